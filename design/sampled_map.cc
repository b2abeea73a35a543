// The sampled loop's one-cycle map, linearised numerically (sampled_map.h), in phases:
//   State      the run's state at the instant (Simulate up to t_k), flattened into z;
//   Jacobian   central differences of one ControlCycle::Step per component, with the one-sided
//              differences kept for the smoothness check of the controller's states;
//   Leave out  held, not-fed-back and not-differentiable controller states;
//   Poles      eigenvalues of the analysed map and their kinds (participation factors of
//              design/poles.h);
//   Contraction  dr(k+1)/dr(k) of the fixed-point iteration over two cycles.
#include "design/sampled_map.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "design/poles.h"

namespace adaptune {
namespace {

[[noreturn]] void Fail(const std::string& msg) { throw std::invalid_argument(msg); }

constexpr double kDeadbeat = 1e-6;  // |z| below this is reported as z = 0

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// z = [plant, discrete, continuous] and back.
std::vector<double> Flatten(const LoopState& z) {
  std::vector<double> v = z.plant;
  v.insert(v.end(), z.discrete.begin(), z.discrete.end());
  v.insert(v.end(), z.continuous.begin(), z.continuous.end());
  return v;
}

LoopState Unflatten(const std::vector<double>& v, const LoopState& shape) {
  LoopState z;
  z.k = shape.k;
  const auto np = static_cast<std::ptrdiff_t>(shape.plant.size());
  const auto nd = static_cast<std::ptrdiff_t>(shape.discrete.size());
  z.plant.assign(v.begin(), v.begin() + np);
  z.discrete.assign(v.begin() + np, v.begin() + np + nd);
  z.continuous.assign(v.begin() + np + nd, v.end());
  return z;
}

// One cycle on flattened states from instant `k`.
class FlatMap {
 public:
  FlatMap(const ControlCycle& cycle, const LoopState& shape) : cycle_(cycle), shape_(shape) {}
  std::vector<double> operator()(const std::vector<double>& v, long k,
                                 std::vector<double>* diagnostics = nullptr) const {
    LoopState z = Unflatten(v, shape_);
    z.k = k;
    std::vector<double> out = Flatten(cycle_.Step(z, nullptr, diagnostics));
    for (double x : out)
      if (!std::isfinite(x))
        throw std::runtime_error(
            "sampled-loop map: one cycle from (a perturbation of) the state "
            "at t_k gives a non-finite state");
    return out;
  }

