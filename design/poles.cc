#include "design/poles.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <tuple>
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

// Participation shares of every pole of `M` among the kinds: shares(k, kind). Left eigenvectors
// are rows of V^-1; for a (nearly) defective M they are ill-conditioned, then the right
// eigenvector's |v|^2 shares are used.
struct Participation {
  Eigen::VectorXcd lambda;
  Eigen::MatrixXd part;  // part(k, i): participation of coordinate i in pole k, rows sum to 1
};

Participation Participations(const Eigen::MatrixXd& M) {
  const Eigen::Index n = M.rows();
  Eigen::EigenSolver<Eigen::MatrixXd> es(M, /*computeEigenvectors=*/true);
  if (es.info() != Eigen::Success) throw std::runtime_error("pole analysis: eigensolver failed");
  Participation out;
  out.lambda = es.eigenvalues();
  const Eigen::MatrixXcd V = es.eigenvectors();
  Eigen::FullPivLU<Eigen::MatrixXcd> lu(V);
  const bool use_left = lu.isInvertible() && lu.rcond() > 1e-10;
  const Eigen::MatrixXcd W = use_left ? Eigen::MatrixXcd(lu.inverse()) : Eigen::MatrixXcd();
  out.part.resize(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    double total = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      out.part(k, i) = use_left ? std::abs(W(k, i) * V(i, k)) : std::norm(V(i, k));
      total += out.part(k, i);
    }
    if (total > 0) out.part.row(k) /= total;
  }
  return out;
}

}  // namespace

Eigen::MatrixXd ParticipationShares(const Eigen::MatrixXd& M, Eigen::VectorXcd* eigenvalues) {
  Participation p = Participations(M);
  if (eigenvalues) *eigenvalues = p.lambda;
  return p.part;
}

namespace {

// The kind with the largest participation share of pole k.
StateKind DominantKind(const Participation& p, Eigen::Index k, const std::vector<StateKind>& kinds,
                       double* share_out = nullptr) {
  double share[3] = {0, 0, 0};
  for (Eigen::Index i = 0; i < p.part.cols(); ++i)
    share[static_cast<int>(kinds[i])] += p.part(k, i);
  const int kind = static_cast<int>(std::max_element(share, share + 3) - share);
  if (share_out) *share_out = share[kind];
  return static_cast<StateKind>(kind);
}

// Matches every pole of `from` to one of `to` (a permutation, to[match[k]] ~ from[k]) by
// repeatedly pairing the closest remaining pair.
std::vector<Eigen::Index> MatchPoles(const Eigen::VectorXcd& from, const Eigen::VectorXcd& to) {
  const Eigen::Index n = from.size();
  std::vector<std::tuple<double, Eigen::Index, Eigen::Index>> pairs;
  pairs.reserve(static_cast<std::size_t>(n * n));
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < n; ++b) pairs.emplace_back(std::abs(from[a] - to[b]), a, b);
  std::sort(pairs.begin(), pairs.end());
  std::vector<Eigen::Index> match(static_cast<std::size_t>(n), -1);
  std::vector<bool> taken(static_cast<std::size_t>(n), false);
  for (const auto& [d, a, b] : pairs) {
    if (match[static_cast<std::size_t>(a)] >= 0 || taken[static_cast<std::size_t>(b)]) continue;
    match[static_cast<std::size_t>(a)] = b;
    taken[static_cast<std::size_t>(b)] = true;
  }
  return match;
}

// Kinds of the adaptive loop's poles by continuation in the adaptation gain: the estimate rows of
// A are Gamma^-1 times a matrix that does not depend on Gamma, so A(eps) = D(eps) A with D = diag(1
// on plant states, eps on estimates) is the loop with eps Gamma^-1. At eps -> 0 the loop is block
// triangular: the adaptation-off poles (classified by participation, which is clean there) plus one
// pole at the origin per estimate (adaptation). Each pole is followed along eps = 1e-9 .. 1
// (log-spaced, refined where poles move fast relative to their spacing) and keeps the kind of the
// branch it started on. Returns the kinds for the eigenvalues `lambda` of A(1) (in their order).
std::vector<StateKind> BranchKinds(const Linearisation& lin, const Eigen::MatrixXd& B,
                                   const Eigen::MatrixXd& B_inv,
                                   const std::vector<StateKind>& kinds,
                                   const Eigen::VectorXcd& lambda) {
  const Eigen::Index nz = lin.A.rows();
  auto at = [&](double eps) {
    Eigen::MatrixXd a = lin.A;
    for (Eigen::Index i = 0; i < nz; ++i)
      if (lin.state_kinds[static_cast<std::size_t>(i)] == StateKind::kAdaptation) a.row(i) *= eps;
    return Eigen::MatrixXd(B * a * B_inv);
  };
  double log_eps = -9.0;
  const Participation start = Participations(at(std::pow(10.0, log_eps)));
  std::vector<StateKind> branch(static_cast<std::size_t>(nz));
  for (Eigen::Index k = 0; k < nz; ++k)
    branch[static_cast<std::size_t>(k)] = DominantKind(start, k, kinds);
  Eigen::VectorXcd current = start.lambda;
  const double scale = std::max(1.0, lin.A.cwiseAbs().rowwise().sum().maxCoeff());
  double step = 0.05;
  while (log_eps < 0.0) {
    const double next_log = std::min(0.0, log_eps + step);
    Eigen::EigenSolver<Eigen::MatrixXd> es(at(std::pow(10.0, next_log)), false);
    if (es.info() != Eigen::Success) throw std::runtime_error("pole analysis: eigensolver failed");
    const Eigen::VectorXcd next = es.eigenvalues();
    const std::vector<Eigen::Index> match = MatchPoles(current, next);
    // Refine when a pole moves more than a third of its distance to the nearest other pole.
    bool too_far = false;
    for (Eigen::Index k = 0; k < nz && !too_far; ++k) {
      double nearest = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < nz; ++j)
        if (j != k) nearest = std::min(nearest, std::abs(current[k] - current[j]));
      const double moved = std::abs(next[match[static_cast<std::size_t>(k)]] - current[k]);
      too_far = moved > std::max(nearest / 3.0, 1e-6 * scale);
    }
    if (too_far && step > 1e-4) {
      step /= 2.0;
      continue;
    }
    std::vector<StateKind> moved_kinds(static_cast<std::size_t>(nz));
    for (Eigen::Index k = 0; k < nz; ++k)
      moved_kinds[static_cast<std::size_t>(match[static_cast<std::size_t>(k)])] =
          branch[static_cast<std::size_t>(k)];
    branch = moved_kinds;
    current = next;
    log_eps = next_log;
    step = std::min(0.05, step * 2.0);
  }
  const std::vector<Eigen::Index> match = MatchPoles(current, lambda);
  std::vector<StateKind> out(static_cast<std::size_t>(nz));
  for (Eigen::Index k = 0; k < nz; ++k)
    out[static_cast<std::size_t>(match[static_cast<std::size_t>(k)])] =
        branch[static_cast<std::size_t>(k)];
  return out;
}

