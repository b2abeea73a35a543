// One control cycle of the sampled loop that Simulate runs (simulator.h), from a given state:
// the one-period map z_{k+1} = F_k(z_k) that analyses of a discrete-time loop need (e.g. the
// numerical sampled-loop map of design/sampled_map.h). The cycle is Simulate's own phases
// (measure, control, hold, integrate) on the same plant, controller, trajectory, integrator and
// disturbances, so a cycle from the state Simulate has at t_k gives the state it has at t_k+1.
#pragma once

#include <memory>
#include <vector>

#include "models/simulator.h"

namespace adaptune {

// The sampled loop's state at control instant k, before that instant's measurement: the plant
// state x(t_k), the controller's continuous states x_c(t_k) and its discrete states x_d(k) (what
// the previous instants left).
struct LoopState {
  long k = 0;
  std::vector<double> plant;       // Plant::NumStates()
  std::vector<double> continuous;  // Controller::NumContinuousStates()
  std::vector<double> discrete;    // Controller::NumDiscreteStates()
};

// t_k of Simulate's sampled clock: k / f_s when the rate 1/T_s is a whole number (no accumulated
// rounding), else k T_s [s].
double ControlInstantTime(long k, double sample_period_s);

// The control cycle of one problem. The measurement is ideal: sensors (noise, quantisation),
// velocity by difference and the observer are left out (their memories and random draws are not
// part of LoopState), so for a config with ideal sensors Step reproduces Simulate bit for bit.
class ControlCycle {
 public:
  // Sampled mode only. Throws std::invalid_argument for a continuous-mode option set, or for
  // anything Simulate refuses.
  ControlCycle(const SimulationProblem& problem, const SimulationOptions& options);
  ~ControlCycle();
  ControlCycle(const ControlCycle&) = delete;
  ControlCycle& operator=(const ControlCycle&) = delete;

  // The state Simulate starts from (k = 0).
  LoopState Initial() const;
  // z_{k+1} from z_k. `tau` (inputs) and `diagnostics` (Controller::NumDiagnostics()), when not
  // null, receive the saturated command held over the cycle and the controller's diagnostics at
  // t_k. Throws std::invalid_argument for a state of the wrong size.
  LoopState Step(const LoopState& z, std::vector<double>* tau = nullptr,
                 std::vector<double>* diagnostics = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adaptune
