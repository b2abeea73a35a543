// EMPS inverse-dynamic-model least squares (IDIM-LS): the benchmark's standard recipe
// (../shared/data/emps/README.md, "Recommended preprocessing"; workload W3 'emps-idim' in
// ../shared/spec/benchmarks.md) from a logged run to the estimates of
//     tau = M q'' + Fv q' + Fc sign(q') + offset
// (or the asymmetric-friction variant). The regression builder and the least-squares solve are
// separate so that the later Ceres-based `identify idim` can reuse them.
#ifndef ADAPTUNE_IDENTIFY_EMPS_OLS_H_
#define ADAPTUNE_IDENTIFY_EMPS_OLS_H_

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "data/logged_run.h"

namespace adaptune {

// Options of RunEmpsIdim / BuildEmpsRegression. Defaults reproduce W3 (no decimation).
struct EmpsIdimOptions {
  // Step 6 of the recipe: low-pass every column of X and tau with Decimate(., decimation)
  // (MATLAB decimate: Chebyshev I 8th order, zero-phase, end-aligned) and keep 1 row in
  // `decimation`. The benchmark's full recipe uses true; W3 uses false.
  bool decimate = false;
  // Decimation factor r (>= 1), used when `decimate`.
  int decimation = 10;
  // Asymmetric friction: X = [ddq, dq(1+s)/2, s(1+s)/2, dq(1-s)/2, s(1-s)/2], s = sign(dq),
  // parameters [M, Fv+, Fc+, Fv-, Fc-] (no offset). Otherwise X = [ddq, dq, s, 1],
  // parameters [M, Fv, Fc, offset].
  bool asymmetric = false;
  // Samples dropped at the start (edge effects) after differentiation (>= 0); 49 keeps samples
  // 50..N (1-based) as the reference script.
  int drop_first = 49;
  // Cut-off of the zero-phase Butterworth position filter, normalised to Nyquist, in (0, 1)
  // (0.2 = 100 Hz at 1 kHz).
  double cutoff_normalised = 0.2;
  // Order of that Butterworth filter (1..20).
  int butter_order = 4;
  // Sample period used for the derivatives, s (> 0). The nominal 1 kHz period, not the jittery
  // stored time channel.
  double sample_period_s = 1e-3;

  // True if every field is in its domain; otherwise false with the reason in *why (if non-null),
  // e.g. "decimation = 0; expected >= 1".
  bool IsValid(std::string* why) const;
};

// The linear regression y = X theta built from one run.
struct EmpsRegression {
  // Observation matrix, rows x parameters (4 columns, or 5 when asymmetric).
  Eigen::MatrixXd X;
  // Force tau = gtau * vir in N, one entry per row of X.
  Eigen::VectorXd y;
  // Parameter names, one per column of X: {"M", "Fv", "Fc", "offset"} or
  // {"M", "Fv+", "Fc+", "Fv-", "Fc-"}. Units: kg, N s/m, N, N.
  std::vector<std::string> parameter_names;
};

// Builds the regression from `run` (channels `qm` in m and `vir` in V, scalar `gtau` in N/V):
// tau = gtau vir; q = FiltFilt(ButterLowPass(butter_order, cutoff_normalised), qm);
// dq = Gradient(q, dt); ddq = Gradient(dq, dt); drop the first `drop_first` samples; X as in
// EmpsIdimOptions::asymmetric with sign(0) = 0; optionally Decimate every column and tau.
// Throws std::invalid_argument for invalid options, a missing channel/scalar (naming the file),
// or a run too short for the filters and the drop.
EmpsRegression BuildEmpsRegression(const LoggedRun& run, const EmpsIdimOptions& options);

// Ordinary least squares theta = argmin ||y - X theta||, solved by column-pivoting Householder
// QR (no normal equations).
struct LeastSquaresSolution {
  Eigen::VectorXd theta;
  // Standard deviations std(e) sqrt(diag((X^T X)^-1)), std with N - 1 like MATLAB std.
  Eigen::VectorXd theta_std;
  // Residual e = y - X theta.
  Eigen::VectorXd residual;
  // 100 ||e|| / ||y||, percent.
  double relative_error_pct = 0.0;
  // sqrt(mean(e^2)), in the unit of y.
  double residual_rms = 0.0;
  // Ratio of largest to smallest singular value of X (infinite if rank deficient).
  double condition_number = 0.0;
  // Numerical rank of X from the QR decomposition.
  int rank = 0;
};

// Solves the OLS problem. Throws std::invalid_argument if X and y disagree in rows or there are
// fewer rows than columns + 1. A rank-deficient X is reported through `rank` (not thrown).
LeastSquaresSolution SolveOrdinaryLeastSquares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y);

// Result of RunEmpsIdim.
struct EmpsIdimSummary {
  std::vector<std::string> parameter_names;
  // Estimates, in the order of parameter_names.
  Eigen::VectorXd theta;
  // Their standard deviations (LeastSquaresSolution::theta_std).
  Eigen::VectorXd theta_std;
  // 100 ||e|| / ||y||, percent.
  double relative_error_pct = 0.0;
  // RMS of the residual, N.
  double residual_rms = 0.0;
  // Condition number of X.
  double condition_number = 0.0;
  // Rows of X (after the drop and decimation) and its numerical rank.
  std::size_t rows = 0;
  int rank = 0;
  // Wall time of preprocessing and solve, s (excludes reading the file).
  double time_s = 0.0;

  // True when X has full column rank and every estimate is finite.
  bool IsSolutionUsable() const;
  // A few lines: rows, estimates +- std, relative error, condition number.
  std::string BriefReport() const;
};

// The whole recipe on the estimation run: BuildEmpsRegression then SolveOrdinaryLeastSquares.
// Throws std::invalid_argument as BuildEmpsRegression.
EmpsIdimSummary RunEmpsIdim(const LoggedRun& run, const EmpsIdimOptions& options);

// Cross-test validation of estimates on another run.
struct EmpsValidationSummary {
  // 100 ||y - X theta|| / ||y||, percent.
  double relative_error_pct = 0.0;
  // RMS of y - X theta, N.
  double residual_rms = 0.0;
  std::size_t rows = 0;
};

// Builds X and y from `run` with the same `options` as the estimation and compares X theta with
// its force. Throws std::invalid_argument if theta's size differs from the number of columns.
EmpsValidationSummary ValidateEmpsIdim(const LoggedRun& run, const EmpsIdimOptions& options,
                                       const Eigen::VectorXd& theta);

}  // namespace adaptune

#endif  // ADAPTUNE_IDENTIFY_EMPS_OLS_H_
