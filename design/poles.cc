#include "design/poles.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace adaptune {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

bool Before(const Pole& a, const Pole& b) {
  const double scale = std::max({1.0, a.natural_frequency_rad_s, b.natural_frequency_rad_s});
  if (std::abs(a.re - b.re) > 1e-9 * scale) return a.re < b.re;
  if (std::abs(a.im - b.im) > 1e-9 * scale) return a.im > b.im;
  return false;
}

}  // namespace

bool PoleAnalysisOptions::IsValid(std::string* why) const {
  auto bad = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(zero_tol_rel > 0))
    return bad("zero_tol_rel = " + std::to_string(zero_tol_rel) + "; expected > 0");
  if (!(with_observer_factor > 0))
    return bad("with_observer_factor = " + std::to_string(with_observer_factor) + "; expected > 0");
  if (!(without_observer_factor > 0))
    return bad("without_observer_factor = " + std::to_string(without_observer_factor) +
               "; expected > 0");
  return true;
}

std::string PoleAnalysis::BriefReport() const {
  std::ostringstream os;
  os << poles.size() << " poles at t = " << t_s << " s (" << ModeName(mode) << "), "
     << (stable ? "stable" : "UNSTABLE") << ", " << num_structural_zeros
     << " structural zero(s), max response frequency " << max_response_frequency_hz << " Hz";
  return os.str();
}

PoleAnalysis AnalysePoles(const Linearisation& lin, const PoleAnalysisOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("pole analysis options: " + why);
  const Eigen::Index nz = lin.A.rows();
  if (lin.A.cols() != nz || !lin.A.allFinite())
    throw std::invalid_argument("pole analysis: A is not a finite square matrix");
  const bool have_basis = lin.basis.rows() == nz && lin.basis.cols() == nz;
  const Eigen::MatrixXd B = have_basis ? lin.basis : Eigen::MatrixXd::Identity(nz, nz);
  const std::vector<StateKind>& kinds =
      static_cast<Eigen::Index>(lin.basis_kinds.size()) == nz ? lin.basis_kinds : lin.state_kinds;
  const std::vector<std::string>& names =
      static_cast<Eigen::Index>(lin.basis_names.size()) == nz ? lin.basis_names : lin.state_names;
  const Eigen::MatrixXd Ab = B * lin.A * B.inverse();

  PoleAnalysis out;
  out.t_s = lin.t_s;
  out.mode = lin.mode;
  if (nz == 0) {
    out.stable = true;
    return out;
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(Ab, /*computeEigenvectors=*/true);
  if (es.info() != Eigen::Success) throw std::runtime_error("pole analysis: eigensolver failed");
  const Eigen::VectorXcd lambda = es.eigenvalues();
  const Eigen::MatrixXcd V = es.eigenvectors();
  // Left eigenvectors: rows of V^-1. For a (nearly) defective A they are ill-conditioned; then
  // fall back to the right eigenvector's |v|^2 shares.
  Eigen::FullPivLU<Eigen::MatrixXcd> lu(V);
  const bool use_left = lu.isInvertible() && lu.rcond() > 1e-10;
  const Eigen::MatrixXcd W = use_left ? Eigen::MatrixXcd(lu.inverse()) : Eigen::MatrixXcd();
  const double zero_tol =
      options.zero_tol_rel * std::max(1.0, Ab.cwiseAbs().rowwise().sum().maxCoeff());

  for (Eigen::Index k = 0; k < nz; ++k) {
    Pole p;
    p.re = lambda[k].real();
    p.im = lambda[k].imag();
    const double mag = std::abs(lambda[k]);
    p.structural_zero = mag < zero_tol;
    if (p.structural_zero) {
      p.re = p.im = 0.0;
      p.note = "structural zero: a parameter direction the regressor cannot see at this instant";
    }
    p.natural_frequency_rad_s = p.structural_zero ? 0.0 : mag;
    p.natural_frequency_hz = p.natural_frequency_rad_s / kTwoPi;
    p.damping_ratio = p.natural_frequency_rad_s > 0 ? -p.re / p.natural_frequency_rad_s : 1.0;
    p.time_constant_s = p.re != 0.0 ? -1.0 / p.re : std::numeric_limits<double>::infinity();
    std::vector<double> part(nz);
    double total = 0.0;
    for (Eigen::Index i = 0; i < nz; ++i) {
      part[i] = use_left ? std::abs(W(k, i) * V(i, k)) : std::norm(V(i, k));
      total += part[i];
    }
    double share[3] = {0, 0, 0};
    Eigen::Index best = 0;
    for (Eigen::Index i = 0; i < nz; ++i) {
      share[static_cast<int>(kinds[i])] += total > 0 ? part[i] / total : 0.0;
      if (part[i] > part[best]) best = i;
    }
    const int kind = static_cast<int>(std::max_element(share, share + 3) - share);
    p.kind = static_cast<StateKind>(kind);
    p.share = share[kind];
    p.dominant_coordinate = names[best];
    out.poles.push_back(p);
  }
  std::stable_sort(out.poles.begin(), out.poles.end(), Before);

  out.stable = true;
  for (const Pole& p : out.poles) {
    if (p.structural_zero) {
      ++out.num_structural_zeros;
      continue;
    }
    if (!(p.re < 0)) out.stable = false;
    out.max_pole_frequency_hz = std::max(out.max_pole_frequency_hz, p.natural_frequency_hz);
    if (p.kind == StateKind::kControl)
      out.max_response_frequency_hz =
          std::max(out.max_response_frequency_hz, p.natural_frequency_hz);
  }
  out.recommended_sampling_hz_with_observer =
      options.with_observer_factor * out.max_response_frequency_hz;
  out.recommended_sampling_hz_without_observer =
      options.without_observer_factor * out.max_response_frequency_hz;
  return out;
}

}  // namespace adaptune
