// `adaptune design PROBLEM.yaml [-o controller.yaml] [--report report.json]
//  [--markdown report.md] [--json] [--set key=value]...`: controller design by optimising the
// simulated tracking error over scenarios under stability, pole and peak-command constraints
// (docs/design.md).
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "data/work_limits.h"
#include "cli/figure_output.h"

namespace adaptune::cli {

struct DesignOptions {
  std::string problem;                 // PROBLEM.yaml
  std::vector<std::string> overrides;  // --set key=value on the problem file
  std::string output;                  // -o: designed controller config (simulate config)
  std::string report;                  // --report: JSON report file
  std::string markdown;                // --markdown: Markdown report file
  bool json = false;                   // --json: the report on stdout instead of the table
  bool quiet = false;                  // --quiet: no progress line on stderr
  WorkLimits limits;                   // --max-steps, --max-log-rows
  bool progress = false;        // --progress: the progress line also when stderr is not a terminal
  FigureOutputOptions figures;  // --plot, --html
};

void SetupDesign(CLI::App& app, DesignOptions& options);
int RunDesign(const DesignOptions& options, std::ostream& out, std::ostream& err);

}  // namespace adaptune::cli
