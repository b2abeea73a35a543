#include "design/design_evaluator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "design/design_gradient.h"
#include "design/design_result_codec.h"
#include "design/pole_sensitivity.h"
#include "design/rfpt_design.h"

namespace adaptune {
namespace {

std::string Short(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// Exact text of a double (hex float), for cache keys.
void Key(std::string* key, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a,", v);
  key->append(buf);
}

// Everything DesignLoopObserver reads, as text.
std::string ObserverKey(const ObserverConfig& oc, double sample_period_s) {
  std::string key = std::to_string(static_cast<int>(oc.type)) + "," +
                    std::to_string(static_cast<int>(oc.estimate)) + ",";
  Key(&key, sample_period_s);
  for (const ObserverAxisConfig& a : oc.axes) {
    key += "|" + std::to_string(a.dof) + "," + std::to_string(a.input) + ",";
    for (double v : {a.mass, a.coulomb, a.Q, a.R}) Key(&key, v);
    for (const auto* list : {&a.K, &a.L, &a.initial_estimate}) {
      key += std::to_string(list->size()) + ":";
      for (double v : *list) Key(&key, v);
    }
  }
  return key;
}

}  // namespace

std::shared_ptr<const LoopObserverDesign> DesignEvaluator::ObserverFor(
    const SimulationConfig& config) const {
  const std::string key = ObserverKey(config.observer, config.options.sample_period_s);
  const std::lock_guard<std::mutex> lock(observer_mutex_);
  auto it = observers_.find(key);
  if (it != observers_.end()) return it->second;
  auto design = std::make_shared<LoopObserverDesign>();
  try {
    *design = DesignLoopObserver(config.observer, config.options.sample_period_s);
  } catch (const std::invalid_argument& e) {
    design->usable = false;
    design->message = e.what();
  }
  observers_.emplace(key, design);
  return design;
}

int DesignEvaluator::NumObserverDesigns() const {
  const std::lock_guard<std::mutex> lock(observer_mutex_);
  return static_cast<int>(observers_.size());
}

DesignEvaluator::DesignEvaluator(const DesignProblem& problem,
                                 std::shared_ptr<BatchExecutor> executor)
    : problem_(problem),
      executor_(executor ? std::move(executor)
                         : std::make_shared<ThreadBatchExecutor>(problem.threads)) {
  problem_.base = YAML::Clone(problem.base);
  if (problem_.gradient == GradientMode::kExact) plan_ = PlanExactGradients(problem_);
  const DesignConstraints& c = problem_.constraints;
  if (c.all_stable) constraint_names_.push_back("all scenarios stable");
  for (std::size_t i = 0; i < c.poles.size(); ++i) {
    const PoleConstraint& pc = c.poles[i];
    for (double t : pc.at_s) {
      const std::string at = "poles[" + std::to_string(i) + "] at t = " + Short(t) + " s: ";
      if (pc.max_abs_rad_s > 0)
        constraint_names_.push_back(at + "|lambda| <= " + Short(pc.max_abs_rad_s) + " rad/s");
      if (pc.min_damping >= 0) constraint_names_.push_back(at + "zeta >= " + Short(pc.min_damping));
      if (pc.max_adaptation_fraction > 0)
        constraint_names_.push_back(at + "adaptation |lambda| <= " +
                                    Short(pc.max_adaptation_fraction) + " x control |lambda|");
      if (pc.stable) constraint_names_.push_back(at + "Re lambda < 0");
    }
  }
  for (std::size_t i = 0; i < c.peak_command.size(); ++i)
    if (c.peak_command[i] > 0) {
      peak_inputs_.push_back(static_cast<int>(i));
      constraint_names_.push_back("peak |" + problem_.input_names[i] + "| <= " +
                                  Short(c.peak_command[i]) + " " + problem_.input_units[i]);
    }
  if (c.contraction.Enabled())
    constraint_names_.push_back("contraction |G'_est| <= " + Short(c.contraction.max_abs) +
                                (c.contraction.window_s.empty()
                                     ? std::string(" over the run")
                                     : " over [" + Short(c.contraction.window_s[0]) + ", " +
                                           Short(c.contraction.window_s[1]) + "] s"));
}

std::string DesignEvaluator::GradientNote() const {
  if (problem_.gradient != GradientMode::kExact) return "";
  const OptimizerOptions& o = problem_.optimizer;
  static const std::set<std::string> kGradientBased = {"slsqp", "mma", "lbfgs", "ipopt"};
  if (!kGradientBased.count(o.algorithm) &&
      !(o.algorithm == "mlsl" && kGradientBased.count(o.local_algorithm)))
    return "gradient: exact has no effect: " + o.algorithm + " does not use gradients";
  if (!UsesExactGradients())
    return "gradient: finite differences (exact gradients not available: " + plan_.unsupported +
           ")";
  return "gradient: exact (forward-mode automatic differentiation of the scenarios; pole "
         "constraints by eigenvalue sensitivities of the linearisation, central differences where "
         "an active eigenvalue is near-repeated)";
}

std::vector<double> DesignEvaluator::ToCoordinates(const std::vector<double>& values) const {
  std::vector<double> x(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    x[i] = problem_.variables[i].ToCoordinate(values[i]);
  return x;
}

std::vector<double> DesignEvaluator::FromCoordinates(const std::vector<double>& coords) const {
  // (With the epigraph form the last coordinate is t, not a variable.)
  std::vector<double> v(problem_.variables.size());
  for (std::size_t i = 0; i < v.size() && i < coords.size(); ++i) {
    const DesignVariable& var = problem_.variables[i];
    // x0 maps back to itself exactly (10^log10(500) is not 500 in floating point).
    v[i] = coords[i] == var.ToCoordinate(var.x0)
               ? var.x0
               : std::clamp(var.FromCoordinate(coords[i]), var.lower, var.upper);
  }
  return v;
}

DesignPointResult DesignEvaluator::EvaluateValues(const std::vector<double>& values) const {
  return EvaluateValues(std::vector<std::vector<double>>{values}).front();
}

std::vector<DesignPointResult> DesignEvaluator::EvaluateValues(
    const std::vector<std::vector<double>>& points) const {
  return EvaluatePoints(points, true);
}

bool DesignEvaluator::ConstraintsReadPoleKinds() const {
  for (const PoleConstraint& pc : problem_.constraints.poles)
    if (pc.max_adaptation_fraction > 0) return true;
  return false;
}

std::vector<DesignPointResult> DesignEvaluator::EvaluatePoints(
    const std::vector<std::vector<double>>& points, bool pole_kinds) const {
  const bool kinds_by_branch = pole_kinds || ConstraintsReadPoleKinds();
  const int np = static_cast<int>(points.size());
  const int ns = static_cast<int>(problem_.scenarios.size());
  std::vector<DesignPointResult> results(np);
  // Configs are built on this thread (the YAML structure is not shared between threads); the
  // simulations and linearisations run in parallel, each writing only its own slot.
  std::vector<std::unique_ptr<SimulationConfig>> sims(static_cast<std::size_t>(np) * ns);
  std::vector<std::unique_ptr<SimulationConfig>> bases(np);
  for (int p = 0; p < np; ++p) {
    DesignPointResult& r = results[p];
    r.values = points[p];
    r.scenarios.resize(ns);
    for (int s = 0; s < ns; ++s) r.scenarios[s].name = problem_.scenarios[s].name;
    try {
      for (int s = 0; s < ns; ++s)
        sims[p * ns + s] = std::make_unique<SimulationConfig>(
            BuildConfig(problem_, points[p], &problem_.scenarios[s]));
      if (!problem_.constraints.poles.empty())
        bases[p] = std::make_unique<SimulationConfig>(BuildConfig(problem_, points[p], nullptr));
    } catch (const std::invalid_argument& e) {
      r.error = e.what();
    }
    // The observer exactly as `simulate` runs it (cli/simulate.cc): designed from the config's
    // `observer:` section and sample period; a failed design fails the scenario.
    if (r.error.empty())
      for (int s = 0; s < ns; ++s) {
        SimulationConfig& c = *sims[p * ns + s];
        if (c.observer.type == ObserverConfig::Type::kNone) continue;
        r.scenarios[s].observer = true;
        const auto design = ObserverFor(c);
        if (design->usable)
          c.options.observer = design->spec;
        else
          r.scenarios[s].observer_error = "observer: " + design->message;
      }
    r.poles = PoleChecks();
  }
  const int npole = results.empty() ? 0 : static_cast<int>(results[0].poles.size());
  const int per_point = ns + npole;
  const DesignObjective& ob = problem_.objective;
  BatchTasks tasks;
  tasks.count = np * per_point;
  tasks.run = [&](int task) {
    const int p = task / per_point, k = task % per_point;
    DesignPointResult& r = results[p];
    if (!r.error.empty()) return;
    if (k < ns) {
      ScenarioResult& sr = r.scenarios[k];
      if (!sr.observer_error.empty()) {
        sr.value = ob.diverged_value;
        return;
      }
      const SimulationConfig& c = *sims[p * ns + k];
      const SimulationOptions o = ScenarioOptions(c);
      const ContractionConstraint& cc = problem_.constraints.contraction;
      const SimulationSummary sum = Simulate(c.Problem(), o);
      if (cc.Enabled() && sum.IsUsable())
        sr.contraction = EstimateContraction(sum.log, cc.channels, cc.window_s);
      sr.status = sum.status;
      sr.message = sum.message;
      sr.diverged_at_s = sum.diverged_at_s;
      sr.metrics = sum.metrics;
      sr.peak_command = sum.peak_command;
      sr.final_estimates = sum.final_estimates;
      sr.value = 0.0;
      for (const ObjectiveTerm& term : ob.terms) {
        double v = std::numeric_limits<double>::infinity();
        for (const auto& m : sum.metrics)
          if (m.name == term.output) {
            if (term.over_window && m.window.samples == 0 && sum.IsUsable())
              throw std::invalid_argument(
                  problem_.source + ": objective.window_s = [" + std::to_string(ob.window_s[0]) +
                  ", " + std::to_string(ob.window_s[1]) + "] s holds no sample of scenario " +
                  problem_.scenarios[static_cast<std::size_t>(k)].name + " (" +
                  std::to_string(o.duration_s) + " s); expected a window inside the run");
            if (term.inter_sample && m.inter_sample.samples == 0 && sum.IsUsable())
              throw std::invalid_argument(problem_.source + ": objective term on " + term.output +
                                          ": at = all needs sampling.mode = sampled (scenario " +
                                          problem_.scenarios[static_cast<std::size_t>(k)].name +
                                          " runs in continuous mode, where every point is a "
                                          "sample); expected at: instants");
            const ErrorMetrics& fig =
                term.inter_sample ? (term.over_window ? m.inter_sample_window : m.inter_sample)
                                  : (term.over_window ? m.window : m.whole);
            const double span = term.over_window
                                    ? std::min(ob.window_s[1], sum.simulated_s) - ob.window_s[0]
                                    : sum.simulated_s;
            v = TermValue(term, fig.max_abs, fig.mean_abs, fig.rms, std::max(0.0, span));
          }
        sr.term_values.push_back(v);
        sr.value += v;
      }
      if (ob.effort_weight > 0)
        for (std::size_t i = 0; i < sum.peak_command.size() && i < ob.effort_scale.size(); ++i)
          sr.effort_value += ob.effort_weight * sum.peak_command[i] / ob.effort_scale[i];
      sr.value += sr.effort_value;
      if (!sum.IsUsable() || !std::isfinite(sr.value)) sr.value = ob.diverged_value;
    } else {
      RunPoleCheck(*bases[p], &r.poles[k - ns], kinds_by_branch);
    }
  };
  // Slots of points that could not be built stay as they are on every process.
  tasks.save = [&](int task, BatchWriter* w) {
    const int p = task / per_point, k = task % per_point;
    if (!results[p].error.empty()) return;
    if (k < ns)
      SaveResult(results[p].scenarios[k], w);
    else
      SaveResult(results[p].poles[k - ns], w);
  };
  tasks.load = [&](int task, BatchReader* in) {
    const int p = task / per_point, k = task % per_point;
    if (!results[p].error.empty()) return;
    if (k < ns)
      LoadResult(in, &results[p].scenarios[k]);
    else
      LoadResult(in, &results[p].poles[k - ns]);
  };
  executor_->Run(tasks);
  for (auto& r : results) Finish(&r);
  return results;
}

std::vector<PoleCheck> DesignEvaluator::PoleChecks() const {
  std::vector<PoleCheck> checks;
  for (std::size_t i = 0; i < problem_.constraints.poles.size(); ++i)
    for (double t : problem_.constraints.poles[i].at_s) {
      PoleCheck pc;
      pc.constraint = static_cast<int>(i);
      pc.t_s = t;
      checks.push_back(pc);
    }
  return checks;
}

std::vector<double> DesignEvaluator::PoleCheckRows(const SimulationConfig& base,
                                                   const std::vector<double>& values,
                                                   const std::vector<double>& coordinates,
                                                   int check, const std::vector<double>& lo,
                                                   const std::vector<double>& hi,
                                                   bool* fell_back) const {
  const int nv = static_cast<int>(problem_.variables.size());
  PoleCheck pc = PoleChecks()[static_cast<std::size_t>(check)];
  const PoleConstraint& spec = problem_.constraints.poles[pc.constraint];
  // Eigenvalue sensitivities: dA / d value_j through the law's parameters theta (the variables'
  // paths, design/design_gradient.h), then d lambda = w^H dA v / w^H v of the active eigenvalues.
  *fell_back = true;
  PoleFigureDerivatives f;
  try {
    const GainSensitivity g = ControllerSensitivity(plan_, base, values);
    LinearisationOptions lo_options = spec.options;
    lo_options.t_s = pc.t_s;
    lo_options.a_star = base.controller_model_parameters;
    for (double& a : lo_options.a_star) a *= spec.a_star_fraction;
    const Linearisation lin = LineariseWithGainDerivatives(base, lo_options, g.d, nv);
    if (static_cast<int>(lin.A_gain_derivatives.size()) == nv) {
      // The poles' kinds only for the adaptation fraction (the continuation in the gain is the
      // costly part of the analysis).
      PoleAnalysis analysis;
      if (spec.max_adaptation_fraction > 0) analysis = AnalysePoles(lin);
      f = DifferentiatePoleFigures(lin, spec.max_adaptation_fraction > 0 ? &analysis : nullptr);
      *fell_back = !f.ok;
    }
  } catch (const std::exception&) {
    *fell_back = true;  // the linearisation fails here: differences, as the values see it
  }
  std::vector<double> rows;
  if (!*fell_back) {
    const std::vector<double> chain = ChainFactors(values);
    auto row = [&](const std::vector<double>& d, double factor) {
      for (int j = 0; j < nv; ++j) rows.push_back(factor * d[j] * chain[j]);
    };
    if (spec.max_abs_rad_s > 0) row(f.d_max_abs, 1.0 / spec.max_abs_rad_s);
    if (spec.min_damping >= 0) row(f.d_min_damping, -1.0);
    if (spec.max_adaptation_fraction > 0)
      row(f.d_adaptation_fraction,
          std::isfinite(f.adaptation_fraction) ? 1.0 / spec.max_adaptation_fraction : 0.0);
    if (spec.stable) row(f.d_max_real, 1.0);
    return rows;
  }
  // Central differences of this check between lo and hi (the check's constraints at each).
  auto values_at = [&](const std::vector<double>& x) {
    PoleCheck c = pc;
    std::vector<double> v;
    try {
      RunPoleCheck(BuildConfig(problem_, FromCoordinates(x), nullptr), &c,
                   ConstraintsReadPoleKinds());
    } catch (const std::invalid_argument&) {
      c.ok = false;
    }
    AppendCheckConstraints(c, &v);
    return v;
  };
  std::vector<std::vector<double>> lower(nv), upper(nv);
  for (int j = 0; j < nv; ++j) {
    std::vector<double> x = coordinates;
    x[j] = lo[j];
    lower[j] = values_at(x);
    x[j] = hi[j];
    upper[j] = values_at(x);
  }
  const std::size_t nc = lower.empty() ? 0 : lower[0].size();
  rows.assign(nc * nv, 0.0);
  for (std::size_t i = 0; i < nc; ++i)
    for (int j = 0; j < nv; ++j)
      if (hi[j] > lo[j]) rows[i * nv + j] = (upper[j][i] - lower[j][i]) / (hi[j] - lo[j]);
  return rows;
}

SimulationOptions DesignEvaluator::ScenarioOptions(const SimulationConfig& c) const {
  const DesignObjective& ob = problem_.objective;
  SimulationOptions o = c.options;
  if (!ob.window_s.empty()) {
    o.window_start_s = ob.window_s[0];
    o.window_end_s = ob.window_s[1];
  }
  // The contraction estimate reads every control cycle's deformed input from the log.
  o.log_every = problem_.constraints.contraction.Enabled()
                    ? 1
                    : std::max(1, static_cast<int>(o.duration_s / o.sample_period_s));
  // The points between the control instants only when a term asks for them (`at: all`).
  o.inter_sample_metrics = false;
  for (const ObjectiveTerm& term : ob.terms) o.inter_sample_metrics |= term.inter_sample;
  return o;
}

void DesignEvaluator::RunPoleCheck(const SimulationConfig& c, PoleCheck* out,
                                   bool kinds_by_branch) const {
  PoleCheck& pc = *out;
  const PoleConstraint& spec = problem_.constraints.poles[pc.constraint];
  LinearisationOptions lo = spec.options;
  lo.t_s = pc.t_s;
  lo.a_star = c.controller_model_parameters;
  for (double& a : lo.a_star) a *= spec.a_star_fraction;
  try {
    PoleAnalysisOptions options;
    options.kinds_by_branch = kinds_by_branch;
    pc.analysis = AnalysePoles(Linearise(c, lo), options);
    pc.ok = true;
  } catch (const std::exception& e) {
    pc.error = e.what();
    return;
  }
  pc.max_abs_rad_s = 0.0;
  pc.min_damping = 1.0;
  pc.max_real_rad_s = -std::numeric_limits<double>::infinity();
  double min_control = std::numeric_limits<double>::infinity(), max_adapt = 0.0;
  for (const Pole& pole : pc.analysis.poles) {
    if (pole.structural_zero) continue;
    pc.max_abs_rad_s = std::max(pc.max_abs_rad_s, pole.natural_frequency_rad_s);
    pc.min_damping = std::min(pc.min_damping, pole.damping_ratio);
    pc.max_real_rad_s = std::max(pc.max_real_rad_s, pole.re);
    if (pole.kind == StateKind::kControl)
      min_control = std::min(min_control, pole.natural_frequency_rad_s);
    if (pole.kind == StateKind::kAdaptation)
      max_adapt = std::max(max_adapt, pole.natural_frequency_rad_s);
  }
  if (!std::isfinite(pc.max_real_rad_s)) pc.max_real_rad_s = 0.0;
  pc.adaptation_fraction = std::isfinite(min_control) && min_control > 0
                               ? max_adapt / min_control
                               : std::numeric_limits<double>::infinity();
}

void DesignEvaluator::AppendPoleConstraints(const std::vector<PoleCheck>& poles,
                                            std::vector<double>* c) const {
  // PoleChecks' order: per constraint, per frozen time.
  for (const PoleCheck& pc : poles) AppendCheckConstraints(pc, c);
}

void DesignEvaluator::AppendCheckConstraints(const PoleCheck& pc, std::vector<double>* c) const {
  const PoleConstraint& spec = problem_.constraints.poles[pc.constraint];
  const bool ok = pc.ok;
  if (spec.max_abs_rad_s > 0) c->push_back(ok ? pc.max_abs_rad_s / spec.max_abs_rad_s - 1.0 : 1.0);
  if (spec.min_damping >= 0) c->push_back(ok ? spec.min_damping - pc.min_damping : 1.0);
  if (spec.max_adaptation_fraction > 0)
    c->push_back(ok && std::isfinite(pc.adaptation_fraction)
                     ? pc.adaptation_fraction / spec.max_adaptation_fraction - 1.0
                     : 1.0);
  if (spec.stable) c->push_back(ok ? pc.max_real_rad_s : 1.0);
}

void DesignEvaluator::Finish(DesignPointResult* r) const {
  const DesignProblem& pb = problem_;
  const double big = pb.objective.diverged_value;
  r->constraints.clear();
  if (!r->error.empty()) {
    r->objective = big;
    r->constraints.assign(constraint_names_.size(), 1.0);
    r->feasible = false;
    return;
  }
  // Objective (aggregated in scenario order).
  double worst = -std::numeric_limits<double>::infinity(), sum = 0.0, wsum = 0.0;
  for (std::size_t s = 0; s < r->scenarios.size(); ++s) {
    const double v = r->scenarios[s].value;
    worst = std::max(worst, v);
    sum += pb.scenarios[s].weight * v;
    wsum += pb.scenarios[s].weight;
  }
  r->objective = pb.objective.worst_case ? worst : sum / wsum;
  // Constraints, in the order of ConstraintNames().
  if (pb.constraints.all_stable) {
    // -1 when every scenario stays bounded, else the number of diverged scenarios.
    double c = 0.0;
    for (const auto& s : r->scenarios) c += s.Ok() ? 0.0 : 1.0;
    r->constraints.push_back(c > 0 ? c : -1.0);
  }
  AppendPoleConstraints(r->poles, &r->constraints);
  for (int in : peak_inputs_) {
    double peak = 0.0;
    for (const auto& s : r->scenarios)
      if (in < static_cast<int>(s.peak_command.size())) peak = std::max(peak, s.peak_command[in]);
    r->constraints.push_back(peak / pb.constraints.peak_command[in] - 1.0);
  }
  if (pb.constraints.contraction.Enabled()) {
    // The worst scenario; a failed run or an estimate without excitation counts as violated.
    double worst = 0.0;
    for (const auto& s : r->scenarios)
      worst = std::max(worst, s.Ok() && std::isfinite(s.contraction)
                                  ? s.contraction
                                  : std::numeric_limits<double>::infinity());
    r->constraints.push_back(std::isfinite(worst) ? worst / pb.constraints.contraction.max_abs - 1.0
                                                  : 1.0);
  }
  r->feasible = true;
  for (double c : r->constraints) r->feasible &= c <= pb.optimizer.constraint_tol;
}

void DesignEvaluator::EvaluateBatch(const std::vector<std::vector<double>>& coordinates,
                                    std::vector<Evaluation>* out) const {
  std::vector<std::vector<double>> values;
  for (const auto& x : coordinates) values.push_back(FromCoordinates(x));
  // The optimiser reads only the constraint values: the poles' kinds (for the reports) only where
  // a constraint needs them.
  const std::vector<DesignPointResult> results = EvaluatePoints(values, false);
  const bool epigraph = problem_.objective.epigraph;
  const std::size_t n = problem_.variables.size();
  out->assign(results.size(), Evaluation{});
  for (std::size_t i = 0; i < results.size(); ++i) {
    Evaluation& ev = (*out)[i];
    ev.constraints = results[i].constraints;
    ev.ok = results[i].error.empty();
    if (!epigraph) {
      ev.objective = results[i].objective;
      continue;
    }
    // min t s.t. J_s(x) - t <= 0, the constraints scaled by t's range.
    const double t = coordinates[i].size() > n ? coordinates[i][n] : results[i].objective;
    ev.objective = t;
    for (const auto& s : results[i].scenarios)
      ev.constraints.push_back((s.value - t) / epigraph_scale_);
    if (!ev.ok) ev.constraints.resize(NumOptimizerConstraints(), 1.0);
  }
}

void DesignEvaluator::DerivativesBatch(const std::vector<std::vector<double>>& coordinates,
                                       std::vector<Derivatives>* out) const {
  const int np = static_cast<int>(coordinates.size());
  const int ns = static_cast<int>(problem_.scenarios.size());
  const int nv = static_cast<int>(problem_.variables.size());
  const int nchecks = static_cast<int>(PoleChecks().size());
  // Per point: the scenarios on Jets, then the pole checks' rows (eigenvalue sensitivities).
  const int per_point = ns + nchecks;
  std::vector<std::vector<double>> values(np);
  std::vector<std::vector<std::unique_ptr<SimulationConfig>>> sims(np);
  std::vector<std::unique_ptr<SimulationConfig>> bases(np);
  std::vector<std::string> errors(np);
  std::vector<std::vector<double>> lo(np), hi(np);  // the difference points' coordinates
  for (int p = 0; p < np; ++p) {
    values[p] = FromCoordinates(coordinates[p]);
    try {
      for (int s = 0; s < ns; ++s)
        sims[p].push_back(std::make_unique<SimulationConfig>(
            BuildConfig(problem_, values[p], &problem_.scenarios[s])));
      if (nchecks > 0)
        bases[p] = std::make_unique<SimulationConfig>(BuildConfig(problem_, values[p], nullptr));
    } catch (const std::invalid_argument& e) {
      errors[p] = e.what();
    }
    for (int j = 0; j < nv; ++j) {
      const DesignVariable& v = problem_.variables[j];
      const double lower = v.ToCoordinate(v.lower), upper = v.ToCoordinate(v.upper);
      const double h = problem_.optimizer.fd_step_rel * (upper - lower);
      lo[p].push_back(std::max(lower, coordinates[p][j] - h));
      hi[p].push_back(std::min(upper, coordinates[p][j] + h));
    }
  }
  std::vector<ScenarioDerivatives> scen(static_cast<std::size_t>(np) * ns);
  std::vector<std::vector<double>> pole_rows(static_cast<std::size_t>(np) * nchecks);
  std::vector<char> fell_back(static_cast<std::size_t>(np) * nchecks, 0);
  BatchTasks tasks;
  tasks.count = np * per_point;
  tasks.run = [&](int task) {
    const int p = task / per_point, k = task % per_point;
    if (!errors[p].empty()) return;
    if (k < ns) {
      const SimulationConfig& c = *sims[p][k];
      scen[p * ns + k] = DifferentiateScenario(problem_.objective, c, ScenarioOptions(c),
                                               ControllerSensitivity(plan_, c, values[p]));
      return;
    }
    bool fb = false;
    pole_rows[p * nchecks + (k - ns)] =
        PoleCheckRows(*bases[p], values[p], coordinates[p], k - ns, lo[p], hi[p], &fb);
    fell_back[p * nchecks + (k - ns)] = fb ? 1 : 0;
  };
  tasks.save = [&](int task, BatchWriter* w) {
    const int p = task / per_point, k = task % per_point;
    if (!errors[p].empty()) return;
    if (k >= ns) {
      w->Put(fell_back[p * nchecks + (k - ns)] != 0);
      return w->Put(pole_rows[p * nchecks + (k - ns)]);
    }
    const ScenarioDerivatives& d = scen[p * ns + k];
    w->Put(d.ok);
    w->Put(d.value);
    w->Put(d.d_value);
    w->Put(d.peak_command);
    w->Put(static_cast<std::uint64_t>(d.d_peak_command.size()));
    for (const auto& row : d.d_peak_command) w->Put(row);
  };
  tasks.load = [&](int task, BatchReader* in) {
    const int p = task / per_point, k = task % per_point;
    if (!errors[p].empty()) return;
    if (k >= ns) {
      bool fb = false;
      in->Get(&fb);
      fell_back[p * nchecks + (k - ns)] = fb ? 1 : 0;
      return in->Get(&pole_rows[p * nchecks + (k - ns)]);
    }
    ScenarioDerivatives& d = scen[p * ns + k];
    in->Get(&d.ok);
    in->Get(&d.value);
    in->Get(&d.d_value);
    in->Get(&d.peak_command);
    std::uint64_t rows = 0;
    in->Get(&rows);
    d.d_peak_command.resize(rows);
    for (auto& row : d.d_peak_command) in->Get(&row);
  };
  executor_->Run(tasks);

  out->assign(np, Derivatives{});
  for (int p = 0; p < np; ++p) {
    if (!errors[p].empty()) {
      (*out)[p].ok = false;
      continue;
    }
    for (int q = 0; q < nchecks; ++q) {
      ++pole_row_checks_;
      pole_fallbacks_ += fell_back[p * nchecks + q];
    }
    const std::vector<ScenarioDerivatives> s(scen.begin() + p * ns, scen.begin() + (p + 1) * ns);
    const std::vector<std::vector<double>> rows(pole_rows.begin() + p * nchecks,
                                                pole_rows.begin() + (p + 1) * nchecks);
    (*out)[p] = AssembleDerivatives(values[p], s, rows);
  }
}

std::vector<double> DesignEvaluator::ChainFactors(const std::vector<double>& values) const {
  std::vector<double> chain(values.size(), 1.0);
  for (std::size_t j = 0; j < values.size(); ++j)
    if (problem_.variables[j].log_scale) chain[j] = values[j] * std::log(10.0);
  return chain;
}

Derivatives DesignEvaluator::AssembleDerivatives(
    const std::vector<double>& values, const std::vector<ScenarioDerivatives>& scen,
    const std::vector<std::vector<double>>& pole_rows) const {
  const DesignProblem& pb = problem_;
  const int nv = static_cast<int>(pb.variables.size());
  const bool epigraph = pb.objective.epigraph;
  const int n = nv + (epigraph ? 1 : 0);
  const std::vector<double> chain = ChainFactors(values);
  // A scenario's value and gradient in coordinates (a diverged run scores a constant).
  auto scenario_value = [&](std::size_t s) {
    return scen[s].ok ? scen[s].value : pb.objective.diverged_value;
  };
  auto gradient = [&](const std::vector<double>& d_values, bool ok) {
    std::vector<double> g(n, 0.0);
    if (ok)
      for (int j = 0; j < nv; ++j) g[j] = d_values[j] * chain[j];
    return g;
  };
  Derivatives d;
  // Objective: t (epigraph); the worst scenario's gradient (the first of equal worst ones: a
  // subgradient of the max); or the weighted mean of the gradients.
  d.objective.assign(n, 0.0);
  if (epigraph) {
    d.objective[nv] = 1.0;
  } else if (pb.objective.worst_case) {
    std::size_t worst = 0;
    for (std::size_t s = 1; s < scen.size(); ++s)
      if (scenario_value(s) > scenario_value(worst)) worst = s;
    d.objective = gradient(scen[worst].d_value, scen[worst].ok);
  } else {
    double wsum = 0.0;
    for (std::size_t s = 0; s < scen.size(); ++s) {
      const std::vector<double> g = gradient(scen[s].d_value, scen[s].ok);
      for (int j = 0; j < n; ++j) d.objective[j] += pb.scenarios[s].weight * g[j];
      wsum += pb.scenarios[s].weight;
    }
    for (double& v : d.objective) v /= wsum;
  }
  // Constraints, rows in the order of ConstraintNames(), then the epigraph's.
  auto row = [&](std::vector<double> r) {
    d.constraints.insert(d.constraints.end(), r.begin(), r.end());
  };
  if (pb.constraints.all_stable) row(std::vector<double>(n, 0.0));  // piecewise constant
  for (const std::vector<double>& rows : pole_rows)  // per check: its constraints x variables
    for (std::size_t i = 0; i + nv <= rows.size(); i += nv) {
      std::vector<double> r(n, 0.0);
      std::copy(rows.begin() + i, rows.begin() + i + nv, r.begin());
      row(r);
    }
  for (int in : peak_inputs_) {
    // The scenario of the largest peak (a subgradient of the max over scenarios and time).
    std::size_t at = 0;
    double peak = -1.0;
    for (std::size_t s = 0; s < scen.size(); ++s)
      if (scen[s].ok && scen[s].peak_command[in] > peak) peak = scen[s].peak_command[in], at = s;
    std::vector<double> r =
        peak >= 0 ? gradient(scen[at].d_peak_command[in], true) : std::vector<double>(n, 0.0);
    for (double& v : r) v /= pb.constraints.peak_command[in];
    row(r);
  }
  if (epigraph)
    for (std::size_t s = 0; s < scen.size(); ++s) {
      std::vector<double> r = gradient(scen[s].d_value, scen[s].ok);
      r[nv] = -1.0;
      for (double& v : r) v /= epigraph_scale_;
      row(r);
    }
  return d;
}

int DesignEvaluator::NumOptimizerConstraints() const {
  return NumConstraints() +
         (problem_.objective.epigraph ? static_cast<int>(problem_.scenarios.size()) : 0);
}

OptimizationProblem DesignEvaluator::MakeOptimizationProblem() const {
  OptimizationProblem op;
  op.num_variables = static_cast<int>(problem_.variables.size());
  for (const auto& v : problem_.variables) {
    op.lower.push_back(v.ToCoordinate(v.lower));
    op.upper.push_back(v.ToCoordinate(v.upper));
    op.x0.push_back(v.ToCoordinate(v.x0));
    op.variable_names.push_back(v.log_scale ? "log10(" + v.name + ")" : v.name);
  }
  op.num_constraints = NumOptimizerConstraints();
  op.constraint_names = constraint_names_;
  if (problem_.objective.epigraph) {
    // t in [0, 2 J(x0)], starting at J(x0).
    const double j0 = EvaluateValues(problem_.BaselineValues()).objective;
    epigraph_scale_ = std::max(j0, 1e-12);
    op.num_variables += 1;
    op.lower.push_back(0.0);
    op.upper.push_back(2.0 * epigraph_scale_);
    op.x0.push_back(j0);
    op.variable_names.push_back("t (epigraph: worst-case objective)");
    for (const auto& s : problem_.scenarios)
      op.constraint_names.push_back("scenario " + s.name + " objective <= t");
  }
  op.evaluate_batch = [this](const std::vector<std::vector<double>>& points,
                             std::vector<Evaluation>* out) { EvaluateBatch(points, out); };
  if (UsesExactGradients())
    op.evaluate_derivatives = [this](const std::vector<std::vector<double>>& points,
                                     std::vector<Derivatives>* out) {
      DerivativesBatch(points, out);
    };
  return op;
}

}  // namespace adaptune
