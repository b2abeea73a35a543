// The design problem schema (design/design_problem_schema.h): every shipped problem passes it,
// the documented defaults are the parser's (and writing them out changes nothing), bad values get
// the schema's message with file, line and path, and the JSON Schema's properties are exactly the
// keys the reader accepts.
#include "design/design_problem_schema.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "data/yaml_reader.h"
#include "design/design_problem.h"

namespace adaptune {
namespace {

std::string Examples() { return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/"; }

// A small problem on the W1 base: one variable, one term, one pole constraint; `extra` is
// appended (a section given twice is an error, so the sections named in `extra` are left out).
std::string Problem(const std::string& objective = "{terms: [{output: r}]}",
                    const std::string& constraints = "{poles: [{at_s: [0.1], stable: true}]}",
                    const std::string& optimizer = "{algorithm: cobyla}") {
  return "base: " + Examples() +
         "w1_rt_sim.yaml\n"
         "variables: [{name: g, path: controller.gamma_inv.3, lower: 1, upper: 1000, x0: 500}]\n"
         "objective: " +
         objective + "\nconstraints: " + constraints + "\noptimizer: " + optimizer + "\n";
}

DesignProblem FromText(const std::string& text) {
  return ParseDesignProblem(LoadYamlText(text, "problem.yaml", {}));
}

std::string Error(const std::string& text) {
  try {
    FromText(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

// The schema's scenario entries of a problem document (a list, or the factors of a product).
std::vector<Field> ScenarioEntries(const Field& root) {
  std::vector<Field> out;
  const Field f = root["scenarios"];
  if (f.IsSequence()) {
    for (std::size_t i = 0; i < f.Size(); ++i) out.push_back(f.At(i));
  } else if (f.IsMap()) {
    const Field p = f["product"];
    for (std::size_t k = 0; k < p.Size(); ++k)
      for (std::size_t j = 0; j < p.At(k).Size(); ++j) out.push_back(p.At(k).At(j));
  }
  return out;
}

TEST(DesignSchema, AcceptsEveryShippedDesignProblem) {
  const DesignSchema& s = DesignProblemSchema();
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(Examples())) {
    if (entry.path().extension() != ".yaml") continue;
    const Field root = LoadYamlFile(entry.path().string(), {});
    if (!root.IsMap() || !root["variables"].IsDefined() || !root["objective"].IsDefined()) continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(schema::Validate(root, s.root));
    for (const Field& e : ScenarioEntries(root)) EXPECT_NO_THROW(schema::Validate(e, s.scenario));
    if (root["scenarios"].IsMap()) {
      EXPECT_NO_THROW(schema::Validate(root["scenarios"], s.product));
    }
    if (root["base"].IsMap() && root["base"]["config"].IsDefined()) {
      EXPECT_NO_THROW(schema::Validate(root["base"], s.base_file));
    }
    ++checked;
  }
  EXPECT_GE(checked, 9);
}

double Def(const schema::Section& sec, const std::string& key) {
  const schema::FieldDef* f = sec.Find(key);
  EXPECT_NE(f, nullptr) << key;
  return f ? std::stod(f->default_text) : 0.0;
}

// The documented defaults are the values the parser gives a field it is not given.
TEST(DesignSchema, DocumentedDefaultsAreTheParsersDefaults) {
  const DesignSchema& s = DesignProblemSchema();
  const DesignProblem p = FromText(Problem("{terms: [{output: r}]}",
                                           "{poles: [{at_s: [0.1], "
                                           "stable: true}]}",
                                           "{}"));
  const OptimizerOptions& o = p.optimizer;
  EXPECT_EQ(s.optimizer.Find("algorithm")->default_text, o.algorithm);
  EXPECT_EQ(s.optimizer.Find("local_algorithm")->default_text, o.local_algorithm);
  EXPECT_EQ(Def(s.optimizer, "max_evaluations"), o.max_evaluations);
  EXPECT_EQ(Def(s.optimizer, "max_time_s"), o.max_time_s);
  EXPECT_EQ(Def(s.optimizer, "x_tol_rel"), o.x_tol_rel);
  EXPECT_EQ(Def(s.optimizer, "f_tol_rel"), o.f_tol_rel);
  EXPECT_EQ(Def(s.optimizer, "num_starts"), o.num_starts);
  EXPECT_EQ(Def(s.optimizer, "seed"), static_cast<double>(o.seed));
  EXPECT_EQ(Def(s.optimizer, "constraint_tol"), o.constraint_tol);
  EXPECT_EQ(Def(s.optimizer, "fd_step_rel"), o.fd_step_rel);
  EXPECT_EQ(Def(s.optimizer, "penalty_weight"), o.penalty_weight);
  EXPECT_EQ(Def(s.optimizer, "threads"), p.threads);
  EXPECT_EQ(s.optimizer.Find("gradient")->default_text, "finite_difference");
  EXPECT_EQ(p.gradient, GradientMode::kFiniteDifference);
  EXPECT_EQ(Def(s.objective, "diverged_value"), p.objective.diverged_value);
  EXPECT_EQ(s.objective.Find("aggregate")->default_text, "worst_case");
  EXPECT_TRUE(p.objective.worst_case);
  ASSERT_EQ(p.objective.terms.size(), 1u);
  const ObjectiveTerm& t = p.objective.terms[0];
  EXPECT_EQ(s.term.Find("metric")->default_text, MetricName(t.metric));
  EXPECT_EQ(Def(s.term, "scale"), t.scale);
  EXPECT_EQ(Def(s.term, "weight"), t.weight);
  EXPECT_FALSE(t.over_window);
  EXPECT_FALSE(t.inter_sample);
  ASSERT_EQ(p.constraints.poles.size(), 1u);
  const PoleConstraint& pc = p.constraints.poles[0];
  EXPECT_EQ(Def(s.pole, "a_star_fraction"), pc.a_star_fraction);
  EXPECT_EQ(Def(s.pole, "max_abs_rad_s"), pc.max_abs_rad_s);
  EXPECT_EQ(Def(s.pole, "min_damping"), pc.min_damping);
  EXPECT_EQ(Def(s.pole, "max_adaptation_fraction"), pc.max_adaptation_fraction);
  EXPECT_EQ(s.pole.Find("include_actuator_states")->default_text,
            pc.options.include_actuator_states ? "true" : "false");
  EXPECT_EQ(s.constraints.Find("all_stable")->default_text,
            p.constraints.all_stable ? "true" : "false");
  EXPECT_EQ(p.scenarios.size(), 1u);  // "the base alone"
}

// Every optimizer field written out with its documented default reads as the field left out: the
// reader accepts every declared key, and the declared defaults are the ones it applies.
TEST(DesignSchema, WritingOutTheDocumentedDefaultsChangesNothing) {
  const DesignSchema& s = DesignProblemSchema();
  std::string written = "{";
  for (const schema::FieldDef& f : s.optimizer.fields) {
    ASSERT_FALSE(f.default_text.empty()) << f.key;
    written += (written.size() > 1 ? ", " : "") + f.key + ": " + f.default_text;
  }
  written += "}";
  const DesignProblem given = FromText(Problem("{terms: [{output: r}]}", "{}", written));
  const DesignProblem absent = FromText(Problem("{terms: [{output: r}]}", "{}", "{}"));
  EXPECT_EQ(given.optimizer.algorithm, absent.optimizer.algorithm);
  EXPECT_EQ(given.optimizer.local_algorithm, absent.optimizer.local_algorithm);
  EXPECT_EQ(given.optimizer.max_evaluations, absent.optimizer.max_evaluations);
  EXPECT_EQ(given.optimizer.max_time_s, absent.optimizer.max_time_s);
  EXPECT_EQ(given.optimizer.x_tol_rel, absent.optimizer.x_tol_rel);
  EXPECT_EQ(given.optimizer.f_tol_rel, absent.optimizer.f_tol_rel);
  EXPECT_EQ(given.optimizer.num_starts, absent.optimizer.num_starts);
  EXPECT_EQ(given.optimizer.seed, absent.optimizer.seed);
  EXPECT_EQ(given.optimizer.constraint_tol, absent.optimizer.constraint_tol);
  EXPECT_EQ(given.optimizer.fd_step_rel, absent.optimizer.fd_step_rel);
  EXPECT_EQ(given.optimizer.fd_central, absent.optimizer.fd_central);
  EXPECT_EQ(given.optimizer.penalty_weight, absent.optimizer.penalty_weight);
  EXPECT_EQ(given.gradient, absent.gradient);
  EXPECT_EQ(given.threads, absent.threads);
}

TEST(DesignSchema, BadValuesGetTheSchemasMessage) {
  EXPECT_EQ(Error(Problem("{terms: [{output: r}]}", "{}", "{threads: 0}")),
            "problem.yaml:5:22: optimizer.threads = 0; expected >= 1");
  EXPECT_EQ(Error(Problem("{terms: [{output: r, scale: -1}]}")),
            "problem.yaml:3:40: objective.terms[0].scale = -1; expected > 0 the output's (IAE: "
            "the output's unit s)");
  EXPECT_EQ(Error(Problem("{terms: [{output: r, metric: rmse}]}")),
            "problem.yaml:3:41: objective.terms[0].metric = rmse; expected one of max_abs, "
            "mean_abs, rms, iae");
  EXPECT_EQ(Error(Problem("{terms: [{output: r}], effort: {scale: [1, 0]}}")),
            "problem.yaml:3:55: objective.effort.scale[1] = 0; expected > 0 N or N m (the "
            "input's)");
  EXPECT_EQ(Error(Problem("{terms: [{output: r}]}", "{poles: [{at_s: 1, min_damping: 2}]}")),
            "problem.yaml:4:46: constraints.poles[0].min_damping = 2; expected <= 1");
  EXPECT_EQ(Error(Problem("{terms: [{output: r}]}", "{}", "{algorithm: newton}")),
            "problem.yaml:5:24: optimizer.algorithm = newton; expected one of bobyqa, cobyla, "
            "sbplx, neldermead, slsqp, mma, lbfgs, direct-l, crs2, isres, mlsl, ipopt");
  // A scenario entry in a product factor: checked against the entry's schema, with its path.
  const std::string e =
      Error("scenarios: {product: [[{name: a}, {name: b, wieght: 2}]]}\n" + Problem());
  EXPECT_NE(e.find("problem.yaml:1:45: unknown field scenarios.product[0][1].wieght"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("did you mean weight?"), std::string::npos) << e;
  EXPECT_NE(Error("scenarios: [{name: a, weight: 0}]\n" + Problem())
                .find("problem.yaml:1:31: scenarios[0].weight = 0; expected > 0"),
            std::string::npos);
  EXPECT_NE(Error("scenarios: [{corners: {parameters: [P1], percent: 5, count: 3}}]\n" + Problem())
                .find("unknown field scenarios[0].corners.count"),
            std::string::npos);
}

// One JSON Schema definition per section reached by a map, list or field; its properties are
// the keys the reader accepts.
TEST(DesignSchema, JsonSchemaPropertiesAreTheAcceptedKeys) {
  const DesignSchema& s = DesignProblemSchema();
  const nlohmann::json j = nlohmann::json::parse(schema::JsonSchema(s.root, "id", "title"));
  std::map<std::string, nlohmann::json> by_title;
  for (const auto& [name, def] : j["definitions"].items()) by_title[def["title"]] = def;
  auto keys = [](const nlohmann::json& object) {
    std::set<std::string> k;
    for (const auto& [key, value] : object["properties"].items()) k.insert(key);
    return k;
  };
  for (const schema::Section* sec : {&s.root, &s.variable, &s.objective, &s.term, &s.effort,
                                     &s.constraints, &s.pole, &s.contraction, &s.optimizer}) {
    ASSERT_TRUE(by_title.count(sec->title)) << sec->title;
    EXPECT_EQ(keys(by_title[sec->title]), sec->Keys()) << sec->title;
  }
  const auto& evals = by_title["optimizer"]["properties"]["max_evaluations"];
  EXPECT_EQ(evals["minimum"], 1);
  EXPECT_EQ(evals["default"], 200);
  EXPECT_EQ(by_title["constraints.contraction"]["required"], nlohmann::json::array({"max_abs"}));
  std::function<void(const nlohmann::json&)> walk = [&](const nlohmann::json& n) {
    if (n.is_object()) {
      if (n.contains("$ref")) {
        const std::string ref = n["$ref"];
        ASSERT_EQ(ref.rfind("#/definitions/", 0), 0u);
        EXPECT_TRUE(j["definitions"].contains(ref.substr(14))) << ref;
      }
      for (const auto& [k, v] : n.items()) walk(v);
    } else if (n.is_array()) {
      for (const auto& v : n) walk(v);
    }
  };
  walk(j);
}

}  // namespace
}  // namespace adaptune
