// A libFuzzer program for one target of fuzz_targets.h, named by ADAPTUNE_FUZZ_TARGET at compile
// time (tests/fuzz/CMakeLists.txt builds one program per target).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const adaptune::fuzz::Target* target = [] {
    const adaptune::fuzz::Target* t = adaptune::fuzz::FindTarget(ADAPTUNE_FUZZ_TARGET);
    if (!t) {
      std::fprintf(stderr, "no fuzz target %s\n", ADAPTUNE_FUZZ_TARGET);
      std::abort();
    }
    return t;
  }();
  target->entry(data, size);
  return 0;
}
