#include "identify/emps_ols.h"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "identify/filters.h"

namespace adaptune {
namespace {

std::string Str(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

double Sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

}  // namespace

bool EmpsIdimOptions::IsValid(std::string* why) const {
  std::string reason;
  if (decimation < 1) {
    reason = "decimation = " + std::to_string(decimation) + "; expected >= 1";
  } else if (drop_first < 0) {
    reason = "drop_first = " + std::to_string(drop_first) + "; expected >= 0";
  } else if (!(cutoff_normalised > 0.0 && cutoff_normalised < 1.0)) {
    reason = "cutoff_normalised = " + Str(cutoff_normalised) + "; expected in (0, 1)";
  } else if (butter_order < 1 || butter_order > 20) {
    reason = "butter_order = " + std::to_string(butter_order) + "; expected 1..20";
  } else if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s)) {
    reason = "sample_period_s = " + Str(sample_period_s) + "; expected finite and > 0";
  }
  if (why != nullptr) *why = reason;
  return reason.empty();
}

EmpsRegression BuildEmpsRegression(const LoggedRun& run, const EmpsIdimOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("EmpsIdimOptions: " + why);
  const std::vector<double>& qm = run.Get("qm").values;
  const std::vector<double>& vir = run.Get("vir").values;
  const auto gtau_it = run.scalars.find("gtau");
  if (gtau_it == run.scalars.end()) {
    throw std::invalid_argument(run.DisplayName() +
                                ": scalar `gtau` (drive gain, N/V) is missing; expected beside the "
                                "channels (tau = gtau * vir)");
  }
  const double gtau = gtau_it->second;
  const std::size_t n = qm.size();
  const std::size_t drop = static_cast<std::size_t>(options.drop_first);
  if (n <= drop + 1) {
    throw std::invalid_argument(
        run.DisplayName() + ": " + std::to_string(n) +
        " samples; expected more than drop_first + 1 = " + std::to_string(drop + 1));
  }

  const TransferFunction butter = ButterLowPass(options.butter_order, options.cutoff_normalised);
  const std::vector<double> q = FiltFilt(butter.b, butter.a, qm);
  const std::vector<double> dq = Gradient(q, options.sample_period_s);
  const std::vector<double> ddq = Gradient(dq, options.sample_period_s);

  const std::size_t rows = n - drop;
  const int cols = options.asymmetric ? 5 : 4;
  EmpsRegression reg;
  reg.X.resize(static_cast<Eigen::Index>(rows), cols);
  reg.y.resize(static_cast<Eigen::Index>(rows));
  for (std::size_t k = drop; k < n; ++k) {
    const Eigen::Index i = static_cast<Eigen::Index>(k - drop);
    const double s = Sign(dq[k]);
    reg.y(i) = gtau * vir[k];
    reg.X(i, 0) = ddq[k];
    if (options.asymmetric) {
      const double pos = (1.0 + s) / 2.0;
      const double neg = (1.0 - s) / 2.0;
      reg.X(i, 1) = dq[k] * pos;
      reg.X(i, 2) = s * pos;
      reg.X(i, 3) = dq[k] * neg;
      reg.X(i, 4) = s * neg;
    } else {
      reg.X(i, 1) = dq[k];
      reg.X(i, 2) = s;
      reg.X(i, 3) = 1.0;
    }
  }
  reg.parameter_names = options.asymmetric
                            ? std::vector<std::string>{"M", "Fv+", "Fc+", "Fv-", "Fc-"}
                            : std::vector<std::string>{"M", "Fv", "Fc", "offset"};

  if (options.decimate && options.decimation > 1) {
    auto decimate = [&](const Eigen::VectorXd& v) {
      return Decimate(std::vector<double>(v.data(), v.data() + v.size()), options.decimation);
    };
    const std::vector<double> yd = decimate(reg.y);
    Eigen::MatrixXd xd(static_cast<Eigen::Index>(yd.size()), cols);
    for (int c = 0; c < cols; ++c) {
      const std::vector<double> col = decimate(reg.X.col(c));
      xd.col(c) = Eigen::Map<const Eigen::VectorXd>(col.data(), xd.rows());
    }
    reg.X = std::move(xd);
    reg.y = Eigen::Map<const Eigen::VectorXd>(yd.data(), static_cast<Eigen::Index>(yd.size()));
  }
  return reg;
}

