#include "models/rfpt.h"

#include <cmath>
#include <stdexcept>

#include "models/regressor_registry.h"

namespace adaptune {
namespace {

[[noreturn]] void Fail(const std::string& msg) { throw std::invalid_argument(msg); }

// Discrete state: [cycle, then per axis kRfptAxisStates entries]; diagnostics:
// kRfptAxisDiagnostics per axis.

void CheckOptions(const RfptOptions& o, int n, const std::string& field) {
  ValidateKinematicBlock(o.kinematic, n, field);
  auto finite = [&](const char* name, double v, bool ok, const char* rule) {
    if (!std::isfinite(v) || !ok)
      Fail(field + "." + name + " = " + FormatValue(v) + "; expected " + rule);
  };
  finite("K", o.K, o.K != 0.0, "finite and != 0");
  finite("B", o.B, o.B == 1.0 || o.B == -1.0, "+1 or -1");
  finite("A", o.A, o.A > 0, "> 0");
  finite("alpha_per_s", o.alpha_per_s, o.alpha_per_s > 0, "> 0");
  finite("eps_goal", o.eps_goal, o.eps_goal > -1 && o.eps_goal < 0, "in (-1, 0)");
  finite("eps_denominator", o.eps_denominator, o.eps_denominator >= 0, ">= 0");
  finite("sensitivity_window_s", o.sensitivity_window_s, o.sensitivity_window_s > 0, "> 0");
  if (o.warmup_cycles < 1)
    Fail(field + ".warmup_cycles = " + std::to_string(o.warmup_cycles) + "; expected >= 1");
  if (o.tune_wait_cycles < 3)
    Fail(field + ".tune_wait_cycles = " + std::to_string(o.tune_wait_cycles) +
         "; expected >= 3 (the estimate needs three inputs made with the new A)");
  if (!o.deform_axes.empty() && static_cast<int>(o.deform_axes.size()) != n)
    Fail(field + ".deform_axes: " + std::to_string(o.deform_axes.size()) + " entries; expected " +
         std::to_string(n) + " (one per axis)");
  for (const auto* names : {&o.axis_names, &o.axis_units})
    if (!names->empty() && static_cast<int>(names->size()) != n)
      Fail(field + ": " + std::to_string(names->size()) + " axis names/units; expected " +
           std::to_string(n));
}

template <class Regressor>
class RfptController final : public Controller {
 public:
  static constexpr int n = Regressor::kAxes, m = Regressor::kParams;

  RfptController(const RfptOptions& o, const std::string& field) : o_(o) {
    CheckOptions(o, n, field);
    if (static_cast<int>(o.model_parameters.size()) != m)
      Fail(field + ".model_parameters = " + FormatValues(o.model_parameters) + " has " +
           std::to_string(o.model_parameters.size()) + " entries; expected " + std::to_string(m) +
           " for model " + Regressor::Name());
    for (int i = 0; i < n; ++i) deform_[i] = o.deform_axes.empty() || o.deform_axes[i];
    Declare();
  }

  std::string Family() const override { return "rfpt"; }
  std::string Name() const override { return Regressor::Name(); }
  int NumAxes() const override { return n; }
  bool IsDiscreteTime() const override { return true; }
  const ControllerSignalList& DiscreteStates() const override { return states_; }
  std::vector<double> InitialDiscreteState() const override {
    std::vector<double> x(1 + n * kRfptAxisStates, 0.0);
    for (int i = 0; i < n; ++i) x[1 + i * kRfptAxisStates + kRfptA] = o_.A;
    return x;
  }
  const ControllerSignalList& Diagnostics() const override { return diagnostics_; }

  void Step(const ControllerSignals& s, const ControlInstant& in, const double*, double* xd,
            double* tau, double*, double* diag) const override {
    const double Ts = in.period_s;
    const long cycle = std::lround(xd[0]);
    double r[n];
    for (int i = 0; i < n; ++i)
      r[i] = RfptAxisCycle(o_, i, deform_[i], cycle, Ts, s, xd + 1 + i * kRfptAxisStates,
                           diag + i * kRfptAxisDiagnostics);
    // 4. The approximate inverse model Q = Y(q, qd, qd, r) a.
    double Y[n * m];
    Regressor::Compute(s.q, s.qd, s.qd, r, Y);
    for (int i = 0; i < n; ++i) {
      double acc = 0.0;
      for (int j = 0; j < m; ++j) acc += Y[i * m + j] * o_.model_parameters[j];
      tau[i] = acc;
    }
    xd[0] = static_cast<double>(cycle + 1);
  }

 private:
  void Declare() {
    states_.push_back({"cycle", "1", "rfpt_cycle", "control cycles done"});
    for (int i = 0; i < n; ++i)
      DeclareRfptAxis(o_.axis_names.empty() ? "axis" + std::to_string(i) : o_.axis_names[i],
                      o_.axis_units.empty() ? "" : o_.axis_units[i], &states_, &diagnostics_);
  }

