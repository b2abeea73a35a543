#include "cli/schema.h"

#include "cli/app.h"
#include "cli/checks.h"
#include "cli/core/config_schemas.h"
#include "data/atomic_write.h"

namespace adaptune::cli {

void SetupSchema(CLI::App& app, SchemaOptions& o) {
  std::vector<std::string> names;
  for (const auto& e : ConfigSchemas()) names.push_back(e.name);
  app.add_option("name", o.name, "the config file whose schema to print")
      ->required()
      ->check(CLI::IsMember(names));
  app.add_option("--format", o.format,
                 "json: a JSON Schema (draft-07) for editors; markdown: the reference page")
      ->check(CLI::IsMember({"json", "markdown"}));
  app.add_option("-o,--output", o.output, "write to FILE instead of standard output");
  app.footer(
      "Example: adaptune schema simulate -o simulate.schema.json\n"
      "  then, in VS Code with the YAML extension, start a config with\n"
      "  # yaml-language-server: $schema=simulate.schema.json");
}

int RunSchema(const SchemaOptions& o, std::ostream& out, std::ostream&) {
  const ConfigSchemaEntry& entry = FindConfigSchema(o.name);
  const std::string text =
      o.format == "markdown" ? ConfigSchemaMarkdown(entry) : ConfigSchemaJson(entry);
  if (o.output.empty()) {
    out << text;
    return kExitOk;
  }
  CheckOutputPath("--output", o.output);
  AtomicWriteText(o.output, text);
  return kExitOk;
}

}  // namespace adaptune::cli
