// Replays every seed input (tests/fuzz/corpus/<target>/) and every input a fuzzer once crashed
// on (tests/fuzz/regressions/<target>/) through the same entry function as the libFuzzer
// program, in the ordinary build: each must be read or refused as documented (fuzz_targets.h),
// without another exception; under ADAPTUNE_SANITIZE also without a sanitizer report.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_targets.h"

namespace adaptune::fuzz {
namespace {

const std::filesystem::path kFuzzDir = std::filesystem::path(ADAPTUNE_SOURCE_DIR) / "tests/fuzz";

// The regular files in `dir` (none when it does not exist) whose extension is `ext` (any when
// empty), appended to `files`.
void AddFiles(const std::filesystem::path& dir, const std::string& ext,
              std::vector<std::filesystem::path>* files) {
  if (!std::filesystem::is_directory(dir)) return;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && (ext.empty() || e.path().extension() == ext))
      files->push_back(e.path());
}

std::vector<std::filesystem::path> Seeds(const Target& target) {
  std::vector<std::filesystem::path> files;
  AddFiles(kFuzzDir / "corpus" / target.name, "", &files);
  if (target.example_seeds)
    AddFiles(std::filesystem::path(ADAPTUNE_SOURCE_DIR) / "data/examples", ".yaml", &files);
  return files;
}

std::vector<std::filesystem::path> Regressions(const Target& target) {
  std::vector<std::filesystem::path> files;
  AddFiles(kFuzzDir / "regressions" / target.name, "", &files);
  return files;
}

std::vector<std::uint8_t> Bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

class Replay : public ::testing::TestWithParam<Target> {};

// Each target has seeds: the project's examples or small files in tests/fuzz/corpus/<target>/.
TEST_P(Replay, SeedsAreReadOrRefusedAsDocumented) {
  const std::vector<std::filesystem::path> seeds = Seeds(GetParam());
  ASSERT_FALSE(seeds.empty()) << "no seeds for " << GetParam().name;
  for (const auto& f : seeds) {
    SCOPED_TRACE(f.string());
    const std::vector<std::uint8_t> bytes = Bytes(f);
    EXPECT_NO_THROW(GetParam().entry(bytes.data(), bytes.size()));
  }
}

TEST_P(Replay, RegressionInputsAreReadOrRefusedAsDocumented) {
  for (const auto& f : Regressions(GetParam())) {
    SCOPED_TRACE(f.string());
    const std::vector<std::uint8_t> bytes = Bytes(f);
    EXPECT_NO_THROW(GetParam().entry(bytes.data(), bytes.size()));
  }
}

INSTANTIATE_TEST_SUITE_P(Fuzz, Replay, ::testing::ValuesIn(Targets()),
                         [](const ::testing::TestParamInfo<Target>& p) {
                           return std::string(p.param.name);
                         });

}  // namespace
}  // namespace adaptune::fuzz
