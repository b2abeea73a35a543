#include "identify/idim.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace adaptune {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Num(double v) { return FormatShortest(v); }

// Residuals r = A.middleRows(row0, rows) theta - b.segment(row0, rows), Jacobian A's rows: the
// linear inverse model as one Ceres residual block (or one per row).
class LinearRowsCost : public ceres::CostFunction {
 public:
  LinearRowsCost(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::Index row0,
                 Eigen::Index rows)
      : A_(A), b_(b), row0_(row0), rows_(rows) {
    set_num_residuals(static_cast<int>(rows));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(A.cols()));
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Index p = A_.cols();
    const Eigen::Map<const Eigen::VectorXd> theta(parameters[0], p);
    Eigen::Map<Eigen::VectorXd>(residuals, rows_) =
        A_.middleRows(row0_, rows_) * theta - b_.segment(row0_, rows_);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          jacobians[0], rows_, p) = A_.middleRows(row0_, rows_);
    }
    return true;
  }

 private:
  const Eigen::MatrixXd& A_;
  const Eigen::VectorXd& b_;
  Eigen::Index row0_, rows_;
};

std::unique_ptr<ceres::LossFunction> MakeLoss(const IdimOptions& o) {
  switch (o.loss) {
    case IdimLoss::kHuber:
      return std::make_unique<ceres::HuberLoss>(o.loss_scale);
    case IdimLoss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(o.loss_scale);
    case IdimLoss::kSoftL1:
      return std::make_unique<ceres::SoftLOneLoss>(o.loss_scale);
    case IdimLoss::kSquared:
      break;
  }
  return nullptr;
}

// Singular values and right singular vectors of a tall matrix through its R factor.
struct TallSvd {
  Eigen::VectorXd s;
  Eigen::MatrixXd V;
};
TallSvd SvdOfTall(const Eigen::MatrixXd& M) {
  const Eigen::Index p = M.cols();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
  const Eigen::MatrixXd R = qr.matrixQR().topRows(p).triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeFullV);
  return {svd.singularValues(), svd.matrixV()};
}

// The HAC scores h_t = sum over the rows i of sample t of omega_i e_i a_i (a_i the row of A):
// the rows of one run and sample (its axes) are summed, since they share the instant; the runs
// are independent segments. Rows are grouped by run, then axis, each group in time order, so a
// row's sample is its position within its (run, axis) group. Without row_run/row_axis every row
// is a sample of one segment.
struct SampleScores {
  Eigen::MatrixXd h;
  std::vector<Segment> segments;
};
SampleScores ScoresBySample(const Regression& reg, const Eigen::MatrixXd& A,
                            const Eigen::VectorXd& weighted_score) {
  const Eigen::Index n = A.rows();
  SampleScores out;
  if (reg.row_run.size() != static_cast<std::size_t>(n) ||
      reg.row_axis.size() != static_cast<std::size_t>(n)) {
    out.h = weighted_score.asDiagonal() * A;
    out.segments.push_back({0, n});
    return out;
  }
  // Sample index of each row within its run, and each run's length in samples.
  std::vector<Eigen::Index> sample(static_cast<std::size_t>(n));
  std::vector<int> runs;  // runs in order of appearance
  std::vector<Eigen::Index> run_length;
  std::vector<std::vector<Eigen::Index>> counts;  // per run, per axis
  for (Eigen::Index i = 0; i < n; ++i) {
    const int r = reg.row_run[static_cast<std::size_t>(i)];
    const int a = reg.row_axis[static_cast<std::size_t>(i)];
    std::size_t ri = 0;
    while (ri < runs.size() && runs[ri] != r) ++ri;
    if (ri == runs.size()) {
      runs.push_back(r);
      counts.emplace_back();
      run_length.push_back(0);
    }
    auto& c = counts[ri];
    if (c.size() <= static_cast<std::size_t>(a)) c.resize(static_cast<std::size_t>(a) + 1, 0);
    sample[static_cast<std::size_t>(i)] = c[static_cast<std::size_t>(a)]++;
    run_length[ri] = std::max(run_length[ri], c[static_cast<std::size_t>(a)]);
  }
  std::vector<Eigen::Index> offset(runs.size(), 0);
  Eigen::Index total = 0;
  for (std::size_t ri = 0; ri < runs.size(); ++ri) {
    offset[ri] = total;
    out.segments.push_back({total, total + run_length[ri]});
    total += run_length[ri];
  }
  out.h = Eigen::MatrixXd::Zero(total, A.cols());
  for (Eigen::Index i = 0; i < n; ++i) {
    std::size_t ri = 0;
    while (runs[ri] != reg.row_run[static_cast<std::size_t>(i)]) ++ri;
    out.h.row(offset[ri] + sample[static_cast<std::size_t>(i)]) += weighted_score(i) * A.row(i);
  }
  return out;
}

