#include "design/observer.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace adaptune {
namespace {

std::string Dims(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

void RequireFinite(const Eigen::MatrixXd& m, const char* name) {
  Require(m.allFinite(), std::string(name) + " has non-finite entries");
}

bool IsSymmetric(const Eigen::MatrixXd& m) {
  const double scale = std::max(1e-300, m.cwiseAbs().maxCoeff());
  return (m - m.transpose()).cwiseAbs().maxCoeff() <= 1e-10 * scale;
}

Eigen::MatrixXd Sym(const Eigen::MatrixXd& m) { return 0.5 * (m + m.transpose()); }

// L = M Cᵀ (C M Cᵀ + R)⁻¹ and P = M − L C M for a given a-priori M.
void Update(const Eigen::MatrixXd& M, const Eigen::MatrixXd& C, const Eigen::MatrixXd& R,
            Eigen::MatrixXd& L, Eigen::MatrixXd& P) {
  const Eigen::MatrixXd S = Sym(C * M * C.transpose() + R);
  L = S.ldlt().solve(C * M).transpose();
  P = Sym(M - L * C * M);
}

double RelativeChange(const Eigen::MatrixXd& next, const Eigen::MatrixXd& prev) {
  const double n = next.norm();
  const double d = (next - prev).norm();
  if (d == 0.0) return 0.0;
  return n > 0.0 ? d / n : INFINITY;
}

}  // namespace

KalmanDesign DesignSteadyStateKalman(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G,
                                     const Eigen::MatrixXd& C, const Eigen::MatrixXd& Q,
                                     const Eigen::MatrixXd& R, const KalmanOptions& options) {
  const Eigen::Index n = A.rows();
  Require(n > 0 && A.cols() == n, "A must be square and non-empty, got " + Dims(A));
  Require(G.rows() == n && G.cols() > 0,
          "G must have " + std::to_string(n) + " rows (as A), got " + Dims(G));
  Require(C.cols() == n && C.rows() > 0,
          "C must have " + std::to_string(n) + " columns (as A), got " + Dims(C));
  Require(Q.rows() == G.cols() && Q.cols() == G.cols(), "Q must be " + std::to_string(G.cols()) +
                                                            "x" + std::to_string(G.cols()) +
                                                            " (columns of G), got " + Dims(Q));
  Require(R.rows() == C.rows() && R.cols() == C.rows(), "R must be " + std::to_string(C.rows()) +
                                                            "x" + std::to_string(C.rows()) +
                                                            " (rows of C), got " + Dims(R));
  RequireFinite(A, "A");
  RequireFinite(G, "G");
  RequireFinite(C, "C");
  RequireFinite(Q, "Q");
  RequireFinite(R, "R");
  Require(IsSymmetric(Q), "Q must be symmetric");
  Require(IsSymmetric(R), "R must be symmetric");
  {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eq(Sym(Q), Eigen::EigenvaluesOnly);
    Require(eq.eigenvalues().minCoeff() >= -1e-12 * std::max(1.0, Q.cwiseAbs().maxCoeff()),
            "Q must be positive semidefinite");
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> er(Sym(R), Eigen::EigenvaluesOnly);
    Require(er.eigenvalues().minCoeff() > 0.0, "R must be positive definite (all eigenvalues > 0)");
  }
  Require(
      options.tolerance >= 0.0 && options.residual_tolerance >= 0.0 && options.max_iterations > 0,
      "options: tolerances must be >= 0 and max_iterations > 0");

  const Eigen::MatrixXd GQG = Sym(G * Q * G.transpose());
  KalmanDesign d;
  Eigen::MatrixXd M = GQG;  // M(1) from P(0) = 0
  bool settled = false;
  if (options.method == KalmanOptions::Method::kDoubling) {
    // Structured doubling (Chu, Fan, Lin 2005) on the dual (control) form: Ak = Aᵀ,
    // Gk = Cᵀ R⁻¹ C, Hk = G Q Gᵀ; Hk = M(2^k) of the recursion from P(0) = 0.
    Eigen::MatrixXd Ak = A.transpose();
    Eigen::MatrixXd Gk = C.transpose() * R.ldlt().solve(C);
    Eigen::MatrixXd Hk = GQG;
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    for (int k = 0; k < options.max_iterations; ++k) {
      const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + Gk * Hk);
      const Eigen::MatrixXd WA = W.solve(Ak);  // (I + G H)⁻¹ A
      const Eigen::MatrixXd WG = W.solve(Gk);  // (I + G H)⁻¹ G
      const Eigen::MatrixXd H_next = Sym(Hk + Ak.transpose() * Hk * WA);
      Gk = Sym(Gk + Ak * WG * Ak.transpose());
      Ak = Ak * WA;
      d.iterations = k + 1;
      if (!H_next.allFinite()) {
        M = H_next;
        break;
      }
      const double change = RelativeChange(H_next, Hk);
      Hk = H_next;
      M = Hk;
      if (change <= options.tolerance) {
        settled = true;
        break;
      }
    }
  } else {
    Eigen::MatrixXd L, P;
    for (int k = 0; k < options.max_iterations; ++k) {
      Update(M, C, R, L, P);
      const Eigen::MatrixXd M_next = Sym(A * P * A.transpose() + GQG);
      d.iterations = k + 1;
      if (!M_next.allFinite()) {
        M = M_next;
        break;
      }
      const double change = RelativeChange(M_next, M);
      M = M_next;
      if (change <= options.tolerance) {
        settled = true;
        break;
      }
    }
  }

