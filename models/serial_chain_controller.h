// Slotine–Li adaptive control and PD of an n-joint serial chain (../shared/spec/serial-robots.md,
// "Adaptive control of an n-joint arm"): the law of slotine_li.h with the chain's regressor
//   Y(q, q', q_r', q_r'') a = M(q) q_r'' + C(q, q') q_r' + g(q) + tau_f(q'),
// C the Coriolis matrix with M' - 2C skew-symmetric (SerialChain::ReferenceDynamics), in the
// parameterisation identification reports: the chain's base parameters plus friction
// (models/base_parameters.h; a = beta, Y = Y_b = Y(:, base.independent)). PD is the frozen case
// (adapt = false, a_hat = the friction-compensation estimates or zero).
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "models/base_parameters.h"
#include "models/controller.h"
#include "models/serial_chain.h"
#include "models/slotine_li.h"

namespace adaptune {

// The controller's model: the chain and its base parameters (with friction columns).
struct SerialChainControllerModel {
  SerialChainControllerModel(std::shared_ptr<const SerialChain> chain, BaseParameters base);
  std::shared_ptr<const SerialChain> chain;
  BaseParameters base;
  ParameterList parameters;    // base.parameters (names "Izz_1R", ..., "fv_1", ...)
  std::vector<bool> friction;  // per base parameter: a friction column
  int NumAxes() const { return chain->NumJoints(); }
  int NumParams() const { return base.rank; }
  // Base parameters of the chain's standard + friction vector p (13 n): K p.
  std::vector<double> BaseOf(const Eigen::VectorXd& p) const;
  // Diagonal of M(q_wp) for the base parameters a (the omega0 gains' design inertia).
  std::vector<double> DesignInertia(const std::vector<double>& a,
                                    const std::vector<double>& q_wp) const;
};

// The law for any scalar (the controller and the autodiff linearisation): q~ = q - q_d,
// s = q~' + Lambda q~, q_r' = q_d' - Lambda q~, q_r'' = q_d'' - Lambda q~', tau = Y_b a_hat -
// Kd s, a_hat' = -Gamma^-1 Y_b^T s (zero when !adapt). Arrays: n = NumAxes(), m = NumParams().
template <typename T>
void SerialChainSlotineLiLaw(const SerialChainControllerModel& model, const T* q, const T* qd,
                             const T* q_d, const T* qd_d, const T* qdd_d, const T* a_hat,
                             const double* Kd, const double* Lambda, const double* gamma_inv,
                             bool adapt, T* tau, T* a_hat_dot) {
  const int n = model.NumAxes(), m = model.NumParams();
  std::vector<T> s(n), qr_d(n), qr_dd(n);
  for (int i = 0; i < n; ++i) {
    const T e = q[i] - q_d[i];
    const T ed = qd[i] - qd_d[i];
    s[i] = ed + T(Lambda[i]) * e;
    qr_d[i] = qd_d[i] - T(Lambda[i]) * e;
    qr_dd[i] = qdd_d[i] - T(Lambda[i]) * ed;
  }
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> Y;
  model.chain->Regressor(q, qd, qr_d.data(), qr_dd.data(), &Y);
  const std::vector<int>& col = model.base.independent;
  for (int i = 0; i < n; ++i) {
    T acc(0);
    for (int k = 0; k < m; ++k) acc += Y(i, col[k]) * a_hat[k];
    tau[i] = acc - T(Kd[i]) * s[i];
  }
  for (int k = 0; k < m; ++k) {
    if (!adapt) {
      a_hat_dot[k] = T(0);
      continue;
    }
    T acc(0);
    for (int i = 0; i < n; ++i) acc += Y(i, col[k]) * s[i];
    a_hat_dot[k] = -T(gamma_inv[k]) * acc;
  }
}

// Builds the controller (options.model = "serial_chain"; gains per joint, gamma_inv, a_hat0 per
// base parameter). Throws std::invalid_argument naming `field` on inconsistent sizes or values.
std::unique_ptr<Controller> MakeSerialChainSlotineLi(
    const SlotineLiOptions& options, std::shared_ptr<const SerialChainControllerModel> model,
    const std::string& field = "controller");

}  // namespace adaptune
