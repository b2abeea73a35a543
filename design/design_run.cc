#include "design/design_run.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace adaptune {
namespace {

YAML::Node Numbers(const std::vector<double>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : v) n.push_back(x);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

}  // namespace

std::string DesignRunSummary::BriefReport() const {
  std::ostringstream os;
  os.precision(6);
  os << "design: objective " << baseline.objective << " (baseline) -> " << optimum.objective
     << " (ratio " << ratio << "), " << (optimum.feasible ? "feasible" : "INFEASIBLE") << "; "
     << optimizer.BriefReport();
  return os.str();
}

DesignRunSummary RunDesign(const DesignProblem& problem, const DesignRunOptions& options) {
  DesignEvaluator evaluator(problem, options.executor);
  const int processes = evaluator.Executor().NumProcesses();
  // Ipopt checks its own time limit (max_cpu_time) on each process's clock: the processes could
  // stop at different iterations.
  if (processes > 1 && problem.optimizer.algorithm == "ipopt" && problem.optimizer.max_time_s > 0)
    throw std::invalid_argument(problem.source + ": optimizer.max_time_s = " +
                                std::to_string(problem.optimizer.max_time_s) +
                                " s with algorithm ipopt on " + std::to_string(processes) +
                                " processes; expected 0 (no time budget) or one process");
  DesignRunSummary s;
  s.execution = evaluator.Executor().Describe();
  s.gradient_note = evaluator.GradientNote();
  for (const auto& v : problem.variables) s.variable_names.push_back(v.name);
  s.constraint_names = evaluator.ConstraintNames();
  s.baseline_values = problem.BaselineValues();
  s.baseline = evaluator.EvaluateValues(s.baseline_values);
  OptimizerOptions oo = problem.optimizer;
  oo.progress = options.progress;
  if (processes > 1)
    oo.agree_stop = [&evaluator](int flags) { return evaluator.Executor().AgreeStop(flags); };
  s.optimizer = Minimize(evaluator.MakeOptimizationProblem(), oo);
  s.optimum_values = s.optimizer.x_best.size() >= problem.variables.size()
                         ? evaluator.FromCoordinates(s.optimizer.x_best)
                         : s.baseline_values;
  s.optimum = evaluator.EvaluateValues(s.optimum_values);
  s.ratio = s.baseline.objective != 0 ? s.optimum.objective / s.baseline.objective
                                      : std::numeric_limits<double>::quiet_NaN();
  return s;
}

std::string DesignedConfigYaml(const DesignProblem& problem, const DesignRunSummary& summary,
                               const DesignProvenance& provenance) {
  YAML::Node node = BuildConfigNode(problem, summary.optimum_values, nullptr);
  const SimulationConfig c = BuildConfig(problem, summary.optimum_values, nullptr);
  YAML::Node d(YAML::NodeType::Map);
  d["problem"] = provenance.problem_file;
  d["problem_sha256"] = provenance.problem_sha256;
  d["tool"] = provenance.tool;
  YAML::Node opt(YAML::NodeType::Map);
  opt["algorithm"] = problem.optimizer.algorithm;
  opt["seed"] = problem.optimizer.seed;
  opt["num_starts"] = problem.optimizer.num_starts;
  opt["max_evaluations"] = problem.optimizer.max_evaluations;
  opt["evaluations"] = summary.optimizer.num_evaluations;
  opt["status"] = summary.optimizer.raw_status;
  if (summary.optimizer.interrupted) opt["interrupted"] = summary.optimizer.message;
  d["optimizer"] = opt;
  YAML::Node obj(YAML::NodeType::Map);
  obj["baseline"] = summary.baseline.objective;
  obj["optimum"] = summary.optimum.objective;
  obj["feasible"] = summary.optimum.feasible;
  d["objective"] = obj;
  YAML::Node vars(YAML::NodeType::Map);
  for (std::size_t i = 0; i < problem.variables.size(); ++i)
    vars[problem.variables[i].name] = summary.optimum_values[i];
  d["variables"] = vars;
  // What the controller computes from the fields above (for reading; not read back).
  YAML::Node g(YAML::NodeType::Map);
  if (c.controller_type == "slotine_li" || c.controller_type == "pd") {
    g["Kp"] = Numbers(c.controller_options.gains.Kp);
    g["Kd"] = Numbers(c.controller_options.gains.Kd);
    g["Lambda"] = Numbers(c.controller_options.gains.Lambda);
  }
  if (c.controller_type == "slotine_li") g["gamma_inv"] = Numbers(c.controller_options.gamma_inv);
  g["motor_weight"] = c.options.feedback.motor_weight;
  g["end_effector_weight"] = c.options.feedback.end_effector_weight;
  if (c.options.mode == ControlMode::kSampled) g["sample_period_s"] = c.options.sample_period_s;
  d["resolved"] = g;
  node["design"] = d;
  const std::string base_description =
      node["description"] && node["description"].IsScalar() ? node["description"].Scalar() : "";
  node["description"] = "designed from " + provenance.problem_file +
                        (base_description.empty() ? "" : "; base: " + base_description);
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << node;
  const std::string label = summary.optimizer.interrupted
                                ? "# INTERRUPTED: the best point so far, not a finished design (" +
                                      summary.optimizer.message + ")\n"
                                : "";
  return label + e.c_str() + "\n";
}

}  // namespace adaptune
