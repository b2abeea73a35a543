// The closed-loop simulator: owns the plant state, the controller's states, the clock, the
// zero-order hold and the log. Plant + controller + trajectory are const descriptions.
//
// Sampled mode (slotine-li.md §2, §4.6; benchmark W1): at t_k = k T_s the plant is measured
// (sensors: quantisation, noise; observer), the controller computes tau_k from its current states
// and advances its discrete states, its continuous states (Slotine-Li: the estimates) are updated
// by forward Euler  a_{k+1} = a_k + T_s a_dot(t_k)  (tau_k uses a_k), and the plant is integrated
// over [t_k, t_k+1] with tau_k held (fixed-step RK4 with `substeps` steps, or an adaptive
// error-controlled Dormand-Prince 5(4) step). Continuous mode: plant and controller continuous
// states form one ODE, the controller is evaluated inside every integrator stage; discrete-time
// controllers are refused there.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "models/controller.h"
#include "models/plant.h"
#include "models/trajectory.h"

namespace adaptune {

enum class ControlMode { kSampled, kContinuous };
// kRk4: classic fixed-step RK4; kEuler: fixed-step forward Euler (the RFPT sources' own programs,
// rfpt.md §3.3: Euler at T_s / 10); kDopri5: error-controlled Dormand-Prince 5(4).
enum class IntegratorKind { kRk4, kDopri5, kEuler };

// Linear one-step-ahead predictor of one plant coordinate, run at the control instants (sampled
// mode; slotine-li.md §3, thesis §5.3 / App. E):
//   x̂(k+1|k) = A x̂(k|k−1) + B [u_i(k) − coulomb sign x̂_1] + K (y_j(k) − C x̂(k|k−1)),
// y_j the measured (sensor) position of coordinate `dof`, u_i the saturated command of input
// `input`. x̂_0 is the position and x̂_1 the velocity estimate; they replace the measured position
// and velocity of `dof` fed to the controller. For the thesis model (5.1) A, B come from
// AxisObserverModel (B includes 1/P_m) and K = A L from DesignSteadyStateKalman
// (design/observer.h).
struct AxisObserverSpec {
  int dof = 0;           // observed plant coordinate (index into Plant::Coordinates())
  int input = 0;         // plant input whose command drives the model (index into Plant::Inputs())
  Eigen::MatrixXd A;     // n x n state transition, n >= 2 (x̂_0 position, x̂_1 velocity)
  Eigen::VectorXd B;     // n: response to one unit of command (N or N m) over one sample
  Eigen::RowVectorXd C;  // 1 x n: measured position = C x
  Eigen::VectorXd K;     // n: predictor gain (estimate = kPredicted)
  Eigen::VectorXd L;     // n: measurement-update gain (estimate = kFiltered; K is then A L)
  double coulomb = 0.0;  // Coulomb level subtracted from the command [N or N m], >= 0; 0 = none
  std::vector<double> initial_estimate;  // x̂(0|−1), n values; empty = [first measurement, 0, ...]
};

// The observer in the loop: which estimate is fed back, and one predictor per observed coordinate.
struct ObserverSpec {
  enum class Estimate {
    kPredicted,  // x̂(k|k−1): computed before y(k) arrives (the thesis's one-step-ahead observer)
    kFiltered,  // x̂(k|k) = x̂(k|k−1) + L (y(k) − C x̂(k|k−1)); then x̂(k+1|k) = A x̂(k|k) + B u
  };
  Estimate estimate = Estimate::kPredicted;
  std::vector<AxisObserverSpec> axes;  // empty = no observer
  bool Enabled() const { return !axes.empty(); }
};

// An external force or torque d(t) on the mechanism along one plant input: added to the force
// the mechanism sees (B (u_applied + d), after saturation and after any actuator lag), unknown
// to the controller. Evaluated at the integrator's stage times. Zero before start_s.
struct DisturbanceSpec {
  enum class Shape {
    kConstant,  // d = value for t >= start_s
    kStep,      // d = value for start_s <= t < end_s
    kSine,  // d = offset + amplitude sin(2 pi frequency_hz (t - start_s) + phase_rad), t >= start_s
    kPulseTrain,  // d = value while (t - start_s) mod period_s < duty period_s, t >= start_s
  };
  int input = 0;  // plant input index (Plant::Inputs()); the unit is that input's (N or N m)
  Shape shape = Shape::kConstant;
  double value = 0.0;    // constant, step, pulse_train level [N or N m]
  double start_s = 0.0;  // onset [s], >= 0
  double end_s = std::numeric_limits<double>::infinity();  // step: end [s], > start_s
  double amplitude = 0.0;                                  // sine amplitude [N or N m]
  double frequency_hz = 0.0;                               // sine frequency [Hz], >= 0
  double phase_rad = 0.0;                                  // sine phase at start_s [rad]
  double offset = 0.0;                                     // sine offset [N or N m]
  double period_s = 1.0;                                   // pulse_train period [s], > 0
  double duty = 0.5;  // pulse_train fraction of the period at `value`, in (0, 1]
  double Evaluate(double t) const;
  // Throws std::invalid_argument naming `field` (e.g. "disturbances[0]"); the input index is
  // checked against the plant in Simulate().
  void Validate(const std::string& field) const;
};

struct SimulationOptions {
  double duration_s = 1.0;  // simulated time [s], > 0
  ControlMode mode = ControlMode::kSampled;
  double sample_period_s = 1e-3;  // sampled mode: control period T_s [s]
  int substeps = 10;              // RK4 / Euler steps per control period (sampled mode), >= 1
  // Sampled mode: also measure the tracking error at every integration point between the
  // control instants (OutputMetrics::inter_sample). The control-instant metrics (`whole`,
  // `window`; benchmark W1's convention) are unchanged either way. Default off here (a
  // simulate config turns it on by default: metrics.inter_sample).
  bool inter_sample_metrics = false;
  double step_s = 1e-4;  // continuous mode: RK4 / Euler step, adaptive max step [s]
  IntegratorKind integrator = IntegratorKind::kRk4;
  double rel_tol = 1e-8;   // adaptive integrator relative tolerance
  double abs_tol = 1e-10;  // adaptive integrator absolute tolerance
  // Log every `log_every`-th metric sample (sampled mode: control instants; continuous mode:
  // integrator grid points t_j = j step_s). 1 = all.
  int log_every = 1;
  // Divergence: a tracking error whose magnitude exceeds this (output unit) or is non-finite,
  // or a state entry whose magnitude exceeds `state_bound` or is non-finite, stops the run.
  double error_bound = 1e3;
  double state_bound = 1e9;
  // Metrics are also reported over [window_start_s, window_end_s] when window_end_s >
  // window_start_s.
  double window_start_s = 0.0;
  double window_end_s = 0.0;
  std::uint64_t seed = 1;  // measurement-noise generator seed
  FeedbackOptions feedback;
  std::vector<SensorSpec> sensors;  // per plant DOF; empty = ideal
  // Sampled mode: velocity measured as the backward difference of the measured positions
  // instead of the true (noisy) velocity.
  bool velocity_from_difference = false;
  // Initial plant state; empty = at rest at the trajectory's start.
  std::vector<double> initial_state;
  // Sampled mode: observer estimates replace the measured position and velocity of the observed
  // coordinates (after sensors and velocity_from_difference). Empty = off. Checked against the
  // plant in Simulate() (indices, sizes); continuous mode with an observer is invalid.
  ObserverSpec observer;
  // External disturbances (summed per input); empty = none, and the run is bit-identical to one
  // without this field. Each present input is logged as d_<input>.
  std::vector<DisturbanceSpec> disturbances;
  void Validate() const;  // throws std::invalid_argument naming the field
};

struct ErrorMetrics {
  double max_abs = 0.0;   // max |e| [output unit]
  double mean_abs = 0.0;  // mean |e|
  double rms = 0.0;       // sqrt(mean e^2)
  int samples = 0;
};

// Error of the position and velocity fed back to the controller (after sensors, differencing
// and observer) against the true plant state, at the control instants k = 0 .. N−1.
struct FeedbackErrorMetrics {
  std::string name;           // coordinate name
  std::string unit;           // position unit (m or rad)
  std::string velocity_unit;  // m/s or rad/s
  ErrorMetrics position;
  ErrorMetrics velocity;
};

struct OutputMetrics {
  std::string name;
  std::string unit;
  ErrorMetrics whole;
  ErrorMetrics window;  // samples == 0 when no window was set
  // Sampled mode with SimulationOptions::inter_sample_metrics: the same figures over the
  // control instants and every integration point between them (RK4/Euler substeps, accepted
  // Dormand-Prince steps), so the motion between samples is measured too; samples == 0 when
  // not computed.
  ErrorMetrics inter_sample;
  ErrorMetrics inter_sample_window;
};

// Column-oriented log: channel names/units and one vector per channel (first channel "t").
struct SimulationLog {
  std::vector<std::string> names;
  std::vector<std::string> units;
  std::vector<std::vector<double>> columns;
};

enum class SimulationStatus { kOk, kDiverged };

struct SimulationSummary {
  SimulationStatus status = SimulationStatus::kOk;
  std::string message;
  double diverged_at_s = std::numeric_limits<double>::quiet_NaN();
  double simulated_s = 0.0;
  std::vector<OutputMetrics> metrics;  // per plant output
  // Sampled mode: per plant coordinate (empty in continuous mode, where feedback is exact).
  std::vector<FeedbackErrorMetrics> feedback_errors;
  // The controller's continuous states at the end (Slotine-Li: the estimates a_hat) and its
  // discrete states after the last control instant.
  std::vector<double> final_estimates;
  std::vector<double> final_discrete_state;
  std::vector<double> final_state;
  std::vector<double> peak_command;  // max |tau_i| per input over the run (input unit)
  long derivative_evaluations = 0;
  SimulationLog log;
  double wall_time_s = 0.0;
  bool IsUsable() const { return status == SimulationStatus::kOk; }
  std::string BriefReport() const;
};

struct SimulationProblem {
  const Plant* plant = nullptr;
  std::vector<double> plant_parameters;  // empty = plant nominal
  const Controller* controller = nullptr;
  const Trajectory* trajectory = nullptr;
};

// Runs one closed-loop simulation. Bad input throws std::invalid_argument; divergence is a status.
SimulationSummary Simulate(const SimulationProblem& problem, const SimulationOptions& options);

}  // namespace adaptune