 private:
  const ControlCycle& cycle_;
  LoopState shape_;
};

std::vector<MapState> DescribeStates(const SimulationProblem& pr, const std::vector<double>& v) {
  const Plant& plant = *pr.plant;
  const Controller& ctrl = *pr.controller;
  const int n = plant.NumDof(), nx = plant.NumStates();
  std::vector<bool> driven(static_cast<std::size_t>(n), false);
  for (const auto& in : plant.Inputs()) driven[static_cast<std::size_t>(in.dof)] = true;
  std::vector<MapState> states;
  const auto names = plant.StateNames();
  const auto units = plant.StateUnits();
  for (int j = 0; j < nx; ++j) {
    MapState s;
    s.name = names[static_cast<std::size_t>(j)];
    s.unit = units[static_cast<std::size_t>(j)];
    s.kind = j < 2 * n && driven[static_cast<std::size_t>(j % n)] ? StateKind::kControl
                                                                  : StateKind::kUnmodelled;
    states.push_back(s);
  }
  for (const auto* list : {&ctrl.DiscreteStates(), &ctrl.ContinuousStates()})
    for (const auto& info : *list) {
      MapState s;
      s.name = info.LogName();
      s.unit = info.unit;
      s.kind = StateKind::kAdaptation;
      s.controller = true;
      states.push_back(s);
    }
  for (std::size_t j = 0; j < states.size(); ++j) states[j].value = v[j];
  return states;
}

// Central differences of F around v, with the smoothness check of the controller's columns.
Eigen::MatrixXd Jacobian(const FlatMap& F, long k, const std::vector<double>& v,
                         const SampledMapOptions& o, std::vector<MapState>& states) {
  const std::vector<double> f0 = F(v, k);
  const auto nz = static_cast<Eigen::Index>(v.size());
  Eigen::MatrixXd J(nz, nz);
  for (Eigen::Index j = 0; j < nz; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    std::vector<double> vp = v, vm = v;
    const double h = o.relative_step * std::max(std::abs(v[ju]), 1.0);
    vp[ju] += h;
    vm[ju] -= h;
    const double hp = vp[ju] - v[ju], hm = v[ju] - vm[ju];
    const std::vector<double> fp = F(vp, k), fm = F(vm, k);
    bool smooth = true;
    for (Eigen::Index i = 0; i < nz; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      J(i, j) = (fp[iu] - fm[iu]) / (hp + hm);
      const double a = (fp[iu] - f0[iu]) / hp, b = (f0[iu] - fm[iu]) / hm;
      const double roundoff = 1e-13 * std::max(std::abs(f0[iu]), 1.0) / std::min(hp, hm);
      if (std::abs(a - b) > o.smoothness_tol * std::max(std::abs(a), std::abs(b)) + roundoff)
        smooth = false;
    }
    if (states[ju].controller && !smooth) states[ju].role = MapStateRole::kNotDifferentiable;
  }
  return J;
}

// Marks held and not-fed-back controller states among the analysed ones until none is left.
void LeaveOut(const Eigen::MatrixXd& J, std::vector<MapState>& states) {
  const auto nz = static_cast<Eigen::Index>(states.size());
  auto analysed = [&](Eigen::Index i) {
    return states[static_cast<std::size_t>(i)].role == MapStateRole::kAnalysed;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (Eigen::Index j = 0; j < nz; ++j) {
      MapState& s = states[static_cast<std::size_t>(j)];
      if (!s.controller || !analysed(j)) continue;
      bool row_free = true, column_free = true;  // off-diagonal entries among analysed states
      for (Eigen::Index i = 0; i < nz; ++i) {
        if (i == j || !analysed(i)) continue;
        row_free = row_free && J(j, i) == 0.0;
        column_free = column_free && J(i, j) == 0.0;
      }
      if (row_free && std::abs(J(j, j) - 1.0) <= 1e-9) {
        s.role = MapStateRole::kHeld;
      } else if (column_free) {
        s.role = MapStateRole::kNotFedBack;
      } else {
        continue;
      }
      changed = true;
    }
  }
  for (Eigen::Index j = 0; j < nz; ++j) states[static_cast<std::size_t>(j)].diagonal = J(j, j);
}

// Eigenvalues of the analysed map and the participation shares of the kinds (design/poles.h).
std::vector<SampledMapPole> MapPoles(const Eigen::MatrixXd& J,
                                     const std::vector<const MapState*>& kept, double Ts) {
  std::vector<SampledMapPole> poles;
  if (J.rows() == 0) return poles;
  Eigen::VectorXcd lambda;
  const Eigen::MatrixXd part = ParticipationShares(J, &lambda);
  for (Eigen::Index k = 0; k < lambda.size(); ++k) {
    SampledMapPole sp;
    // |z| at the finite differences' noise level is a memory the cycle overwrites (deadbeat).
    const std::complex<double> z = std::abs(lambda[k]) < kDeadbeat ? 0.0 : lambda[k];
    sp.z_re = z.real();
    sp.z_im = z.imag();
    sp.z_abs = std::abs(z);
    sp.z_angle_rad = std::arg(z);
    if (sp.z_abs > 0) {
      const std::complex<double> s = std::log(z) / Ts;
      sp.s_re = s.real();
      sp.s_im = s.imag();
      sp.natural_frequency_rad_s = std::abs(s);
      sp.damping_ratio = std::abs(s) > 0 ? -s.real() / std::abs(s) : 1.0;
    } else {
      sp.s_re = sp.s_im = std::numeric_limits<double>::quiet_NaN();
      sp.natural_frequency_rad_s = std::numeric_limits<double>::infinity();
    }
    sp.natural_frequency_hz = sp.natural_frequency_rad_s / (2.0 * M_PI);
    Eigen::Index best = 0;
    part.row(k).maxCoeff(&best);
    sp.dominant_coordinate = kept[static_cast<std::size_t>(best)]->name;
    for (Eigen::Index i = 0; i < part.cols(); ++i)
      sp.kind_shares[static_cast<int>(kept[static_cast<std::size_t>(i)]->kind)] += part(k, i);
    const int kind =
        static_cast<int>(std::max_element(sp.kind_shares, sp.kind_shares + 3) - sp.kind_shares);
    sp.kind = static_cast<StateKind>(kind);
    sp.share = sp.kind_shares[kind];
    poles.push_back(sp);
  }
  std::stable_sort(poles.begin(), poles.end(),
                   [](const SampledMapPole& a, const SampledMapPole& b) {
                     if (std::abs(a.z_abs - b.z_abs) > 1e-12) return a.z_abs > b.z_abs;
                     return a.z_angle_rad > b.z_angle_rad;
                   });
  return poles;
}

// The deformed inputs of the RFPT family: r_<axis> (not r_prev_<axis>), Q_def_<axis>.
bool IsDeformedInput(const std::string& name) {
  return (name.rfind("r_", 0) == 0 && name.rfind("r_prev_", 0) != 0) ||
         name.rfind("Q_def_", 0) == 0;
}

ContractionFactor Contraction(const FlatMap& F, long k, const std::vector<double>& v,
                              const std::vector<MapState>& states, const Controller& ctrl,
                              const SampledMapOptions& o) {
  ContractionFactor c;
  std::vector<std::size_t> inputs;
  for (std::size_t j = 0; j < states.size(); ++j)
    if (states[j].controller && IsDeformedInput(states[j].name)) inputs.push_back(j);
  if (inputs.empty()) {
    c.reason = "the law has no fixed-point iteration (no deformed input r or Q_def)";
    return c;
  }
  // Perturbing the stored r(k-1) moves r(k) (and nothing else the cycle feeds back); the next
  // cycle turns the response to r(k) into r(k+1).
  const auto m = static_cast<Eigen::Index>(inputs.size());
  Eigen::MatrixXd D1(m, m), D2(m, m);
  for (Eigen::Index a = 0; a < m; ++a) {
    const std::size_t j = inputs[static_cast<std::size_t>(a)];
    std::vector<double> vp = v, vm = v;
    const double h = o.relative_step * std::max(std::abs(v[j]), 1.0);
    vp[j] += h;
    vm[j] -= h;
    const std::vector<double> p1 = F(vp, k), m1 = F(vm, k);
    const std::vector<double> p2 = F(p1, k + 1), m2 = F(m1, k + 1);
    for (Eigen::Index b = 0; b < m; ++b) {
      const std::size_t i = inputs[static_cast<std::size_t>(b)];
      D1(b, a) = (p1[i] - m1[i]) / (vp[j] - vm[j]);
      D2(b, a) = (p2[i] - m2[i]) / (vp[j] - vm[j]);
    }
  }
  // Inputs the deformation did not move at this instant (deformation off, an axis not deformed,
  // the warm-up cycles) are not part of the iteration.
  std::vector<Eigen::Index> active;
  for (Eigen::Index a = 0; a < m; ++a)
    if (std::abs(D1(a, a)) > 1e-6) active.push_back(a);
  if (active.empty()) {
    c.reason = "the deformation does not act at this instant (deformation off or warm-up)";
    return c;
  }
  const auto na = static_cast<Eigen::Index>(active.size());
  Eigen::MatrixXd A1(na, na), A2(na, na);
  for (Eigen::Index r = 0; r < na; ++r)
    for (Eigen::Index q = 0; q < na; ++q) {
      A1(r, q) = D1(active[static_cast<std::size_t>(r)], active[static_cast<std::size_t>(q)]);
      A2(r, q) = D2(active[static_cast<std::size_t>(r)], active[static_cast<std::size_t>(q)]);
    }
  c.available = true;
  c.G = A2 * A1.inverse();
  c.spectral_radius = c.G.eigenvalues().cwiseAbs().maxCoeff();
  for (Eigen::Index a : active)
    c.inputs.push_back(states[inputs[static_cast<std::size_t>(a)]].name);
  // The logged estimates of instant k+1.
  std::vector<double> diagnostics;
  F(F(v, k), k + 1, &diagnostics);
  const auto& info = ctrl.Diagnostics();
  for (std::size_t d = 0; d < info.size(); ++d)
    if (info[d].name.rfind("G_est", 0) == 0) {
      c.logged_names.push_back(info[d].LogName());
      c.logged.push_back(diagnostics[d]);
    }
  return c;
}

}  // namespace

bool SampledMapOptions::IsValid(std::string* why) const {
  auto bad = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (!std::isfinite(t_s) || t_s < 0) return bad("t_s = " + Num(t_s) + "; expected >= 0");
  if (!(relative_step > 0) || !(relative_step < 1e-2))
    return bad("relative_step = " + Num(relative_step) + "; expected in (0, 1e-2)");
  if (!(smoothness_tol > 0) || !std::isfinite(smoothness_tol))
    return bad("smoothness_tol = " + Num(smoothness_tol) + "; expected > 0");
  return true;
}

const char* MapStateRoleName(MapStateRole role) {
  switch (role) {
    case MapStateRole::kAnalysed:
      return "analysed";
    case MapStateRole::kHeld:
      return "held";
    case MapStateRole::kNotFedBack:
      return "not_fed_back";
    case MapStateRole::kNotDifferentiable:
      return "not_differentiable";
  }
  return "?";
}

const char* MapKindName(StateKind kind) {
  switch (kind) {
    case StateKind::kControl:
      return "plant";
    case StateKind::kAdaptation:
      return "controller";
    case StateKind::kUnmodelled:
      return "unmodelled";
  }
  return "?";
}

const char* SampledMapCaveat() {
  return "cannot say: a frozen-time local map of one cycle of a time-varying loop around this "
         "run's state, so |z| < 1 is not a proof that the run is stable, nor says anything about "
         "other instants, large deviations, sensor noise or quantisation, the observer, or the "
         "tuning acts of A between which A is held";
}

std::string SampledMapAnalysis::BriefReport() const {
  std::ostringstream os;
  int left_out = 0;
  for (const auto& s : states) left_out += s.role != MapStateRole::kAnalysed;
  os << "sampled-loop map (" << family << ") over the cycle at t_k = " << t_s << " s (k = " << k
     << ", T_s = " << sample_period_s << " s), " << poles.size() << " states analysed, " << left_out
     << " left out: spectral radius " << spectral_radius << ", "
     << (stable ? "contracting" : "NOT contracting") << " at this instant";
  return os.str();
}

SampledMapAnalysis AnalyseSampledMapAt(const SimulationProblem& problem,
                                       const SimulationOptions& options, const LoopState& z,
                                       const SampledMapOptions& o, const std::string& family) {
  std::string why;
  if (!o.IsValid(&why)) Fail("sampled-map options: " + why);
  const ControlCycle cycle(problem, options);
  const FlatMap F(cycle, z);
  const std::vector<double> v = Flatten(z);
  SampledMapAnalysis r;
  r.t_requested_s = o.t_s;
  r.k = z.k;
  r.sample_period_s = options.sample_period_s;
  r.t_s = ControlInstantTime(z.k, r.sample_period_s);
  r.family = family;
  r.states = DescribeStates(problem, v);
  const Eigen::MatrixXd J = Jacobian(F, z.k, v, o, r.states);
  LeaveOut(J, r.states);
  std::vector<Eigen::Index> keep;
  std::vector<const MapState*> kept;
  for (std::size_t j = 0; j < r.states.size(); ++j)
    if (r.states[j].role == MapStateRole::kAnalysed) {
      keep.push_back(static_cast<Eigen::Index>(j));
      kept.push_back(&r.states[j]);
    }
  const auto nk = static_cast<Eigen::Index>(keep.size());
  r.J.resize(nk, nk);
  for (Eigen::Index a = 0; a < nk; ++a)
    for (Eigen::Index b = 0; b < nk; ++b)
      r.J(a, b) = J(keep[static_cast<std::size_t>(a)], keep[static_cast<std::size_t>(b)]);
  r.poles = MapPoles(r.J, kept, r.sample_period_s);
  for (const auto& p : r.poles) r.spectral_radius = std::max(r.spectral_radius, p.z_abs);
  r.stable = r.spectral_radius < 1.0;
  r.contraction = Contraction(F, z.k, v, r.states, *problem.controller, o);
  return r;
}

SampledMapAnalysis AnalyseSampledMap(const SimulationConfig& c, const SampledMapOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) Fail(c.source + ": sampled-map options: " + why);
  if (c.options.mode != ControlMode::kSampled)
    Fail(c.source +
         ": sampling.mode = continuous; the sampled-loop map needs sampling.mode = "
         "sampled");
  const double Ts = c.options.sample_period_s;
  const long N = std::lround(c.options.duration_s / Ts);
  const long k = std::lround(o.t_s / Ts);
  if (N < 2 || k > N - 2) {
    std::ostringstream os;
    os << c.source << ": --at = " << o.t_s << " s; expected a time in [0, "
       << ControlInstantTime(std::max(N - 2, 0L), Ts)
       << "] s (duration_s minus two control periods: the map and the contraction factor need "
          "the cycles at t_k and t_k+1 of the run)";
    throw std::invalid_argument(os.str());
  }
  const SimulationProblem problem = c.Problem();
  LoopState z;
  if (k == 0) {
    z = ControlCycle(problem, c.options).Initial();
  } else {
    SimulationOptions run = c.options;
    run.duration_s = static_cast<double>(k) * Ts;
    run.window_start_s = run.window_end_s = 0.0;
    run.log_every = static_cast<int>(std::min<long>(k, 1L << 30));
    const SimulationSummary s = Simulate(problem, run);
    if (!s.IsUsable()) {
      std::ostringstream os;
      os << c.source << ": the simulated run diverged at t = " << s.diverged_at_s << " s ("
         << s.message << "), before the instant t_k = " << ControlInstantTime(k, Ts)
         << " s: there is no state to linearise the map around";
      throw std::runtime_error(os.str());
    }
    z = {k, s.final_state, s.final_estimates, s.final_discrete_state};
  }
  SampledMapAnalysis r = AnalyseSampledMapAt(problem, c.options, z, o, c.controller_type);
  r.t_requested_s = o.t_s;
  return r;
}

}  // namespace adaptune
