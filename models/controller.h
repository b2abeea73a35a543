// The controller interface shared by every control family (Slotine-Li / PD in slotine_li.h,
// RFPT in rfpt.h). A controller is a const description; the simulator owns its states:
//   - continuous states x_c (e.g. the Slotine-Li estimates a_hat): integrated with the plant in
//     continuous mode, by forward Euler over each control period in sampled mode;
//   - discrete states x_d (e.g. RFPT's previous deformed input): updated at each control instant
//     (sampled mode only);
//   - diagnostics: signals computed at each control instant and logged, not fed back.
// All three are declared with names and units and are logged by the simulator.
#pragma once

#include <string>
#include <vector>

namespace adaptune {

// A declared controller state or diagnostic signal.
struct ControllerSignalInfo {
  std::string name;      // e.g. "P1", "r_q1", "sigma_eps_q3"
  std::string unit;      // SI unit, e.g. "kg", "m/s^2", "1"
  std::string log_name;  // log channel, e.g. "P1_hat" (empty = name)
  std::string description;
  const std::string& LogName() const { return log_name.empty() ? name : log_name; }
};
using ControllerSignalList = std::vector<ControllerSignalInfo>;

// Signals of one controller evaluation, all in controller coordinates (NumAxes() each).
struct ControllerSignals {
  const double* q;      // measured positions
  const double* qd;     // measured rates
  const double* q_d;    // desired positions
  const double* qd_d;   // desired rates
  const double* qdd_d;  // desired accelerations
};

// One control instant of a sampled loop.
struct ControlInstant {
  long k = 0;             // instant index, t = t_k
  double t = 0.0;         // [s]
  double period_s = 0.0;  // control period T_s [s]
};

class Controller {
 public:
  virtual ~Controller() = default;
  // The family's config name ("slotine_li", "pd", "rfpt", ...).
  virtual std::string Family() const = 0;
  // The controller's model (e.g. the regressor "rt_robot"), for reports.
  virtual std::string Name() const = 0;
  virtual int NumAxes() const = 0;

  virtual const ControllerSignalList& ContinuousStates() const { return Empty(); }
  virtual std::vector<double> InitialContinuousState() const { return {}; }
  virtual const ControllerSignalList& DiscreteStates() const { return Empty(); }
  virtual std::vector<double> InitialDiscreteState() const { return {}; }
  virtual const ControllerSignalList& Diagnostics() const { return Empty(); }
  int NumContinuousStates() const { return static_cast<int>(ContinuousStates().size()); }
  int NumDiscreteStates() const { return static_cast<int>(DiscreteStates().size()); }
  int NumDiagnostics() const { return static_cast<int>(Diagnostics().size()); }
  // True when the law exists only at control instants (the simulator then refuses continuous
  // mode); the default: it has discrete states.
  virtual bool IsDiscreteTime() const { return NumDiscreteStates() > 0; }

  // Continuous-time law: the command tau (NumAxes) and x_c' (NumContinuousStates) from the
  // signals and x_c. Discrete-time controllers do not have one (throws std::logic_error).
  virtual void Compute(const ControllerSignals& s, const double* xc, double* tau,
                       double* xc_dot) const;
  // One control instant: tau, x_c' at t_k, the discrete state advanced in place (x_d(k) ->
  // x_d(k+1)) and the diagnostics (NumDiagnostics). Default: Compute (no discrete states).
  virtual void Step(const ControllerSignals& s, const ControlInstant& instant, const double* xc,
                    double* xd, double* tau, double* xc_dot, double* diagnostics) const;

 private:
  static const ControllerSignalList& Empty();
};

}  // namespace adaptune