// sqrt of the diagonal; NaN where the covariance is NaN.
double SigmaOf(const Eigen::MatrixXd& cov, Eigen::Index c) { return std::sqrt(cov(c, c)); }

}  // namespace

bool IdimOptions::IsValid(std::string* why) const {
  std::string r;
  if (!(loss_scale > 0.0) || !std::isfinite(loss_scale))
    r = "idim.loss.scale = " + Num(loss_scale) + "; expected finite and > 0";
  else if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0))
    r = "idim.rank_tolerance = " + Num(rank_tolerance) + "; expected in (0, 1)";
  else if (max_iterations < 1)
    r = "idim.max_iterations = " + std::to_string(max_iterations) + "; expected >= 1";
  else if (!(function_tolerance > 0.0) || !std::isfinite(function_tolerance))
    r = "idim.function_tolerance = " + Num(function_tolerance) + "; expected finite and > 0";
  else if (!hac.IsValid(&r) || !residual_analysis.IsValid(&r))
    r = "idim." + r;
  if (why != nullptr) *why = r;
  return r.empty();
}

bool IdimSummary::IsSolutionUsable() const {
  if (status == IdimStatus::kFailed) return false;
  for (const auto& p : fit.parameters)
    if (!std::isfinite(p.value)) return false;
  return true;
}

std::string IdimSummary::BriefReport() const {
  std::string out;
  char buf[256];
  const char* st = status == IdimStatus::kConverged       ? "converged"
                   : status == IdimStatus::kNoConvergence ? "NOT CONVERGED"
                                                          : "FAILED";
  std::snprintf(buf, sizeof(buf), "idim: %s, %d rows, rank %d of %zu free, cond %.4g (scaled)\n",
                st, rows, rank, fit.free_indices.size(), fit.condition_number);
  out += buf;
  std::snprintf(buf, sizeof(buf), "  %-10s %16s %12s %9s  %s\n", "parameter", "value", "sigma",
                "sigma %", "unit");
  out += buf;
  for (const auto& p : fit.parameters) {
    std::snprintf(buf, sizeof(buf), "  %-10s %16.10g %12.6g %9.4f  %s%s\n", p.name.c_str(), p.value,
                  p.sigma, p.SigmaPercent(), p.unit.c_str(),
                  p.fixed ? " (fixed)" : (p.at_bound ? " (at bound)" : ""));
    out += buf;
  }
  for (const auto& q : fit.quality) {
    std::snprintf(buf, sizeof(buf), "  %s: relative error %.4f %%, fit %.3f %%, rms %.5g %s\n",
                  q.signal.c_str(), q.relative_error_pct, q.fit_pct, q.residual_rms,
                  q.unit.c_str());
    out += buf;
  }
  for (const auto& w : fit.warnings) out += "  warning: " + w + "\n";
  return out;
}

FitQuality EvaluateFit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                       const Eigen::VectorXd& theta, const std::string& signal,
                       const std::string& unit, const ResidualAnalysisOptions* analysis,
                       const ParameterList* parameters) {
  FitQuality q;
  q.signal = signal;
  q.unit = unit;
  q.num_samples = static_cast<int>(y.size());
  if (y.size() == 0) return q;
  const Eigen::VectorXd e = y - X * theta;
  const double en = e.norm();
  q.residual_rms = en / std::sqrt(static_cast<double>(y.size()));
  const double yn = y.norm();
  q.relative_error_pct = yn > 0.0 ? 100.0 * en / yn : kNaN;
  const double dev = (y.array() - y.mean()).matrix().norm();
  q.fit_pct = dev > 0.0 ? 100.0 * (1.0 - en / dev) : kNaN;
  if (analysis != nullptr) {
    std::vector<std::string> names;
    for (Eigen::Index c = 0; c < X.cols(); ++c)
      names.push_back(parameters != nullptr && static_cast<std::size_t>(c) < parameters->size()
                          ? "regressor of " + (*parameters)[static_cast<std::size_t>(c)].name
                          : "column " + std::to_string(c));
    q.residuals = AnalyseResiduals(e, X, names, *analysis);
    q.analysed = true;
  }
  return q;
}

