#include "data/work_limits.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace adaptune {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

}  // namespace

SimulationWork EstimateSimulationWork(const SimulationOptions& o) {
  SimulationWork w;
  const bool sampled = o.mode == ControlMode::kSampled;
  const double periods = std::ceil(o.duration_s / o.sample_period_s);
  if (sampled && o.integrator != IntegratorKind::kDopri5)
    w.steps = periods * o.substeps;
  else
    w.steps = std::ceil(o.duration_s / o.step_s);
  w.log_rows = (sampled ? periods : w.steps) / std::max(1, o.log_every) + 1.0;
  return w;
}

void CheckSimulationWork(const std::string& source, const SimulationOptions& o,
                         const WorkLimits& limits, double runs, const std::string& runs_text) {
  const SimulationWork w = EstimateSimulationWork(o);
  const bool sampled = o.mode == ControlMode::kSampled;
  const std::string per_run =
      sampled && o.integrator != IntegratorKind::kDopri5
          ? "duration_s " + Num(o.duration_s) + " s / sampling.period_s " + Num(o.sample_period_s) +
                " s x integrator.substeps " + std::to_string(o.substeps)
          : "duration_s " + Num(o.duration_s) + " s / integrator.step_s " + Num(o.step_s) + " s";
  const double total = w.steps * runs;
  if (!(total <= limits.max_steps)) {
    throw std::invalid_argument(source + ": the run takes " + Num(total) + " integrator steps (" +
                                per_run + (runs_text.empty() ? "" : ", times " + runs_text) +
                                "); expected at most " + Num(limits.max_steps) +
                                " (raise the limit with --max-steps N)");
  }
  if (!(w.log_rows <= limits.max_log_rows)) {
    throw std::invalid_argument(
        source + ": the simulation log would hold " + Num(w.log_rows) + " rows in memory (" +
        (sampled ? "duration_s / sampling.period_s" : "duration_s / integrator.step_s") +
        " / log.every " + std::to_string(o.log_every) + "); expected at most " +
        Num(limits.max_log_rows) +
        " (log fewer samples with log.every, or raise the limit with --max-log-rows N)");
  }
}

}  // namespace adaptune
