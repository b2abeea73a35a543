// The closed-loop check of an excitation trajectory (docs/serial_chain.md, "Closed-loop check"):
// the serial-chain plant of a `simulate` config tracks the trajectory under the config's
// controller (sampled loop), and at every control instant t_k the simulated joint positions q,
// velocities q' and accelerations q'' and the commanded torques tau_k are measured against the
// limits of a chain description (the datasheet's, e.g. data/robots/panda_dh.yaml):
//   - q(t_k), q'(t_k): the plant state the controller is fed (ideal feedback);
//   - q''(t_k): the plant's own dynamics at that state, both with the command held before t_k
//     (tau_{k-1}) and with the new one (tau_k), since the held command jumps there;
//   - tau_k: the controller's command (before the plant's saturation).
// The plant starts on the trajectory, (q(0), q'(0)) (an excitation starts moving; the robot
// enters it with a ramp that is not part of the check), unless the config sets
// plant.initial_state.
#pragma once

#include <string>
#include <vector>

#include "data/sim_config.h"
#include "design/excitation.h"
#include "models/serial_chain.h"
#include "models/trajectory.h"

namespace adaptune {

struct ClosedLoopCheck {
  std::string config;                   // the simulate config
  bool simulated = false;               // the run reached its end (did not diverge)
  std::string message;                  // why it did not
  int num_instants = 0;                 // control instants measured
  double sample_rate_hz = 0.0;          // of the control loop
  double duration_s = 0.0;              // simulated [s]
  std::vector<JointLimitUsage> usage;   // max over the instants, per joint [-] (1 = at the limit)
  std::vector<JointLimitUsage> when_s;  // the instant of each maximum [s] (same layout)
  double MaxUsage() const { return adaptune::MaxUsage(usage); }
  // One line per usage above max_usage, e.g. "joint 4 velocity: 101.3 % of 2.175 rad/s at
  // t = 0.412 s".
  std::vector<std::string> Exceeded(const SerialChain& limits, double max_usage = 1.0) const;
  bool Passed(double max_usage = 1.0) const { return simulated && MaxUsage() <= max_usage; }
};

// Loads the simulate config at `path` with its `trajectory` replaced by `coefficients` (the
// `type: fourier` map `excite --coefficients` writes) and its `duration_s` by theirs, then
// `overrides`; the plant starts on the trajectory unless plant.initial_state is given. Throws
// ConfigError naming the file for a config the check cannot take: a plant that is not a
// serial_chain with the joints of `limits`, whose state is not (q, q') (actuator lags, LuGre),
// a continuous-time loop, sensors, velocities from differences or an observer (the check reads
// the plant state from the controller's feedback).
SimulationConfig LoadClosedLoopConfig(const std::string& path, const FourierOptions& coefficients,
                                      const SerialChain& limits,
                                      const std::vector<std::string>& overrides = {});

// Simulates `config` (from LoadClosedLoopConfig) and measures the usages against `limits`.
// `torque`: measure the commanded torques (false: their usage stays 0).
ClosedLoopCheck CheckClosedLoop(const SimulationConfig& config, const SerialChain& limits,
                                bool torque = true);

}  // namespace adaptune
