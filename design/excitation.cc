#include "design/excitation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

namespace adaptune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// |value| / limit, 0 for an infinite limit.
double Usage(double value, double limit) {
  return std::isfinite(limit) ? std::abs(value) / limit : 0.0;
}

// Position usage |q - m| / h on [lower, upper] (0 when a side is infinite).
double PositionUsage(double q, const JointLimits& l) {
  if (!std::isfinite(l.lower) || !std::isfinite(l.upper)) return 0.0;
  const double mid = 0.5 * (l.lower + l.upper), half = 0.5 * (l.upper - l.lower);
  return std::abs(q - mid) / half;
}

// Conditioning of the Gram matrix G = W^T W of the stacked regressor (N rows per joint block).
struct Conditioning {
  bool ok = false;
  double raw = kInf, unit = kInf, neg_log_det_raw = kInf, neg_log_det_unit = kInf;
};

Conditioning Condition(const Eigen::MatrixXd& G, int num_samples) {
  Conditioning c;
  const Eigen::Index r = G.rows();
  Eigen::VectorXd d(r);
  for (Eigen::Index i = 0; i < r; ++i) {
    if (!(G(i, i) > 0.0)) return c;  // a column that is zero along the trajectory
    d(i) = 1.0 / std::sqrt(G(i, i));
  }
  // cond = sqrt(lambda_max / lambda_min) and -sum log(lambda_i / divisor) of a Gram matrix.
  auto figures = [&](const Eigen::MatrixXd& A, double divisor, double* cond, double* nld) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A, Eigen::EigenvaluesOnly);
    const Eigen::VectorXd& lambda = es.eigenvalues();  // increasing
    const double lo = lambda(0), hi = lambda(r - 1);
    if (!(lo > hi * 1e-15)) return false;
    *cond = std::sqrt(hi / lo);
    *nld = 0.0;
    for (Eigen::Index i = 0; i < r; ++i) *nld -= std::log(lambda(i) / divisor);
    return true;
  };
  // Unscaled: the information per sample G / N; unit-norm: D G D (unit diagonal) itself.
  c.ok = figures(G, num_samples, &c.raw, &c.neg_log_det_raw) &&
         figures(d.asDiagonal() * G * d.asDiagonal(), 1.0, &c.unit, &c.neg_log_det_unit);
  return c;
}

// The stacked Gram matrix and the limit usages of `traj` on `instants`.
struct Pass {
  Conditioning cond;
  std::vector<JointLimitUsage> usage;
};

// One instant of a trajectory: q, q', q'', the base regressor Y_b and tau = Y_b beta.
struct Sample {
  Eigen::VectorXd q, qd, qdd, tau;
  Eigen::MatrixXd Y, Yb;
  void At(const SerialChain& chain, const BaseParameters& base, const Trajectory& traj, double t,
          const Eigen::VectorXd& beta) {
    const int n = chain.NumJoints();
    q.resize(n), qd.resize(n), qdd.resize(n), Yb.resize(n, base.rank);
    traj.Evaluate(t, q.data(), qd.data(), qdd.data());
    chain.Regressor(q.data(), qd.data(), qdd.data(), &Y);
    for (int k = 0; k < base.rank; ++k) Yb.col(k) = Y.col(base.independent[static_cast<size_t>(k)]);
    tau.noalias() = Yb * beta;
  }
};

