#include "identify/serial_chain_identify.h"

#include <ceres/ceres.h>
#include <ceres/jet.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "data/serial_chain_io.h"
#include "identify/identify_spec.h"
#include "identify/identify_spec_schema.h"

namespace adaptune {
namespace {

std::string Num(double v) { return FormatShortest(v); }

// --- the feasible least squares --------------------------------------------------------------
// With [A b] = Q [R c; 0 r] (A = sqrt(w) Y_b, b = sqrt(w) tau), ||A beta - b||^2 =
// ||R beta - c||^2 + r^2, so the fit needs only the r x r triangle: residuals RK p - c with
// p = [pi(theta_1) .. pi(theta_n), f].
class ReducedCost : public ceres::CostFunction {
 public:
  ReducedCost(const Eigen::MatrixXd& RK, const Eigen::VectorXd& c, int links)
      : RK_(RK), c_(c), links_(links) {
    set_num_residuals(static_cast<int>(RK.rows()));
    for (int i = 0; i < links; ++i) mutable_parameter_block_sizes()->push_back(10);
    mutable_parameter_block_sizes()->push_back(3 * links);
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    using Jet = ceres::Jet<double, 10>;
    const Eigen::Index r = RK_.rows();
    Eigen::VectorXd p(RK_.cols());
    std::vector<Eigen::Matrix<double, 10, 10>> D(static_cast<std::size_t>(links_));
    for (int i = 0; i < links_; ++i) {
      Jet th[10];
      for (int k = 0; k < 10; ++k) th[k] = Jet(x[i][k], k);
      const Eigen::Matrix<Jet, 10, 1> pi = LogCholeskyToInertial(th);
      for (int k = 0; k < 10; ++k) {
        p(10 * i + k) = pi(k).a;
        D[static_cast<std::size_t>(i)].row(k) = pi(k).v.transpose();
      }
    }
    for (int k = 0; k < 3 * links_; ++k) p(10 * links_ + k) = x[links_][k];
    Eigen::Map<Eigen::VectorXd>(residuals, r) = RK_ * p - c_;
    if (jacobians == nullptr) return true;
    using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    for (int i = 0; i < links_; ++i)
      if (jacobians[i] != nullptr)
        Eigen::Map<RowMat>(jacobians[i], r, 10) =
            RK_.middleCols(10 * i, 10) * D[static_cast<std::size_t>(i)];
    if (jacobians[links_] != nullptr)
      Eigen::Map<RowMat>(jacobians[links_], r, 3 * links_) =
          RK_.middleCols(10 * links_, 3 * links_);
    return true;
  }

 private:
  const Eigen::MatrixXd& RK_;
  const Eigen::VectorXd& c_;
  int links_;
};

// sqrt(mu) (theta - theta0): the weak pull of one link towards its start.
class PullCost : public ceres::SizedCostFunction<10, 10> {
 public:
  PullCost(const Eigen::Matrix<double, 10, 1>& theta0, double sqrt_mu)
      : theta0_(theta0), sqrt_mu_(sqrt_mu) {}
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    for (int k = 0; k < 10; ++k) residuals[k] = sqrt_mu_ * (x[0][k] - theta0_(k));
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 10, 10, Eigen::RowMajor>>(jacobians[0]).setZero();
      for (int k = 0; k < 10; ++k) jacobians[0][11 * k] = sqrt_mu_;
    }
    return true;
  }

 private:
  Eigen::Matrix<double, 10, 1> theta0_;
  double sqrt_mu_;
};

// The pseudo-inertia with every eigenvalue raised to at least floor * the largest (and to a
// tiny absolute value), so that it has a Cholesky factor.
Eigen::Matrix4d MakeFeasible(const Eigen::Matrix4d& J, double floor, bool* changed) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(J);
  Eigen::Vector4d ev = es.eigenvalues();
  const double lo = std::max(floor * std::max(ev.maxCoeff(), 0.0), 1e-9);
  bool c = false;
  for (int k = 0; k < 4; ++k)
    if (ev(k) < lo) {
      ev(k) = lo;
      c = true;
    }
  *changed = c;
  return es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
}

InertialParameters FromPseudoInertia(const Eigen::Matrix4d& J) {
  const double tr = J(0, 0) + J(1, 1) + J(2, 2);
  InertialParameters p;
  p << J(3, 3), J(0, 3), J(1, 3), J(2, 3), tr - J(0, 0), -J(0, 1), -J(0, 2), tr - J(1, 1), -J(1, 2),
      tr - J(2, 2);
  return p;
}

}  // namespace

