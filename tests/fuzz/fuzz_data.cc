// The entry function of the simulate config reader (fuzz_targets.h).
#include "data/sim_config.h"
#include "data/yaml_reader.h"
#include "tests/fuzz/fuzz_common.h"
#include "tests/fuzz/fuzz_targets.h"

namespace adaptune::fuzz {

void FuzzSimConfig(const std::uint8_t* data, std::size_t size) {
  Rejections([&] { ParseSimulationConfig(LoadYamlText(Text(data, size), YamlSource(), {})); });
}

}  // namespace adaptune::fuzz
