// Slotine–Li adaptive control and PD of an n-joint serial chain (../shared/spec/serial-robots.md,
// "Adaptive control of an n-joint arm"): the law of slotine_li.h with the chain's regressor
//   Y(q, q', q_r', q_r'') a = M(q) q_r'' + C(q, q') q_r' + g(q) + tau_f(q'),
// C the Coriolis matrix with M' - 2C skew-symmetric (SerialChain::ReferenceDynamics), in the
// parameterisation identification reports: the chain's base parameters plus friction
// (models/base_parameters.h; a = beta). The regressor in beta is Y_b = Y K^+ (K^+ = K^T (K
// K^T)^-1): the identification's Y(:, independent) is not enough here, because the C of this
// factorisation, unlike M, g and C q', also depends on standard-parameter directions the base
// parameters do not see (Y(q, q', q_r', q_r'') pi is not a function of K pi when q_r' != q');
// Y K^+ a is the law of the standard parameters pi = K^+ a, which have the base parameters a,
// so M, g and C q' are the plant's and the Lyapunov argument holds (docs/serial_chain.md).
// PD is the frozen case (adapt = false, a_hat = the friction-compensation estimates or zero).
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
  // K^+ = K^T (K K^T)^-1 (P x r): standard parameters of base parameters, pi = K^+ beta.
  Eigen::MatrixXd k_pinv;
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
  SlotineLiReference(n, q, qd, q_d, qd_d, qdd_d, Lambda, s.data(), qr_d.data(), qr_dd.data());
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> Y;
  model.chain->Regressor(q, qd, qr_d.data(), qr_dd.data(), &Y);
  // pi_hat = K^+ a_hat (the minimum-norm standard parameters of the estimates); tau = Y pi_hat.
  const Eigen::MatrixXd& Kp = model.k_pinv;
  const int P = static_cast<int>(Kp.rows());
  std::vector<T> pi_hat(P, T(0)), w(P, T(0));
  for (int p = 0; p < P; ++p)
    for (int k = 0; k < m; ++k) pi_hat[p] += T(Kp(p, k)) * a_hat[k];
  for (int i = 0; i < n; ++i) {
    T acc(0);
    for (int p = 0; p < P; ++p) acc += Y(i, p) * pi_hat[p];
    tau[i] = acc - T(Kd[i]) * s[i];
  }
  if (!adapt) {
    for (int k = 0; k < m; ++k) a_hat_dot[k] = T(0);
    return;
  }
  // a_hat' = -Gamma (Y K^+)^T s = -Gamma K^+^T (Y^T s).
  for (int p = 0; p < P; ++p)
    for (int i = 0; i < n; ++i) w[p] += Y(i, p) * s[i];
  for (int k = 0; k < m; ++k) {
    T acc(0);
    for (int p = 0; p < P; ++p) acc += T(Kp(p, k)) * w[p];
    a_hat_dot[k] = -T(gamma_inv[k]) * acc;
  }
}

// Builds the controller (options.model = "serial_chain"; gains per joint, gamma_inv, a_hat0 per
// base parameter). Throws std::invalid_argument naming `field` on inconsistent sizes or values.
std::unique_ptr<Controller> MakeSerialChainSlotineLi(
    const SlotineLiOptions& options, std::shared_ptr<const SerialChainControllerModel> model,
    const std::string& field = "controller");

}  // namespace adaptune
