// The entry functions of the logged-run readers, CSV and the own MAT 5 codec (fuzz_targets.h).
#include <string_view>

#include "data/csv.h"
#include "data/mat_internal.h"
#include "tests/fuzz/fuzz_common.h"
#include "tests/fuzz/fuzz_targets.h"

namespace adaptune::fuzz {

void FuzzCsv(const std::uint8_t* data, std::size_t size) {
  Rejections([&] {
    const LoggedRun run =
        ParseCsv(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv");
    FormatCsv(run);
  });
}

void FuzzMat5(const std::uint8_t* data, std::size_t size) {
  Rejections([&] {
    mat_internal::Assemble("fuzz.mat", mat_internal::ReadMat5("fuzz.mat", data, size, {}));
  });
}

}  // namespace adaptune::fuzz
