// Inverse-model identification of serial chains (arms; models/serial_chain.h): the spec's
// `model: {serial_chain: {urdf | dh, ...}}` as a run-time regressor in the chain's base
// parameters plus friction (models/base_parameters.h), so the existing preprocessing and IDIM
// fit it; and the physically feasible variant: every link's 4 x 4 pseudo-inertia in the
// log-Cholesky parametrisation (Rucker & Wensing 2022), fitted with Ceres to the same least
// squares, so the solver can only return links with m > 0, a positive definite inertia at the
// centre of mass and the triangle inequalities (docs/identify.md, "Serial chains").
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "data/yaml_reader.h"
#include "identify/fit_result.h"
#include "identify/idim.h"
#include "identify/regression.h"
#include "models/base_parameters.h"
#include "models/serial_chain.h"

namespace adaptune {

// Options of the feasible fit.
struct FeasibleChainOptions {
  bool enabled = false;
  // Weight of the pull of every link's log-Cholesky coordinates towards the starting point,
  // relative to the mean squared column norm of the (R-reduced) regressor. It decides the
  // directions the data cannot see (e.g. all of link 1 but Izz_1) and keeps an optimum that the
  // data push onto the boundary of the feasible set (a zero eigenvalue of J, where the
  // log-Cholesky coordinates run off to -infinity) inside it. In [0, 1e-2], default 1e-5.
  double regularisation = 1e-5;
  // Smallest eigenvalue of a starting pseudo-inertia, relative to its largest, when the OLS
  // projection is not feasible (the eigenvalues below are raised to it). In (0, 1), default 1e-3.
  double start_eigenvalue_floor = 1e-3;
  int max_iterations = 500;  // Ceres iterations, >= 1
  bool IsValid(std::string* why) const;
};

// The serial chain of an identify spec and its base-parameter regressor: Y_b(q, q', q'') =
// Y(q, q', q'')(:, base.independent), n rows, base.rank columns (rigid body and friction).
class SerialChainRegressor : public RuntimeRegressor {
 public:
  SerialChainRegressor(SerialChain chain, BaseParameters base, std::string source);
  int Axes() const override { return chain_.NumJoints(); }
  int Params() const override { return base_.rank; }
  void Compute(const double* q, const double* qd, const double* qdd, double* Y) const override;
  const SerialChain& chain() const { return chain_; }
  const BaseParameters& base() const { return base_; }
  const std::string& source() const { return source_; }  // the URDF or DH file

 private:
  SerialChain chain_;
  BaseParameters base_;
  std::string source_;
};

// What `model: {serial_chain: ...}` configures.
struct SerialChainModelSpec {
  std::shared_ptr<const SerialChainRegressor> regressor;
  std::string format;  // "urdf" or "dh"
  BaseParameterOptions base_options;
  FeasibleChainOptions feasible;
};

// Reads `model: {serial_chain: {urdf: PATH | dh: PATH, tip_link, base_parameters: {samples,
// seed, rank_tolerance}, feasible: {enabled, regularisation, start_eigenvalue_floor,
// max_iterations}}}` (paths relative to `spec_dir`, then to the current folder) and fills
// `model` (name "serial_chain:" + the robot's name, parameters = the base parameters with their
// expressions as descriptions, axis units N m or N). Throws ConfigError naming the field.
SerialChainModelSpec ParseSerialChainModel(const Field& f, const std::string& spec_dir,
                                           IdentifyModel* model);

// The inertial parameters [m, mcx, mcy, mcz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz] (inertia about the
// link origin) of the pseudo-inertia J = U U^T, U upper triangular with diagonal
// exp(theta_0..3) and (0,1), (0,2), (0,3), (1,2), (1,3), (2,3) = theta_4..9. J = [S h; h^T m],
// S = int r r^T dm = tr(I)/2 1 - I, h = m c. Every theta gives a positive definite J.
template <typename T>
Eigen::Matrix<T, 10, 1> LogCholeskyToInertial(const T* theta) {
  using std::exp;
  Eigen::Matrix<T, 4, 4> U = Eigen::Matrix<T, 4, 4>::Zero();
  for (int k = 0; k < 4; ++k) U(k, k) = exp(theta[k]);
  U(0, 1) = theta[4];
  U(0, 2) = theta[5];
  U(0, 3) = theta[6];
  U(1, 2) = theta[7];
  U(1, 3) = theta[8];
  U(2, 3) = theta[9];
  const Eigen::Matrix<T, 4, 4> J = U * U.transpose();
  const T tr = J(0, 0) + J(1, 1) + J(2, 2);
  Eigen::Matrix<T, 10, 1> p;
  p << J(3, 3), J(0, 3), J(1, 3), J(2, 3), tr - J(0, 0), -J(0, 1), -J(0, 2), tr - J(1, 1), -J(1, 2),
      tr - J(2, 2);
  return p;
}

// The 4 x 4 pseudo-inertia of inertial parameters (see LogCholeskyToInertial).
Eigen::Matrix4d PseudoInertia(const InertialParameters& p);
// Its log-Cholesky coordinates. Throws std::invalid_argument when J is not positive definite.
Eigen::Matrix<double, 10, 1> InertialToLogCholesky(const InertialParameters& p);

// Physical consistency of one link's inertial parameters.
struct LinkFeasibility {
  double mass = 0.0;                                    // [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();        // centre of mass [m], link frame
  Eigen::Vector3d principal = Eigen::Vector3d::Zero();  // principal moments at the com [kg m^2]
  double min_pseudo_eigenvalue = 0.0;                   // smallest eigenvalue of J [kg m^2]
  bool mass_positive = false;
  bool inertia_positive_definite = false;  // at the centre of mass
  bool triangle = false;                   // each principal moment <= the sum of the others
  bool Feasible() const { return mass_positive && inertia_positive_definite && triangle; }
};
LinkFeasibility CheckLinkFeasibility(const InertialParameters& p);

// The feasible fit's outcome.
struct FeasibleChainFit {
  bool ran = false;
  bool converged = false;
  std::string message;  // Ceres' brief report
  int iterations = 0;
  Eigen::VectorXd standard;  // 13 n: the links' inertial parameters, then friction (fv, fc, fo)
  Eigen::VectorXd base;      // K standard: the base parameters of the feasible links
  std::vector<LinkFeasibility> links;
  bool start_projected = false;      // the OLS projection needed raising of eigenvalues
  double ols_rss = 0.0;              // sum of squared weighted residuals of OLS [unit^2]
  double feasible_rss = 0.0;         // the same for the feasible parameters
  double residual_growth_pct = 0.0;  // 100 (sqrt(feasible_rss / ols_rss) - 1)
  std::vector<FitQuality> quality;   // per axis of the estimation data
  double relative_error_pct = 0.0;   // 100 ||tau - Y_b base|| / ||tau|| over every joint
  double time_s = 0.0;
  bool AllFeasible() const;
};

// Fits the feasible links to the regression `reg` (estimation runs, base-parameter columns) of
// `model`, starting from the OLS estimate `ols` (its base parameters, all free) projected on the
// standard parameters and made feasible. Throws std::invalid_argument for invalid options or a
// fit with fixed parameters.
FeasibleChainFit FitFeasibleChain(const SerialChainRegressor& model, const Regression& reg,
                                  const ParameterFit& ols, const FeasibleChainOptions& options,
                                  const std::vector<std::string>& axis_units);

// 100 ||y - X theta|| / ||y|| over all rows (every joint stacked; the paper's relative error).
double RelativeErrorAllRows(const Regression& reg, const Eigen::VectorXd& theta);

}  // namespace adaptune