// The Gram matrix over `instants` and the usages over them and over `constraint_only` (the
// instants added by refinement).
Pass Sweep(const SerialChain& chain, const BaseParameters& base, const Trajectory& traj,
           const std::vector<double>& instants, const Eigen::VectorXd& beta,
           const std::vector<double>& constraint_only = {}) {
  const int n = chain.NumJoints();
  const auto& joints = chain.Description().joints;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(base.rank, base.rank);
  Sample x;
  Pass p;
  p.usage.assign(static_cast<size_t>(n), {});
  auto add_usage = [&] {
    for (int j = 0; j < n; ++j)
      AddUsage(joints[static_cast<size_t>(j)].limits, x.q(j), x.qd(j), x.qdd(j), x.tau(j),
               &p.usage[static_cast<size_t>(j)]);
  };
  for (double t : instants) {
    x.At(chain, base, traj, t, beta);
    G.noalias() += x.Yb.transpose() * x.Yb;
    add_usage();
  }
  for (double t : constraint_only) {
    x.At(chain, base, traj, t, beta);
    add_usage();
  }
  p.cond = Condition(G, static_cast<int>(instants.size()));
  return p;
}

// The usage / margin ratios of every joint and limit (4 per joint: position, velocity,
// acceleration, torque; torque 0 when not constrained) at every instant, channel-major.
std::vector<std::vector<double>> UsageRatios(const SerialChain& chain, const BaseParameters& base,
                                             const Trajectory& traj,
                                             const std::vector<double>& instants,
                                             const Eigen::VectorXd& beta,
                                             const ExcitationOptions& o) {
  const int n = chain.NumJoints();
  std::vector<std::vector<double>> r(static_cast<size_t>(4 * n),
                                     std::vector<double>(instants.size()));
  Sample x;
  for (size_t k = 0; k < instants.size(); ++k) {
    x.At(chain, base, traj, instants[k], beta);
    for (int j = 0; j < n; ++j) {
      JointLimitUsage u;
      AddUsage(chain.Description().joints[static_cast<size_t>(j)].limits, x.q(j), x.qd(j), x.qdd(j),
               x.tau(j), &u);
      const size_t c = static_cast<size_t>(4 * j);
      r[c][k] = u.position / o.position_margin;
      r[c + 1][k] = u.velocity / o.velocity_margin;
      r[c + 2][k] = u.acceleration / o.acceleration_margin;
      r[c + 3][k] = o.torque_limits ? u.torque / o.torque_margin : 0.0;
    }
  }
  return r;
}

