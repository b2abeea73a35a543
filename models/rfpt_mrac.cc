#include "models/rfpt_mrac.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "models/regressor_registry.h"

namespace adaptune {
namespace {

[[noreturn]] void Fail(const std::string& msg) { throw std::invalid_argument(msg); }

// Discrete state: [n, then per axis kPerAxis entries]; diagnostics: kDiagPerAxis per axis.
enum AxisState { kEInt, kQdPrev, kQDesPrev, kX, kDQMax, kPerAxis };  // kX: Q_Def or D
enum AxisDiag { kQddDes, kQdd, kQDes, kQRecalc, kDQ, kDiagPerAxis };

void CheckOptions(const MracOptions& o, int n, int m, const std::string& model,
                  const std::string& field) {
  ValidateKinematicBlock(o.kinematic, n, field);
  auto check = [&](const char* name, double v, bool ok, const char* rule) {
    if (!std::isfinite(v) || !ok)
      Fail(field + "." + name + " = " + FormatValue(v) + "; expected " + rule);
  };
  auto sized = [&](const char* name, const std::vector<double>& v, int size, const char* what) {
    if (static_cast<int>(v.size()) != size)
      Fail(field + "." + name + " = " + FormatValues(v) + " has " + std::to_string(v.size()) +
           " entries; expected " + std::to_string(size) + " " + what);
  };
  sized("model_parameters", o.model_parameters, m, ("for model " + model).c_str());
  check("report_after_s", o.report_after_s, o.report_after_s >= 0, ">= 0 [s]");
  for (const auto* names : {&o.axis_names, &o.axis_units, &o.axis_force_units})
    if (!names->empty() && static_cast<int>(names->size()) != n)
      Fail(field + ": " + std::to_string(names->size()) + " axis names/units; expected " +
           std::to_string(n));
  if (o.law == MracOptions::Law::kRfpt) {
    check("K", o.K, o.K != 0.0, "finite and != 0");
    check("B", o.B, o.B == 1.0 || o.B == -1.0, "+1 or -1");
    check("A", o.A, o.A > 0, "> 0");
    if (o.warmup_cycles < 1)
      Fail(field + ".warmup_cycles = " + std::to_string(o.warmup_cycles) + "; expected >= 1");
    if (o.output == MracOptions::Output::kApproximateModel)
      sized("approximate_parameters", o.approximate_parameters, m,
            ("for model " + model + " (output: approximate_model)").c_str());
    return;
  }
  sized("Lambda", o.Lambda, n, "(one per axis)");
  sized("Gamma", o.Gamma, n, "(one per axis)");
  for (double v : o.Lambda)
    if (!std::isfinite(v) || !(v > 0))
      Fail(field + ".Lambda = " + FormatValues(o.Lambda) + "; expected entries > 0 [1/s]");
  for (double v : o.Gamma)
    if (!std::isfinite(v) || !(v >= 0))
      Fail(field + ".Gamma = " + FormatValues(o.Gamma) + "; expected entries >= 0");
  check("alpha", o.alpha, o.alpha > 0, "> 0");
}

template <class Regressor>
class MracController final : public Controller {
 public:
  static constexpr int n = Regressor::kAxes, m = Regressor::kParams;

  MracController(const MracOptions& o, const std::string& field) : o_(o) {
    CheckOptions(o, n, m, Regressor::Name(), field);
    Declare();
  }

  std::string Family() const override {
    return o_.law == MracOptions::Law::kRfpt ? "rfpt" : "mrac";
  }
  std::string Name() const override { return Regressor::Name(); }
  int NumAxes() const override { return n; }
  bool IsDiscreteTime() const override { return true; }
  const ControllerSignalList& DiscreteStates() const override { return states_; }
  std::vector<double> InitialDiscreteState() const override {
    return std::vector<double>(1 + n * kPerAxis, 0.0);
  }
  const ControllerSignalList& Diagnostics() const override { return diagnostics_; }