// A conjugate pair whose two members come from branches of different kinds (a control and an
// adaptation pole that met on the real axis and left it together): both members take the kind
// with the larger participation share and a note says so.
void LabelMergedPairs(std::vector<Pole>& poles, const Participation& pa,
                      const std::vector<StateKind>& kinds) {
  const std::size_t n = poles.size();
  std::vector<bool> done(n, false);
  for (std::size_t a = 0; a < n; ++a) {
    if (done[a] || !(poles[a].im > 0)) continue;
    std::size_t partner = n;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < n; ++b) {
      if (b == a || done[b] || !(poles[b].im < 0)) continue;
      const double d = std::hypot(poles[b].re - poles[a].re, poles[b].im + poles[a].im);
      if (d < best) best = d, partner = b;
    }
    if (partner == n) continue;
    done[a] = done[partner] = true;
    if (poles[a].kind == poles[partner].kind) continue;
    const StateKind from_a = poles[a].kind, from_b = poles[partner].kind;
    double share = 0.0;
    const StateKind kind = DominantKind(pa, static_cast<Eigen::Index>(a), kinds, &share);
    for (std::size_t m : {a, partner}) {
      poles[m].kind = kind;
      poles[m].share = share;
      poles[m].note = std::string("merged pair of a ") + StateKindName(from_a) + " branch and " +
                      (from_b == StateKind::kControl ? "a " : "an ") + StateKindName(from_b) +
                      " branch";
    }
  }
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
  const Participation pa = Participations(Ab);
  const Eigen::VectorXcd& lambda = pa.lambda;
  const double zero_tol =
      options.zero_tol_rel * std::max(1.0, Ab.cwiseAbs().rowwise().sum().maxCoeff());
  // Adaptive loops: kinds by continuation in the adaptation gain (participation mixes control
  // and estimate coordinates once adaptation couples them, so it labels almost every pole
  // "control" there).
  const bool by_branch = options.kinds_by_branch && lin.mode == LinearisationOptions::kAdaptive &&
                         lin.num_estimates > 0 &&
                         static_cast<Eigen::Index>(lin.state_kinds.size()) == nz;
  const std::vector<StateKind> branch =
      by_branch ? BranchKinds(lin, B, B.inverse(), kinds, lambda) : std::vector<StateKind>();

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
    p.kind = DominantKind(pa, k, kinds, &p.share);
    if (by_branch) {
      p.kind = branch[static_cast<std::size_t>(k)];
      p.share = 0.0;
      for (Eigen::Index i = 0; i < nz; ++i)
        if (kinds[static_cast<std::size_t>(i)] == p.kind) p.share += pa.part(k, i);
    }
    Eigen::Index best = 0;
    pa.part.row(k).maxCoeff(&best);
    p.dominant_coordinate = names[static_cast<std::size_t>(best)];
    out.poles.push_back(p);
  }
  if (by_branch) LabelMergedPairs(out.poles, pa, kinds);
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
  for (std::size_t i = 0; i < out.poles.size(); ++i) {
    const Pole& p = out.poles[i];
    if (p.structural_zero) continue;
    if (p.kind == StateKind::kControl && out.response_pole < 0 &&
        p.natural_frequency_hz == out.max_response_frequency_hz)
      out.response_pole = static_cast<int>(i);
    if (p.kind != StateKind::kControl && p.im >= 0 &&
        p.natural_frequency_hz > out.max_response_frequency_hz)
      out.uncovered_poles.push_back(static_cast<int>(i));
  }
  std::stable_sort(out.uncovered_poles.begin(), out.uncovered_poles.end(), [&](int a, int b) {
    return out.poles[static_cast<std::size_t>(a)].natural_frequency_hz >
           out.poles[static_cast<std::size_t>(b)].natural_frequency_hz;
  });
  out.with_observer_factor = options.with_observer_factor;
  out.without_observer_factor = options.without_observer_factor;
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
