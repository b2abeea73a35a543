// The entry function of the design problem reader (fuzz_targets.h).
#include "data/yaml_reader.h"
#include "design/design_problem.h"
#include "tests/fuzz/fuzz_common.h"
#include "tests/fuzz/fuzz_targets.h"

namespace adaptune::fuzz {

void FuzzDesignProblem(const std::uint8_t* data, std::size_t size) {
  Rejections([&] { ParseDesignProblem(LoadYamlText(Text(data, size), YamlSource(), {})); });
}

}  // namespace adaptune::fuzz