Eigen::VectorXd ParameterValues(const ParameterFit& fit) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(fit.parameters.size()));
  for (std::size_t i = 0; i < fit.parameters.size(); ++i)
    v(static_cast<Eigen::Index>(i)) = fit.parameters[i].value;
  return v;
}

IdimSummary SolveIdim(const Regression& reg, const ParameterList& parameters,
                      const std::vector<ParameterSetup>& setup_in, const IdimOptions& options,
                      const std::vector<std::string>& run_labels,
                      const std::vector<std::string>& axis_units) {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  const Eigen::Index p = reg.X.cols();
  const Eigen::Index n = reg.X.rows();
  if (static_cast<Eigen::Index>(parameters.size()) != p)
    throw std::invalid_argument("SolveIdim: " + std::to_string(parameters.size()) +
                                " parameters for " + std::to_string(p) + " regressor columns");
  if (reg.y.size() != n || reg.weight.size() != n)
    throw std::invalid_argument("SolveIdim: X has " + std::to_string(n) + " rows, y " +
                                std::to_string(reg.y.size()) + ", weights " +
                                std::to_string(reg.weight.size()) + "; expected equal");
  std::vector<ParameterSetup> setup = setup_in;
  if (setup.empty()) setup.assign(static_cast<std::size_t>(p), ParameterSetup{});
  if (static_cast<Eigen::Index>(setup.size()) != p)
    throw std::invalid_argument("SolveIdim: " + std::to_string(setup.size()) +
                                " parameter setups; expected " + std::to_string(p));
  std::vector<int> free;
  for (Eigen::Index i = 0; i < p; ++i) {
    const ParameterSetup& s = setup[static_cast<std::size_t>(i)];
    const std::string& name = parameters[static_cast<std::size_t>(i)].name;
    if (!std::isfinite(s.initial))
      throw std::invalid_argument("parameters." + name + ".initial = " + Num(s.initial) +
                                  "; expected finite");
    if (!(s.lower <= s.upper) || std::isnan(s.lower) || std::isnan(s.upper))
      throw std::invalid_argument("parameters." + name + " bounds [" + Num(s.lower) + ", " +
                                  Num(s.upper) + "]; expected lower <= upper");
    if (!s.fixed) free.push_back(static_cast<int>(i));
  }
  const Eigen::Index nf = static_cast<Eigen::Index>(free.size());
  if (nf == 0)
    throw std::invalid_argument("parameters: every parameter is fixed; expected >= 1 free");
  if (n < nf + 1)
    throw std::invalid_argument("the regression has " + std::to_string(n) +
                                " rows; expected at least " + std::to_string(nf + 1) +
                                " (free parameters + 1)");
  if (!reg.X.allFinite() || !reg.y.allFinite() || !reg.weight.allFinite())
    throw std::invalid_argument("the regression contains non-finite values");

  // Weighted free problem: A theta_f ~ b with A = sqrt(w) X_f, b = sqrt(w) (y - X_fixed
  // theta_fixed).
  const Eigen::VectorXd sw = reg.weight.cwiseSqrt();
  Eigen::MatrixXd A(n, nf);
  Eigen::VectorXd b = reg.y;
  for (Eigen::Index i = 0; i < p; ++i)
    if (setup[static_cast<std::size_t>(i)].fixed)
      b -= reg.X.col(i) * setup[static_cast<std::size_t>(i)].initial;
  for (Eigen::Index c = 0; c < nf; ++c) A.col(c) = sw.cwiseProduct(reg.X.col(free[c]));
  b = sw.cwiseProduct(b);

  IdimSummary out;
  out.rows = static_cast<int>(n);
  Eigen::VectorXd theta(nf);
  for (Eigen::Index c = 0; c < nf; ++c) {
    const ParameterSetup& s = setup[static_cast<std::size_t>(free[c])];
    theta(c) = std::min(std::max(s.initial, s.lower), s.upper);
  }

  // --- Ceres solve ---------------------------------------------------------------------------
  std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options);
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  if (loss == nullptr && options.dense_block) {
    problem.AddResidualBlock(new LinearRowsCost(A, b, 0, n), nullptr, theta.data());
  } else {
    for (Eigen::Index i = 0; i < n; ++i)
      problem.AddResidualBlock(new LinearRowsCost(A, b, i, 1), loss.get(), theta.data());
  }
  bool bounded = false;
  for (Eigen::Index c = 0; c < nf; ++c) {
    const ParameterSetup& s = setup[static_cast<std::size_t>(free[c])];
    if (std::isfinite(s.lower)) {
      problem.SetParameterLowerBound(theta.data(), static_cast<int>(c), s.lower);
      bounded = true;
    }
    if (std::isfinite(s.upper)) {
      problem.SetParameterUpperBound(theta.data(), static_cast<int>(c), s.upper);
      bounded = true;
    }
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-15;
  // The problem is linear: a nearly undamped first step is the Gauss-Newton (least-squares) step.
  so.initial_trust_region_radius = bounded || loss != nullptr ? 1e4 : 1e12;
  so.num_threads = 1;
  ceres::Solver::Summary cs;
  ceres::Solve(so, &problem, &cs);
  out.message = cs.BriefReport();
  out.ceres_termination = ceres::TerminationTypeToString(cs.termination_type);
  out.iterations = std::max(0, static_cast<int>(cs.iterations.size()) - 1);
  out.initial_cost = cs.initial_cost;
  out.final_cost = cs.final_cost;
  out.status = cs.termination_type == ceres::CONVERGENCE      ? IdimStatus::kConverged
               : cs.termination_type == ceres::NO_CONVERGENCE ? IdimStatus::kNoConvergence
                                                              : IdimStatus::kFailed;
  if (!theta.allFinite()) out.status = IdimStatus::kFailed;

  // --- rank, conditioning, covariance --------------------------------------------------------
  const Eigen::VectorXd e_w = b - A * theta;         // weighted residual
  Eigen::VectorXd omega = Eigen::VectorXd::Ones(n);  // IRLS weights rho'(s)
  if (loss != nullptr) {
    for (Eigen::Index i = 0; i < n; ++i) {
      double rho[3];
      loss->Evaluate(e_w(i) * e_w(i), rho);
      omega(i) = rho[1];
    }
  }
  const Eigen::MatrixXd Aw = omega.cwiseSqrt().asDiagonal() * A;
  Eigen::VectorXd col_scale(nf);
  for (Eigen::Index c = 0; c < nf; ++c) {
    const double cn = Aw.col(c).norm();
    col_scale(c) = cn > 0.0 ? 1.0 / cn : 1.0;
  }
  const TallSvd scaled = SvdOfTall(Aw * col_scale.asDiagonal());
  const TallSvd unscaled = SvdOfTall(A);
  const double smax = scaled.s(0);
  out.fit.condition_number =
      scaled.s(nf - 1) > 0.0 ? smax / scaled.s(nf - 1) : std::numeric_limits<double>::infinity();
  out.condition_number_unscaled = unscaled.s(nf - 1) > 0.0
                                      ? unscaled.s(0) / unscaled.s(nf - 1)
                                      : std::numeric_limits<double>::infinity();
  int rank = 0;
  for (Eigen::Index k = 0; k < nf; ++k)
    if (scaled.s(k) > options.rank_tolerance * smax) ++rank;
  if (smax == 0.0) rank = 0;
  out.rank = rank;

  const double dof = static_cast<double>(n - rank);
  double s2 = 0.0;
  if (loss == nullptr && options.noise_variance == NoiseVariance::kMatlabStd) {
    s2 = (e_w.array() - e_w.mean()).square().sum() / static_cast<double>(n - 1);
  } else {
    s2 = (omega.array() * e_w.array().square()).sum() / dof;
  }
  out.fit.noise_variance = s2;

  Eigen::MatrixXd cov = Eigen::MatrixXd::Constant(nf, nf, kNaN);
  std::vector<bool> identifiable(static_cast<std::size_t>(nf), true);
  if (rank == nf && loss == nullptr) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.num_threads = 1;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{theta.data(), theta.data()}};
    if (covariance.Compute(blocks, &problem)) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(nf, nf);
      covariance.GetCovarianceBlock(theta.data(), theta.data(), c.data());
      cov = s2 * c;
      out.covariance_method =
          "ceres::Covariance (DENSE_SVD) of the weighted residuals, times the residual variance";
    }
  }
  if (!cov.allFinite()) {
    // SVD pseudo-inverse of the column-scaled (IRLS-weighted) regressor; unidentifiable
    // parameters (those entering a null direction) get NaN.
    Eigen::VectorXd inv_s2 = Eigen::VectorXd::Zero(nf);
    for (Eigen::Index k = 0; k < rank; ++k) inv_s2(k) = 1.0 / (scaled.s(k) * scaled.s(k));
    const Eigen::MatrixXd pinv = scaled.V * inv_s2.asDiagonal() * scaled.V.transpose();
    cov = s2 * col_scale.asDiagonal() * pinv * col_scale.asDiagonal();
    out.covariance_method =
        loss != nullptr
            ? "s^2 (A^T Omega A)^-1 with the robust loss's IRLS weights Omega = rho'(e^2) at the "
              "solution and s^2 = sum(Omega e^2) / (N - rank)"
            : "SVD pseudo-inverse of the column-scaled regressor, times the residual variance";
    for (Eigen::Index k = rank; k < nf; ++k) {
      const Eigen::VectorXd v = scaled.V.col(k);
      Eigen::VectorXd d = col_scale.cwiseProduct(v);
      d /= d.norm();
      UnidentifiableDirection u;
      u.singular_value = smax > 0.0 ? scaled.s(k) / smax : 0.0;
      for (Eigen::Index c = 0; c < nf; ++c) {
        if (std::abs(v(c)) > 1e-6) identifiable[static_cast<std::size_t>(c)] = false;
        if (std::abs(d(c)) >= 0.05) {
          u.parameters.push_back(parameters[static_cast<std::size_t>(free[c])].name);
          u.coefficients.push_back(d(c));
        }
      }
      out.fit.unidentifiable.push_back(u);
    }
    for (Eigen::Index c = 0; c < nf; ++c) {
      if (identifiable[static_cast<std::size_t>(c)]) continue;
      cov.row(c).setConstant(kNaN);
      cov.col(c).setConstant(kNaN);
    }
  }
  // HAC sandwich with the same bread, (A^T Omega A)^-1 = cov / s^2, its unidentifiable
  // rows/cols NaN like the classical one's.
  Eigen::MatrixXd bread = Eigen::MatrixXd::Zero(nf, nf);
  if (s2 > 0.0) bread = cov.unaryExpr([s2](double v) { return std::isfinite(v) ? v / s2 : 0.0; });
  const SampleScores scores = ScoresBySample(reg, A, omega.cwiseProduct(e_w));
  const HacCovariance hac = HacSandwich(bread, scores.h, scores.segments, options.hac);
  Eigen::MatrixXd cov_hac = hac.covariance;
  for (Eigen::Index c = 0; c < nf; ++c) {
    if (identifiable[static_cast<std::size_t>(c)]) continue;
    cov_hac.row(c).setConstant(kNaN);
    cov_hac.col(c).setConstant(kNaN);
  }
  out.fit.covariance_classical = cov;
  out.fit.covariance_hac = cov_hac;
  out.fit.hac_bandwidth = hac.bandwidth;
  out.fit.ci_method = "value -+ 1.959964 sigma_hac (normal, 95 %)";
  const bool use_hac = options.covariance == IdimCovariance::kHac;
  out.fit.sigma_method = use_hac ? "hac" : "classical";
  if (use_hac) {
    cov = cov_hac;
    out.covariance_method =
        "Newey-West HAC sandwich (A^T A)^-1 Omega (A^T A)^-1, Bartlett kernel, bandwidth " +
        Num(hac.bandwidth) + " samples" +
        (std::isnan(options.hac.bandwidth) ? " (Andrews AR(1) plug-in)" : "") +
        ", scores summed over the axes of each sample, runs independent, times N / (N - p)";
  }
  out.fit.covariance = cov;
  out.fit.correlation.resize(nf, nf);
  for (Eigen::Index i = 0; i < nf; ++i)
    for (Eigen::Index j = 0; j < nf; ++j)
      out.fit.correlation(i, j) = cov(i, j) / std::sqrt(cov(i, i) * cov(j, j));

  // --- parameters ----------------------------------------------------------------------------
  out.fit.method = "idim";
  out.fit.free_indices = free;
  std::vector<std::string> unidentified_names;
  for (Eigen::Index i = 0, c = 0; i < p; ++i) {
    const ParameterSetup& s = setup[static_cast<std::size_t>(i)];
    FittedParameter fp;
    fp.name = parameters[static_cast<std::size_t>(i)].name;
    fp.unit = parameters[static_cast<std::size_t>(i)].unit;
    fp.initial = s.initial;
    fp.lower = s.lower;
    fp.upper = s.upper;
    fp.fixed = s.fixed;
    if (s.fixed) {
      fp.value = s.initial;
      fp.sigma = fp.sigma_classical = fp.sigma_hac = 0.0;
      fp.ci95_low = fp.ci95_high = fp.value;
    } else {
      fp.value = theta(c);
      fp.identifiable = identifiable[static_cast<std::size_t>(c)];
      fp.sigma = fp.identifiable ? std::sqrt(cov(c, c)) : kNaN;
      fp.sigma_classical = fp.identifiable ? SigmaOf(out.fit.covariance_classical, c) : kNaN;
      fp.sigma_hac = fp.identifiable ? SigmaOf(cov_hac, c) : kNaN;
      const double half = ConfidenceHalfWidth(fp.sigma_hac);
      fp.ci95_low = fp.value - half;
      fp.ci95_high = fp.value + half;
      const double tol = 1e-12 * std::max(1.0, std::abs(fp.value));
      fp.at_bound = (std::isfinite(s.lower) && fp.value <= s.lower + tol) ||
                    (std::isfinite(s.upper) && fp.value >= s.upper - tol);
      if (!fp.identifiable) unidentified_names.push_back(fp.name);
      ++c;
    }
    out.fit.parameters.push_back(fp);
  }
  if (!out.fit.unidentifiable.empty()) {
    std::string names;
    for (const auto& nm : unidentified_names) names += (names.empty() ? "" : ", ") + nm;
    std::string w = "rank deficiency: the data determine " + std::to_string(rank) + " of " +
                    std::to_string(nf) + " free parameter combinations; sigma = NaN for " + names +
                    "; unidentifiable:";
    for (const auto& u : out.fit.unidentifiable) w += " [" + u.Describe() + "]";
    out.fit.warnings.push_back(w);
  }
  for (const auto& fp : out.fit.parameters)
    if (fp.at_bound)
      out.fit.warnings.push_back(fp.name + " = " + Num(fp.value) + " " + fp.unit +
                                 " sits on its bound; its sigma ignores the bound");
  if (out.status != IdimStatus::kConverged)
    out.fit.warnings.push_back("Ceres: " + out.ceres_termination + ": " + cs.message);

  // --- quality per (run, axis) ---------------------------------------------------------------
  const Eigen::VectorXd all = ParameterValues(out.fit);
  int max_run = 0, max_axis = 0;
  for (int r : reg.row_run) max_run = std::max(max_run, r);
  for (int a : reg.row_axis) max_axis = std::max(max_axis, a);
  const bool have_groups = reg.row_run.size() == static_cast<std::size_t>(n) &&
                           reg.row_axis.size() == static_cast<std::size_t>(n);
  if (have_groups) {
    for (int r = 0; r <= max_run; ++r) {
      for (int a = 0; a <= max_axis; ++a) {
        std::vector<Eigen::Index> rows;
        for (Eigen::Index i = 0; i < n; ++i)
          if (reg.row_run[static_cast<std::size_t>(i)] == r &&
              reg.row_axis[static_cast<std::size_t>(i)] == a)
            rows.push_back(i);
        if (rows.empty()) continue;
        Eigen::MatrixXd Xg(static_cast<Eigen::Index>(rows.size()), p);
        Eigen::VectorXd yg(static_cast<Eigen::Index>(rows.size()));
        for (std::size_t k = 0; k < rows.size(); ++k) {
          Xg.row(static_cast<Eigen::Index>(k)) = reg.X.row(rows[k]);
          yg(static_cast<Eigen::Index>(k)) = reg.y(rows[k]);
        }
        const std::string label = static_cast<std::size_t>(r) < run_labels.size()
                                      ? run_labels[static_cast<std::size_t>(r)]
                                      : "run " + std::to_string(r);
        const std::string unit = static_cast<std::size_t>(a) < axis_units.size()
                                     ? axis_units[static_cast<std::size_t>(a)]
                                     : "";
        out.fit.quality.push_back(EvaluateFit(Xg, yg, all, label + " axis " + std::to_string(a),
                                              unit, &options.residual_analysis, &parameters));
      }
    }
  } else {
    out.fit.quality.push_back(EvaluateFit(reg.X, reg.y, all, "all rows", ""));
  }
  out.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace adaptune
