// A libFuzzer program for one entry function of fuzz_targets.h, named by ADAPTUNE_FUZZ_ENTRY at
// compile time (tests/fuzz/CMakeLists.txt builds one program per target).
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  adaptune::fuzz::ADAPTUNE_FUZZ_ENTRY(data, size);
  return 0;
}
