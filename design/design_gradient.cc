#include "design/design_gradient.h"

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "models/control_cycle.h"
#include "models/fixed_step.h"
#include "models/plant_registry.h"
#include "models/regressor_registry.h"
#include "models/slotine_li.h"

namespace adaptune {
namespace {

// --- the plan ----------------------------------------------------------------------------------

// The variable path `path` as a GainPath of `config`'s gains form; false when the exact path does
// not cover it.
bool ParseGainPath(const std::string& path, const YAML::Node& gains, GainPath* out) {
  const std::string prefix = "controller.";
  if (path.rfind(prefix, 0) != 0) return false;
  std::vector<std::string> parts;
  std::size_t start = prefix.size();
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  auto index = [&](std::size_t at) {
    if (parts.size() == at) return true;
    if (parts.size() != at + 1 || parts[at].empty() ||
        parts[at].find_first_not_of("0123456789") != std::string::npos)
      return false;
    out->index = std::stoi(parts[at]);
    return true;
  };
  out->index = -1;
  if (parts[0] == "gamma_inv") {
    out->kind = GainPath::kGammaInv;
    return index(1);
  }
  if (parts[0] == "friction_compensation") {
    out->kind = GainPath::kFrictionCompensation;
    return parts.size() == 1;
  }
  if (parts[0] != "gains" || parts.size() < 2) return false;
  const std::string& key = parts[1];
  if (key == "omega0_rad_s")
    out->kind = GainPath::kOmega0;
  else if (key == "beta")
    out->kind = GainPath::kBeta;
  else if (key == "Kd")
    out->kind = gains["Kp"].IsDefined() ? GainPath::kKdWithKp : GainPath::kKd;
  else if (key == "Lambda")
    out->kind = GainPath::kLambda;
  else if (key == "Kp")
    out->kind = GainPath::kKp;
  else
    return false;
  return index(2);
}

// Why the exact path does not cover `c` ("" = it does).
std::string UnsupportedLoop(const SimulationConfig& c, const DesignObjective& ob) {
  if (c.controller_type != "slotine_li" && c.controller_type != "pd")
    return "controller.type = " + c.controller_type +
           " (exact gradients cover the slotine_li and pd laws)";
  const SimulationOptions& o = c.options;
  if (o.mode != ControlMode::kSampled) return "sampling.mode = continuous (sampled mode only)";
  if (o.integrator == IntegratorKind::kDopri5)
    return "integrator.method = dopri5 (fixed-step rk4 or euler only)";
  for (const SensorSpec& s : o.sensors)
    if (s.noise_std > 0 || s.resolution > 0 || s.velocity_noise_std > 0)
      return "plant.sensors (noise or quantisation in the loop)";
  if (c.observer.type != ObserverConfig::Type::kNone) return "an observer in the loop";
  if (!o.disturbances.empty()) return "disturbances";
  for (const ObjectiveTerm& t : ob.terms)
    if (t.inter_sample) return "objective term on " + t.output + " at: all";
  return "";
}

// --- the differentiated loop -------------------------------------------------------------------

template <int N>
using JetT = ceres::Jet<double, N>;

// The Slotine-Li/PD law on Jets with the parameters theta (Jets), for the regressor `model`.
template <int N>
using JetLaw = std::function<void(const JetT<N>* q, const JetT<N>* qd, const JetT<N>* q_d,
                                  const JetT<N>* qd_d, const JetT<N>* qdd_d, const JetT<N>* a_hat,
                                  JetT<N>* tau, JetT<N>* a_hat_dot)>;

template <int N>
JetLaw<N> MakeJetLaw(const std::string& model, const std::vector<JetT<N>>& theta, int na,
                     bool adapt) {
  using J = JetT<N>;
  return VisitRegressor(model, "controller.model", [&](auto r) -> JetLaw<N> {
    using R = decltype(r);
    return [theta, na, adapt](const J* q, const J* qd, const J* q_d, const J* qd_d, const J* qdd_d,
                              const J* a_hat, J* tau, J* a_hat_dot) {
      const J* Kd = theta.data();
      SlotineLiLaw<R, J, J>(q, qd, q_d, qd_d, qdd_d, a_hat, Kd, Kd + na, Kd + 2 * na, adapt, tau,
                            a_hat_dot);
    };
  });
}

// |e| statistics of one output on Jets (models/sim_recorder.h Accumulator): the maximum keeps
// the first sample that attains it.
template <class J>
struct JetAccumulator {
  J max_abs = J(0.0), sum_abs = J(0.0), sum_sq = J(0.0);
  int n = 0;
  void Add(const J& e) {
    const J a = ceres::abs(e);
    if (a.a > max_abs.a) max_abs = a;
    sum_abs += a;
    sum_sq += e * e;
    ++n;
  }
};

// The sampled loop of models/simulator.cc (Measure with ideal sensors, optionally velocity by
// backward difference; Control, Record, Hold, Integrate) on Jets; fills the per-output accumulators
// and the peak commands. False when the run diverges (the simulator's rules: an error beyond
// error_bound, a state beyond state_bound or anything non-finite).
template <int N, class PlantT>
bool RunLoop(const PlantT& plant, const SimulationConfig& c, const SimulationOptions& o,
             const JetLaw<N>& law, const std::vector<JetT<N>>& a_hat0,
             std::vector<JetAccumulator<JetT<N>>>* whole,
             std::vector<JetAccumulator<JetT<N>>>* window, std::vector<JetT<N>>* peak,
             double* simulated_s) {
  using J = JetT<N>;
  using Model = typename PlantT::ModelType;
  constexpr int n = PlantT::kDof;
  const int nx = plant.NumStates(), nu = plant.NumInputs(), na = nu, ny = plant.NumOutputs();
  const Trajectory& traj = *c.trajectory;
  const std::vector<double> pd =
      c.plant_parameters.empty() ? plant.NominalParameters() : c.plant_parameters;
  std::vector<J> p;
  for (double v : pd) p.push_back(J(v));
  std::vector<double> q_task(na), qd_task(na), qdd_task(na), scale(na), limit(nu);
  for (int i = 0; i < na; ++i) scale[i] = plant.TaskScale(i);
  for (int i = 0; i < nu; ++i) limit[i] = plant.Actuators()[i].saturation;
  std::vector<double> x0 = o.initial_state;
  if (x0.empty()) {
    traj.Evaluate(0.0, q_task.data(), qd_task.data(), qdd_task.data());
    x0 = plant.RestState(q_task);
  }
  std::vector<J> x;
  for (double v : x0) x.push_back(J(v));
  std::vector<J> xc = a_hat0, xc_dot(a_hat0.size(), J(0.0)), tau(nu, J(0.0)), y(ny);
  std::vector<J> qc(n + na), qcd(n + na), des(3 * na), qdf(n), q_prev(n);
  const auto& outs = plant.Outputs();
  whole->assign(ny, {});
  window->assign(ny, {});
  peak->assign(nu, J(0.0));
  const bool has_window = o.window_end_s > o.window_start_s;
  FixedStepRk4<J> rk4(nx);
  std::vector<J> dx(nx);
  auto f = [&](const J* xx, J* xdot) {
    plant.template DerivativesT<J>(J(0.0), xx, tau.data(), p.data(), xdot);
  };
  const double Ts = o.sample_period_s;
  const long steps = std::lround(o.duration_s / Ts);
  *simulated_s = 0.0;
  for (long k = 0;; ++k) {
    const double t = ControlInstantTime(k, Ts);
    traj.Evaluate(t, q_task.data(), qd_task.data(), qdd_task.data());
    // Measure (ideal sensors): the positions, and the rates or their backward differences.
    for (int j = 0; j < n; ++j) {
      qdf[j] = o.velocity_from_difference && k > 0 ? (x[j] - q_prev[j]) / Ts : x[n + j];
      q_prev[j] = x[j];
    }
    if (k < steps) {  // Control: tau_k, then saturation
      for (int i = 0; i < na; ++i) {
        des[i] = J(q_task[i] / scale[i]);
        des[na + i] = J(qd_task[i] / scale[i]);
        des[2 * na + i] = J(qdd_task[i] / scale[i]);
      }
      Model::Feedback(x.data(), qdf.data(), o.feedback, qc.data(), qcd.data());
      law(qc.data(), qcd.data(), des.data(), des.data() + na, des.data() + 2 * na, xc.data(),
          tau.data(), xc_dot.data());
      for (int i = 0; i < nu; ++i) {
        if (limit[i] > 0 && tau[i].a > limit[i]) tau[i] = J(limit[i]);
        if (limit[i] > 0 && tau[i].a < -limit[i]) tau[i] = J(-limit[i]);
        if (std::abs(tau[i].a) > (*peak)[i].a) (*peak)[i] = ceres::abs(tau[i]);
      }
    }
    // Record: the tracking error at t_k, and the divergence checks.
    Model::EvalOutputs(x.data(), x.data() + n, p.data(), y.data());
    const bool in_window =
        has_window && t >= o.window_start_s - 1e-12 && t <= o.window_end_s + 1e-12;
    for (int j = 0; j < ny; ++j) {
      const J e = y[j] - q_task[outs[j].axis];
      if (!std::isfinite(e.a) || std::abs(e.a) > o.error_bound) return false;
      (*whole)[j].Add(e);
      if (in_window) (*window)[j].Add(e);
    }
    for (const J& v : x)
      if (!std::isfinite(v.a) || std::abs(v.a) > o.state_bound) return false;
    if (k == steps) break;
    // Hold: forward Euler on the estimates; Integrate: the plant with tau_k held.
    for (std::size_t j = 0; j < xc.size(); ++j) xc[j] += Ts * xc_dot[j];
    const double t1 = ControlInstantTime(k + 1, Ts);
    const double h = (t1 - t) / o.substeps;
    if (o.integrator == IntegratorKind::kRk4) {
      rk4.Steps(f, h, o.substeps, x.data());
    } else {
      for (int s = 0; s < o.substeps; ++s) {
        f(x.data(), dx.data());
        for (int i = 0; i < nx; ++i) x[i] += h * dx[i];
      }
    }
    *simulated_s = t1;
  }
  for (const J& v : xc)
    if (!std::isfinite(v.a)) return false;
  return true;
}

template <int N>
ScenarioDerivatives Differentiate(const DesignObjective& ob, const SimulationConfig& c,
                                  const SimulationOptions& o, const GainSensitivity& g) {
  using J = JetT<N>;
  const int nv = g.num_variables;
  std::vector<J> theta(g.theta.size());
  for (std::size_t k = 0; k < theta.size(); ++k) {
    theta[k] = J(g.theta[k]);
    for (int j = 0; j < nv; ++j) theta[k].v[j] = g.d[k * nv + j];
  }
  const SlotineLiOptions& so = c.controller_options;
  const int na = static_cast<int>(so.gains.Kd.size()), m = static_cast<int>(so.a_hat0.size());
  const std::vector<J> a_hat0(theta.begin() + 2 * na + m, theta.end());
  const JetLaw<N> law = MakeJetLaw<N>(so.model, theta, na, so.adapt);
  std::vector<JetAccumulator<J>> whole, window;
  std::vector<J> peak;
  double simulated_s = 0.0;
  ScenarioDerivatives out;
  out.ok = VisitPlant(*c.plant, [&](const auto& plant) {
    return RunLoop<N>(plant, c, o, law, a_hat0, &whole, &window, &peak, &simulated_s);
  });
  if (!out.ok) return out;
  // The scenario value: the objective terms and the effort (DesignEvaluator's sum).
  const auto& outs = c.plant->Outputs();
  J value(0.0);
  for (const ObjectiveTerm& term : ob.terms) {
    for (std::size_t j = 0; j < outs.size(); ++j) {
      if (outs[j].name != term.output) continue;
      const JetAccumulator<J>& acc = term.over_window ? window[j] : whole[j];
      if (acc.n == 0)
        throw std::invalid_argument("objective term on " + term.output +
                                    ": no sample in the window");
      const J mean_abs = acc.sum_abs / static_cast<double>(acc.n);
      const J rms = sqrt(acc.sum_sq / static_cast<double>(acc.n));
      const double span =
          term.over_window ? std::min(ob.window_s[1], simulated_s) - ob.window_s[0] : simulated_s;
      value += TermValue<J>(term, acc.max_abs, mean_abs, rms, std::max(0.0, span));
    }
  }
  if (ob.effort_weight > 0)
    for (std::size_t i = 0; i < peak.size() && i < ob.effort_scale.size(); ++i)
      value += ob.effort_weight * peak[i] / ob.effort_scale[i];
  out.ok = std::isfinite(value.a);
  out.value = value.a;
  out.d_value.assign(value.v.data(), value.v.data() + nv);
  for (const J& pk : peak) {
    out.peak_command.push_back(pk.a);
    out.d_peak_command.emplace_back(pk.v.data(), pk.v.data() + nv);
  }
  return out;
}

}  // namespace

ExactGradientPlan PlanExactGradients(const DesignProblem& problem) {
  ExactGradientPlan plan;
  const int nv = static_cast<int>(problem.variables.size());
  if (nv > kMaxExactGradientVariables) {
    plan.unsupported = std::to_string(nv) + " variables (at most " +
                       std::to_string(kMaxExactGradientVariables) + ")";
    return plan;
  }
  if (problem.constraints.contraction.Enabled()) {
    plan.unsupported = "the contraction constraint";
    return plan;
  }
  const std::vector<double> x0 = problem.BaselineValues();
  const YAML::Node base = BuildConfigNode(problem, x0, nullptr);
  const YAML::Node gains = base["controller"]["gains"];
  plan.paths.resize(nv);
  for (int j = 0; j < nv; ++j) {
    const DesignVariable& v = problem.variables[j];
    if (!v.complement_paths.empty()) {
      plan.unsupported = "variable " + v.name + " has a complement_path";
      return plan;
    }
    for (const std::string& path : v.paths) {
      GainPath gp;
      if (!ParseGainPath(path, gains, &gp)) {
        plan.unsupported =
            "variable " + v.name + " on " + path +
            " (exact gradients cover controller.gains.{omega0_rad_s, beta, Kd, "
            "Lambda, Kp}, controller.gamma_inv and controller.friction_compensation)";
        return plan;
      }
      // A scenario that sets the same value again would cut the variable off.
      for (const DesignScenario& s : problem.scenarios)
        for (const std::string& a : s.assignments) {
          const std::string target = a.substr(0, a.find('='));
          if (target.rfind(path, 0) == 0 || path.rfind(target, 0) == 0) {
            plan.unsupported =
                "scenario " + s.name + " sets " + target + " over variable " + v.name;
            return plan;
          }
        }
      plan.paths[j].push_back(gp);
    }
  }
  std::string why = UnsupportedLoop(BuildConfig(problem, x0, nullptr), problem.objective);
  for (std::size_t s = 0; s < problem.scenarios.size() && why.empty(); ++s) {
    why = UnsupportedLoop(BuildConfig(problem, x0, &problem.scenarios[s]), problem.objective);
    if (!why.empty()) why = "scenario " + problem.scenarios[s].name + ": " + why;
  }
  plan.unsupported = why;
  return plan;
}

GainSensitivity ControllerSensitivity(const ExactGradientPlan& plan, const SimulationConfig& c,
                                      const std::vector<double>& values) {
  const SlotineLiOptions& so = c.controller_options;
  const int na = static_cast<int>(so.gains.Kd.size()), m = static_cast<int>(so.a_hat0.size());
  const int nv = static_cast<int>(values.size());
  GainSensitivity g;
  g.num_variables = nv;
  for (const auto* part : {&so.gains.Kd, &so.gains.Lambda, &so.gamma_inv, &so.a_hat0})
    g.theta.insert(g.theta.end(), part->begin(), part->end());
  g.d.assign(g.theta.size() * nv, 0.0);
  const double* Kd = so.gains.Kd.data();
  const double* Lambda = so.gains.Lambda.data();
  auto dKd = [&](int i, int j) -> double& { return g.d[i * nv + j]; };
  auto dLambda = [&](int i, int j) -> double& { return g.d[(na + i) * nv + j]; };
  auto dGamma = [&](int i, int j) -> double& { return g.d[(2 * na + i) * nv + j]; };
  auto dAhat = [&](int i, int j) -> double& { return g.d[(2 * na + m + i) * nv + j]; };
  const std::vector<bool> friction = plan.paths.empty()
                                         ? std::vector<bool>{}
                                         : RegressorFrictionMask(so.model, "controller.model");
  for (int j = 0; j < nv; ++j) {
    const double v = values[j];
    for (const GainPath& gp : plan.paths[j]) {
      const int count =
          gp.kind == GainPath::kGammaInv || gp.kind == GainPath::kFrictionCompensation ? m : na;
      const int lo = gp.index < 0 ? 0 : gp.index, hi = gp.index < 0 ? count : gp.index + 1;
      if (hi > count)
        throw std::invalid_argument("exact gradient: path index " + std::to_string(gp.index) +
                                    " beyond " + std::to_string(count) + " entries");
      for (int i = lo; i < hi; ++i) switch (gp.kind) {
          case GainPath::kOmega0:  // Kd ~ omega0, Lambda ~ omega0
            dKd(i, j) += Kd[i] / v;
            dLambda(i, j) += Lambda[i] / v;
            break;
          case GainPath::kBeta:  // Kd ~ beta, Lambda ~ 1 / beta
            dKd(i, j) += Kd[i] / v;
            dLambda(i, j) -= Lambda[i] / v;
            break;
          case GainPath::kKd:
            dKd(i, j) += 1.0;
            break;
          case GainPath::kKdWithKp:  // Lambda = Kp / Kd
            dKd(i, j) += 1.0;
            dLambda(i, j) -= Lambda[i] / Kd[i];
            break;
          case GainPath::kLambda:
            dLambda(i, j) += 1.0;
            break;
          case GainPath::kKp:
            dLambda(i, j) += 1.0 / Kd[i];
            break;
          case GainPath::kGammaInv:
            dGamma(i, j) += 1.0;
            break;
          case GainPath::kFrictionCompensation:
            if (friction[i]) dAhat(i, j) += c.controller_model_parameters[i];
            break;
        }
    }
  }
  return g;
}

ScenarioDerivatives DifferentiateScenario(const DesignObjective& objective,
                                          const SimulationConfig& config,
                                          const SimulationOptions& options,
                                          const GainSensitivity& gains) {
  // A few Jet sizes keep the instantiations (and the build time) down; unused slots stay zero.
  if (gains.num_variables <= 4) return Differentiate<4>(objective, config, options, gains);
  if (gains.num_variables <= 8) return Differentiate<8>(objective, config, options, gains);
  return Differentiate<kMaxExactGradientVariables>(objective, config, options, gains);
}

}  // namespace adaptune
