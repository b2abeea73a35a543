// `adaptune simulate CONFIG.yaml... [--set key=value]... [-o run.csv|run.mat] [--json]`
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "data/work_limits.h"
#include "cli/figure_output.h"

namespace adaptune::cli {

struct SimulateOptions {
  std::vector<std::string> configs;
  std::vector<std::string> overrides;  // --set key=value
  std::string output;                  // -o: log file (.csv or .mat)
  bool json = false;
  WorkLimits limits;  // --max-steps, --max-log-rows
  FigureOutputOptions figures;  // --plot, --html
};

void SetupSimulate(CLI::App& app, SimulateOptions& options);
int RunSimulate(const SimulateOptions& options, std::ostream& out, std::ostream& err);

}  // namespace adaptune::cli