  void Step(const ControllerSignals& s, const ControlInstant& in, const double*, double* xd,
            double* tau, double*, double* diag) const override {
    const double Ts = in.period_s;
    const long cycle = std::lround(xd[0]);
    double qdd_des[n], response[n], e[n], ed[n];
    for (int i = 0; i < n; ++i) {
      double* st = xd + 1 + i * kPerAxis;
      response[i] = cycle == 0 ? 0.0 : (s.qd[i] - st[kQdPrev]) / Ts;
      e[i] = s.q_d[i] - s.q[i];
      ed[i] = s.qd_d[i] - s.qd[i];
      st[kEInt] += Ts * e[i];
      qdd_des[i] =
          KinematicDesiredAcceleration(o_.kinematic, i, e[i], ed[i], st[kEInt], s.qdd_d[i]);
    }
    // The reference model's forces for the desired and for the observed acceleration.
    double q_des[n], q_recalc[n], cmd[n];
    Force(o_.model_parameters, s, qdd_des, q_des);
    Force(o_.model_parameters, s, response, q_recalc);
    const bool rfpt = o_.law == MracOptions::Law::kRfpt;
    for (int i = 0; i < n; ++i) {
      double* st = xd + 1 + i * kPerAxis;
      double* dg = diag + i * kDiagPerAxis;
      const double dq = cycle == 0 ? 0.0 : q_recalc[i] - st[kQDesPrev];
      if (rfpt) {
        const bool deform =
            o_.deformation == MracOptions::Deformation::kRfpt && cycle >= o_.warmup_cycles;
        st[kX] = deform ? RfptDeform(st[kX], q_recalc[i], q_des[i], o_.K, o_.B, o_.A, o_.squash)
                        : q_des[i];
        cmd[i] = st[kX];
      } else {
        cmd[i] = q_des[i] + st[kX];
        st[kX] += Ts * o_.alpha * o_.Gamma[i] * (ed[i] + o_.Lambda[i] * e[i]);
      }
      if (cycle > 0 && in.t >= o_.report_after_s) st[kDQMax] = std::max(st[kDQMax], std::abs(dq));
      dg[kQddDes] = qdd_des[i];
      dg[kQdd] = response[i];
      dg[kQDes] = q_des[i];
      dg[kQRecalc] = q_recalc[i];
      dg[kDQ] = dq;
      st[kQDesPrev] = q_des[i];
      st[kQdPrev] = s.qd[i];
    }
    if (rfpt && o_.output == MracOptions::Output::kApproximateModel) {
      // qdd_Def = M_ref^-1 (Q_Def - h_ref), then Q = M^ qdd_Def + h^.
      const double zero[n] = {};
      double h_ref[n], unit[n], col[n];
      Force(o_.model_parameters, s, zero, h_ref);
      Eigen::Matrix<double, n, n> M_ref;
      Eigen::Matrix<double, n, 1> rhs;
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) unit[i] = i == j ? 1.0 : 0.0;
        Force(o_.model_parameters, s, unit, col);
        for (int i = 0; i < n; ++i) M_ref(i, j) = col[i] - h_ref[i];
        rhs[j] = cmd[j] - h_ref[j];
      }
      const Eigen::Matrix<double, n, 1> qdd_def = M_ref.colPivHouseholderQr().solve(rhs);
      double acc[n];
      for (int i = 0; i < n; ++i) acc[i] = qdd_def[i];
      Force(o_.approximate_parameters, s, acc, tau);
    } else {
      for (int i = 0; i < n; ++i) tau[i] = cmd[i];
    }
    xd[0] = static_cast<double>(cycle + 1);
  }

 private:
  // Q = Y(q, qd, qd, acc) a.
  static void Force(const std::vector<double>& a, const ControllerSignals& s, const double* acc,
                    double* Q) {
    double Y[n * m];
    Regressor::Compute(s.q, s.qd, s.qd, acc, Y);
    for (int i = 0; i < n; ++i) {
      double sum = 0.0;
      for (int j = 0; j < m; ++j) sum += Y[i * m + j] * a[j];
      Q[i] = sum;
    }
  }

  void Declare() {
    const bool rfpt = o_.law == MracOptions::Law::kRfpt;
    states_.push_back({"cycle", "1", "mrac_cycle", "control cycles done"});
    for (int i = 0; i < n; ++i) {
      const std::string ax = o_.axis_names.empty() ? "axis" + std::to_string(i) : o_.axis_names[i];
      const std::string u = o_.axis_units.empty() ? "" : o_.axis_units[i];
      const std::string f = o_.axis_force_units.empty() ? "" : o_.axis_force_units[i];
      const std::string acc = u.empty() ? "1/s^2" : u + "/s^2";
      states_.push_back({"e_int_" + ax, u.empty() ? "s" : u + " s", "", "integral of q_N - q"});
      states_.push_back({"qd_prev_" + ax, u.empty() ? "1/s" : u + "/s", "",
                         "measured rate of the previous cycle"});
      states_.push_back({"Q_des_prev_" + ax, f, "", "Q_Des of the previous cycle"});
      if (rfpt)
        states_.push_back({"Q_def_" + ax, f, "", "deformed force Q_Def(n)"});
      else
        states_.push_back({"D_" + ax, f, "", "additive adaptive force D(n+1)"});
      states_.push_back({"dQ_max_" + ax, f, "", "running max |Q_Recalc - Q_Des|"});
      diagnostics_.push_back({"qdd_des_" + ax, acc, "", "desired acceleration (kinematic block)"});
      diagnostics_.push_back({"qdd_" + ax, acc, "", "response of the previous cycle"});
      diagnostics_.push_back({"Q_des_" + ax, f, "", "reference model's force for qdd_Des(n)"});
      diagnostics_.push_back({"Q_recalc_" + ax, f, "", "reference model's force for qdd(n-1)"});
      diagnostics_.push_back({"dQ_" + ax, f, "", "Q_Recalc(n-1) - Q_Des(n-1)"});
    }
  }

  MracOptions o_;
  ControllerSignalList states_, diagnostics_;
};

}  // namespace

std::unique_ptr<Controller> MakeMrac(const MracOptions& options, const std::string& field) {
  return VisitRegressor(options.model, field + ".model",
                        [&](auto r) -> std::unique_ptr<Controller> {
                          return std::make_unique<MracController<decltype(r)>>(options, field);
                        });
}

}  // namespace adaptune
