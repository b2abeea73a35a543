// The declarative config schema (data/config_schema.h): a small schema checks types, ranges,
// choices, unknown keys and variants with the documented messages; the simulate schema accepts
// every shipped simulate example and documents the parser's defaults; the JSON Schema is valid
// JSON whose properties are exactly the keys the reader accepts.
#include "data/config_schema.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "data/sim_config.h"
#include "data/sim_config_schema.h"

namespace adaptune::schema {
namespace {

struct Toy {
  Section leaf{"leaf", "", {Number("gain", "1/s", "a gain").Above(0), Flag("on", "switch")}};
  Section circle{"shape (kind: circle)", "", {Number("radius", "m", "radius").AtLeast(0)}};
  Section square{"shape (kind: square)", "", {Number("side", "m", "side").AtLeast(0)}};
  Section shape{"shape", "",       {Choice("kind", {"circle", "square"}, "kind")},
                "kind",  "circle", {{"circle", &circle}, {"square", &square}}};
  Section root{
      "toy",
      "",
      {Integer("count", "how many").AtLeast(1), Numbers("levels", "N", "levels").Within(0, 10),
       Choice("method", {"rk4", "euler"}, "method"), Sub("leaf", leaf, "a leaf"),
       MapOf("per_axis", "axis name", leaf, "per axis"), Sub("shape", shape, "shape"),
       ListOf("items", leaf, "items")}};
};

std::string Error(const std::string& yaml) {
  static const Toy toy;
  try {
    Validate(LoadYamlText(yaml, "toy.yaml", {}), toy.root);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigSchema, AcceptsAWellFormedDocument) {
  EXPECT_EQ(Error("count: 3\nlevels: [0, 10]\nmethod: rk4\nleaf: {gain: 2, on: true}\n"
                  "per_axis: {x: {gain: 1}}\nshape: {kind: square, side: 1}\nitems: [{gain: 1}]\n"),
            "");
  EXPECT_EQ(Error("shape: {radius: 2}\n"), "");  // the default variant
}

TEST(ConfigSchema, TypesRangesAndChoicesNameTheFieldAndTheRule) {
  EXPECT_EQ(Error("count: 0\n"), "toy.yaml:1:8: count = 0; expected >= 1");
  EXPECT_EQ(Error("count: 1.5\n"), "toy.yaml:1:8: count = 1.5; expected a whole number");
  EXPECT_EQ(Error("levels: [1, 11]\n"), "toy.yaml:1:13: levels[1] = 11; expected within [0, 10] N");
  EXPECT_EQ(Error("method: rk5\n"), "toy.yaml:1:9: method = rk5; expected one of rk4, euler");
  EXPECT_EQ(Error("leaf: {gain: nan}\n"),
            "toy.yaml:1:14: leaf.gain = nan; expected a number (not NaN)");
  EXPECT_EQ(Error("leaf: {gain: 0}\n"), "toy.yaml:1:14: leaf.gain = 0; expected > 0 1/s");
  EXPECT_EQ(Error("per_axis: {x: {gain: -1}}\n"),
            "toy.yaml:1:22: per_axis.x.gain = -1; expected > 0 1/s");
  EXPECT_EQ(Error("items: [{on: maybe}]\n"),
            "toy.yaml:1:14: items[0].on = maybe; expected true or false");
  EXPECT_EQ(Error("items: 3\n"), "toy.yaml:1:8: items = 3; expected a list of maps (leaf)");
}

TEST(ConfigSchema, UnknownKeysAndVariants) {
  EXPECT_EQ(Error("leaf: {gian: 1}\n"),
            "toy.yaml:1:8: unknown field leaf.gian; known fields of leaf: gain, on; did you mean "
            "gain?");
  EXPECT_EQ(Error("shape: {kind: square, radius: 1}\n"),
            "toy.yaml:1:31: shape.radius: belongs to kind circle, not square");
  EXPECT_EQ(Error("shape: {kind: hexagon}\n"),
            "toy.yaml:1:15: shape.kind = hexagon; expected one of circle, square");
}

TEST(ConfigSchema, RangeText) {
  Range r;
  EXPECT_EQ(r.Text("s"), "a number");
  r.min = 0;
  r.min_open = true;
  EXPECT_EQ(r.Text("s"), "> 0 s");
  EXPECT_FALSE(r.Contains(0));
  EXPECT_TRUE(r.Contains(1e-300));
  r.max = 1;
  EXPECT_EQ(r.Text(""), "within (0, 1]");
  EXPECT_FALSE(r.Contains(std::nan("")));
}

// Every shipped simulate config passes the schema (the schema knows every field they use).
TEST(SimulateSchema, AcceptsEveryShippedSimulateExample) {
  int checked = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples")) {
    if (entry.path().extension() != ".yaml") continue;
    const Field root = LoadYamlFile(entry.path().string(), {});
    if (!root.IsMap() || !root["plant"].IsDefined() || !root["controller"].IsDefined()) continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(Validate(root, SimulateConfigSchema().root));
    ++checked;
  }
  EXPECT_GE(checked, 40);
}

// The documented defaults of the run options are the parser's.
TEST(SimulateSchema, DocumentedDefaultsAreTheParsersDefaults) {
  const SimulationConfig c = ParseSimulationConfig(
      LoadYamlFile(std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/w1_rt_sim.yaml",
                   {"integrator={}", "divergence={}", "seed=~", "log={}"}));
  const SimulateSchema& s = SimulateConfigSchema();
  auto def = [](const Section& sec, const std::string& key) {
    return std::stod(sec.Find(key)->default_text);
  };
  EXPECT_EQ(def(s.integrator, "substeps"), c.options.substeps);
  EXPECT_EQ(def(s.integrator, "rel_tol"), c.options.rel_tol);
  EXPECT_EQ(def(s.integrator, "abs_tol"), c.options.abs_tol);
  EXPECT_EQ(def(s.divergence, "error_bound"), c.options.error_bound);
  EXPECT_EQ(def(s.divergence, "state_bound"), c.options.state_bound);
  EXPECT_EQ(def(s.root, "seed"), static_cast<double>(c.options.seed));
  EXPECT_EQ(def(s.log, "every"), c.options.log_every);
  EXPECT_EQ(s.integrator.Find("method")->default_text, "rk4");
}

// The JSON Schema: valid JSON, one definition per section, and each object's properties are
// exactly the keys the reader accepts for that section (and variant).
TEST(SimulateSchema, JsonSchemaPropertiesAreTheAcceptedKeys) {
  const SimulateSchema& s = SimulateConfigSchema();
  const nlohmann::json j = nlohmann::json::parse(JsonSchema(s.root, "id", "title"));
  EXPECT_EQ(j["$schema"], "http://json-schema.org/draft-07/schema#");
  const auto& defs = j["definitions"];
  auto keys = [](const nlohmann::json& object) {
    std::set<std::string> k;
    for (auto it = object["properties"].begin(); it != object["properties"].end(); ++it)
      k.insert(it.key());
    return k;
  };
  EXPECT_EQ(keys(defs["integrator"]), s.integrator.Keys());
  EXPECT_EQ(defs["integrator"]["properties"]["substeps"]["minimum"], 1);
  EXPECT_EQ(defs["integrator"]["properties"]["substeps"]["default"], 10);
  // A section with variants: one branch per variant, its keys the variant's.
  const auto& branches = defs["controller"]["oneOf"];
  ASSERT_EQ(branches.size(), s.controller.variants.size());
  for (std::size_t i = 0; i < branches.size(); ++i) {
    const std::string name = s.controller.variants[i].first;
    EXPECT_EQ(branches[i]["properties"]["type"]["const"], name);
    EXPECT_EQ(keys(branches[i]), s.controller.Keys(name)) << name;
  }
  // Every $ref resolves.
  std::function<void(const nlohmann::json&)> walk = [&](const nlohmann::json& n) {
    if (n.is_object()) {
      if (n.contains("$ref")) {
        const std::string ref = n["$ref"];
        ASSERT_EQ(ref.rfind("#/definitions/", 0), 0u);
        EXPECT_TRUE(defs.contains(ref.substr(14))) << ref;
      }
      if (n.contains("required")) {  // draft-07: unique entries
        const std::vector<std::string> req = n["required"];
        EXPECT_EQ(std::set<std::string>(req.begin(), req.end()).size(), req.size()) << n.dump();
      }
      for (const auto& [k, v] : n.items()) walk(v);
    } else if (n.is_array()) {
      for (const auto& v : n) walk(v);
    }
  };
  walk(j);
}

}  // namespace
}  // namespace adaptune::schema
