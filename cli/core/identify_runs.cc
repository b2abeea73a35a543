#include "cli/core/identify_runs.h"

#include <filesystem>
#include <utility>

namespace adaptune {
namespace {

RunSpec GivenRun(const std::string& file, bool validation, const std::string& field) {
  RunSpec r;
  r.file_given = file;
  r.file = ResolveDataPath(file, "", field);
  r.label = std::filesystem::path(file).filename().string();
  r.validation = validation;
  return r;
}

}  // namespace

void SelectRuns(IdentifySpec& spec, const std::vector<std::string>& runs,
                const std::vector<std::string>& validate, const std::string& run_field,
                const std::string& validate_field) {
  if (!runs.empty()) {
    std::vector<RunSpec> kept;
    for (auto& r : spec.runs)
      if (r.validation) kept.push_back(r);
    for (const auto& f : runs) kept.push_back(GivenRun(f, false, run_field));
    spec.runs = std::move(kept);
  }
  for (const auto& f : validate) spec.runs.push_back(GivenRun(f, true, validate_field));
}

}  // namespace adaptune
