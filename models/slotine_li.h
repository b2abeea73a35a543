// The Slotine-Li adaptive law (slotine-li.md §0, (2.3)-(2.4)) on a controller model
// (regressor), and PD with a friction-compensation fraction as its special case (frozen
// estimates that hold only the friction terms). Gains are diagonal per axis. The estimates a_hat
// are the controller's continuous states.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "models/controller.h"
#include "models/controller_model.h"
#include "models/parameters.h"

namespace adaptune {

// Diagonal gains of the Slotine-Li / PD law, per controller axis. Lambda = Kd^-1 Kp.
struct Gains {
  std::vector<double> Kp;      // [N/m or N m/rad]
  std::vector<double> Kd;      // [N s/m or N m s/rad]
  std::vector<double> Lambda;  // Kp / Kd [1/s]
  // Kp = omega0^2 I, Kd = 2 beta omega0 I, Lambda = omega0 / (2 beta) per axis ((3.7), (4.7),
  // (5.6)).
  static Gains FromBandwidth(const std::vector<double>& omega0_rad_s,
                             const std::vector<double>& beta, const std::vector<double>& inertia);
  // From Kd and Lambda (Kp = Kd Lambda), as benchmark W1 states them.
  static Gains FromKdLambda(const std::vector<double>& Kd, const std::vector<double>& Lambda);
  static Gains FromKpKd(const std::vector<double>& Kp, const std::vector<double>& Kd);
};

struct SlotineLiOptions {
  std::string model;  // regressor name (RegressorNames())
  Gains gains;
  std::vector<double> gamma_inv;  // diagonal of Gamma^-1 per parameter (>= 0)
  std::vector<double> a_hat0;     // initial estimates
  bool adapt = true;              // false: estimates frozen (PD, "adaptation off")
  // Units of the parameters for reports (empty = the regressor's own, which for the generic
  // mass_coulomb_N models cannot know whether an axis is linear or rotary).
  std::vector<std::string> parameter_units;
};

// Builds a Slotine-Li controller; throws std::invalid_argument naming `field` (e.g.
// "controller") on inconsistent sizes or values.
std::unique_ptr<Controller> MakeSlotineLi(const SlotineLiOptions& options,
                                          const std::string& field = "controller");

// Checks the options against a model with n axes and the parameters *info (whose units
// options.parameter_units overrides when given); throws std::invalid_argument naming `field`.
void CheckSlotineLiOptions(const SlotineLiOptions& options, int n, const std::string& model,
                           const std::string& field, ParameterList* info);
// The estimates as controller states: name, unit, log name NAME_hat.
ControllerSignalList EstimateStates(const ParameterList& info);

// The Slotine-Li law for any scalar type (used by the controller and, through autodiff, by
// closed-loop linearisation):  q~ = q - q_d, s = q~' + Lambda q~, q_r' = q_d' - Lambda q~,
// q_r'' = q_d'' - Lambda q~', tau = Y a_hat - Kd s, a_hat' = -Gamma^-1 Y^T s.
// G: the gains' scalar type (double; or T, for derivatives with respect to the gains, as the
// exact design gradients take them, design/design_gradient.h).
// The Slotine-Li reference signals of n axes: s = q~' + Lambda q~, q_r' = q_d' - Lambda q~,
// q_r'' = q_d'' - Lambda q~' with q~ = q - q_d.
template <typename T, typename G>
void SlotineLiReference(int n, const T* q, const T* qd, const T* q_d, const T* qd_d, const T* qdd_d,
                        const G* Lambda, T* s, T* qr_d, T* qr_dd) {
  for (int i = 0; i < n; ++i) {
    const T e = q[i] - q_d[i];
    const T ed = qd[i] - qd_d[i];
    s[i] = ed + T(Lambda[i]) * e;
    qr_d[i] = qd_d[i] - T(Lambda[i]) * e;
    qr_dd[i] = qdd_d[i] - T(Lambda[i]) * ed;
  }
}

template <class Regressor, typename T, typename G = double>
void SlotineLiLaw(const T* q, const T* qd, const T* q_d, const T* qd_d, const T* qdd_d,
                  const T* a_hat, const G* Kd, const G* Lambda, const G* gamma_inv, bool adapt,
                  T* tau, T* a_hat_dot) {
  constexpr int n = Regressor::kAxes, m = Regressor::kParams;
  T s[n], qr_d[n], qr_dd[n], Y[n * m];
  SlotineLiReference(n, q, qd, q_d, qd_d, qdd_d, Lambda, s, qr_d, qr_dd);
  Regressor::Compute(q, qd, qr_d, qr_dd, Y);
  for (int i = 0; i < n; ++i) {
    T acc(0);
    for (int j = 0; j < m; ++j) acc += Y[i * m + j] * a_hat[j];
    tau[i] = acc - T(Kd[i]) * s[i];
  }
  for (int j = 0; j < m; ++j) {
    if (!adapt) {
      a_hat_dot[j] = T(0);
      continue;
    }
    T acc(0);
    for (int i = 0; i < n; ++i) acc += Y[i * m + j] * s[i];
    a_hat_dot[j] = -T(gamma_inv[j]) * acc;
  }
}

}  // namespace adaptune
