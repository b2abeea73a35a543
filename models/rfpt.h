// Robust Fixed Point Transformation (RFPT) adaptive control (Tar et al.; ../shared/spec/rfpt.md,
// docs/rfpt.md). A discrete-time law, once per control cycle n (period T_s):
//   1. kinematic block (§1.1): the desired acceleration qdd_Des(n) from the nominal trajectory and
//      the measured state, without any model;
//   2. deformation (§2.2, component-wise): the deformed input
//        r(n) = (r(n-1) + K) [1 + B S(A (qdd(n-1) - qdd_Des(n)))] - K,
//      S = tanh or the sigmoid x / (1 + |x|), qdd(n-1) the response realised in the previous cycle
//      (the measured rate's difference (qd(n) - qd(n-1)) / T_s: the mean acceleration under the
//      held command); off = the non-adaptive baseline r(n) = qdd_Des(n);
//   3. optional tuning of A (§2.3): eps_est(n) = [r(n) - r(n-1)] / [r(n-1) - r(n-2)] - 1 estimates
//      G' - 1; every `tune_wait_cycles` cycles A <- A exp(alpha (n - n_last) T_s [sigma(eps_est) -
//      sigma(eps_goal)]), sigma(x) = x / (1 + |x|);
//   4. the approximate inverse model (a regressor of models/regressors.h with the model's
//      parameter values a): Q(n) = Y(q, qd, qd, r(n)) a = M^(q) r(n) + h^(q, qd).
// The contraction factor estimate G'_est = eps_est + 1 is logged per axis.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "models/controller.h"

namespace adaptune {

// The kinematic block (rfpt.md §1.1), per axis, with e = q_N - q:
//   third_order_pid:  qdd_Des = qdd_N + 3 Lambda e' + 3 Lambda^2 e + Lambda^3 int e   ((d/dt +
//                     Lambda)^3 int e = 0; A.6.4 Lambda = 12/s, A.8 Lambda = 15/s);
//   pid:              qdd_Des = qdd_N + P e + D e' + I int e   (AGV, A.6.2.4: P = 50/s^2, D = 10/s,
//                     I = 5/s^3).
// int e is the rectangle sum T_s sum_{k<=n} e(k).
struct KinematicBlockOptions {
  enum class Kind { kThirdOrderPid, kPid };
  Kind kind = Kind::kThirdOrderPid;
  std::vector<double> Lambda;  // third_order_pid: per axis [1/s], > 0
  std::vector<double> P;       // pid: per axis [1/s^2], >= 0
  std::vector<double> D;       // pid: per axis [1/s], >= 0
  std::vector<double> I;       // pid: per axis [1/s^3], >= 0
};

// qdd_Des of axis i from e = q_N - q, e', int e and qdd_N.
inline double KinematicDesiredAcceleration(const KinematicBlockOptions& kb, int i, double e,
                                           double ed, double e_int, double qdd_n) {
  if (kb.kind == KinematicBlockOptions::Kind::kThirdOrderPid) {
    const double L = kb.Lambda[i];
    return qdd_n + 3.0 * L * ed + 3.0 * L * L * e + L * L * L * e_int;
  }
  return qdd_n + kb.P[i] * e + kb.D[i] * ed + kb.I[i] * e_int;
}

// Checks the per-axis gains of the kinematic block; throws std::invalid_argument naming
// `field`.kinematic.*.
void ValidateKinematicBlock(const KinematicBlockOptions& kb, int axes, const std::string& field);

struct RfptOptions {
  std::string model;                     // the inverse model's regressor (RegressorNames())
  std::vector<double> model_parameters;  // its parameter values a (the approximate model)
  KinematicBlockOptions kinematic;
  // Axis names and position units (controller coordinates), for the declared states; empty =
  // axis<i> without units.
  std::vector<std::string> axis_names, axis_units;

  enum class Deformation {
    kOff,   // non-adaptive baseline: r(n) = qdd_Des(n)
    kSiso,  // component-wise SISO RFPT (§2.2)
  };
  Deformation deformation = Deformation::kSiso;
  enum class Squash { kTanh, kSigmoid };  // S in the transformation (§2.1)
  Squash squash = Squash::kTanh;
  double K = -4000.0;             // Kctrl [acceleration unit], |K| >> every signal
  double B = 1.0;                 // Bctrl = +1 or -1, sign(B K f') = -1
  double A = 1e-4;                // Actrl, initial [1 / acceleration unit], > 0
  std::vector<bool> deform_axes;  // per axis: deformed (true) or r = qdd_Des; empty = all
  // Cycles without deformation at the start (r = qdd_Des while no past response exists), >= 1.
  int warmup_cycles = 1;

