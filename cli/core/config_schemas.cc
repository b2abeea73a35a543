#include "cli/core/config_schemas.h"

#include <stdexcept>

#include "cli/core/pipeline_schema.h"
#include "data/sim_config_schema.h"
#include "design/design_problem_schema.h"
#include "identify/identify_spec_schema.h"

namespace adaptune {

const std::vector<ConfigSchemaEntry>& ConfigSchemas() {
  static const std::vector<ConfigSchemaEntry> entries = {
      {"simulate", "adaptune simulate config",
       "The fields of a `simulate` config file, generated from the schema the reader checks "
       "every file against (`adaptune schema simulate --format markdown`; do not edit by hand). "
       "docs/config.md explains the sections with examples.",
       &SimulateConfigSchema().root},
      {"identify", "adaptune identify spec",
       "The fields of an `identify` spec file, generated from the schema the reader checks every "
       "spec against (`adaptune schema identify --format markdown`; do not edit by hand). "
       "docs/identify.md explains the methods and the sections with examples.",
       &IdentifySpecSchema().root},
      {"design", "adaptune design problem",
       "The fields of a design problem file (`adaptune design PROBLEM.yaml`), generated from the "
       "schema the reader checks every problem against (`adaptune schema design --format "
       "markdown`; do not edit by hand). The base simulate config has the fields of "
       "[simulate.md](simulate.md). docs/design.md explains the problem with examples.",
       &DesignProblemSchema().root},
      {"pipeline", "adaptune pipeline file",
       "The fields of a pipeline file (`adaptune pipeline PIPELINE.yaml`), generated from the "
       "schema the reader checks every file against (`adaptune schema pipeline --format "
       "markdown`; do not edit by hand). Each step's input file has its own schema "
       "([simulate.md](simulate.md), [design.md](design.md)). docs/pipeline.md explains the "
       "steps with an example.",
       &PipelineFileSchema().root},
  };
  return entries;
}

const ConfigSchemaEntry& FindConfigSchema(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& e : ConfigSchemas()) {
    if (e.name == name) return e;
    names.push_back(e.name);
  }
  throw std::invalid_argument("schema " + name + ": unknown; expected " +
                              schema::ChoiceList(names));
}

std::string ConfigSchemaMarkdown(const ConfigSchemaEntry& entry) {
  return schema::Markdown(*entry.root, entry.title, entry.intro);
}

std::string ConfigSchemaJson(const ConfigSchemaEntry& entry) {
  return schema::JsonSchema(*entry.root, "https://adaptune.invalid/schema/" + entry.name + ".json",
                            entry.title);
}

}  // namespace adaptune