// --- the model ---------------------------------------------------------------------------------

bool FeasibleChainOptions::IsValid(std::string* why) const {
  std::string r;
  if (!(regularisation >= 0.0 && regularisation <= 1e-2))
    r = "feasible.regularisation = " + Num(regularisation) + "; expected in [0, 1e-2]";
  else if (!(start_eigenvalue_floor > 0.0 && start_eigenvalue_floor < 1.0))
    r = "feasible.start_eigenvalue_floor = " + Num(start_eigenvalue_floor) + "; expected in (0, 1)";
  else if (max_iterations < 1)
    r = "feasible.max_iterations = " + std::to_string(max_iterations) + "; expected >= 1";
  if (why != nullptr) *why = r;
  return r.empty();
}

SerialChainRegressor::SerialChainRegressor(SerialChain chain, BaseParameters base,
                                           std::string source)
    : chain_(std::move(chain)), base_(std::move(base)), source_(std::move(source)) {}

void SerialChainRegressor::Compute(const double* q, const double* qd, const double* qdd,
                                   double* Y) const {
  Eigen::MatrixXd full;
  chain_.Regressor(q, qd, qdd, &full);
  const int n = chain_.NumJoints();
  const int r = base_.rank;
  for (int j = 0; j < n; ++j)
    for (int c = 0; c < r; ++c)
      Y[j * r + c] = full(j, base_.independent[static_cast<std::size_t>(c)]);
}

SerialChainModelSpec ParseSerialChainModel(const Field& root, const std::string& spec_dir,
                                           IdentifyModel* model) {
  schema::CheckKeys(root, IdentifySpecSchema().model);
  const Field f = root["serial_chain"];
  if (!f.IsMap()) f.Fail("a map {urdf: PATH | dh: PATH, tip_link, base_parameters, feasible}");
  schema::CheckKeys(f, IdentifySpecSchema().serial_chain);
  SerialChainModelSpec s;
  const bool urdf = f["urdf"].IsDefined(), dh = f["dh"].IsDefined();
  if (urdf == dh) f.Fail("exactly one of urdf: PATH or dh: PATH");
  const Field file = urdf ? f["urdf"] : f["dh"];
  s.format = urdf ? "urdf" : "dh";
  if (!urdf && f["tip_link"].IsDefined()) f["tip_link"].Fail("absent with dh: (URDF only)");
  std::string path;
  SerialChainDescription d;
  try {
    path = ResolveDataPath(file.AsString(), spec_dir, file.Path());
    if (urdf) {
      UrdfChainOptions uo;
      uo.tip_link = f.String("tip_link", "");
      uo.lock_beyond_tip = !uo.tip_link.empty();
      d = LoadUrdfChain(path, uo);
    } else {
      d = LoadDhChain(path);
    }
  } catch (const std::invalid_argument& e) {
    throw ConfigError(file.Where() + ": " + e.what());
  } catch (const std::runtime_error& e) {
    throw ConfigError(file.Where() + ": " + e.what());
  }
  const Field bf = f["base_parameters"];
  schema::CheckKeys(bf, IdentifySpecSchema().base_parameters);
  s.base_options.num_samples = bf.Int("samples", s.base_options.num_samples);
  s.base_options.seed = static_cast<unsigned>(bf.Int("seed", 1));
  s.base_options.rank_tolerance = bf.Double("rank_tolerance", s.base_options.rank_tolerance);
  s.base_options.include_friction = true;
  std::string why;
  if (!s.base_options.IsValid(&why)) bf.FailMessage(why);
  const Field ff = f["feasible"];
  schema::CheckKeys(ff, IdentifySpecSchema().feasible);
  s.feasible.enabled = ff.Bool("enabled", false);
  s.feasible.regularisation = ff.Double("regularisation", s.feasible.regularisation);
  s.feasible.start_eigenvalue_floor =
      ff.Double("start_eigenvalue_floor", s.feasible.start_eigenvalue_floor);
  s.feasible.max_iterations = ff.Int("max_iterations", s.feasible.max_iterations);
  if (!s.feasible.IsValid(&why)) ff.FailMessage(why);

  SerialChain chain(d);
  BaseParameters base = ComputeBaseParameters(chain, s.base_options);
  model->name = "serial_chain:" + d.name;
  model->regressor = "serial_chain_base(" + s.format + ")";
  model->parameters = base.parameters;
  model->axes = chain.NumJoints();
  model->axis_units.clear();
  for (const SerialJoint& j : d.joints)
    model->axis_units.push_back(j.type == JointType::kPrismatic ? "N" : "N m");
  auto reg = std::make_shared<const SerialChainRegressor>(std::move(chain), std::move(base), path);
  model->runtime = reg;
  s.regressor = reg;
  return s;
}