  // Adaptive tuning of A (§2.3).
  bool tune_A = false;
  double alpha_per_s = 6.0;  // tuning rate alpha [1/s], > 0
  int tune_wait_cycles = 3;  // cycles between tuning acts, >= 3
  double eps_goal = -0.5;    // the goal of eps = G' - 1, in (-1, 0)
  // eps_est is skipped when |r(n-1) - r(n-2)| <= eps_denominator * (|r(n-1)| + |K|) [-].
  double eps_denominator = 1e-12;
  // How eps_est = G' - 1 is estimated from past data (rfpt.md §2.3, docs/rfpt.md):
  //  kInputRatio: [r(n) - r(n-1)] / [r(n-1) - r(n-2)] - 1 (the reconstruction; on a smoothly
  //    moving fixed point the ratio tends to 1, eps to 0, whatever G' is);
  //  kSensitivity: the derivative of the deformation at r(n-1),
  //    G' = 1 + B S(A h) + (r(n-1) + K) B A S'(A h) f'_est, h = response - qdd_Des, with the
  //    plant's sensitivity f'_est = s_xy / s_xx, the least-squares slope of the response
  //    differences on the input differences with forgetting over `sensitivity_window_s` (s_xy = l
  //    s_xy + dr dq, s_xx = l s_xx + dr^2, l = exp(-T_s / window)); the drift of the fixed point
  //    excites it.
  enum class EpsEstimator { kInputRatio, kSensitivity };
  EpsEstimator eps_estimator = EpsEstimator::kInputRatio;
  double sensitivity_window_s = 2.0;  // > 0 [s]
};

// sigma(x) = x / (1 + |x|), the bounded squashing of rfpt.md §2.1/§2.3.
inline double RfptSigmoid(double x) { return x / (1.0 + std::abs(x)); }

// One deformation step of rfpt.md §2.2: G(r_prev | target) with the response `response`.
inline double RfptDeform(double r_prev, double response, double target, double K, double B,
                         double A, RfptOptions::Squash squash) {
  const double arg = A * (response - target);
  const double s = squash == RfptOptions::Squash::kTanh ? std::tanh(arg) : RfptSigmoid(arg);
  return (r_prev + K) * (1.0 + B * s) - K;
}

// dG/dr of that step at r_prev, with the plant's sensitivity d response / d r = `slope`.
inline double RfptDeformSlope(double r_prev, double response, double target, double K, double B,
                              double A, RfptOptions::Squash squash, double slope) {
  const double arg = A * (response - target);
  double s, ds;
  if (squash == RfptOptions::Squash::kTanh) {
    s = std::tanh(arg);
    ds = 1.0 - s * s;
  } else {
    s = RfptSigmoid(arg);
    ds = 1.0 / ((1.0 + std::abs(arg)) * (1.0 + std::abs(arg)));
  }
  return 1.0 + B * s + (r_prev + K) * B * A * ds * slope;
}

// The per-axis SISO machinery of one control cycle (steps 1-3 above) for axis i, on the axis's
// block of discrete states `st` (kRfptAxisStates: e_int, qd_prev, r, r_prev, A, n_tune, qdd_prev,
// s_xy, s_xx) and
// diagnostics `dg` (kRfptAxisDiagnostics: qdd_des, qdd, sigma_eps, G_est); returns r(n).
// `deform_axis` false: r = qdd_Des. Shared by the controllers of the RFPT family.
constexpr int kRfptAxisStates = 9, kRfptAxisDiagnostics = 4, kRfptA = 4;
double RfptAxisCycle(const RfptOptions& o, int i, bool deform_axis, long cycle, double Ts,
                     const ControllerSignals& s, double* st, double* dg);
// Declares the axis block's states and diagnostics (names suffixed _<ax>, units from the
// position unit u).
void DeclareRfptAxis(const std::string& ax, const std::string& u, ControllerSignalList* states,
                     ControllerSignalList* diagnostics);

// Builds an RFPT controller; throws std::invalid_argument naming `field` (e.g. "controller") for
// inconsistent sizes or values.
std::unique_ptr<Controller> MakeRfpt(const RfptOptions& options,
                                     const std::string& field = "controller");

}  // namespace adaptune
