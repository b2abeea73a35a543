#include "cli/core/simulate_run.h"

#include <cmath>

namespace adaptune {
namespace {

nlohmann::json MetricsJson(const ErrorMetrics& m) {
  return {{"max_abs_error", m.max_abs},
          {"mean_abs_error", m.mean_abs},
          {"rms_error", m.rms},
          {"samples", m.samples}};
}

nlohmann::json ObserverJson(const SimulationConfig& c, const LoopObserverDesign& d) {
  nlohmann::json j;
  j["type"] = c.observer.type == ObserverConfig::Type::kKalmanOneStep ? "kalman_one_step" : "gains";
  j["estimate"] = d.spec.estimate == ObserverSpec::Estimate::kPredicted ? "predicted" : "filtered";
  j["axes"] = nlohmann::json::array();
  for (std::size_t i = 0; i < d.spec.axes.size(); ++i) {
    const auto& ax = d.spec.axes[i];
    const auto& ac = c.observer.axes[i];
    nlohmann::json a;
    a["coordinate"] = c.plant->Coordinates()[ax.dof].name;
    a["input"] = c.plant->Inputs()[ax.input].name;
    a["mass"] = ac.mass;
    a["coulomb"] = ac.coulomb;
    if (c.observer.type == ObserverConfig::Type::kKalmanOneStep) {
      a["Q"] = ac.Q;
      a["R"] = ac.R;
    }
    a["K"] = {ax.K(0), ax.K(1)};
    if (ax.L.size() == 2) a["L"] = {ax.L(0), ax.L(1)};
    a["poles"] = nlohmann::json::array();
    for (const auto& z : d.poles[i])
      a["poles"].push_back({{"re", z.real()}, {"im", z.imag()}, {"abs", std::abs(z)}});
    j["axes"].push_back(a);
  }
  return j;
}

}  // namespace

std::optional<LoopObserverDesign> PrepareLoopObserver(SimulationConfig& c) {
  if (c.observer.type == ObserverConfig::Type::kNone) return std::nullopt;
  LoopObserverDesign d = DesignLoopObserver(c.observer, c.options.sample_period_s);
  if (d.usable) c.options.observer = d.spec;
  return d;
}

LoggedRun ToLoggedRun(const SimulationLog& log) {
  LoggedRun run;
  for (std::size_t i = 0; i < log.names.size(); ++i)
    run.Add(log.names[i], log.units[i], log.columns[i]);
  return run;
}

nlohmann::json SimulationReportJson(const SimulationConfig& c, const SimulationSummary& s,
                                    const LoopObserverDesign* d) {
  nlohmann::json j;
  j["config"] = c.source;
  j["status"] = s.status == SimulationStatus::kOk ? "ok" : "diverged";
  j["message"] = s.message;
  j["diverged_at_s"] =
      std::isnan(s.diverged_at_s) ? nlohmann::json(nullptr) : nlohmann::json(s.diverged_at_s);
  j["simulated_s"] = s.simulated_s;
  j["plant"] = c.plant->Name();
  j["controller"] = {{"type", c.controller_type}, {"model", c.controller->Name()}};
  for (const auto& m : s.metrics) {
    nlohmann::json mj = MetricsJson(m.whole);
    mj["unit"] = m.unit;
    if (m.window.samples > 0) mj["window"] = MetricsJson(m.window);
    if (m.inter_sample.samples > 0) {
      mj["inter_sample"] = MetricsJson(m.inter_sample);
      if (m.inter_sample_window.samples > 0)
        mj["inter_sample"]["window"] = MetricsJson(m.inter_sample_window);
    }
    j["metrics"][m.name] = mj;
  }
  const auto& info = c.controller->ContinuousStates();
  j["final_estimates"] = nlohmann::json::object();
  for (std::size_t i = 0; i < s.final_estimates.size(); ++i)
    j["final_estimates"][info[i].name] = s.final_estimates[i];
  const auto& dinfo = c.controller->DiscreteStates();
  if (!dinfo.empty()) {
    j["final_discrete_state"] = nlohmann::json::object();
    for (std::size_t i = 0; i < s.final_discrete_state.size(); ++i)
      j["final_discrete_state"][dinfo[i].name] = s.final_discrete_state[i];
  }
  j["peak_command"] = nlohmann::json::object();
  for (std::size_t i = 0; i < s.peak_command.size(); ++i)
    j["peak_command"][c.plant->Inputs()[i].name] = s.peak_command[i];
  j["derivative_evaluations"] = s.derivative_evaluations;
  if (d) j["observer"] = ObserverJson(c, *d);
  if (!s.feedback_errors.empty()) {
    j["feedback_error"] = nlohmann::json::object();
    for (const auto& f : s.feedback_errors) {
      nlohmann::json p = MetricsJson(f.position), v = MetricsJson(f.velocity);
      p["unit"] = f.unit;
      v["unit"] = f.velocity_unit;
      j["feedback_error"][f.name] = {{"position", p}, {"velocity", v}};
    }
  }
  return j;
}

}  // namespace adaptune
