// `adaptune emit FILE --format yaml|ros2_control|header|urdf|mujoco [-o OUT]`: a (designed)
// controller config's gains for the target (a ros2_control parameter file for pid_controller or
// joint_trajectory_controller, a C header with the full law, or a YAML summary), or the joint
// friction of an `identify` fitted-parameter YAML as URDF <dynamics> / MuJoCo joint attributes
// (docs/design.md, "adaptune emit"; ../shared/spec/ros2_control.md).
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace adaptune::cli {

struct EmitOptions {
  // yaml/ros2_control/header: a simulate config (e.g. written by `design -o`); urdf/mujoco: a
  // fitted-parameter YAML written by `identify -o`.
  std::string config;
  std::vector<std::string> overrides;  // --set key=value
  std::string format = "yaml";         // yaml, ros2_control, header, urdf or mujoco
  // ros2_control: pid_controller or joint_trajectory_controller.
  std::string ros2_controller = "pid_controller";
  std::string output;                        // -o FILE; empty = stdout
  std::string name = "adaptune_controller";  // --name: ROS node name / C identifier prefix
  std::vector<std::string> joints;           // --joints: joint names; empty = the plant's
};

void SetupEmit(CLI::App& app, EmitOptions& options);
// Warnings (what the target cannot hold) go to `err` as "warning: ..." lines.
int RunEmit(const EmitOptions& options, std::ostream& out, std::ostream& err);

}  // namespace adaptune::cli
