// Inverse-dynamic-model identification (IDIM): weighted least squares of the linear regression
// y = X theta (identify/regression.h) solved with Ceres, with an optional robust loss, bounds and
// fixed parameters, covariance and correlation of the estimates, and explicit detection of
// rank deficiency (unidentifiable parameter combinations get sigma = NaN instead of nonsense).
#ifndef ADAPTUNE_IDENTIFY_IDIM_H_
#define ADAPTUNE_IDENTIFY_IDIM_H_

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "identify/covariance.h"
#include "identify/fit_result.h"
#include "identify/regression.h"
#include "models/parameters.h"

namespace adaptune {

// Robust loss rho(s) applied to each squared residual s = w_i (y_i - x_i theta)^2.
enum class IdimLoss { kSquared, kHuber, kCauchy, kSoftL1 };

// How the residual variance that scales (J^T J)^-1 is estimated.
enum class NoiseVariance {
  kResidualDof,  // ||e||^2 / (N - rank): the unbiased estimate (default)
  kMatlabStd,    // std(e)^2 (mean removed, N - 1), the EMPS benchmark script's std(e)
};

// Which covariance is `sigma` (and ParameterFit::covariance); both are always computed.
using IdimCovariance = SigmaCovariance;

// Options of SolveIdim.
struct IdimOptions {
  IdimLoss loss = IdimLoss::kSquared;  // default: plain least squares
  double loss_scale = 1.0;  // the loss's scale a [unit of y] (residuals above a are down-weighted)
  NoiseVariance noise_variance = NoiseVariance::kResidualDof;
  // A direction of the column-scaled regressor whose singular value is at or below
  // rank_tolerance * the largest one is reported unidentifiable; in (0, 1), default 1e-9.
  double rank_tolerance = 1e-9;
  // One dense residual block for the whole regression (analytic Jacobian X) when true; one block
  // per row otherwise. A robust loss always uses one block per row (the loss acts per residual).
  bool dense_block = true;
  IdimCovariance covariance = IdimCovariance::kHac;
  HacOptions hac;                             // the HAC covariance's bandwidth
  ResidualAnalysisOptions residual_analysis;  // lags and confidence of the residual tests
  int max_iterations = 50;                    // Ceres iterations (>= 1)
  // Ceres stops when |cost change| / cost < function_tolerance (> 0), default 1e-15.
  double function_tolerance = 1e-15;

  bool IsValid(std::string* why) const;
};

// Starting value, bounds and fixing of one parameter (in the model's parameter order).
struct ParameterSetup {
  double initial = 0.0;  // starting value [unit]; the fixed value when `fixed`
  double lower = -std::numeric_limits<double>::infinity();  // [unit]
  double upper = std::numeric_limits<double>::infinity();   // [unit]
  bool fixed = false;
};

// Solver outcome of SolveIdim (the numbers are in `fit`).
enum class IdimStatus { kConverged, kNoConvergence, kFailed };

struct IdimSummary {
  IdimStatus status = IdimStatus::kFailed;
  std::string message;            // Ceres' brief report or the reason of a failure
  std::string ceres_termination;  // Ceres' raw termination type
  int iterations = 0;
  double initial_cost = 0.0;               // 1/2 sum w_i e_i^2 at the start
  double final_cost = 0.0;                 // at the solution
  int rows = 0;                            // rows of the regression
  int rank = 0;                            // numerical rank of the column-scaled free regressor
  double condition_number_unscaled = 0.0;  // s_max / s_min of the weighted free regressor
  double solve_time_s = 0.0;               // wall time of Ceres solve + covariance [s]
  std::string covariance_method;           // how the covariance was computed (for the report)
  ParameterFit fit;

  bool IsSolutionUsable() const;
  std::string BriefReport() const;  // status line and a parameter table
};

// Solves min sum_i rho(w_i (y_i - x_i theta)^2) over the free parameters, the fixed ones held at
// their `initial`. `setup` has one entry per column of X (empty = all free, starting at 0).
// The covariance of the free parameters is s^2 (A^T A)^-1 with A = diag(sqrt w) X_free (robust
// loss: A^T Omega A with the IRLS weights Omega = rho'(s_i) at the solution), s^2 the residual
// variance per `noise_variance`; with full rank it comes from ceres::Covariance (DENSE_SVD), and
// with a rank deficiency from the SVD pseudo-inverse with NaN rows/columns for every parameter
// that enters an unidentifiable direction. Quality: one FitQuality per (run, axis) of the data.
// Throws std::invalid_argument for invalid options, mismatched sizes, inconsistent bounds or
// fewer rows than free parameters + 1; solver trouble is a status.
IdimSummary SolveIdim(const Regression& regression, const ParameterList& parameters,
                      const std::vector<ParameterSetup>& setup, const IdimOptions& options,
                      const std::vector<std::string>& run_labels = {},
                      const std::vector<std::string>& axis_units = {});

// Quality of the prediction X theta of y (all rows, unweighted). With `analysis`, also the
// residual analysis (`analysed` true) of y - X theta against the columns of X as inputs, named
// by `parameters`.
FitQuality EvaluateFit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                       const Eigen::VectorXd& theta, const std::string& signal,
                       const std::string& unit, const ResidualAnalysisOptions* analysis = nullptr,
                       const ParameterList* parameters = nullptr);

// Full parameter vector (fixed and free) of a fit, in the model's order.
Eigen::VectorXd ParameterValues(const ParameterFit& fit);

}  // namespace adaptune

#endif  // ADAPTUNE_IDENTIFY_IDIM_H_