  d.M = M;
  if (M.allFinite()) {
    Update(M, C, R, d.L, d.P);
  } else {
    d.L = Eigen::MatrixXd::Constant(n, C.rows(), NAN);
    d.P = Eigen::MatrixXd::Constant(n, n, NAN);
  }
  d.K = A * d.L;
  if (M.allFinite() && d.L.allFinite()) {
    const Eigen::MatrixXd res = M - (A * d.P * A.transpose() + GQG);
    const double mn = M.norm();
    d.residual = res.norm() == 0.0 ? 0.0 : (mn > 0.0 ? res.norm() / mn : INFINITY);
    bool stable = true;
    for (const auto& p : ObserverPoles(A, C, d.K)) stable = stable && std::abs(p) < 1.0;
    d.stabilizing = stable;
  } else {
    d.residual = INFINITY;
  }
  d.converged = settled && d.residual <= options.residual_tolerance;
  return d;
}

std::vector<std::complex<double>> ObserverPoles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                                                const Eigen::MatrixXd& K) {
  Require(
      A.rows() == A.cols() && C.cols() == A.rows() && K.rows() == A.rows() && K.cols() == C.rows(),
      "ObserverPoles: A " + Dims(A) + ", C " + Dims(C) + ", K " + Dims(K) + " do not match");
  const Eigen::MatrixXd F = A - K * C;
  std::vector<std::complex<double>> poles;
  if (!F.allFinite()) return poles;
  Eigen::EigenSolver<Eigen::MatrixXd> es(F, false);
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) poles.push_back(es.eigenvalues()(i));
  return poles;
}

AxisModel AxisObserverModel(double mass_kg, double Ts) {
  Require(std::isfinite(mass_kg) && mass_kg > 0.0, "mass_kg must be > 0");
  Require(std::isfinite(Ts) && Ts > 0.0, "Ts must be > 0");
  AxisModel m;
  m.A << 1.0, Ts, 0.0, 1.0;
  m.B << Ts * Ts / 2.0 / mass_kg, Ts / mass_kg;
  m.G = m.B;
  m.C << 1.0, 0.0;
  return m;
}

