// A controller-design problem (`adaptune design PROBLEM.yaml`, docs/design.md): a base `simulate`
// config, scenarios (named overrides of the base, given or generated: ±x % corners and samples
// from an identification's covariance, design/design_scenarios.h), decision variables mapped
// onto config paths, an objective over the scenarios' tracking errors, constraints (stability,
// closed-loop poles, peak command, the RFPT contraction factor) and the optimiser's options. Parsed
// once; the evaluator builds every simulation config from the parsed YAML structure.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "data/yaml_reader.h"
#include "design/linearise.h"
#include "design/optimizer.h"

namespace adaptune {

// One decision variable: a number written to one or more paths of the base config.
struct DesignVariable {
  std::string name;
  std::vector<std::string> paths;             // dotted config paths set to the value
  std::vector<std::string> complement_paths;  // dotted paths set to 1 - value (W_e = 1 - W_m)
  double lower = 0.0;                         // physical lower bound [unit of the path]
  double upper = 0.0;                         // physical upper bound, > lower
  double x0 = 0.0;                            // initial (baseline) value, within the bounds
  bool log_scale = false;  // the optimiser works on log10(value) (bounds then > 0)
  // value <-> optimiser coordinate.
  double ToCoordinate(double value) const;
  double FromCoordinate(double coordinate) const;
};

// One scenario: overrides of the base applied in order (a generated scenario's values included).
struct DesignScenario {
  std::string name;
  // "path=value" assignments (value as YAML flow text), ApplyOverride convention.
  std::vector<std::string> assignments;
  double weight = 1.0;  // for the weighted-mean aggregate [-], > 0
};

// One objective term: a tracking-error figure of one plant output, divided by its scale.
struct ObjectiveTerm {
  enum Metric { kMaxAbs, kMeanAbs, kRms, kIae };
  std::string output;  // plant output name (e.g. "r", "x_ee")
  Metric metric = kMaxAbs;
  bool over_window = false;  // false: the whole run; true: objective.window_s
  // false: the figure over the control instants; true (`at: all`): over the control instants
  // and every integration point between them (sampled mode; OutputMetrics::inter_sample).
  bool inter_sample = false;
  double scale = 1.0;   // [output unit] (IAE: [output unit s]), > 0
  double weight = 1.0;  // [-], >= 0
};
const char* MetricName(ObjectiveTerm::Metric metric);

struct DesignObjective {
  std::vector<ObjectiveTerm> terms;  // summed per scenario
  bool worst_case = true;            // aggregate over scenarios: max (true) or weighted mean
  // worst_case only: hand the optimiser the epigraph form  min t  s.t.  J_s(x) <= t  for every
  // scenario s (one extra coordinate t and one constraint per scenario), which is smooth where
  // max_s J_s is not; for the constrained algorithms (cobyla, isres, ipopt). Default false.
  bool epigraph = false;
  std::vector<double> window_s;  // [start, end] [s] for terms with over: window; else empty
  // Control effort: + effort_weight * sum_i peak|tau_i| / effort_scale_i (per input).
  double effort_weight = 0.0;
  std::vector<double> effort_scale;  // [input unit], one per plant input, > 0
  // A diverged scenario scores this instead of its terms [-].
  double diverged_value = 1e3;
};

// Frozen-time pole constraints of the base config with the variables applied.
struct PoleConstraint {
  std::vector<double> at_s;      // frozen times [s], non-empty
  LinearisationOptions options;  // mode, plant_without_coulomb, actuator states, design model
  double a_star_fraction = 1.0;  // a* = fraction x controller.model_parameters [-]
  double max_abs_rad_s = 0.0;    // |lambda| <= this [rad/s]; 0 = not constrained
  double min_damping = -1.0;     // zeta >= this [-]; < 0 = not constrained
  // Largest adaptation-pole |lambda| <= this x the smallest control-pole |lambda| of the same
  // analysis [-]; 0 = not constrained.
  double max_adaptation_fraction = 0.0;
  bool stable = false;  // every non-structural pole has Re < 0
};

// The RFPT families' estimated contraction factor (design/rfpt_design.h): in every scenario
// max |G'_est| <= max_abs over window_s, G'_est the least-squares ratio of successive increments
// of the deformed input (one estimate per fixed-point iteration: per deformed axis of the SISO
// law, one for the MIMO vector law).
struct ContractionConstraint {
  double max_abs = 0.0;          // (0, 1] [-]; 0 = not constrained
  std::vector<double> window_s;  // [start, end] [s]; empty = the whole run
  // Log channels of the deformed input, one group per fixed-point iteration (from the base).
  std::vector<std::vector<std::string>> channels;
  bool Enabled() const { return max_abs > 0; }
};

struct DesignConstraints {
  bool all_stable = true;  // every scenario's simulation stays bounded
  std::vector<PoleConstraint> poles;
  std::vector<double> peak_command;  // per plant input [input unit]; empty = none; 0 = none
  ContractionConstraint contraction;
};

// Most scenarios a problem may have (lists, generators and products together): a larger
// product is refused while it is built, before it takes memory or time.
inline constexpr std::size_t kMaxDesignScenarios = 10000;

// How the gradient-based algorithms (slsqp, mma, lbfgs, ipopt) get their derivatives
// (`optimizer.gradient`): finite differences of the evaluations (default), or exact ones by
// forward-mode automatic differentiation through the closed loop (design/design_gradient.h),
// where the problem allows them (else finite differences, with the reason in the report).
enum class GradientMode { kFiniteDifference, kExact };

// The parsed problem.
struct DesignProblem {
  std::string source;       // problem file name
  std::string base_source;  // the base config's file (or the problem file when inline)
  YAML::Node base;          // the base simulate config document (not modified after loading)
  std::vector<DesignScenario> scenarios;  // at least one
  std::vector<DesignVariable> variables;  // at least one
  DesignObjective objective;
  DesignConstraints constraints;
  OptimizerOptions optimizer;
  GradientMode gradient = GradientMode::kFiniteDifference;
  int threads = 2;  // scenario simulations in parallel, >= 1
  // Plant inputs / outputs of the base (for reports).
  std::vector<std::string> output_names, output_units, input_names, input_units;
  std::vector<double> BaselineValues() const;  // the variables' x0
};

// Reads a problem file (with `--set` overrides of the problem applied first). Throws ConfigError
// naming file, line, field, value and rule for any bad input, including a variable path that the
// base config does not accept and an x0 outside the bounds.
DesignProblem LoadDesignProblem(const std::string& path,
                                const std::vector<std::string>& overrides = {});
DesignProblem ParseDesignProblem(const Field& root);

// The base with `values` (physical, one per variable) and then the scenario applied (nullptr: no
// scenario), as a YAML document and as a parsed config. Throws ConfigError.
YAML::Node BuildConfigNode(const DesignProblem& problem, const std::vector<double>& values,
                           const DesignScenario* scenario);
SimulationConfig BuildConfig(const DesignProblem& problem, const std::vector<double>& values,
                             const DesignScenario* scenario);

}  // namespace adaptune