  RfptOptions o_;
  bool deform_[n];
  ControllerSignalList states_, diagnostics_;
};

}  // namespace

double RfptAxisCycle(const RfptOptions& o, int i, bool deform_axis, long cycle, double Ts,
                     const ControllerSignals& s, double* st, double* dg) {
  enum { kEInt, kQdPrev, kR, kRPrev, kA, kNLast, kQddPrev, kSxy, kSxx };
  enum { kQddDes, kQdd, kSigmaEps, kGEst };
  // 1. The response of the previous cycle and the kinematic block.
  const double response = cycle == 0 ? 0.0 : (s.qd[i] - st[kQdPrev]) / Ts;
  const double e = s.q_d[i] - s.q[i], ed = s.qd_d[i] - s.qd[i];
  st[kEInt] += Ts * e;
  const double qdd_des = KinematicDesiredAcceleration(o.kinematic, i, e, ed, st[kEInt], s.qdd_d[i]);
  // 2. Deformation.
  const bool deform =
      o.deformation == RfptOptions::Deformation::kSiso && deform_axis && cycle >= o.warmup_cycles;
  const double r =
      deform ? RfptDeform(st[kR], response, qdd_des, o.K, o.B, st[kA], o.squash) : qdd_des;
  // 3. The contraction estimate and the tuning of A.
  if (deform && cycle >= o.warmup_cycles + 2) {
    const double den = st[kR] - st[kRPrev];
    const bool sensitivity = o.eps_estimator == RfptOptions::EpsEstimator::kSensitivity;
    if (sensitivity) {  // the plant's slope d response / d r, least squares with forgetting
      const double l = std::exp(-Ts / o.sensitivity_window_s);
      st[kSxy] = l * st[kSxy] + den * (response - st[kQddPrev]);
      st[kSxx] = l * st[kSxx] + den * den;
    }
    const double floor = o.eps_denominator * (std::abs(st[kR]) + std::abs(o.K));
    if (sensitivity ? st[kSxx] > floor * floor : std::abs(den) > floor) {
      const double eps = sensitivity ? RfptDeformSlope(st[kR], response, qdd_des, o.K, o.B, st[kA],
                                                       o.squash, st[kSxy] / st[kSxx]) -
                                           1.0
                                     : (r - st[kR]) / den - 1.0;
      dg[kGEst] = eps + 1.0;
      dg[kSigmaEps] = RfptSigmoid(eps);
      if (o.tune_A && cycle - static_cast<long>(st[kNLast]) >= o.tune_wait_cycles) {
        const double dt = static_cast<double>(cycle - static_cast<long>(st[kNLast])) * Ts;
        st[kA] *= std::exp(o.alpha_per_s * dt * (dg[kSigmaEps] - RfptSigmoid(o.eps_goal)));
        st[kNLast] = static_cast<double>(cycle);
      }
    }
  }
  dg[kQddDes] = qdd_des;
  dg[kQdd] = response;
  st[kRPrev] = st[kR];
  st[kR] = r;
  st[kQdPrev] = s.qd[i];
  st[kQddPrev] = response;
  return r;
}

void DeclareRfptAxis(const std::string& ax, const std::string& u, ControllerSignalList* states,
                     ControllerSignalList* diagnostics) {
  const std::string acc = u.empty() ? "1/s^2" : u + "/s^2";
  states->push_back({"e_int_" + ax, u.empty() ? "s" : u + " s", "", "integral of q_N - q"});
  states->push_back(
      {"qd_prev_" + ax, u.empty() ? "1/s" : u + "/s", "", "measured rate of the previous cycle"});
  states->push_back({"r_" + ax, acc, "", "deformed input r(n)"});
  states->push_back({"r_prev_" + ax, acc, "", "deformed input r(n-1)"});
  states->push_back({"A_" + ax, u.empty() ? "s^2" : "s^2/" + u, "", "Actrl (tuned or fixed)"});
  states->push_back({"n_tune_" + ax, "1", "", "cycle of the last tuning act of A"});
  states->push_back({"qdd_prev_" + ax, acc, "", "response of the previous cycle"});
  states->push_back(
      {"s_xy_" + ax, acc + " " + acc, "", "sensitivity estimate: sum of l^k dr d(response)"});
  states->push_back({"s_xx_" + ax, acc + " " + acc, "", "sensitivity estimate: sum of l^k dr^2"});
  diagnostics->push_back({"qdd_des_" + ax, acc, "", "desired acceleration (kinematic block)"});
  diagnostics->push_back({"qdd_" + ax, acc, "", "response of the previous cycle"});
  diagnostics->push_back({"sigma_eps_" + ax, "1", "", "sigma(eps_est), eps_est = G' - 1"});
  diagnostics->push_back({"G_est_" + ax, "1", "", "contraction factor estimate G'"});
}

void ValidateKinematicBlock(const KinematicBlockOptions& kb, int n, const std::string& field) {
  auto per_axis = [&](const std::vector<double>& v, const std::string& name, bool strict) {
    if (static_cast<int>(v.size()) != n)
      Fail(field + "." + name + " = " + FormatValues(v) + " has " + std::to_string(v.size()) +
           " entries; expected " + std::to_string(n) + " (one per axis)");
    for (double x : v)
      if (!std::isfinite(x) || (strict ? !(x > 0) : !(x >= 0)))
        Fail(field + "." + name + " = " + FormatValues(v) + "; expected entries " +
             (strict ? "> 0" : ">= 0"));
  };
  if (kb.kind == KinematicBlockOptions::Kind::kThirdOrderPid) {
    per_axis(kb.Lambda, "kinematic.Lambda", true);
  } else {
    per_axis(kb.P, "kinematic.P", false);
    per_axis(kb.D, "kinematic.D", false);
    per_axis(kb.I, "kinematic.I", false);
  }
}

std::unique_ptr<Controller> MakeRfpt(const RfptOptions& options, const std::string& field) {
  return VisitRegressor(options.model, field + ".model",
                        [&](auto r) -> std::unique_ptr<Controller> {
                          return std::make_unique<RfptController<decltype(r)>>(options, field);
                        });
}

}  // namespace adaptune