// The instants of the local maxima of `ratios` above 1 + tol (any channel), sorted, and the
// largest ratio.
std::vector<double> ExceedingPeaks(const std::vector<std::vector<double>>& ratios,
                                   const std::vector<double>& instants, double tol,
                                   double* max_ratio) {
  std::vector<double> t;
  *max_ratio = 0.0;
  for (const auto& r : ratios)
    for (size_t k = 0; k < r.size(); ++k) {
      *max_ratio = std::max(*max_ratio, r[k]);
      const bool peak = (k == 0 || r[k] >= r[k - 1]) && (k + 1 == r.size() || r[k] >= r[k + 1]);
      if (peak && r[k] > 1.0 + tol) t.push_back(instants[k]);
    }
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

ExcitationMetrics Metrics(const Pass& p, int num_samples, ExcitationColumnScaling scaling) {
  ExcitationMetrics m;
  m.num_samples = num_samples;
  m.condition_number_raw = p.cond.raw;
  m.condition_number_unit = p.cond.unit;
  const bool unit = scaling == ExcitationColumnScaling::kUnitNorm;
  m.condition_number = unit ? p.cond.unit : p.cond.raw;
  m.neg_log_det = unit ? p.cond.neg_log_det_unit : p.cond.neg_log_det_raw;
  m.usage = p.usage;
  return m;
}

Eigen::VectorXd TorqueParameters(const SerialChain& chain, const BaseParameters& base,
                                 const Eigen::VectorXd& given) {
  if (given.size() == 0) return base.K * chain.NominalParameters();
  if (given.size() != base.rank) {
    throw std::invalid_argument(
        "excitation.torque_parameters.size() = " + std::to_string(given.size()) + "; expected " +
        std::to_string(base.rank) + " (the base parameters)");
  }
  return given;
}

// The optimiser's coordinates x in [-1, 1]: a_lj = x s_lj and b_lj = x s_lj with the largest
// amplitude a single harmonic may have within the (margined) limits,
//   s_lj = min(q'_max, q''_max / (l w), h l w),
// and q0_j = m_j + x h_j margin when q0 is a variable.
class Coordinates {
 public:
  Coordinates(const SerialChain& chain, const ExcitationOptions& o, std::vector<double> q0)
      : o_(o), q0_(std::move(q0)) {
    const int n = chain.NumJoints();
    for (int j = 0; j < n; ++j) {
      const JointLimits& l = chain.Description().joints[static_cast<size_t>(j)].limits;
      const bool ranged = std::isfinite(l.lower) && std::isfinite(l.upper);
      mid_.push_back(ranged ? 0.5 * (l.lower + l.upper) : q0_[static_cast<size_t>(j)]);
      half_.push_back(ranged ? 0.5 * (l.upper - l.lower) : kInf);
      for (int k = 1; k <= o.num_harmonics; ++k) {
        const double lw = k * o.omega_f_rad_s;
        double s =
            std::min({o.velocity_margin * l.velocity, o.acceleration_margin * l.acceleration / lw,
                      o.position_margin * half_.back() * lw});
        if (!std::isfinite(s)) s = 1.0;  // no finite limit: 1 rad/s per harmonic
        scale_.push_back(s);
      }
    }
  }
  int NumVariables() const {
    const int n = static_cast<int>(q0_.size());
    return 2 * n * o_.num_harmonics + (o_.optimise_q0 ? n : 0);
  }
  // Variable order: a (joint-major, harmonic fastest), b, then q0.
  FourierOptions ToOptions(const std::vector<double>& x) const {
    const size_t n = q0_.size(), L = static_cast<size_t>(o_.num_harmonics);
    FourierOptions f;
    f.omega_f_rad_s = o_.omega_f_rad_s;
    f.duration_s = o_.duration_s;
    f.offset = o_.offset;
    f.q0 = q0_;
    f.a.assign(n, std::vector<double>(L));
    f.b.assign(n, std::vector<double>(L));
    for (size_t j = 0; j < n; ++j)
      for (size_t l = 0; l < L; ++l) {
        f.a[j][l] = x[j * L + l] * scale_[j * L + l];
        f.b[j][l] = x[n * L + j * L + l] * scale_[j * L + l];
      }
    if (o_.optimise_q0)
      for (size_t j = 0; j < n; ++j)
        f.q0[j] = std::isfinite(half_[j])
                      ? mid_[j] + x[2 * n * L + j] * half_[j] * o_.position_margin
                      : q0_[j] + x[2 * n * L + j];
    return f;
  }
  std::vector<double> FromOptions(const FourierOptions& f) const {
    const size_t n = q0_.size(), L = static_cast<size_t>(o_.num_harmonics);
    std::vector<double> x(static_cast<size_t>(NumVariables()), 0.0);
    auto clamp = [](double v) { return std::clamp(v, -1.0, 1.0); };
    for (size_t j = 0; j < n; ++j)
      for (size_t l = 0; l < L; ++l) {
        x[j * L + l] = clamp(f.a[j][l] / scale_[j * L + l]);
        x[n * L + j * L + l] = clamp(f.b[j][l] / scale_[j * L + l]);
      }
    if (o_.optimise_q0)
      for (size_t j = 0; j < n; ++j)
        x[2 * n * L + j] = std::isfinite(half_[j])
                               ? clamp((f.q0[j] - mid_[j]) / (half_[j] * o_.position_margin))
                               : f.q0[j] - q0_[j];
    return x;
  }

 private:
  const ExcitationOptions& o_;
  std::vector<double> q0_;
  std::vector<double> mid_, half_, scale_;
};

// The q0 of the design: given, else the baseline's (same meaning of q0), else the midpoints.
std::vector<double> StartQ0(const SerialChain& chain, const ExcitationOptions& o,
                            const FourierOptions* baseline) {
  if (!o.q0.empty()) return o.q0;
  if (baseline && baseline->offset == o.offset) return baseline->q0;
  std::vector<double> q0;
  for (const auto& j : chain.Description().joints) {
    const bool ranged = std::isfinite(j.limits.lower) && std::isfinite(j.limits.upper);
    q0.push_back(ranged ? 0.5 * (j.limits.lower + j.limits.upper) : 0.0);
  }
  return q0;
}

// The constraints of a pass: c = usage / margin - 1 <= 0, four per joint (position, velocity,
// acceleration, torque; -1 for an unconstrained one).
std::vector<double> Constraints(const Pass& p, const ExcitationOptions& o) {
  std::vector<double> c;
  for (const auto& u : p.usage) {
    c.push_back(u.position / o.position_margin - 1.0);
    c.push_back(u.velocity / o.velocity_margin - 1.0);
    c.push_back(u.acceleration / o.acceleration_margin - 1.0);
    c.push_back(o.torque_limits ? u.torque / o.torque_margin - 1.0 : -1.0);
  }
  return c;
}

}  // namespace