ProcessNoiseEstimate EstimateProcessNoise(const std::vector<double>& position,
                                          const std::vector<double>& force, double mass_kg,
                                          double coulomb, double Ts) {
  Require(position.size() >= 4,
          "position: need at least 4 samples, got " + std::to_string(position.size()));
  Require(force.size() == position.size(), "force: " + std::to_string(force.size()) +
                                               " samples, expected " +
                                               std::to_string(position.size()) + " (as position)");
  Require(std::isfinite(mass_kg) && mass_kg > 0.0, "mass_kg must be > 0");
  Require(std::isfinite(coulomb) && coulomb >= 0.0, "coulomb must be >= 0");
  Require(std::isfinite(Ts) && Ts > 0.0, "Ts must be > 0");
  for (std::size_t k = 0; k < position.size(); ++k) {
    Require(std::isfinite(position[k]),
            "position: non-finite value at sample " + std::to_string(k + 1));
    Require(std::isfinite(force[k]), "force: non-finite value at sample " + std::to_string(k + 1));
  }
  const std::size_t n = position.size();
  std::vector<double> v(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) v[k] = (position[k + 1] - position[k]) / Ts;
  auto sign = [](double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); };
  auto applied = [&](std::size_t k) { return force[k] - coulomb * sign(v[k]); };
  ProcessNoiseEstimate est;
  est.residual.resize(n - 2);
  double sum = 0.0;
  for (std::size_t k = 0; k + 2 < n; ++k) {
    const double accel = (v[k + 1] - v[k]) / Ts;
    est.residual[k] = mass_kg * accel - 0.5 * (applied(k) + applied(k + 1));
    sum += est.residual[k];
  }
  const double m = n - 2;
  est.residual_mean = sum / m;
  double ss = 0.0;
  for (double e : est.residual) ss += (e - est.residual_mean) * (e - est.residual_mean);
  est.residual_variance = ss / (m - 1.0);
  est.Q = 2.0 * est.residual_variance;
  return est;
}

LoopObserverDesign DesignLoopObserver(const ObserverConfig& config, double sample_period_s,
                                      const KalmanOptions& options) {
  Require(std::isfinite(sample_period_s) && sample_period_s > 0.0, "sample_period_s must be > 0");
  Require(config.type != ObserverConfig::Type::kNone && !config.axes.empty(),
          "DesignLoopObserver: the observer config has no axes");
  LoopObserverDesign d;
  d.spec.estimate = config.estimate;
  std::ostringstream problems;
  for (std::size_t i = 0; i < config.axes.size(); ++i) {
    const ObserverAxisConfig& c = config.axes[i];
    const AxisModel m = AxisObserverModel(c.mass, sample_period_s);
    AxisObserverSpec ax;
    ax.dof = c.dof;
    ax.input = c.input;
    ax.A = m.A;
    ax.B = m.B;
    ax.C = m.C;
    ax.coulomb = c.coulomb;
    ax.initial_estimate = c.initial_estimate;
    if (config.type == ObserverConfig::Type::kKalmanOneStep) {
      const KalmanDesign k =
          DesignSteadyStateKalman(m.A, m.G, m.C, Eigen::MatrixXd::Constant(1, 1, c.Q),
                                  Eigen::MatrixXd::Constant(1, 1, c.R), options);
      ax.L = k.L.col(0);
      ax.K = k.K.col(0);
      if (!k.converged)
        problems << "axis " << i << ": the Riccati equation did not converge (residual "
                 << k.residual << "); ";
      d.kalman.push_back(k);
    } else if (!c.L.empty()) {
      ax.L = Eigen::Vector2d(c.L[0], c.L[1]);
      ax.K = m.A * ax.L;
    } else {
      ax.K = Eigen::Vector2d(c.K[0], c.K[1]);
    }
    d.poles.push_back(ObserverPoles(ax.A, ax.C, ax.K));
    bool stable = !d.poles.back().empty();
    for (const auto& z : d.poles.back()) stable = stable && std::abs(z) < 1.0;
    if (!stable) problems << "axis " << i << ": predictor A - K C is not stable; ";
    d.spec.axes.push_back(std::move(ax));
  }
  d.message = problems.str();
  d.usable = d.message.empty();
  if (d.usable)
    d.message = "ok";
  else
    d.message.resize(d.message.size() - 2);
  return d;
}

double MeasurementNoiseFromResolution(double resolution) {
  Require(std::isfinite(resolution) && resolution > 0.0, "encoder_resolution must be > 0");
  return 2.0 * resolution * resolution / 12.0;
}

}  // namespace adaptune
