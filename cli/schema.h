// `adaptune schema NAME [--format json|markdown] [-o FILE]`: the schema of a config file as a
// JSON Schema (for editors' YAML language servers) or as the reference page (docs/config/).
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

namespace adaptune::cli {

struct SchemaOptions {
  std::string name;             // simulate, identify, design, pipeline
  std::string format = "json";  // json or markdown
  std::string output;           // -o: file (default: standard output)
};

void SetupSchema(CLI::App& app, SchemaOptions& options);
int RunSchema(const SchemaOptions& options, std::ostream& out, std::ostream& err);

}  // namespace adaptune::cli