void AddUsage(const JointLimits& l, double q, double qd, double qdd, double tau,
              JointLimitUsage* u) {
  u->position = std::max(u->position, PositionUsage(q, l));
  u->velocity = std::max(u->velocity, Usage(qd, l.velocity));
  u->acceleration = std::max(u->acceleration, Usage(qdd, l.acceleration));
  u->torque = std::max(u->torque, Usage(tau, l.effort));
}

double MaxUsage(const std::vector<JointLimitUsage>& usage) {
  double m = 0.0;
  for (const auto& u : usage) m = std::max({m, u.position, u.velocity, u.acceleration, u.torque});
  return m;
}

double ExcitationMetrics::MaxUsage() const { return adaptune::MaxUsage(usage); }

bool ExcitationOptions::IsValid(int num_joints, std::string* why) const {
  auto fail = [&](const std::string& field, double v, const std::string& rule) {
    if (why) *why = "excitation." + field + " = " + Num(v) + "; expected " + rule;
    return false;
  };
  if (num_harmonics < 1) return fail("num_harmonics", num_harmonics, ">= 1");
  if (!(omega_f_rad_s > 0.0) || !std::isfinite(omega_f_rad_s))
    return fail("omega_f_rad_s", omega_f_rad_s, "> 0 and finite");
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    return fail("duration_s", duration_s, "> 0 and finite");
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz))
    return fail("sample_rate_hz", sample_rate_hz, "> 0 and finite");
  if (refine_rounds < 0) return fail("refine_rounds", refine_rounds, ">= 0");
  if (!(refine_rate_hz > 0.0) || !std::isfinite(refine_rate_hz))
    return fail("refine_rate_hz", refine_rate_hz, "> 0 and finite");
  if (refine_evaluations < 1) return fail("refine_evaluations", refine_evaluations, ">= 1");
  if (!(refine_initial_step > 0.0) || !std::isfinite(refine_initial_step))
    return fail("refine_initial_step", refine_initial_step, "> 0 and finite");
  if (!q0.empty() && static_cast<int>(q0.size()) != num_joints)
    return fail("q0.size()", static_cast<double>(q0.size()),
                std::to_string(num_joints) + " (one per joint) or 0 (default)");
  const std::pair<const char*, double> margins[] = {{"position_margin", position_margin},
                                                    {"velocity_margin", velocity_margin},
                                                    {"acceleration_margin", acceleration_margin},
                                                    {"torque_margin", torque_margin}};
  for (const auto& [name, v] : margins)
    if (!(v > 0.0 && v <= 1.0)) return fail(name, v, "in (0, 1]");
  std::string w;
  if (!optimizer.IsValid(&w)) {
    if (why) *why = "excitation.optimizer: " + w;
    return false;
  }
  return true;
}

