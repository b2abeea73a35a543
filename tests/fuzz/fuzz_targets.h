// The entry functions of the fuzz targets (docs/testing.md, "Fuzzing"): one per input format,
// shared by the libFuzzer programs (fuzz_main.cc) and the replay of the seed and regression
// inputs in the ordinary test run (replay_test.cc).
//
// Each takes one input as bytes and feeds it to the project's own reader. A rejection the
// reader documents (std::invalid_argument, of which ConfigError is one, or std::runtime_error)
// is a correct answer and returns normally; anything else — another exception (std::bad_alloc,
// std::out_of_range, std::length_error, ...) or a sanitizer report — is a finding.
#ifndef ADAPTUNE_TESTS_FUZZ_FUZZ_TARGETS_H_
#define ADAPTUNE_TESTS_FUZZ_FUZZ_TARGETS_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace adaptune::fuzz {

using Entry = void (*)(const std::uint8_t* data, std::size_t size);

struct Target {
  const char* name;  // the folder name under tests/fuzz/corpus/ and tests/fuzz/regressions/
  Entry entry;
  // True for the YAML targets: every data/examples/*.yaml is a seed too (besides
  // tests/fuzz/corpus/<name>/ when it exists).
  bool example_seeds = false;
};

// The entry functions, one per target (the target's name in brackets):
// [sim_config] a simulate config (data/sim_config.h, ParseSimulationConfig);
void FuzzSimConfig(const std::uint8_t* data, std::size_t size);
// [identify_spec] an identify spec (identify/identify_spec.h, ParseIdentifySpec);
void FuzzIdentifySpec(const std::uint8_t* data, std::size_t size);
// [design_problem] a design problem (design/design_problem.h, ParseDesignProblem);
void FuzzDesignProblem(const std::uint8_t* data, std::size_t size);
// [csv] a logged run as CSV (data/csv.h, ParseCsv), written back with FormatCsv when accepted;
void FuzzCsv(const std::uint8_t* data, std::size_t size);
// [mat5] a MAT 5 file through the own reader (data/mat5.cc, ReadMat5, then Assemble).
void FuzzMat5(const std::uint8_t* data, std::size_t size);

// Every target with its entry function (fuzz_targets.cc).
const std::vector<Target>& Targets();

}  // namespace adaptune::fuzz

#endif  // ADAPTUNE_TESTS_FUZZ_FUZZ_TARGETS_H_
