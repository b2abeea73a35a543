#include "design/design_problem_schema.h"

#include <sstream>

#include "design/design_problem.h"
#include "design/optimizer_config.h"

namespace adaptune {

using namespace schema;  // NOLINT: the declarations below read as a table

namespace {

std::string DefaultText(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// A field whose value takes several forms (a file name or a map, a list or a map): free-form for
// the document check (its parser checks it), documented with the section of its map form.
FieldDef Forms(std::string key, const Section& section, std::string doc) {
  FieldDef f = Any(std::move(key), std::move(doc));
  f.section = &section;
  return f;
}

// An integer field that counts something: the count's name is its unit ("samples").
FieldDef Counted(FieldDef f, std::string what) {
  f.unit = std::move(what);
  return f;
}

const char* kInputUnit = "N or N m (the input's)";
const char* kTargets =
    "the parameters perturbed: a list of plant parameter names (plant.parameters.NAME) or a map "
    "{NAME: dotted.config.path}";

}  // namespace

DesignSchema::DesignSchema() {
  const DesignProblem defaults;

  // ---- base and scenarios ------------------------------------------------------------------
  base_file = {
      "base (config file)",
      "The base simulate config read from a file, with overrides.",
      {
          Text("config", "the simulate config file (relative to the problem file)").Required(),
          MapOfValues("set", "dotted config path", Type::kAny, "",
                      "values written into the base, as `--set PATH=VALUE`"),
      }};
  corners = {"scenario.corners",
             "±percent corners of the nominal parameters (the plant's, or the base config's "
             "number at a path).",
             {
                 Any("parameters", kTargets).Required(),
                 Number("percent", "%", "the perturbation").Required().Above(0).Below(100),
                 Text("mode",
                      "all (every one of the 2^n corners, n <= 16) or uniform (all +x % and all "
                      "-x %)")
                     .Default("all"),
             }};
  samples = {
      "scenario.samples",
      "Seeded draws from an identification's estimate and covariance (design/design_scenarios.h).",
      {
          Text("from",
               "an identify report JSON or fitted-parameter YAML (relative to the problem file)")
              .Required(),
          Any("parameters", kTargets).Required(),
          Counted(Integer("count", "number of draws")
                      .Required()
                      .Within(1, static_cast<double>(kMaxDesignScenarios)),
                  "samples"),
          Integer("seed", "random seed").Default("1").AtLeast(0),
          Text("center",
               "fit (draws around the fitted values) or base (the draws' deviations from the fit "
               "added to the base config's values)")
              .Default("fit"),
      }};
  scenario = {
      "scenario (entry)",
      "One scenario (named overrides of the base) or, with corners or samples, a generator of "
      "several (named NAME:... or after their values).",
      {
          Text("name", "scenario name (a generator's: the prefix of its scenarios' names)")
              .Default("s<i>, in a product f<k>_<j>"),
          MapOfValues("set", "dotted config path", Type::kAny, "", "values written into the base"),
          MapOfValues("scale", "dotted config path", Type::kNumber, "",
                      "factors applied to the base's numbers at these paths (every entry of a "
                      "list)"),
          Number("weight", "", "weight in the weighted-mean aggregate (a product multiplies them)")
              .Default("1")
              .Above(0),
          Sub("corners", corners, "generate the ±percent corners (not with samples)"),
          Sub("samples", samples, "generate draws from an identification (not with corners)"),
      }};
  product = {"scenarios (product form)",
             "`scenarios` is a list of scenario entries, or this map: the Cartesian product of "
             "factor lists (the last factor varying fastest; names joined by '/'). At most " +
                 std::to_string(kMaxDesignScenarios) + " scenarios in all.",
             {Forms("product", scenario,
                    "a non-empty list of factors, each a non-empty list of scenario entries")
                  .Required()}};

  // ---- variables --------------------------------------------------------------------------
  variable = {
      "variables (entry)",
      "A decision variable: a number written to config paths of the base (docs/config/"
      "simulate.md); its unit is the paths'.",
      {
          Text("name", "variable name (unique)").Default("the first path"),
          Names("path", "dotted config path, or a list of them, set to the value").Required(),
          Names("complement_path", "dotted config paths set to 1 - value"),
          Number("lower", "the path's", "lower bound (finite; > 0 with scale: log)").Required(),
          Number("upper", "the path's", "upper bound (finite, > lower)").Required(),
          Number("x0", "the path's", "initial value, within [lower, upper]")
              .Default("the base's value at the first path"),
          Text("scale", "linear or log (the optimiser works on log10 of the value)")
              .Default("linear"),
      }};

  // ---- objective ----------------------------------------------------------------------------
  term = {
      "objective.terms (entry)",
      "A tracking-error figure of one plant output, divided by its scale, times its weight.",
      {
          Text("output", "plant output name").Required(),
          Choice("metric", {"max_abs", "mean_abs", "rms", "iae"}, "error figure")
              .Default("max_abs"),
          Choice("over", {"run", "window"}, "the whole run, or objective.window_s").Default("run"),
          Text("at",
               "instants (the control instants) or all (and every integration point between "
               "them)")
              .Default("instants"),
          Number("scale", "the output's (IAE: the output's unit s)", "divides the figure")
              .Default("1")
              .Above(0),
          Number("weight", "", "weight of the term").Default("1").AtLeast(0),
      }};
  effort = {
      "objective.effort",
      "Control effort: + weight x sum_i peak|u_i| / scale_i over the plant inputs.",
      {
          Number("weight", "", "weight of the effort term").Default("0").AtLeast(0),
          Numbers("scale", kInputUnit, "per plant input (or one for all)").Required().Above(0),
      }};
  objective = {
      "objective",
      "Minimised: per scenario the sum of the terms (and the effort), aggregated over the "
      "scenarios.",
      {
          ListOf("terms", term, "the figures summed per scenario").Required(),
          Choice("aggregate", {"worst_case", "weighted_mean"}, "over the scenarios")
              .Default("worst_case"),
          Flag("epigraph",
               "hand the optimiser min t s.t. J_s <= t per scenario (aggregate: worst_case)")
              .Default(defaults.objective.epigraph ? "true" : "false"),
          Numbers("window_s", "s", "[start, end] of the terms with over: window"),
          Sub("effort", effort, "control-effort term"),
          Number("diverged_value", "", "the score of a diverged scenario (finite)")
              .Default(DefaultText(defaults.objective.diverged_value))
              .Above(0),
      }};

  // ---- constraints --------------------------------------------------------------------------
  pole = {
      "constraints.poles (entry)",
      "Frozen-time closed-loop poles of the base with the variables applied (slotine_li and "
      "pd bases; docs/poles.md). At least one of max_abs_rad_s, min_damping, "
      "max_adaptation_fraction or stable.",
      {
          Numbers("at_s", "s", "frozen times").Required(),
          Choice("mode", {"pd", "adaptation-off", "adaptation_off", "adaptive"},
                 "which loop is linearised")
              .Default("adaptive"),
          Flag("plant_without_coulomb", "linearise the plant without its Coulomb friction")
              .Default("false"),
          Flag("include_actuator_states", "include the actuator lag states").Default("true"),
          Flag("design_model_plant", "the controller's model as the plant").Default("false"),
          Number("a_star_fraction", "", "a* = fraction x controller.model_parameters")
              .Default("1")
              .AtLeast(0),
          Number("max_abs_rad_s", "rad/s", "|lambda| <= this (>= 0; 0 = none)").Default("0"),
          Number("min_damping", "", "damping ratio >= this (< 0 = none)").Default("-1").AtMost(1),
          Number("max_adaptation_fraction", "",
                 "largest adaptation-pole |lambda| <= this x the smallest control-pole "
                 "|lambda| (>= 0; 0 = none)")
              .Default("0"),
          Flag("stable", "every non-structural pole has Re < 0").Default("false"),
      }};
  contraction = {"constraints.contraction",
                 "The RFPT families' estimated contraction factor: max |G'_est| <= max_abs in "
                 "every scenario (design/rfpt_design.h).",
                 {
                     Number("max_abs", "", "bound on |G'_est|, in (0, 1]").Required(),
                     Numbers("window_s", "s", "[start, end] with start < end and inside the run")
                         .Default("the whole run")
                         .AtLeast(0),
                 }};
  constraints = {
      "constraints",
      "Feasibility conditions, in every scenario.",
      {
          Flag("all_stable", "every scenario's simulation stays bounded")
              .Default(defaults.constraints.all_stable ? "true" : "false"),
          ListOf("poles", pole, "pole constraints"),
          Numbers("peak_command", kInputUnit,
                  "limit on peak |input| per plant input, or one for all (>= 0; 0 = no limit)"),
          Sub("contraction", contraction, "RFPT contraction-factor bound"),
      }};

  // ---- optimizer ----------------------------------------------------------------------------
  const std::vector<std::string> local = {"bobyqa", "cobyla", "sbplx", "neldermead",
                                          "slsqp",  "mma",    "lbfgs"};
  std::vector<std::string> algorithms = local;
  for (const char* a : {"direct-l", "crs2", "isres", "mlsl", "ipopt"}) algorithms.push_back(a);
  optimizer = {"optimizer",
               "The optimiser (docs/optimizer.md).",
               {Choice("algorithm", algorithms, "optimisation algorithm")
                    .Default(defaults.optimizer.algorithm)}};
  for (auto& f : OptimizerOptionFields(defaults.optimizer))
    optimizer.fields.push_back(std::move(f));
  optimizer.fields.push_back(Choice("local_algorithm", local, "the local optimiser of mlsl")
                                 .Default(defaults.optimizer.local_algorithm));
  optimizer.fields.push_back(
      Number("penalty_weight", "",
             "weight of the constraint violations (the algorithms without native constraints)")
          .Default(DefaultText(defaults.optimizer.penalty_weight))
          .AtLeast(0));
  optimizer.fields.push_back(
      Choice("gradient", {"finite_difference", "exact"},
             "derivatives of the gradient-based algorithms: finite differences, or exact by "
             "forward-mode automatic differentiation where the problem allows")
          .Default("finite_difference"));
  optimizer.fields.push_back(
      Integer("threads", "simulations and pole analyses run in parallel within one batch")
          .Default(DefaultText(defaults.threads))
          .AtLeast(1));

  root = {"design problem",
          "A controller-design problem (docs/design.md).",
          {
              Text("description", "free text"),
              Forms("base", base_file,
                    "the simulate config to design on: a file name (relative to the problem file), "
                    "{config: FILE, set: {PATH: value}} or an inline simulate config (its fields: "
                    "docs/config/simulate.md)")
                  .Required(),
              Forms("scenarios", product, "a list of scenario entries, or {product: [[...], ...]}")
                  .Default("the base alone"),
              ListOf("variables", variable, "the decision variables (at least one)").Required(),
              Sub("objective", objective, "what is minimised").Required(),
              Sub("constraints", constraints, "feasibility conditions"),
              Sub("optimizer", optimizer, "the optimiser's options"),
          }};
}

const DesignSchema& DesignProblemSchema() {
  static const DesignSchema s;
  return s;
}

}  // namespace adaptune
