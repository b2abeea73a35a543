// The schemas of the configuration files adaptune reads (data/config_schema.h), by the name of
// the subcommand that reads them: the registry behind `adaptune schema NAME` and the generated
// reference pages docs/config/NAME.md.
#pragma once

#include <string>
#include <vector>

#include "data/config_schema.h"

namespace adaptune {

struct ConfigSchemaEntry {
  std::string name;   // "simulate": the subcommand whose file it describes
  std::string title;  // page and JSON Schema title
  std::string intro;  // the page's first paragraph
  const schema::Section* root = nullptr;
};

// Every registered schema, in a fixed order.
const std::vector<ConfigSchemaEntry>& ConfigSchemas();
// The entry named `name`; std::invalid_argument listing the names when there is none.
const ConfigSchemaEntry& FindConfigSchema(const std::string& name);

// The reference page (Markdown) and the JSON Schema of one entry.
std::string ConfigSchemaMarkdown(const ConfigSchemaEntry& entry);
std::string ConfigSchemaJson(const ConfigSchemaEntry& entry);

}  // namespace adaptune
