#include "design/poles.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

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

SampledPoleAnalysis AnalyseSampledPoles(const Linearisation& lin, double sample_period_s,
                                        const PoleAnalysisOptions& options) {
  const double T = sample_period_s;
  if (!(T > 0) || !std::isfinite(T)) {
    std::ostringstream os;
    os << "sample_period_s = " << T << "; expected > 0";
    throw std::invalid_argument(os.str());
  }
  const Eigen::Index nz = lin.A.rows(), nx = lin.num_plant_states;
  if (lin.plant_A.rows() != nx || lin.plant_A.cols() != nx || nx > nz)
    throw std::invalid_argument("linearisation: plant_A is " + std::to_string(lin.plant_A.rows()) +
                                "x" + std::to_string(lin.plant_A.cols()) + "; expected " +
                                std::to_string(nx) + "x" + std::to_string(nx));
  if (!lin.A.allFinite() || !lin.plant_A.allFinite())
    throw std::invalid_argument("linearisation: A or plant_A has non-finite entries");
  // exp([[A_p, I], [0, 0]] T) = [[e^{A_p T}, S(T)], [0, I]].
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(2 * nx, 2 * nx);
  aug.topLeftCorner(nx, nx) = lin.plant_A * T;
  aug.topRightCorner(nx, nx) = Eigen::MatrixXd::Identity(nx, nx) * T;
  const Eigen::MatrixXd E = aug.exp();
  const Eigen::MatrixXd Ad = E.topLeftCorner(nx, nx), S = E.topRightCorner(nx, nx);
  const Eigen::Index na = nz - nx;
  Eigen::MatrixXd Phi(nz, nz);
  Phi.topLeftCorner(nx, nx) = Ad + S * (lin.A.topLeftCorner(nx, nx) - lin.plant_A);
  if (na > 0) {
    Phi.topRightCorner(nx, na) = S * lin.A.topRightCorner(nx, na);
    Phi.bottomLeftCorner(na, nx) = T * lin.A.bottomLeftCorner(na, nx);
    Phi.bottomRightCorner(na, na) =
        Eigen::MatrixXd::Identity(na, na) + T * lin.A.bottomRightCorner(na, na);
  }
  // (Phi − I)/T has the eigenvectors of Phi: its analysis gives the classification and the order;
  // its eigenvalues mu give z = 1 + T mu.
  Linearisation shifted = lin;
  shifted.A = (Phi - Eigen::MatrixXd::Identity(nz, nz)) / T;
  const PoleAnalysis pa = AnalysePoles(shifted, options);
  SampledPoleAnalysis r;
  r.t_s = lin.t_s;
  r.sample_period_s = T;
  r.Phi = Phi;
  r.stable = true;
  for (const Pole& p : pa.poles) {
    SampledPole sp;
    const std::complex<double> z(1.0 + T * p.re, T * p.im);
    sp.z_re = z.real();
    sp.z_im = z.imag();
    sp.z_abs = std::abs(z);
    if (sp.z_abs > 0) {
      const std::complex<double> sv = std::log(z) / T;
      sp.s_re = sv.real();
      sp.s_im = sv.imag();
      sp.natural_frequency_hz = std::abs(sv) / (2.0 * M_PI);
      sp.damping_ratio = std::abs(sv) > 0 ? -sv.real() / std::abs(sv) : 1.0;
    } else {
      sp.s_re = sp.s_im = std::numeric_limits<double>::quiet_NaN();
      sp.natural_frequency_hz = std::numeric_limits<double>::infinity();
    }
    sp.kind = p.kind;
    sp.share = p.share;
    sp.dominant_coordinate = p.dominant_coordinate;
    sp.structural_zero = p.structural_zero;
    if (!sp.structural_zero) {
      r.max_abs = std::max(r.max_abs, sp.z_abs);
      r.stable = r.stable && sp.z_abs < 1.0;
    }
    r.poles.push_back(sp);
  }
  return r;
}

std::string SampledPoleAnalysis::BriefReport() const {
  std::ostringstream os;
  os << poles.size() << " sampled poles at t = " << t_s << " s, T = " << sample_period_s << " s ("
     << 1.0 / sample_period_s << " Hz): " << (stable ? "stable" : "UNSTABLE")
     << ", max |z| = " << max_abs;
  return os.str();
}

}  // namespace adaptune
