// `adaptune schema` (cli/schema.h): JSON Schema and reference page of each registered config,
// the checked-in reference pages are current, bad names and outputs exit 2 without a file.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/core/config_schemas.h"
#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

TEST(SchemaCli, PrintsAJsonSchemaPerConfig) {
  for (const auto& entry : ConfigSchemas()) {
    const CliResult r = RunCli({"schema", entry.name});
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["title"], entry.title);
    EXPECT_FALSE(j["definitions"].empty());
  }
}

// docs/config/NAME.md is generated (`scripts/gen-config-docs.sh`): a changed schema without the
// regenerated page fails here.
TEST(SchemaCli, CheckedInReferencePagesAreCurrent) {
  for (const auto& entry : ConfigSchemas()) {
    const std::string path =
        std::string(ADAPTUNE_SOURCE_DIR) + "/docs/config/" + entry.name + ".md";
    EXPECT_EQ(ReadText(path), ConfigSchemaMarkdown(entry))
        << path << " is stale: run scripts/gen-config-docs.sh";
  }
}

TEST(SchemaCli, WritesTheFileAtomically) {
  const auto dir = TestDir();
  const std::string out = (dir / "simulate.md").string();
  const CliResult r = RunCli({"schema", "simulate", "--format", "markdown", "-o", out});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ReadText(out), ConfigSchemaMarkdown(FindConfigSchema("simulate")));
}

TEST(SchemaCli, BadNameOrOutputExitsTwoWithoutAFile) {
  CliResult r = RunCli({"schema", "simulat"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("simulat"), std::string::npos) << r.err;
  const auto dir = TestDir();
  const std::string out = (dir / "missing" / "s.json").string();
  r = RunCli({"schema", "simulate", "-o", out});
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace adaptune::cli::testing