LeastSquaresSolution SolveOrdinaryLeastSquares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
  if (X.rows() != y.size()) {
    throw std::invalid_argument("SolveOrdinaryLeastSquares: X has " + std::to_string(X.rows()) +
                                " rows but y has " + std::to_string(y.size()) +
                                " entries; expected equal");
  }
  if (X.cols() < 1 || X.rows() <= X.cols()) {
    throw std::invalid_argument("SolveOrdinaryLeastSquares: X is " + std::to_string(X.rows()) +
                                "x" + std::to_string(X.cols()) +
                                "; expected at least 1 column and more rows than columns");
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  LeastSquaresSolution sol;
  sol.rank = static_cast<int>(qr.rank());
  sol.theta = qr.solve(y);
  sol.residual = y - X * sol.theta;
  const double n = static_cast<double>(X.rows());
  const double ynorm = y.norm();
  sol.relative_error_pct =
      ynorm > 0.0 ? 100.0 * sol.residual.norm() / ynorm : std::numeric_limits<double>::quiet_NaN();
  sol.residual_rms = sol.residual.norm() / std::sqrt(n);

  // X P = Q R, so X^T X = P R^T R P^T and the singular values of X are those of R.
  const Eigen::Index p = X.cols();
  const Eigen::MatrixXd r = qr.matrixR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(r).singularValues();
  sol.condition_number =
      sv(p - 1) > 0.0 ? sv(0) / sv(p - 1) : std::numeric_limits<double>::infinity();

  const double mean_e = sol.residual.mean();
  const double std_e = std::sqrt((sol.residual.array() - mean_e).square().sum() / (n - 1.0));
  sol.theta_std = Eigen::VectorXd::Constant(p, std::numeric_limits<double>::quiet_NaN());
  if (sol.rank == p) {
    const Eigen::MatrixXd r_inv =
        r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
    // (X^T X)^-1 = P R^-1 R^-T P^T: diagonal entry of column j of X is row norm^2 of R^-1.
    const Eigen::VectorXd diag_perm = r_inv.rowwise().squaredNorm();
    const auto& perm = qr.colsPermutation().indices();
    for (Eigen::Index i = 0; i < p; ++i) sol.theta_std(perm(i)) = std_e * std::sqrt(diag_perm(i));
  }
  return sol;
}

bool EmpsIdimSummary::IsSolutionUsable() const {
  return rank == theta.size() && theta.size() > 0 && theta.allFinite();
}

std::string EmpsIdimSummary::BriefReport() const {
  std::string out =
      "EMPS IDIM-LS: " + std::to_string(rows) + " rows, rank " + std::to_string(rank) + "\n";
  char buf[160];
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    std::snprintf(buf, sizeof(buf), "  %-7s = %.7g +- %.3g\n",
                  parameter_names[static_cast<std::size_t>(i)].c_str(), theta(i), theta_std(i));
    out += buf;
  }
  std::snprintf(buf, sizeof(buf),
                "  relative error %.4f %%, residual RMS %.4g N, cond(X) %.4g, %.3g s\n",
                relative_error_pct, residual_rms, condition_number, time_s);
  out += buf;
  return out;
}

EmpsIdimSummary RunEmpsIdim(const LoggedRun& run, const EmpsIdimOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const EmpsRegression reg = BuildEmpsRegression(run, options);
  const LeastSquaresSolution sol = SolveOrdinaryLeastSquares(reg.X, reg.y);
  EmpsIdimSummary summary;
  summary.parameter_names = reg.parameter_names;
  summary.theta = sol.theta;
  summary.theta_std = sol.theta_std;
  summary.relative_error_pct = sol.relative_error_pct;
  summary.residual_rms = sol.residual_rms;
  summary.condition_number = sol.condition_number;
  summary.rows = static_cast<std::size_t>(reg.X.rows());
  summary.rank = sol.rank;
  summary.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

EmpsValidationSummary ValidateEmpsIdim(const LoggedRun& run, const EmpsIdimOptions& options,
                                       const Eigen::VectorXd& theta) {
  const EmpsRegression reg = BuildEmpsRegression(run, options);
  if (theta.size() != reg.X.cols()) {
    throw std::invalid_argument("ValidateEmpsIdim: theta has " + std::to_string(theta.size()) +
                                " entries; expected " + std::to_string(reg.X.cols()) +
                                (options.asymmetric ? " (asymmetric model)" : ""));
  }
  const Eigen::VectorXd e = reg.y - reg.X * theta;
  EmpsValidationSummary v;
  v.rows = static_cast<std::size_t>(reg.X.rows());
  const double ynorm = reg.y.norm();
  v.relative_error_pct =
      ynorm > 0.0 ? 100.0 * e.norm() / ynorm : std::numeric_limits<double>::quiet_NaN();
  v.residual_rms = e.norm() / std::sqrt(static_cast<double>(v.rows));
  return v;
}

}  // namespace adaptune
