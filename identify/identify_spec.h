// The identification spec (`adaptune identify SPEC.yaml`): model, logged runs with roles,
// windows and weights, the channel map, preprocessing, method options and per-parameter setup;
// running it (load, preprocess, fit, validate) and writing the fitted-parameter YAML, the report
// JSON and the `--expect` regression check. The schema is documented in docs/identify.md.
#ifndef ADAPTUNE_IDENTIFY_IDENTIFY_SPEC_H_
#define ADAPTUNE_IDENTIFY_IDENTIFY_SPEC_H_

#include <yaml-cpp/yaml.h>

#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "data/interleaved_text.h"
#include "data/logged_run.h"
#include "data/yaml_reader.h"
#include "identify/idim.h"
#include "identify/output_error.h"
#include "identify/regression.h"
#include "identify/serial_chain_identify.h"

namespace adaptune {

// One logged run of the spec.
struct RunSpec {
  std::string file;         // resolved path
  std::string file_given;   // as written in the spec (or on the command line)
  std::string label;        // name in reports; default: the file name without folder
  bool validation = false;  // role: estimation (false, default) or validation (true)
  RunSelection selection;   // time window [s] and weight
  // `text_files:` instead of `file:`: the run spread over plain-text files of interleaved
  // numbers (data/interleaved_text.h); `file` is then the first of them.
  std::vector<InterleavedTextFile> text_files;
};

// A signal taken from a logged run: scale * channel, the scale a number or a run scalar.
struct ScaledChannel {
  std::string channel;       // channel name
  double scale = 1.0;        // [signal unit per channel unit], default 1
  std::string scale_scalar;  // name of a run scalar used as the scale ("" = none)
};

// Where one plant state's initial value comes from (at the first sample of a run's window).
struct InitialStateSource {
  std::string state;            // a Plant::StateNames() entry, e.g. "q", "phi1_dot"
  double value = 0.0;           // the value when `source.channel` is empty [state unit]
  ScaledChannel source;         // else scale * channel at the first sample (derivative 0) ...
  int derivative = 0;           // ... or its rate (1): central difference over +-half_width samples
  int half_width_samples = 10;  // >= 1; one-sided at the ends of the file
};

// The `oe:` section: the output-error problem built from the spec's runs (docs/identify.md).
struct OeSpec {
  std::string plant_model;  // oe.plant.model (a MakePlant name, or serial_chain)
  std::string chain_file;   // serial_chain: oe.plant.chain, resolved
  // The simulated plant, built from plant_model and plant_options (a serial chain from its file).
  std::shared_ptr<const Plant> plant;
  PlantOptions plant_options;                      // friction and actuators
  std::map<std::string, double> parameter_values;  // oe.plant.parameters [unit]
  bool initial_from_idim = false;                  // oe.initial: idim | given
  OeExcitation excitation = OeExcitation::kOpenLoop;
  // emps_cascade gains: a number, a run scalar, or NaN/"" = the run scalar of the gain's name when
  // present, else EmpsCascadeOptions' benchmark value.
  double kp = std::numeric_limits<double>::quiet_NaN();    // [1/s]
  double kv = std::numeric_limits<double>::quiet_NaN();    // [V/(m/s)]
  double gtau = std::numeric_limits<double>::quiet_NaN();  // [N/V]
  std::string kp_scalar, kv_scalar, gtau_scalar;
  double saturation_V = 10.0;                                  // [V], 0 = none
  std::vector<std::pair<std::string, ScaledChannel>> outputs;  // plant output -> channel
  std::vector<std::pair<std::string, ScaledChannel>> inputs;   // open loop: plant input -> channel
  ScaledChannel reference;                                     // emps_cascade: qr [m]
  // joint_pd: the reference of every plant coordinate, and optionally its rate (absent: central
  // differences of the reference on the run's grid), in coordinate order.
  std::vector<std::pair<std::string, ScaledChannel>> joint_reference, joint_reference_rate;
  std::vector<double> pd_kp, pd_kd;  // joint_pd gains, one per input (oe.pd.Kp, oe.pd.Kd)
  std::vector<std::pair<std::string, ScaledChannel>> command;  // emps_cascade, optional
  double sample_period_s = 0.0;                   // [s]; 0 = the median spacing of the time channel
  std::vector<InitialStateSource> initial_state;  // states not listed start at 0
  std::vector<std::string> estimate_initial_state;  // per run, for estimation runs
  std::vector<OutputErrorParameter> estimate;       // the free parameters (initial NaN = default)
  OutputErrorOptions options;
};

struct IdentifySpec {
  std::string source;           // spec file ("" for a spec given as text)
  std::string description;      // free text
  std::string method = "idim";  // "idim" or "oe"
  // The idim model, channel map, preprocessing, options and parameters: the fit itself for
  // method idim; for method oe only the starting point of `oe.initial: idim` (then required).
  bool has_idim_model = true;  // false: an oe spec without `model:`
  IdentifyModel model;
  SerialChainModelSpec chain;  // model: {serial_chain: ...} (chain.regressor null otherwise)
  std::vector<RunSpec> runs;
  ChannelMap channels;
  PreprocessOptions preprocess;
  IdimOptions idim;
  std::vector<ParameterSetup> parameters;  // one per model parameter
  OeSpec oe;                               // method oe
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

// Measured and predicted samples of one fitted signal of a run (for figures): idim, the
// force/torque of one axis and the regression's prediction X theta; oe, a simulated output.
struct SignalTrace {
  std::string signal;             // as in FitQuality::signal
  std::string unit;               // the signal's unit
  std::vector<double> t_s;        // the time of each row (idim: of the regression row) [s]
  std::vector<double> measured;   // [unit]
  std::vector<double> predicted;  // [unit]
  int axis = 0;                   // the axis (force/torque channel) of the signal
};

// What happened to one run.
struct RunOutcome {
  std::string label;
  std::string file;
  bool validation = false;
  std::string sha256;  // of the file's bytes
  int rows = 0;        // regression rows (idim) or simulated samples (oe) from this run
  double sample_period_s = 0.0;
  // idim: per axis (cross-test quality for validation runs); oe: per matched output of the
  // simulated run (validation runs: simulated with the fitted parameters).
  std::vector<FitQuality> quality;
  // oe: the initial state the simulation started from (fitted where estimated).
  std::vector<std::string> state_names;
  std::vector<double> initial_state;
  std::string simulation_message;   // oe: why the simulation of this run failed ("" = ok)
  std::vector<SignalTrace> traces;  // one per entry of `quality`
};

struct IdentificationResult {
  std::string method = "idim";  // "idim" or "oe"
  IdimSummary idim;       // method idim: the fit; method oe with initial idim: the starting point
  bool has_idim = false;  // idim ran
  OutputErrorSummary oe;  // method oe: the fit
  std::string oe_problem_plant;  // method oe: the plant's Describe() line
  // The fit of the method; its solver status.
  const ParameterFit& Fit() const { return method == "oe" ? oe.fit : idim.fit; }
  bool IsSolutionUsable() const {
    return method == "oe" ? oe.IsSolutionUsable() : idim.IsSolutionUsable();
  }
  std::string SolverMessage() const { return method == "oe" ? oe.message : idim.message; }
  std::vector<RunOutcome> runs;       // in spec order
  std::vector<std::string> warnings;  // preprocessing and fit warnings
  double load_s = 0.0;                // reading the runs and hashing them [s]
  double preprocess_s = 0.0;          // building the regressions [s]
  double solve_s = 0.0;               // the fit [s]
  double validate_s = 0.0;            // cross-tests / validation simulations [s]
  double idim_s = 0.0;                // oe with initial idim: the idim fit [s]
  // Serial chains: 100 ||tau - Y_b beta|| / ||tau|| over every joint of the estimation runs,
  // and the feasible fit (when enabled).
  double relative_error_all_pct = std::numeric_limits<double>::quiet_NaN();
  FeasibleChainFit feasible;
  double feasible_s = 0.0;  // the feasible fit [s]
};

// Method idim: loads every run, builds the joint regression of the estimation runs, fits it and
// cross-tests the validation runs. Method oe: loads every run, (initial idim: fits idim on the
// estimation runs first), fits the output-error problem of the estimation runs and simulates
// every validation run with the fitted parameters. Throws std::invalid_argument (bad data, naming
// the file) or std::runtime_error (unreadable files); a solver failure is IdimSummary::status.
IdentificationResult RunIdentification(const IdentifySpec& spec);

// The measured, predicted and residual series of every run and axis of an idim result as one
// table, row by row: channels run (index into result.runs), validation (0/1), axis, t [s],
// measured, predicted, residual (= measured - predicted) [the axis's force/torque unit]. Empty
// (no channels) for method oe.
LoggedRun PredictionSeries(const IdentificationResult& result);

// The fitted-parameter YAML (docs/identify.md): method, model, regressor, spec, inputs with
// sha256, and `parameters: {NAME: {value, sigma, sigma_pct, unit, lower, upper, fixed,
// identifiable}}`, readable by `simulate` through `model_parameters_file:`.
std::string FittedParametersYaml(const IdentifySpec& spec, const IdentificationResult& result);

// The serial-chain part of the brief report: the standard->base map of every base parameter,
// the relative error over all joints and the feasible fit. "" for other models.
std::string SerialChainBrief(const IdentifySpec& spec, const IdentificationResult& result);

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
