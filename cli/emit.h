// `adaptune emit CONTROLLER.yaml --format ros2_control|header|yaml [-o FILE]`: the gains of a
// (designed) controller config for the target: a ros2_control parameter file, a C header, or a
// plain YAML summary (docs/design.md, "emit").
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace adaptune::cli {

struct EmitOptions {
  std::string config;                        // a simulate config (e.g. written by `design -o`)
  std::vector<std::string> overrides;        // --set key=value
  std::string format = "yaml";               // ros2_control, header or yaml
  std::string output;                        // -o FILE; empty = stdout
  std::string name = "adaptune_controller";  // --name: ROS node / C identifier prefix
};

void SetupEmit(CLI::App& app, EmitOptions& options);
int RunEmit(const EmitOptions& options, std::ostream& out, std::ostream& err);

}  // namespace adaptune::cli
