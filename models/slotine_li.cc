#include "models/slotine_li.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "models/regressor_registry.h"

namespace adaptune {
namespace {

[[noreturn]] void Fail(const std::string& msg) { throw std::invalid_argument(msg); }

template <class Regressor>
class SlotineLiController final : public Controller {
 public:
  SlotineLiController(const SlotineLiOptions& o, const std::string& field) : options_(o) {
    ParameterList info = Regressor::Parameters();
    CheckSlotineLiOptions(o, Regressor::kAxes, Regressor::Name(), field, &info);
    states_ = EstimateStates(info);
  }
  std::string Family() const override { return options_.adapt ? "slotine_li" : "pd"; }
  std::string Name() const override { return Regressor::Name(); }
  int NumAxes() const override { return Regressor::kAxes; }
  const ControllerSignalList& ContinuousStates() const override { return states_; }
  std::vector<double> InitialContinuousState() const override { return options_.a_hat0; }
  void Compute(const ControllerSignals& s, const double* a_hat, double* tau,
               double* a_hat_dot) const override {
    SlotineLiLaw<Regressor, double>(s.q, s.qd, s.q_d, s.qd_d, s.qdd_d, a_hat,
                                    options_.gains.Kd.data(), options_.gains.Lambda.data(),
                                    options_.gamma_inv.data(), options_.adapt, tau, a_hat_dot);
  }
  void Step(const ControllerSignals& s, const ControlInstant&, const double* a_hat, double*,
            double* tau, double* a_hat_dot, double*) const override {
    Compute(s, a_hat, tau, a_hat_dot);
  }

 private:
  SlotineLiOptions options_;
  ControllerSignalList states_;  // a_hat, logged as <name>_hat
};

}  // namespace

void CheckSlotineLiOptions(const SlotineLiOptions& o, int n, const std::string& model,
                           const std::string& field, ParameterList* info) {
  const int m = static_cast<int>(info->size());
  if (!o.parameter_units.empty()) {
    if (o.parameter_units.size() != info->size())
      Fail(field + ".parameter_units: " + std::to_string(o.parameter_units.size()) +
           " entries; expected " + std::to_string(info->size()));
    for (std::size_t j = 0; j < info->size(); ++j) (*info)[j].unit = o.parameter_units[j];
  }
  auto check = [&](const std::vector<double>& v, int size, const std::string& name) {
    if (static_cast<int>(v.size()) != size) {
      Fail(field + "." + name + " = " + FormatValues(v) + " has " + std::to_string(v.size()) +
           " entries; expected " + std::to_string(size) + " for model " + model);
    }
    for (double x : v)
      if (!std::isfinite(x))
        Fail(field + "." + name + " = " + FormatValues(v) + "; expected finite");
  };
  check(o.gains.Kd, n, "Kd");
  check(o.gains.Lambda, n, "Lambda");
  check(o.gamma_inv, m, "gamma_inv");
  check(o.a_hat0, m, "initial_estimates");
  for (double v : o.gamma_inv)
    if (v < 0)
      Fail(field + ".gamma_inv = " + FormatValues(o.gamma_inv) + "; expected entries >= 0");
  for (double v : o.gains.Kd)
    if (v <= 0) Fail(field + ".Kd = " + FormatValues(o.gains.Kd) + "; expected entries > 0");
  for (double v : o.gains.Lambda)
    if (v < 0)
      Fail(field + ".Lambda = " + FormatValues(o.gains.Lambda) + "; expected entries >= 0");
}

ControllerSignalList EstimateStates(const ParameterList& info) {
  ControllerSignalList states;
  for (const auto& p : info)
    states.push_back({p.name, p.unit, p.name + "_hat", "estimate of " + p.description});
  return states;
}

Gains Gains::FromBandwidth(const std::vector<double>& w0, const std::vector<double>& beta,
                           const std::vector<double>& inertia) {
  if (w0.size() != inertia.size() || beta.size() != inertia.size())
    Fail("controller.omega0_rad_s / beta: " + std::to_string(w0.size()) + " / " +
         std::to_string(beta.size()) + " entries; expected one per axis (" +
         std::to_string(inertia.size()) + ")");
  Gains g;
  for (std::size_t i = 0; i < inertia.size(); ++i) {
    if (!(w0[i] > 0))
      Fail("controller.omega0_rad_s = " + FormatValues(w0) + "; expected entries > 0");
    if (!(beta[i] > 0)) Fail("controller.beta = " + FormatValues(beta) + "; expected entries > 0");
    g.Kp.push_back(w0[i] * w0[i] * inertia[i]);
    g.Kd.push_back(2.0 * beta[i] * w0[i] * inertia[i]);
    g.Lambda.push_back(g.Kp.back() / g.Kd.back());
  }
  return g;
}

Gains Gains::FromKdLambda(const std::vector<double>& Kd, const std::vector<double>& Lambda) {
  if (Kd.size() != Lambda.size())
    Fail("controller.Kd / Lambda: " + std::to_string(Kd.size()) + " / " +
         std::to_string(Lambda.size()) + " entries; expected equal");
  Gains g;
  g.Kd = Kd;
  g.Lambda = Lambda;
  for (std::size_t i = 0; i < Kd.size(); ++i) g.Kp.push_back(Kd[i] * Lambda[i]);
  return g;
}

Gains Gains::FromKpKd(const std::vector<double>& Kp, const std::vector<double>& Kd) {
  if (Kd.size() != Kp.size())
    Fail("controller.Kp / Kd: " + std::to_string(Kp.size()) + " / " + std::to_string(Kd.size()) +
         " entries; expected equal");
  Gains g;
  g.Kp = Kp;
  g.Kd = Kd;
  for (std::size_t i = 0; i < Kd.size(); ++i) {
    if (!(Kd[i] > 0)) Fail("controller.Kd = " + FormatValues(Kd) + "; expected entries > 0");
    g.Lambda.push_back(Kp[i] / Kd[i]);
  }
  return g;
}

std::unique_ptr<Controller> MakeSlotineLi(const SlotineLiOptions& options,
                                          const std::string& field) {
  return VisitRegressor(options.model, field + ".model",
                        [&](auto r) -> std::unique_ptr<Controller> {
                          return std::make_unique<SlotineLiController<decltype(r)>>(options, field);
                        });
}

}  // namespace adaptune
