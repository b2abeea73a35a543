// The entry function of the identify spec reader (fuzz_targets.h).
#include "data/yaml_reader.h"
#include "identify/identify_spec.h"
#include "tests/fuzz/fuzz_common.h"
#include "tests/fuzz/fuzz_targets.h"

namespace adaptune::fuzz {

void FuzzIdentifySpec(const std::uint8_t* data, std::size_t size) {
  Rejections([&] { ParseIdentifySpec(LoadYamlText(Text(data, size), YamlSource(), {})); });
}

}  // namespace adaptune::fuzz
