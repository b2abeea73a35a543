#include "cli/core/design_report.h"

#include <cmath>

#include "data/sha256.h"

#ifndef ADAPTUNE_VERSION
#define ADAPTUNE_VERSION "0.0.0"
#endif

namespace adaptune {
namespace {

nlohmann::json Finite(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json MetricsJson(const ErrorMetrics& m) {
  return {{"max_abs", m.max_abs}, {"mean_abs", m.mean_abs}, {"rms", m.rms}, {"samples", m.samples}};
}

// "ok", "diverged" or "observer_failed" (the observer design failed; nothing was simulated).
const char* ScenarioStatus(const ScenarioResult& s) {
  if (!s.observer_error.empty()) return "observer_failed";
  return s.status == SimulationStatus::kOk ? "ok" : "diverged";
}

nlohmann::json PointJson(const DesignProblem& p, const DesignPointResult& r) {
  nlohmann::json j;
  j["values"] = nlohmann::json::object();
  for (std::size_t i = 0; i < p.variables.size() && i < r.values.size(); ++i)
    j["values"][p.variables[i].name] = r.values[i];
  j["objective"] = Finite(r.objective);
  j["feasible"] = r.feasible;
  j["constraints"] = nlohmann::json::array();
  for (double c : r.constraints) j["constraints"].push_back(Finite(c));
  if (!r.error.empty()) j["error"] = r.error;
  j["scenarios"] = nlohmann::json::array();
  for (const auto& s : r.scenarios) {
    nlohmann::json sj = {{"name", s.name},
                         {"status", ScenarioStatus(s)},
                         {"observer", s.observer},
                         {"value", Finite(s.value)},
                         {"effort_value", s.effort_value}};
    if (!s.observer_error.empty()) {
      sj["message"] = s.observer_error;
    } else if (s.status != SimulationStatus::kOk) {
      sj["diverged_at_s"] = Finite(s.diverged_at_s);
      sj["message"] = s.message;
    }
    sj["terms"] = nlohmann::json::array();
    for (std::size_t t = 0; t < s.term_values.size(); ++t)
      sj["terms"].push_back({{"output", p.objective.terms[t].output},
                             {"metric", MetricName(p.objective.terms[t].metric)},
                             {"over", p.objective.terms[t].over_window ? "window" : "run"},
                             {"at", p.objective.terms[t].inter_sample ? "all" : "instants"},
                             {"value", Finite(s.term_values[t])}});
    sj["metrics"] = nlohmann::json::array();
    for (const auto& m : s.metrics) {
      nlohmann::json mj = {{"output", m.name}, {"unit", m.unit}, {"run", MetricsJson(m.whole)}};
      if (m.window.samples > 0) mj["window"] = MetricsJson(m.window);
      sj["metrics"].push_back(mj);
    }
    sj["peak_command"] = nlohmann::json::array();
    for (std::size_t i = 0; i < s.peak_command.size(); ++i)
      sj["peak_command"].push_back(
          {{"input", i < p.input_names.size() ? p.input_names[i] : std::to_string(i)},
           {"unit", i < p.input_units.size() ? p.input_units[i] : ""},
           {"value", s.peak_command[i]}});
    sj["final_estimates"] = s.final_estimates;
    if (p.constraints.contraction.Enabled()) sj["contraction"] = Finite(s.contraction);
    j["scenarios"].push_back(sj);
  }
  j["poles"] = nlohmann::json::array();
  for (const auto& pc : r.poles) {
    nlohmann::json pj = {{"constraint", pc.constraint}, {"t_s", pc.t_s}, {"ok", pc.ok}};
    if (!pc.ok) {
      pj["error"] = pc.error;
    } else {
      pj["mode"] = ModeName(pc.analysis.mode);
      pj["stable"] = pc.analysis.stable;
      pj["max_abs_rad_s"] = pc.max_abs_rad_s;
      pj["min_damping"] = pc.min_damping;
      pj["max_real_rad_s"] = pc.max_real_rad_s;
      pj["adaptation_fraction"] = Finite(pc.adaptation_fraction);
      pj["poles"] = nlohmann::json::array();
      for (const auto& pole : pc.analysis.poles)
        pj["poles"].push_back({{"re", pole.re},
                               {"im", pole.im},
                               {"natural_frequency_rad_s", pole.natural_frequency_rad_s},
                               {"damping_ratio", pole.damping_ratio},
                               {"kind", StateKindName(pole.kind)},
                               {"structural_zero", pole.structural_zero}});
    }
    j["poles"].push_back(pj);
  }
  return j;
}

}  // namespace

const char* DesignStatusName(OptimizerSummary::Status s) {
  switch (s) {
    case OptimizerSummary::kConverged:
      return "converged";
    case OptimizerSummary::kBudgetExhausted:
      return "budget_exhausted";
    case OptimizerSummary::kInfeasible:
      return "infeasible";
    case OptimizerSummary::kFailed:
      return "failed";
  }
  return "?";
}

nlohmann::json DesignReportJson(const DesignProblem& p, const DesignRunSummary& s) {
  nlohmann::json j;
  j["problem"] = p.source;
  j["base"] = p.base_source;
  j["scenarios"] = nlohmann::json::array();
  for (const auto& sc : p.scenarios) j["scenarios"].push_back(sc.name);
  // What each scenario changes (also the values generated from corners or samples).
  j["scenario_changes"] = nlohmann::json::array();
  for (const auto& sc : p.scenarios)
    j["scenario_changes"].push_back(
        {{"name", sc.name}, {"weight", sc.weight}, {"set", sc.assignments}});
  j["aggregate"] = p.objective.worst_case ? "worst_case" : "weighted_mean";
  const OptimizerSummary& o = s.optimizer;
  j["optimizer"] = {{"algorithm", p.optimizer.algorithm}, {"seed", p.optimizer.seed},
                    {"num_starts", o.num_starts},         {"status", DesignStatusName(o.status)},
                    {"raw_status", o.raw_status},         {"message", o.message},
                    {"evaluations", o.num_evaluations},   {"time_s", o.time_s}};
  // Where the evaluations ran: threads, or MPI ranks (docs/design.md "Running across ranks").
  j["optimizer"]["execution"] = s.execution;
  if (o.interrupted) j["optimizer"]["interrupted"] = true;
  j["variables"] = nlohmann::json::array();
  for (std::size_t i = 0; i < p.variables.size(); ++i) {
    const DesignVariable& v = p.variables[i];
    j["variables"].push_back({{"name", v.name},
                              {"paths", v.paths},
                              {"complement_paths", v.complement_paths},
                              {"lower", v.lower},
                              {"upper", v.upper},
                              {"scale", v.log_scale ? "log" : "linear"},
                              {"baseline", s.baseline_values[i]},
                              {"optimum", s.optimum_values[i]}});
  }
  j["constraints"] = nlohmann::json::array();
  for (std::size_t i = 0; i < s.constraint_names.size(); ++i) {
    const double cb = i < s.baseline.constraints.size() ? s.baseline.constraints[i] : NAN;
    const double co = i < s.optimum.constraints.size() ? s.optimum.constraints[i] : NAN;
    j["constraints"].push_back({{"name", s.constraint_names[i]},
                                {"baseline", Finite(cb)},
                                {"optimum", Finite(co)},
                                {"optimum_margin", Finite(-co)}});
  }
  j["objective"] = {{"baseline", Finite(s.baseline.objective)},
                    {"optimum", Finite(s.optimum.objective)},
                    {"ratio", Finite(s.ratio)},
                    {"feasible", s.optimum.feasible}};
  j["baseline"] = PointJson(p, s.baseline);
  j["optimum"] = PointJson(p, s.optimum);
  j["history"] = nlohmann::json::array();
  for (const auto& h : o.history)
    j["history"].push_back({{"evaluation", h.evaluation},
                            {"objective", Finite(h.objective)},
                            {"best_feasible", Finite(h.best_feasible)}});
  return j;
}

DesignProvenance FileProvenance(const std::string& problem_file) {
  DesignProvenance prov;
  prov.problem_file = problem_file;
  prov.problem_sha256 = Sha256FileHex(problem_file);
  prov.tool = std::string("adaptune ") + ADAPTUNE_VERSION;
  return prov;
}

}  // namespace adaptune
