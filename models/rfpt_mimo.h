// The MIMO FPT/SVD adaptive controller of rfpt.md §3 (Tar et al., appendix A.8), as
// reconstructed there. Per control cycle (period T_s), in acceleration space:
//   qdd_Des            the kinematic block (§1.1; A.8: third-order PID, Lambda = 15/s);
//   qdd_Red = lambda qdd_Des + (1 - lambda) qdd_prev      (A.8.6, off by default: lambda = 1)
//   alpha   = alpha_max tanh(|qdd_Des - qdd_prev| / K)      (A.8.7)
//   r       = r_prev + alpha W(q) (qdd_Red - qdd_prev)      ((10.1.5) reconstructed)
//   Q_Prop  = M_r r                                         (the very rough model (A.8.4))
//   Q       = sum_l beta^l Q_Prop(n - l) / sum_l beta^l     (A.8.8 forgetting filter)
// W(q) = V Sigma_c^-1 U^T of the approximate response Jacobian J(q) = M^(q)^-1 M_r (Sigma_c =
// max(sigma_i, C_cut)), precomputed by SVD on a grid over two coordinates and interpolated with
// Gaussian weights exp(-gamma |q_k - q|^2) (§3.2, the sign-invariant operator). qdd_prev is the
// measured rate's difference over the last cycle. The non-adaptive baseline: r = qdd_Des.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "models/controller.h"
#include "models/rfpt.h"

namespace adaptune {

struct RfptMimoOptions {
  std::string model;                     // the approximate model's regressor (for J)
  std::vector<double> model_parameters;  // its parameter values
  // Diagonal of the very rough model M_r [mass unit per axis]; empty = the diagonal of the
  // approximate model's M^(q) at q = 0.
  std::vector<double> rough_inertia;
  KinematicBlockOptions kinematic;
  std::vector<std::string> axis_names, axis_units;  // as RfptOptions
  std::vector<std::string> axis_force_units;        // per axis, e.g. "N m"; empty = none
  bool adaptive = true;                             // false: the non-adaptive baseline r = qdd_Des
  enum class Step {
    kNewton,    // W = V Sigma_c^-1 U^T, alpha_max = `alpha_max` (the tested default)
    kRotation,  // W = V U^T, alpha_max(q) = 2 C_cut / sigma_max(q)
  };
  Step step = Step::kNewton;
  double K = 200.0;        // response-error scale of the step factor [acceleration unit], > 0
  double C_cut = 0.5;      // lower cut of the singular values [-], > 0
  double alpha_max = 1.0;  // Newton step factor [-], > 0
  std::vector<int> grid_axes = {0, 1};  // the two coordinates J depends on
  int grid_nodes = 5;                   // nodes per grid coordinate, >= 2
  double grid_min = -3.141592653589793, grid_max = 3.141592653589793;  // [coordinate unit]
  bool grid_periodic = true;  // wrap the grid coordinates into [grid_min, grid_max)
  double gamma = 0.2;         // Gaussian width of the interpolation [1/unit^2], > 0
  // Reduced desired acceleration (A.8.6): lambda = max(eps2, 1 / (1 + xi_a_shape rho)),
  // rho = |qdd_Des - qdd_prev| / (|qdd_prev| + eps1); xi_a_shape = 0 switches it off.
  double xi_a_shape = 0.0;
  double eps1 = 0.2;   // [acceleration unit], > 0
  double eps2 = 1e-5;  // lower bound of lambda, in (0, 1]
  double beta = 0.5;   // forgetting factor of the force filter, in [0, 1); 0 = no filter
};

// Builds the controller (SVDs on the grid happen here, once); throws std::invalid_argument
// naming `field` for inconsistent sizes or values.
std::unique_ptr<Controller> MakeRfptMimo(const RfptMimoOptions& options,
                                         const std::string& field = "controller");

}  // namespace adaptune