bool ExcitationSummary::IsSolutionUsable() const {
  return optimizer.IsSolutionUsable() && optimised.MaxUsage() <= 1.0 &&
         std::isfinite(optimised.condition_number);
}

std::string ExcitationSummary::BriefReport() const {
  std::string s = "excitation: cond " + Num(optimised.condition_number);
  if (has_baseline) s += " (baseline " + Num(baseline.condition_number) + ")";
  s += ", max limit usage " + Num(100.0 * optimised.MaxUsage()) + " %, " +
       std::to_string(total_evaluations) + " evaluations, " + Num(time_s) + " s; " +
       optimizer.BriefReport();
  return s;
}

std::vector<double> SampleInstants(double duration_s, double sample_rate_hz) {
  if (!(duration_s > 0.0) || !(sample_rate_hz > 0.0) || !std::isfinite(duration_s * sample_rate_hz))
    throw std::invalid_argument("SampleInstants: duration_s = " + Num(duration_s) +
                                ", sample_rate_hz = " + Num(sample_rate_hz) + "; expected > 0");
  const auto count = static_cast<long>(std::floor(duration_s * sample_rate_hz + 1e-9));
  std::vector<double> t;
  t.reserve(static_cast<size_t>(count + 1));
  for (long k = 0; k <= count; ++k) t.push_back(static_cast<double>(k) / sample_rate_hz);
  return t;
}

ExcitationMetrics EvaluateExcitation(const SerialChain& chain, const BaseParameters& base,
                                     const Trajectory& traj, const std::vector<double>& instants,
                                     const Eigen::VectorXd& torque_parameters,
                                     ExcitationColumnScaling scaling) {
  if (traj.NumAxes() != chain.NumJoints())
    throw std::invalid_argument("excitation trajectory has " + std::to_string(traj.NumAxes()) +
                                " axes; expected " + std::to_string(chain.NumJoints()) +
                                " (the joints of " + chain.Description().name + ")");
  if (instants.empty()) throw std::invalid_argument("excitation: no sample instants");
  const Eigen::VectorXd beta = TorqueParameters(chain, base, torque_parameters);
  return Metrics(Sweep(chain, base, traj, instants, beta), static_cast<int>(instants.size()),
                 scaling);
}

