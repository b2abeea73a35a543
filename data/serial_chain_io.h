// Serial-chain descriptions from files (models/serial_chain.h, docs/serial_chain.md):
//  - URDF (parsed with urdfdom): revolute, continuous, prismatic and fixed joints; <limit> gives
//    position, velocity and effort limits, <dynamics damping friction> the friction priors,
//    <inertial> the link's inertial prior. Fixed joints and fixed side branches are folded into
//    the link they hang on.
//  - A modified (Craig) DH table in YAML (format in docs/serial_chain.md and
//    data/robots/panda_dh.yaml).
// Both give the same description when they describe the same frames. Bad content throws
// std::invalid_argument naming the file, the element or field, the value and the rule; a file
// that cannot be read throws std::runtime_error.
//
// Link: adaptune_data (the URDF functions link urdfdom; data/CMakeLists.txt).
#pragma once

#include <Eigen/Dense>
#include <string>

#include "models/serial_chain.h"

namespace adaptune {

struct UrdfChainOptions {
  // Last link of the chain. Empty: follow the links while each has a single child (the chain
  // ends at the first link with none or several fixed children).
  std::string tip_link;
  // With tip_link set: moving joints beyond the tip (e.g. a gripper's fingers) are locked at
  // q = 0 and their links folded into the tip's link. False: they are an error.
  bool lock_beyond_tip = false;
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  // [m/s^2] in the root link frame
};

SerialChainDescription LoadUrdfChain(const std::string& path, const UrdfChainOptions& options = {});
// The same from URDF text; `source_name` stands for the file in messages.
SerialChainDescription ParseUrdfChain(const std::string& xml, const std::string& source_name,
                                      const UrdfChainOptions& options = {});

SerialChainDescription LoadDhChain(const std::string& path);
SerialChainDescription ParseDhChain(const std::string& yaml, const std::string& source_name);

}  // namespace adaptune
