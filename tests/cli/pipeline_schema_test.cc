// The pipeline file schema (cli/core/pipeline_schema.h): every shipped pipeline file passes it,
// and the JSON Schema's properties of each step are exactly the keys the reader accepts.
#include "cli/core/pipeline_schema.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "data/yaml_reader.h"

namespace adaptune {
namespace {

TEST(PipelineSchema, AcceptsEveryShippedPipelineFile) {
  const PipelineSchema& s = PipelineFileSchema();
  int checked = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples")) {
    if (entry.path().extension() != ".yaml") continue;
    if (entry.path().filename().string().rfind("pipeline_", 0) != 0) continue;
    const Field root = LoadYamlFile(entry.path().string(), {});
    bool has_step = false;
    for (const char* step : {"simulate", "identify", "design", "emit", "poles"})
      has_step = has_step || (root.IsMap() && root[step].IsDefined());
    if (!has_step) continue;  // (pipeline_*_expected.yaml: expected parameters)
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(schema::Validate(root, s.root));
    ++checked;
  }
  EXPECT_GE(checked, 1);
}

TEST(PipelineSchema, JsonSchemaPropertiesAreTheAcceptedKeys) {
  const PipelineSchema& s = PipelineFileSchema();
  const nlohmann::json j = nlohmann::json::parse(schema::JsonSchema(s.root, "id", "title"));
  std::map<std::string, nlohmann::json> by_title;
  for (const auto& [name, def] : j["definitions"].items()) by_title[def["title"]] = def;
  auto keys = [](const nlohmann::json& object) {
    std::set<std::string> k;
    for (const auto& [key, value] : object["properties"].items()) k.insert(key);
    return k;
  };
  for (const schema::Section* sec :
       {&s.root, &s.simulate, &s.identify, &s.design, &s.emit, &s.poles}) {
    ASSERT_TRUE(by_title.count(sec->title)) << sec->title;
    EXPECT_EQ(keys(by_title[sec->title]), sec->Keys()) << sec->title;
  }
  EXPECT_EQ(by_title["poles"]["properties"]["at_s"]["anyOf"][0]["minimum"], 0);
  EXPECT_EQ(by_title["emit"]["properties"]["formats"]["anyOf"][0]["enum"],
            nlohmann::json::array({"yaml", "ros2_control", "header"}));
  EXPECT_EQ(by_title["simulate"]["required"], nlohmann::json::array({"config"}));
}

}  // namespace
}  // namespace adaptune
