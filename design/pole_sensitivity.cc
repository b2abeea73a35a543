#include "design/pole_sensitivity.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace adaptune {
namespace {

using Complex = std::complex<double>;

// The active eigenvalue of each figure (indices into the eigenvalues; -1 = none).
struct ActivePoles {
  Eigen::Index max_abs = -1, min_damping = -1, max_real = -1, max_adaptation = -1, min_control = -1;
};

double Damping(const Complex& l) { return std::abs(l) > 0 ? -l.real() / std::abs(l) : 1.0; }

// The eigenvalue of `lambda` nearest to the pole p (of the same matrix's analysis).
Eigen::Index Nearest(const Eigen::VectorXcd& lambda, const Pole& p) {
  Eigen::Index best = 0;
  (lambda.array() - Complex(p.re, p.im)).abs().minCoeff(&best);
  return best;
}

// The active eigenvalues as design/design_evaluator.cc's RunPoleCheck picks the figures: over the
// non-structural eigenvalues (|lambda| >= zero_tol), the first one attaining each extremum; the
// adaptation fraction's two from the analysis' kinds, matched to the nearest eigenvalue.
ActivePoles FindActive(const Eigen::VectorXcd& lambda, double zero_tol,
                       const PoleAnalysis* analysis) {
  ActivePoles a;
  for (Eigen::Index k = 0; k < lambda.size(); ++k) {
    const Complex l = lambda[k];
    if (std::abs(l) < zero_tol) continue;
    if (a.max_abs < 0 || std::abs(l) > std::abs(lambda[a.max_abs])) a.max_abs = k;
    if (a.min_damping < 0 || Damping(l) < Damping(lambda[a.min_damping])) a.min_damping = k;
    if (a.max_real < 0 || l.real() > lambda[a.max_real].real()) a.max_real = k;
  }
  if (!analysis) return a;
  const Pole* adapt = nullptr;
  const Pole* control = nullptr;
  for (const Pole& p : analysis->poles) {
    if (p.structural_zero) continue;
    if (p.kind == StateKind::kAdaptation &&
        (!adapt || p.natural_frequency_rad_s > adapt->natural_frequency_rad_s))
      adapt = &p;
    if (p.kind == StateKind::kControl &&
        (!control || p.natural_frequency_rad_s < control->natural_frequency_rad_s))
      control = &p;
  }
  if (adapt) a.max_adaptation = Nearest(lambda, *adapt);
  if (control) a.min_control = Nearest(lambda, *control);
  return a;
}

}  // namespace

EigenvalueSensitivity EigenvalueDerivative(const Eigen::MatrixXd& M,
                                           const Eigen::VectorXcd& eigenvalues, Eigen::Index k,
                                           const std::vector<Eigen::MatrixXd>& dM,
                                           double repeated_tol) {
  const Eigen::Index n = M.rows();
  if (M.cols() != n || eigenvalues.size() != n || k < 0 || k >= n)
    throw std::invalid_argument("eigenvalue derivative: eigenvalue " + std::to_string(k) +
                                " of a " + std::to_string(M.rows()) + "x" +
                                std::to_string(M.cols()) + " matrix");
  EigenvalueSensitivity out;
  out.lambda = eigenvalues[k];
  out.separation = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < n; ++j)
    if (j != k) out.separation = std::min(out.separation, std::abs(eigenvalues[j] - out.lambda));
  std::ostringstream os;
  if (!(out.separation > repeated_tol)) {
    os << "eigenvalue " << out.lambda << " is within " << out.separation
       << " of another (<= " << repeated_tol << ")";
    out.why = os.str();
    return out;
  }
  // v and w span the null spaces of M - lambda I and of its adjoint: the right and left singular
  // vectors of the smallest singular value.
  const Eigen::MatrixXcd shifted =
      M.cast<Complex>() - out.lambda * Eigen::MatrixXcd::Identity(n, n);
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(shifted, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXcd v = svd.matrixV().col(n - 1), w = svd.matrixU().col(n - 1);
  const Complex wv = w.dot(v);  // w^H v (conjugate-linear in w)
  out.condition = std::abs(wv) > 0 ? 1.0 / std::abs(wv) : std::numeric_limits<double>::infinity();
  if (!(out.condition <= kMaxEigenvalueCondition)) {
    os << "eigenvalue " << out.lambda << " is nearly defective (condition " << out.condition
       << " > " << kMaxEigenvalueCondition << ")";
    out.why = os.str();
    return out;
  }
  for (const Eigen::MatrixXd& d : dM) out.d.push_back(w.dot(d.cast<Complex>() * v) / wv);
  out.ok = true;
  return out;
}

