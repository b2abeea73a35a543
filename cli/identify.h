// `adaptune identify SPEC.yaml [--set key=value]... [--run FILE]... [--validate FILE]...
//  [-o fitted.yaml] [--report report.json] [--residuals series.csv|.mat] [--json]
//  [--expect EXPECTED.yaml [--rtol R]] [--max-steps N]`
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "cli/figure_output.h"
#include "data/work_limits.h"

namespace adaptune::cli {

struct IdentifyOptions {
  std::string spec;                    // identification spec (YAML)
  std::vector<std::string> overrides;  // --set key=value
  std::vector<std::string> runs;       // --run: replace the spec's estimation runs
  std::vector<std::string> validate;   // --validate: add validation runs
  std::string output;                  // -o: fitted-parameter YAML
  std::string report;                  // --report: report JSON
  std::string residuals;               // --residuals: measured/predicted/residual series
  bool json = false;                   // --json: report JSON on stdout
  std::string expect;                  // --expect: expected-parameter YAML
  double rtol = -1.0;                  // --rtol: default relative tolerance (< 0 = the file's)
  bool progress = false;  // --progress: the progress line of an oe fit also when not a terminal
  FigureOutputOptions figures;          // --plot, --html
  double max_steps = kDefaultMaxSteps;  // --max-steps: integrator steps of an oe fit
};

void SetupIdentify(CLI::App& app, IdentifyOptions& options);
int RunIdentify(const IdentifyOptions& options, std::ostream& out, std::ostream& err);

}  // namespace adaptune::cli
