#include "cli/core/config_schemas.h"

#include <stdexcept>

#include "data/sim_config_schema.h"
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