// --- feasibility ---------------------------------------------------------------------------

Eigen::Matrix4d PseudoInertia(const InertialParameters& p) {
  Eigen::Matrix3d I;
  I << p[4], p[5], p[6], p[5], p[7], p[8], p[6], p[8], p[9];
  Eigen::Matrix4d J;
  J.topLeftCorner<3, 3>() = 0.5 * I.trace() * Eigen::Matrix3d::Identity() - I;
  J.block<3, 1>(0, 3) = p.segment<3>(1);
  J.block<1, 3>(3, 0) = p.segment<3>(1).transpose();
  J(3, 3) = p[0];
  return J;
}

Eigen::Matrix<double, 10, 1> InertialToLogCholesky(const InertialParameters& p) {
  // J = U U^T with U upper triangular: the Cholesky factor of the reversed matrix, reversed.
  const Eigen::Matrix4d J = PseudoInertia(p);
  const Eigen::Matrix4d rev = J.reverse();
  const Eigen::LLT<Eigen::Matrix4d> llt(rev);
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument(
        "InertialToLogCholesky: the pseudo-inertia is not positive definite");
  const Eigen::Matrix4d L = llt.matrixL();
  const Eigen::Matrix4d U = L.reverse();
  Eigen::Matrix<double, 10, 1> t;
  for (int k = 0; k < 4; ++k) t(k) = std::log(U(k, k));
  t(4) = U(0, 1);
  t(5) = U(0, 2);
  t(6) = U(0, 3);
  t(7) = U(1, 2);
  t(8) = U(1, 3);
  t(9) = U(2, 3);
  return t;
}

LinkFeasibility CheckLinkFeasibility(const InertialParameters& p) {
  LinkFeasibility f;
  f.mass = p[0];
  f.mass_positive = p[0] > 0.0;
  f.min_pseudo_eigenvalue =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(PseudoInertia(p)).eigenvalues()(0);
  if (!f.mass_positive) return f;
  f.com = p.segment<3>(1) / p[0];
  Eigen::Matrix3d I;
  I << p[4], p[5], p[6], p[5], p[7], p[8], p[6], p[8], p[9];
  const Eigen::Matrix3d Ic =
      I - p[0] * (f.com.squaredNorm() * Eigen::Matrix3d::Identity() - f.com * f.com.transpose());
  f.principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Ic).eigenvalues();
  f.inertia_positive_definite = f.principal.minCoeff() > 0.0;
  const Eigen::Vector3d& d = f.principal;
  f.triangle = d(0) <= d(1) + d(2) && d(1) <= d(0) + d(2) && d(2) <= d(0) + d(1);
  return f;
}

bool FeasibleChainFit::AllFeasible() const {
  if (links.empty()) return false;
  for (const auto& l : links)
    if (!l.Feasible()) return false;
  return true;
}

double RelativeErrorAllRows(const Regression& reg, const Eigen::VectorXd& theta) {
  const double yn = reg.y.norm();
  return yn > 0.0 ? 100.0 * (reg.y - reg.X * theta).norm() / yn
                  : std::numeric_limits<double>::quiet_NaN();
}

