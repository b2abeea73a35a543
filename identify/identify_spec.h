// The identification spec (`adaptune identify SPEC.yaml`): model, logged runs with roles,
// windows and weights, the channel map, preprocessing, method options and per-parameter setup;
// running it (load, preprocess, fit, validate) and writing the fitted-parameter YAML, the report
// JSON and the `--expect` regression check. The schema is documented in docs/identify.md.
#ifndef ADAPTUNE_IDENTIFY_IDENTIFY_SPEC_H_
#define ADAPTUNE_IDENTIFY_IDENTIFY_SPEC_H_

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "data/yaml_reader.h"
#include "identify/idim.h"
#include "identify/regression.h"

namespace adaptune {

// One logged run of the spec.
struct RunSpec {
  std::string file;         // resolved path
  std::string file_given;   // as written in the spec (or on the command line)
  std::string label;        // name in reports; default: the file name without folder
  bool validation = false;  // role: estimation (false, default) or validation (true)
  RunSelection selection;   // time window [s] and weight
};

struct IdentifySpec {
  std::string source;           // spec file ("" for a spec given as text)
  std::string description;      // free text
  std::string method = "idim";  // "idim"; "oe" is reserved for the output-error method
  IdentifyModel model;
  std::vector<RunSpec> runs;
  ChannelMap channels;
  PreprocessOptions preprocess;
  IdimOptions idim;
  std::vector<ParameterSetup> parameters;  // one per model parameter
  YAML::Node oe;  // the `oe:` section, passed through unread to the output-error method
};

// Resolves a data file named in a spec: absolute paths as they are; a relative path against the
// spec's folder `spec_dir`, then against the current directory. Throws std::invalid_argument
// naming `field` and the paths tried when none exists.
std::string ResolveDataPath(const std::string& file, const std::string& spec_dir,
                            const std::string& field);

// Reads and checks a spec (overrides `--set KEY=VALUE` applied first). Throws ConfigError
// (file:line:col, field, value, rule) for bad input.
IdentifySpec LoadIdentifySpec(const std::string& path,
                              const std::vector<std::string>& overrides = {});
IdentifySpec ParseIdentifySpec(const Field& root);

// What happened to one run.
struct RunOutcome {
  std::string label;
  std::string file;
  bool validation = false;
  std::string sha256;  // of the file's bytes
  int rows = 0;        // regression rows from this run
  double sample_period_s = 0.0;
  std::vector<FitQuality> quality;  // per axis (cross-test quality for validation runs)
};

struct IdentificationResult {
  IdimSummary idim;
  std::vector<RunOutcome> runs;       // in spec order
  std::vector<std::string> warnings;  // preprocessing and fit warnings
  double load_s = 0.0;                // reading the runs and hashing them [s]
  double preprocess_s = 0.0;          // building the regressions [s]
  double solve_s = 0.0;               // the fit [s]
  double validate_s = 0.0;            // cross-tests [s]
};

// Loads every run, builds the joint regression of the estimation runs, fits it and cross-tests
// the validation runs. Throws std::invalid_argument (bad data, naming the file) or
// std::runtime_error (unreadable files); a solver failure is IdimSummary::status.
IdentificationResult RunIdentification(const IdentifySpec& spec);

// The fitted-parameter YAML (docs/identify.md): method, model, regressor, spec, inputs with
// sha256, and `parameters: {NAME: {value, sigma, sigma_pct, unit, lower, upper, fixed,
// identifiable}}`, readable by `simulate` through `model_parameters_file:`.
std::string FittedParametersYaml(const IdentifySpec& spec, const IdentificationResult& result);

// The report JSON with every figure (estimates, sigma, covariance, correlation, condition
// numbers, quality per run, unidentifiable directions, warnings, preprocessing, timings).
std::string ReportJson(const IdentifySpec& spec, const IdentificationResult& result);

// One expected value of an `--expect` file.
struct ExpectedParameter {
  std::string name;
  double value = 0.0;
  double rtol = 0.0;  // relative tolerance
  double atol = 0.0;  // absolute tolerance [unit]
};

// Reads an expected-parameters file: `parameters: {NAME: VALUE | {value, rtol, atol}}` with
// optional top-level `rtol`/`atol` defaults (a fitted-parameter YAML is accepted as well).
// Tolerances: per parameter, else `cli_rtol` when >= 0, else the file's `rtol`, else 1e-3; atol
// per parameter, else the file's, else 0. Throws ConfigError for a bad file.
std::vector<ExpectedParameter> LoadExpectedParameters(const std::string& path, double cli_rtol);

// Messages for every expected parameter that is missing from `fit` or drifts:
// |value - expected| > atol + rtol |expected|, e.g.
// "Fv = 210.1 N s/m; expected 203.5 +- 0.2035 (rtol 0.001, atol 0)". Empty when all agree.
std::vector<std::string> CheckExpected(const ParameterFit& fit,
                                       const std::vector<ExpectedParameter>& expected);

}  // namespace adaptune

#endif  // ADAPTUNE_IDENTIFY_IDENTIFY_SPEC_H_
