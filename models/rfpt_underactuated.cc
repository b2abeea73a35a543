#include "models/rfpt_underactuated.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "models/regressors.h"

namespace adaptune {
namespace {

[[noreturn]] void Fail(const std::string& msg) { throw std::invalid_argument(msg); }

using R = CartTwoPendulumsRegressor;
constexpr int kQ3 = 2;  // the controlled axis

class RfptUnderactuatedController final : public Controller {
 public:
  RfptUnderactuatedController(const RfptUnderactuatedOptions& o, const std::string& field) : o_(o) {
    if (o.rfpt.model != R::Name())
      Fail(field + ".model = '" + o.rfpt.model + "'; expected " + R::Name() +
           " (the safe-region logic solves that model's cart row)");
    // Checks the shared options (kinematic block, K, B, A, tuning) through the SISO builder.
    MakeRfpt(o.rfpt, field);
    if (!(o.C_per_s > 0) || !std::isfinite(o.C_per_s)) {
      std::ostringstream os;
      os << field << ".safe_region.C_per_s = " << o.C_per_s << "; expected > 0";
      Fail(os.str());
    }
    const auto& a = o.rfpt.model_parameters;
    if (!(a[1] > 0) || !(a[4] > 0))
      Fail(field + ".model_parameters: m1L1 and m2L2 must be > 0 (row 3 divides by them)");
    states_.push_back({"cycle", "1", "rfpt_cycle", "control cycles done"});
    const std::string ax = o.rfpt.axis_names.empty() ? "q3" : o.rfpt.axis_names[kQ3];
    const std::string u = o.rfpt.axis_units.empty() ? "m" : o.rfpt.axis_units[kQ3];
    DeclareRfptAxis(ax, u, &states_, &diagnostics_);
    diagnostics_.push_back({"qdd1_des", "rad/s^2", "", "ancillary acceleration of q1"});
    diagnostics_.push_back({"qdd2_des", "rad/s^2", "", "ancillary acceleration of q2"});
    diagnostics_.push_back({"safe_region", "1", "", "1: q1 in the safe region, qdd1 from row 3"});
    diagnostics_.push_back({"Q30", "N", "", "cart force the model's row 3 would need"});
  }

  std::string Family() const override { return "rfpt"; }
  std::string Name() const override { return R::Name(); }
  int NumAxes() const override { return R::kAxes; }
  bool IsDiscreteTime() const override { return true; }
  const ControllerSignalList& DiscreteStates() const override { return states_; }
  std::vector<double> InitialDiscreteState() const override {
    std::vector<double> x(1 + kRfptAxisStates, 0.0);
    x[1 + kRfptA] = o_.rfpt.A;
    return x;
  }
  const ControllerSignalList& Diagnostics() const override { return diagnostics_; }

  void Step(const ControllerSignals& s, const ControlInstant& in, const double*, double* xd,
            double* tau, double*, double* diag) const override {
    const long cycle = std::lround(xd[0]);
    const double r3 = RfptAxisCycle(o_.rfpt, kQ3, true, cycle, in.period_s, s, xd + 1, diag);
    const double* a = o_.rfpt.model_parameters.data();
    const double s1 = std::sin(s.q[0]), c1 = std::cos(s.q[0]);
    const double s2 = std::sin(s.q[1]), c2 = std::cos(s.q[1]);
    const double C = o_.C_per_s;
    // Row 3 with Q3 = 0: m1L1 s1 qdd1 + m2L2 s2 qdd2 = Mtot r3 - m1L1 c1 q1'^2 - m2L2 c2 q2'^2.
    const double rhs = a[6] * r3 - a[1] * c1 * s.qd[0] * s.qd[0] - a[4] * c2 * s.qd[1] * s.qd[1];
    const bool safe = s.q[0] >= o_.safe_low_rad && s.q[0] <= o_.safe_high_rad;
    double acc[3];
    acc[2] = r3;
    if (safe) {
      acc[1] = C * C * (o_.target_rad - s.q[1]) - 2.0 * C * s.qd[1];
      acc[0] = (rhs - a[4] * s2 * acc[1]) / (a[1] * s1);
    } else {
      acc[0] = C * C * (o_.target_rad - s.q[0]) - 2.0 * C * s.qd[0];
      acc[1] = (rhs - a[1] * s1 * acc[0]) / (a[4] * (std::abs(s2) > 1e-9 ? s2 : 1e-9));
    }
    double Y[R::kAxes * R::kParams];
    R::Compute(s.q, s.qd, s.qd, acc, Y);
    for (int i = 0; i < 3; ++i) {
      double f = 0.0;
      for (int j = 0; j < R::kParams; ++j) f += Y[i * R::kParams + j] * a[j];
      tau[i] = f;
    }
    double* dg = diag + kRfptAxisDiagnostics;
    dg[0] = acc[0];
    dg[1] = acc[1];
    dg[2] = safe ? 1.0 : 0.0;
    dg[3] = tau[2];  // ~0 by construction (round-off); the diagnostic of the source
    tau[2] = 0.0;
    xd[0] = static_cast<double>(cycle + 1);
  }

 private:
  RfptUnderactuatedOptions o_;
  ControllerSignalList states_, diagnostics_;
};

}  // namespace

std::unique_ptr<Controller> MakeRfptUnderactuated(const RfptUnderactuatedOptions& options,
                                                  const std::string& field) {
  return std::make_unique<RfptUnderactuatedController>(options, field);
}

}  // namespace adaptune
