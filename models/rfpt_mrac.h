// Model-reference adaptive control (MRAC) in force space (../shared/spec/rfpt.md §4,
// docs/rfpt.md). Both laws are discrete-time, once per control cycle n (period T_s), with a
// reference model Q = M_ref(q) qdd + h_ref(q, qd) given as a regressor of models/regressors.h
// with parameter values a_ref (the "nice" dynamics the plant should imitate):
//   kinematic block (rfpt.h):  qdd_Des(n) from the nominal trajectory and the measured state;
//   Q_Des(n)      = M_ref qdd_Des(n) + h_ref        (what the reference model would need),
//   Q_Recalc(n-1) = M_ref qdd(n-1) + h_ref          (what it would need for the observed response;
//                   qdd(n-1) = (qd(n) - qd(n-1)) / T_s as in rfpt.h; both at the current state).
// Law `rfpt` (the "novel" MRAC, §4 [R]), per component:
//   Q_Def(n) = (Q_Def(n-1) + K) [1 + B S(A (Q_Recalc(n-1) - Q_Des(n)))] - K,  S = tanh or sigmoid;
//   exerted Q(n) = Q_Def(n) (`output: direct`, the default) or, the variant `output:
//   approximate_model` [A], qdd_Def = M_ref^-1 (Q_Def - h_ref), Q = M^ qdd_Def + h^ with the same
//   regressor and the approximate parameters; `deformation: none` = the non-adaptive baseline
//   Q(n) = Q_Des(n).
// Law `lyapunov` (the traditional MRAC, §4 [A]): Q(n) = Q_Des(n) + D(n), s = e' + Lambda e
// (e = q_N - q), D(n+1) = D(n) + T_s alpha Gamma s(n) (forward Euler of D' = alpha Gamma s; alpha a
// constant factor: the source's law for its tuned alpha(t) is unknown).
// Diagnostics per axis: qdd_Des, qdd(n-1), Q_Des(n), Q_Recalc(n-1) and
// dQ = Q_Recalc(n-1) - Q_Des(n-1) (the same cycle's force mismatch); the discrete states hold
// Q_Def (or D) and the running max of |dQ| from `report_after_s` on.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "models/controller.h"
#include "models/rfpt.h"

namespace adaptune {

struct MracOptions {
  enum class Law {
    kRfpt,      // the "novel" RFPT-based MRAC (family "rfpt")
    kLyapunov,  // the traditional Lyapunov MRAC (family "mrac")
  };
  Law law = Law::kRfpt;
  std::string model;                     // the reference model's regressor (RegressorNames())
  std::vector<double> model_parameters;  // a_ref
  KinematicBlockOptions kinematic;
  // Axis names, position and force units (controller coordinates); empty = axis<i>, no units.
  std::vector<std::string> axis_names, axis_units, axis_force_units;

  // Law rfpt.
  enum class Deformation { kOff, kRfpt };  // kOff: the non-adaptive baseline Q = Q_Des
  Deformation deformation = Deformation::kRfpt;
  RfptOptions::Squash squash = RfptOptions::Squash::kTanh;
  double K = -1e4;        // [force unit], |K| >> every force
  double B = 1.0;         // +1 or -1, sign(B K) = -1 for a reference model with the plant's sign
  double A = 1e-5;        // [1 / force unit], > 0
  int warmup_cycles = 1;  // cycles with Q_Def = Q_Des at the start, >= 1
  enum class Output { kDirect, kApproximateModel };
  Output output = Output::kDirect;
  std::vector<double> approximate_parameters;  // kApproximateModel: a^ of the same regressor

  // Law lyapunov.
  std::vector<double> Lambda;  // per axis [1/s], > 0
  std::vector<double> Gamma;   // per axis [force unit / position unit], >= 0
  double alpha = 1.0;          // constant factor on Gamma [-], > 0

  double report_after_s = 0.0;  // the running max of |dQ| starts here [s], >= 0
};

// Builds the controller; throws std::invalid_argument naming `field` (e.g. "controller"), the
// value and the rule for inconsistent sizes or values.
std::unique_ptr<Controller> MakeMrac(const MracOptions& options,
                                     const std::string& field = "controller");

}  // namespace adaptune