PoleFigureDerivatives DifferentiatePoleFigures(const Linearisation& lin,
                                               const PoleAnalysis* analysis,
                                               const PoleAnalysisOptions& options) {
  const Eigen::Index nz = lin.A.rows();
  const std::size_t nd = lin.A_gain_derivatives.size();
  PoleFigureDerivatives out;
  out.d_max_abs.assign(nd, 0.0);
  out.d_min_damping.assign(nd, 0.0);
  out.d_max_real.assign(nd, 0.0);
  out.d_adaptation_fraction.assign(nd, 0.0);
  if (nz == 0) {
    out.ok = true;
    return out;
  }
  // The analysis' coordinates (design/poles.cc): Ab = B A B^-1 and dAb = B dA B^-1.
  const bool have_basis = lin.basis.rows() == nz && lin.basis.cols() == nz;
  const Eigen::MatrixXd B = have_basis ? lin.basis : Eigen::MatrixXd::Identity(nz, nz);
  const Eigen::MatrixXd B_inv = B.inverse();
  const Eigen::MatrixXd Ab = B * lin.A * B_inv;
  std::vector<Eigen::MatrixXd> dAb;
  for (const Eigen::MatrixXd& d : lin.A_gain_derivatives) {
    if (!d.allFinite()) {
      out.why = "non-finite derivative of A";
      return out;
    }
    dAb.push_back(B * d * B_inv);
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> es(Ab, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) throw std::runtime_error("pole analysis: eigensolver failed");
  const Eigen::VectorXcd lambda = es.eigenvalues();
  const double scale = std::max(1.0, Ab.cwiseAbs().rowwise().sum().maxCoeff());
  const double zero_tol = options.zero_tol_rel * scale;
  const ActivePoles active = FindActive(lambda, zero_tol, analysis);

  // One sensitivity per distinct active eigenvalue.
  std::vector<EigenvalueSensitivity> cache(static_cast<std::size_t>(nz));
  auto sensitivity = [&](Eigen::Index k) -> const EigenvalueSensitivity* {
    EigenvalueSensitivity& s = cache[static_cast<std::size_t>(k)];
    if (s.ok) return &s;
    s = EigenvalueDerivative(Ab, lambda, k, dAb, kRepeatedEigenvalueTolRel * scale);
    if (!s.ok) {
      out.why = s.why;
      return nullptr;
    }
    return &s;
  };
  // d|lambda|, d zeta = d(-Re lambda / |lambda|) and d Re lambda from d lambda.
  auto d_abs = [](const EigenvalueSensitivity& s, std::size_t j) {
    return (std::conj(s.lambda) * s.d[j]).real() / std::abs(s.lambda);
  };
  if (active.max_abs >= 0) {
    const EigenvalueSensitivity* s = sensitivity(active.max_abs);
    if (!s) return out;
    out.max_abs_rad_s = std::abs(s->lambda);
    for (std::size_t j = 0; j < nd; ++j) out.d_max_abs[j] = d_abs(*s, j);
  }
  if (active.min_damping >= 0) {
    const EigenvalueSensitivity* s = sensitivity(active.min_damping);
    if (!s) return out;
    const double r = std::abs(s->lambda), re = s->lambda.real();
    out.min_damping = Damping(s->lambda);
    for (std::size_t j = 0; j < nd; ++j)
      out.d_min_damping[j] = -s->d[j].real() / r + re * d_abs(*s, j) / (r * r);
  }
  if (active.max_real >= 0) {
    const EigenvalueSensitivity* s = sensitivity(active.max_real);
    if (!s) return out;
    out.max_real_rad_s = s->lambda.real();
    for (std::size_t j = 0; j < nd; ++j) out.d_max_real[j] = s->d[j].real();
  }
  if (active.max_adaptation >= 0 && active.min_control >= 0) {
    const EigenvalueSensitivity* a = sensitivity(active.max_adaptation);
    if (!a) return out;
    const EigenvalueSensitivity* c = sensitivity(active.min_control);
    if (!c) return out;
    const double num = std::abs(a->lambda), den = std::abs(c->lambda);
    out.adaptation_fraction = num / den;
    for (std::size_t j = 0; j < nd; ++j)
      out.d_adaptation_fraction[j] = d_abs(*a, j) / den - num * d_abs(*c, j) / (den * den);
  }
  out.ok = true;
  return out;
}

}  // namespace adaptune
