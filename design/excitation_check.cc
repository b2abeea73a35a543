#include "design/excitation_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "data/yaml_reader.h"
#include "design/excitation_spec.h"

namespace adaptune {
namespace {

std::string G17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Num(double v, const char* format = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// The wrapped controller with what it was fed and what it commanded at every control instant
// appended to its diagnostics (logged by the simulator): check_<coordinate>, check_<coordinate>
// _dot and check_<input>, the command before the plant's saturation.
class FeedbackProbe : public Controller {
 public:
  FeedbackProbe(const Controller& inner, const Plant& plant) : inner_(inner) {
    diagnostics_ = inner.Diagnostics();
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < inner.NumAxes(); ++i) {
        const CoordinateInfo& c = plant.Coordinates()[static_cast<size_t>(i)];
        const InputInfo& u = plant.Inputs()[static_cast<size_t>(i)];
        diagnostics_.push_back(
            k == 0   ? ControllerSignalInfo{"check_" + c.name, c.unit, "", ""}
            : k == 1 ? ControllerSignalInfo{"check_" + c.name + "_dot", c.velocity_unit, "", ""}
                     : ControllerSignalInfo{"check_" + u.name, u.unit, "", ""});
      }
  }
  std::string Family() const override { return inner_.Family(); }
  std::string Name() const override { return inner_.Name(); }
  int NumAxes() const override { return inner_.NumAxes(); }
  const ControllerSignalList& ContinuousStates() const override {
    return inner_.ContinuousStates();
  }
  std::vector<double> InitialContinuousState() const override {
    return inner_.InitialContinuousState();
  }
  const ControllerSignalList& DiscreteStates() const override { return inner_.DiscreteStates(); }
  std::vector<double> InitialDiscreteState() const override {
    return inner_.InitialDiscreteState();
  }
  const ControllerSignalList& Diagnostics() const override { return diagnostics_; }
  bool IsDiscreteTime() const override { return inner_.IsDiscreteTime(); }
  void Compute(const ControllerSignals& s, const double* xc, double* tau,
               double* xc_dot) const override {
    inner_.Compute(s, xc, tau, xc_dot);
  }
  void Step(const ControllerSignals& s, const ControlInstant& instant, const double* xc, double* xd,
            double* tau, double* xc_dot, double* diagnostics) const override {
    inner_.Step(s, instant, xc, xd, tau, xc_dot, diagnostics);
    const int n = NumAxes();
    double* out = diagnostics + inner_.NumDiagnostics();
    for (int i = 0; i < n; ++i) {
      out[i] = s.q[i];
      out[n + i] = s.qd[i];
      out[2 * n + i] = tau[i];
    }
  }

 private:
  const Controller& inner_;
  ControllerSignalList diagnostics_;
};

const std::vector<double>& Column(const SimulationLog& log, const std::string& name) {
  const auto it = std::find(log.names.begin(), log.names.end(), name);
  if (it == log.names.end()) throw std::logic_error("closed-loop check: no log channel " + name);
  return log.columns[static_cast<size_t>(it - log.names.begin())];
}

}  // namespace

SimulationConfig LoadClosedLoopConfig(const std::string& path, const FourierOptions& coefficients,
                                      const SerialChain& limits,
                                      const std::vector<std::string>& overrides) {
  std::vector<std::string> all = {"trajectory=" + FourierTrajectoryYaml(coefficients, ""),
                                  "duration_s=" + G17(coefficients.duration_s)};
  all.insert(all.end(), overrides.begin(), overrides.end());
  auto refuse = [&](const std::string& why) {
    throw ConfigError(path + ": the closed-loop check of an excitation " + why);
  };
  const int n = limits.NumJoints();
  auto need_chain = [&](const std::string& got) {
    refuse("needs plant.model serial_chain with " + std::to_string(n) + " joints (those of " +
           limits.Description().name + "); got " + got);
  };
  const std::string model = LoadYamlFile(path, overrides)["plant"].String("model", "");
  if (model != "serial_chain") need_chain(model);  // before the trajectory meets its axes
  SimulationConfig c = LoadSimulationConfig(path, all);
  if (c.plant->Name() != "serial_chain" || c.plant->NumDof() != n)
    need_chain(c.plant->Name() + " with " + std::to_string(c.plant->NumDof()) + " coordinates");
  if (c.plant->NumStates() != 2 * n)
    refuse("reads the plant state (q, q') from the feedback; this plant has " +
           std::to_string(c.plant->NumStates()) + " states (actuator lags or LuGre bristles)");
  const SimulationOptions& o = c.options;
  if (o.mode != ControlMode::kSampled) refuse("needs sampling.mode sampled (control instants)");
  if (!o.sensors.empty() || o.velocity_from_difference ||
      c.observer.type != ObserverConfig::Type::kNone)
    refuse(
        "feeds the true plant state back; remove plant.sensors, sampling.velocity: difference "
        "and the observer");
  if (o.initial_state.empty()) {  // on the trajectory at t = 0
    std::vector<double> q(static_cast<size_t>(n)), qd(q), qdd(q);
    c.trajectory->Evaluate(0.0, q.data(), qd.data(), qdd.data());
    const std::vector<double> xq = c.plant->RestState(q), xv = c.plant->RestState(qd);
    c.options.initial_state = xq;
    for (int j = 0; j < n; ++j) c.options.initial_state[static_cast<size_t>(n + j)] = xv[j];
  }
  c.options.log_every = 1;
  return c;
}

ClosedLoopCheck CheckClosedLoop(const SimulationConfig& c, const SerialChain& limits, bool torque) {
  const Plant& plant = *c.plant;
  const FeedbackProbe probe(*c.controller, plant);
  SimulationProblem problem = c.Problem();
  problem.controller = &probe;
  const SimulationSummary run = Simulate(problem, c.options);

  ClosedLoopCheck check;
  check.config = c.source;
  check.simulated = run.IsUsable();
  check.message = run.message;
  check.sample_rate_hz = 1.0 / c.options.sample_period_s;
  check.duration_s = run.simulated_s;
  const int n = plant.NumDof();
  check.usage.assign(static_cast<size_t>(n), {});
  check.when_s.assign(static_cast<size_t>(n), {});
  const std::vector<double>& t = Column(run.log, "t");
  std::vector<const std::vector<double>*> q, qd, tau;
  for (int j = 0; j < n; ++j) {
    const std::string name = plant.Coordinates()[static_cast<size_t>(j)].name;
    q.push_back(&Column(run.log, "check_" + name));
    qd.push_back(&Column(run.log, "check_" + name + "_dot"));
    tau.push_back(&Column(run.log, "check_" + plant.Inputs()[static_cast<size_t>(j)].name));
  }
  std::vector<double> p =
      c.plant_parameters.empty() ? plant.NominalParameters() : c.plant_parameters;
  std::vector<double> x(static_cast<size_t>(2 * n)), xdot(x), u(static_cast<size_t>(n)), u_prev(u);
  for (size_t k = 0; k < t.size(); ++k) {
    for (int j = 0; j < n; ++j) {
      x[static_cast<size_t>(j)] = (*q[static_cast<size_t>(j)])[k];
      x[static_cast<size_t>(n + j)] = (*qd[static_cast<size_t>(j)])[k];
      const double sat = plant.Actuators()[static_cast<size_t>(j)].saturation;
      const double cmd = (*tau[static_cast<size_t>(j)])[k];
      u[static_cast<size_t>(j)] = sat > 0 ? std::clamp(cmd, -sat, sat) : cmd;  // as applied
    }
    // q'' with the command held up to t_k and with the one applied from t_k.
    for (const std::vector<double>* held : {&u_prev, &u}) {
      if (held == &u_prev && k == 0) continue;
      plant.Derivatives(t[k], x.data(), held->data(), p.data(), xdot.data());
      for (int j = 0; j < n; ++j) {
        JointLimitUsage& u = check.usage[static_cast<size_t>(j)];
        const JointLimitUsage before = u;
        AddUsage(limits.Description().joints[static_cast<size_t>(j)].limits,
                 x[static_cast<size_t>(j)], x[static_cast<size_t>(n + j)],
                 xdot[static_cast<size_t>(n + j)], torque ? (*tau[static_cast<size_t>(j)])[k] : 0.0,
                 &u);
        JointLimitUsage& w = check.when_s[static_cast<size_t>(j)];
        for (auto m : {&JointLimitUsage::position, &JointLimitUsage::velocity,
                       &JointLimitUsage::acceleration, &JointLimitUsage::torque})
          if (u.*m > before.*m) w.*m = t[k];
      }
    }
    u_prev = u;
  }
  check.num_instants = static_cast<int>(t.size());
  return check;
}

std::vector<std::string> ClosedLoopCheck::Exceeded(const SerialChain& limits,
                                                   double max_usage) const {
  std::vector<std::string> lines;
  for (size_t j = 0; j < usage.size(); ++j) {
    const SerialJoint& joint = limits.Description().joints[j];
    const JointLimits& l = joint.limits;
    const bool prismatic = joint.type == JointType::kPrismatic;
    const std::string unit = prismatic ? "m" : "rad", force = prismatic ? " N" : " N m";
    const struct {
      const char* kind;
      double JointLimitUsage::*field;
      std::string limit;
    } items[] = {
        {"position", &JointLimitUsage::position,
         "[" + Num(l.lower) + ", " + Num(l.upper) + "] " + unit},
        {"velocity", &JointLimitUsage::velocity, Num(l.velocity) + " " + unit + "/s"},
        {"acceleration", &JointLimitUsage::acceleration, Num(l.acceleration) + " " + unit + "/s^2"},
        {"torque", &JointLimitUsage::torque, Num(l.effort) + force}};
    for (const auto& item : items)
      if (usage[j].*item.field > max_usage)
        lines.push_back("joint " + std::to_string(j + 1) + " " + item.kind + ": " +
                        Num(100 * usage[j].*item.field, "%.1f") + " % of " + item.limit +
                        " at t = " + Num(when_s[j].*item.field, "%.3f") + " s");
  }
  return lines;
}

}  // namespace adaptune