ExcitationSummary DesignExcitation(const SerialChain& chain, const BaseParameters& base,
                                   const ExcitationOptions& options,
                                   const FourierOptions* baseline) {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(chain.NumJoints(), &why)) throw std::invalid_argument(why);
  const Eigen::VectorXd beta = TorqueParameters(chain, base, options.torque_parameters);
  const std::vector<double> instants = SampleInstants(options.duration_s, options.sample_rate_hz);
  const int N = static_cast<int>(instants.size());
  ExcitationSummary s;

  // Baseline on the same instants.
  if (baseline) {
    const FourierTrajectory traj(*baseline);
    s.has_baseline = true;
    s.baseline_coefficients = *baseline;
    s.baseline = EvaluateExcitation(chain, base, traj, instants, beta, options.scaling);
  }

  // The problem in the optimiser's coordinates.
  const Coordinates coords(chain, options, StartQ0(chain, options, baseline));
  const bool log_det = options.objective == ExcitationObjective::kLogDet;
  const bool unit = options.scaling == ExcitationColumnScaling::kUnitNorm;
  OptimizationProblem problem;
  problem.num_variables = coords.NumVariables();
  problem.lower.assign(static_cast<size_t>(problem.num_variables), -1.0);
  problem.upper.assign(static_cast<size_t>(problem.num_variables), 1.0);
  problem.num_constraints = 4 * chain.NumJoints();
  for (int j = 1; j <= chain.NumJoints(); ++j)
    for (const char* kind : {"position", "velocity", "acceleration", "torque"})
      problem.constraint_names.push_back(std::string(kind) + "_" + std::to_string(j));
  if (baseline && static_cast<int>(baseline->a[0].size()) == options.num_harmonics &&
      static_cast<int>(baseline->q0.size()) == chain.NumJoints()) {
    problem.x0 = coords.FromOptions(*baseline);
  } else {
    std::mt19937_64 rng(options.optimizer.seed);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    problem.x0.resize(static_cast<size_t>(problem.num_variables));
    for (double& x : problem.x0) x = u(rng);
    if (options.optimise_q0)  // q0 starts where it is given
      for (int j = 0; j < chain.NumJoints(); ++j)
        problem.x0[static_cast<size_t>(problem.num_variables - chain.NumJoints() + j)] = 0.0;
  }
  std::vector<double>& added = s.constraint_instants;  // by refinement
  problem.evaluate_batch = [&](const std::vector<std::vector<double>>& points,
                               std::vector<Evaluation>* out) {
    out->resize(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      const FourierTrajectory traj(coords.ToOptions(points[i]));
      const Pass p = Sweep(chain, base, traj, instants, beta, added);
      Evaluation& e = (*out)[i];
      e.constraints = Constraints(p, options);
      e.ok = p.cond.ok;
      const double cond = unit ? p.cond.unit : p.cond.raw;
      e.objective =
          log_det ? (unit ? p.cond.neg_log_det_unit : p.cond.neg_log_det_raw) : std::log(cond);
    }
  };

  // Solve; refine the constraint instants where the trajectory exceeds a margin between them and
  // solve again from the last point; then evaluate the best point.
  s.optimizer = Minimize(problem, options.optimizer);
  s.total_evaluations = s.optimizer.num_evaluations;
  auto best_x = [&] { return s.optimizer.x_best.empty() ? problem.x0 : s.optimizer.x_best; };
  if (options.refine_rounds > 0) {
    const std::vector<double> fine = SampleInstants(options.duration_s, options.refine_rate_hz);
    const double tol = options.optimizer.constraint_tol;
    for (int round = 0;; ++round) {
      const FourierTrajectory traj(coords.ToOptions(best_x()));
      double ratio = 0.0;
      const std::vector<double> peaks =
          ExceedingPeaks(UsageRatios(chain, base, traj, fine, beta, options), fine, tol, &ratio);
      s.refined_max_usage_ratio = ratio;
      if (peaks.empty() || round == options.refine_rounds || !s.optimizer.IsSolutionUsable()) break;
      ExcitationRefinement r;
      r.max_usage_ratio = ratio;
      for (double t : peaks)
        if (!std::binary_search(added.begin(), added.end(), t)) ++r.added_instants;
      added.insert(added.end(), peaks.begin(), peaks.end());
      std::sort(added.begin(), added.end());
      added.erase(std::unique(added.begin(), added.end()), added.end());
      problem.x0 = best_x();
      const size_t num_ab = 2 * static_cast<size_t>(chain.NumJoints() * options.num_harmonics);
      for (size_t i = 0; i < num_ab; ++i) problem.x0[i] /= ratio;
      OptimizerOptions ro = options.optimizer;
      ro.max_evaluations = options.refine_evaluations;
      ro.num_starts = 1;
      ro.initial_step.assign(problem.x0.size(), options.refine_initial_step);
      s.optimizer = Minimize(problem, ro);
      r.num_evaluations = s.optimizer.num_evaluations;
      s.total_evaluations += r.num_evaluations;
      s.refinements.push_back(r);
    }
  }
  s.coefficients = coords.ToOptions(best_x());
  const FourierTrajectory best(s.coefficients);
  s.optimised = Metrics(Sweep(chain, base, best, instants, beta, added), N, options.scaling);
  if (!options.torque_limits)  // not a constraint: not part of the usage either
    for (auto* m : {&s.optimised, &s.baseline})
      for (auto& u : m->usage) u.torque = 0.0;
  s.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace adaptune
