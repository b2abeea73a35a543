#include "tests/fuzz/fuzz_targets.h"

#include <stdexcept>
#include <string>
#include <string_view>

#include "data/csv.h"
#include "data/mat_internal.h"
#include "data/sim_config.h"
#include "data/yaml_reader.h"
#include "design/design_problem.h"
#include "identify/identify_spec.h"

namespace adaptune::fuzz {
namespace {

// A YAML input is named as a file in data/examples/, so that the relative paths of the seeds
// (base configs, trajectories, logged runs) resolve to the project's own example files.
const std::string& YamlSource() {
  static const std::string source = std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/fuzz.yaml";
  return source;
}

std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs `read`; the documented rejections return normally (fuzz_targets.h).
template <typename Read>
void Rejections(Read read) {
  try {
    read();
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
}

void SimConfig(const std::uint8_t* data, std::size_t size) {
  Rejections([&] { ParseSimulationConfig(LoadYamlText(Text(data, size), YamlSource(), {})); });
}

void IdentifySpecInput(const std::uint8_t* data, std::size_t size) {
  Rejections([&] { ParseIdentifySpec(LoadYamlText(Text(data, size), YamlSource(), {})); });
}

void DesignProblemInput(const std::uint8_t* data, std::size_t size) {
  Rejections([&] { ParseDesignProblem(LoadYamlText(Text(data, size), YamlSource(), {})); });
}

void Csv(const std::uint8_t* data, std::size_t size) {
  Rejections([&] {
    const LoggedRun run =
        ParseCsv(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv");
    FormatCsv(run);
  });
}

void Mat5(const std::uint8_t* data, std::size_t size) {
  Rejections([&] {
    mat_internal::Assemble("fuzz.mat", mat_internal::ReadMat5("fuzz.mat", data, size, {}));
  });
}

}  // namespace

const std::vector<Target>& Targets() {
  static const std::vector<Target> targets = {{"sim_config", SimConfig, true},
                                              {"identify_spec", IdentifySpecInput, true},
                                              {"design_problem", DesignProblemInput, true},
                                              {"csv", Csv, false},
                                              {"mat5", Mat5, false}};
  return targets;
}

const Target* FindTarget(const std::string& name) {
  for (const Target& t : Targets())
    if (name == t.name) return &t;
  return nullptr;
}

}  // namespace adaptune::fuzz