FeasibleChainFit FitFeasibleChain(const SerialChainRegressor& model, const Regression& reg,
                                  const ParameterFit& ols, const FeasibleChainOptions& options,
                                  const std::vector<std::string>& axis_units) {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  const BaseParameters& base = model.base();
  const int n = model.chain().NumJoints();
  const int r = base.rank;
  const int P = base.num_standard;
  if (static_cast<int>(ols.parameters.size()) != r || reg.X.cols() != r)
    throw std::invalid_argument("FitFeasibleChain: " + std::to_string(ols.parameters.size()) +
                                " fitted parameters and " + std::to_string(reg.X.cols()) +
                                " regressor columns; expected " + std::to_string(r));
  for (const auto& p : ols.parameters)
    if (p.fixed)
      throw std::invalid_argument("feasible fit: parameter " + p.name +
                                  " is fixed; expected every base parameter free");
  if (P != 13 * n)
    throw std::invalid_argument("feasible fit: the base parameters must include friction");
  FeasibleChainFit out;
  out.ran = true;
  const Eigen::VectorXd beta = ParameterValues(ols);

  // The reduced problem: QR of [A b].
  const Eigen::VectorXd sw = reg.weight.cwiseSqrt();
  Eigen::MatrixXd Ab(reg.X.rows(), r + 1);
  Ab.leftCols(r) = sw.asDiagonal() * reg.X;
  Ab.col(r) = sw.cwiseProduct(reg.y);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Ab);
  const Eigen::MatrixXd Rfull = qr.matrixQR().topRows(r + 1).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd R = Rfull.topLeftCorner(r, r);
  const Eigen::VectorXd c = Rfull.col(r).head(r);
  const double rss_floor = Rfull(r, r) * Rfull(r, r);
  out.ols_rss = (R * beta - c).squaredNorm() + rss_floor;
  const Eigen::MatrixXd RK = R * base.K;

  // Start: the standard parameters closest to the chain's prior that reproduce beta, each
  // link's pseudo-inertia made positive definite.
  const Eigen::VectorXd prior = model.chain().NominalParameters();
  const double eps = 1e-6;
  const Eigen::MatrixXd N = base.K.transpose() * base.K + eps * Eigen::MatrixXd::Identity(P, P);
  const Eigen::VectorXd p0 = N.ldlt().solve(base.K.transpose() * beta + eps * prior);
  std::vector<Eigen::Matrix<double, 10, 1>> theta(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    bool changed = false;
    const Eigen::Matrix4d J = MakeFeasible(PseudoInertia(p0.segment<10>(10 * i)),
                                           options.start_eigenvalue_floor, &changed);
    out.start_projected = out.start_projected || changed;
    theta[static_cast<std::size_t>(i)] = InertialToLogCholesky(FromPseudoInertia(J));
  }
  Eigen::VectorXd friction = p0.tail(3 * n);
  const std::vector<Eigen::Matrix<double, 10, 1>> theta0 = theta;

  ceres::Problem problem;
  std::vector<double*> blocks;
  for (auto& t : theta) blocks.push_back(t.data());
  blocks.push_back(friction.data());
  problem.AddResidualBlock(new ReducedCost(RK, c, n), nullptr, blocks);
  const double mu = options.regularisation * RK.squaredNorm() / static_cast<double>(P);
  if (mu > 0.0)
    for (int i = 0; i < n; ++i)
      problem.AddResidualBlock(new PullCost(theta0[static_cast<std::size_t>(i)], std::sqrt(mu)),
                               nullptr, theta[static_cast<std::size_t>(i)].data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.logging_type = ceres::SILENT;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-10;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-10;
  so.num_threads = 1;
  ceres::Solver::Summary cs;
  ceres::Solve(so, &problem, &cs);
  out.message = cs.BriefReport();
  out.converged = cs.termination_type == ceres::CONVERGENCE;
  out.iterations = std::max(0, static_cast<int>(cs.iterations.size()) - 1);

  out.standard.resize(P);
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix<double, 10, 1> pi =
        LogCholeskyToInertial(theta[static_cast<std::size_t>(i)].data());
    out.standard.segment<10>(10 * i) = pi;
    out.links.push_back(CheckLinkFeasibility(pi));
  }
  out.standard.tail(3 * n) = friction;
  out.base = base.K * out.standard;
  out.feasible_rss = (R * out.base - c).squaredNorm() + rss_floor;
  out.residual_growth_pct =
      out.ols_rss > 0.0 ? 100.0 * (std::sqrt(out.feasible_rss / out.ols_rss) - 1.0) : 0.0;
  out.relative_error_pct = RelativeErrorAllRows(reg, out.base);
  for (int a = 0; a < n; ++a) {
    std::vector<Eigen::Index> rows;
    for (Eigen::Index k = 0; k < reg.X.rows(); ++k)
      if (reg.row_axis[static_cast<std::size_t>(k)] == a) rows.push_back(k);
    Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), r);
    Eigen::VectorXd y(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t k = 0; k < rows.size(); ++k) {
      X.row(static_cast<Eigen::Index>(k)) = reg.X.row(rows[k]);
      y(static_cast<Eigen::Index>(k)) = reg.y(rows[k]);
    }
    const std::string unit =
        static_cast<std::size_t>(a) < axis_units.size() ? axis_units[a] : std::string();
    out.quality.push_back(EvaluateFit(X, y, out.base, "axis " + std::to_string(a), unit));
  }
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace adaptune
