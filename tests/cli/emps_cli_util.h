// Shared by the end-to-end `adaptune identify` tests on the EMPS data: the data files, the skip
// when they are absent, shell quoting, and the command line of a shipped EMPS spec with the run
// files set to the data directory.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_test_util.h"

namespace adaptune::cli::testing {

inline const std::string kEmps = std::string(ADAPTUNE_SHARED_DATA_DIR) + "/emps/DATA_EMPS.mat";
inline const std::string kPulses =
    std::string(ADAPTUNE_SHARED_DATA_DIR) + "/emps/DATA_EMPS_PULSES.mat";

#define SKIP_IF_NO_EMPS()                                                     \
  if (!std::filesystem::exists(kEmps) || !std::filesystem::exists(kPulses)) { \
    GTEST_SKIP() << "EMPS data not found under " << ADAPTUNE_SHARED_DATA_DIR; \
  }

// `s` in single quotes, for the shell command of test::RunBinary.
inline std::string Q(const std::string& s) { return "'" + s + "'"; }

// `identify data/examples/SPEC --set runs.0.file=DATA_EMPS.mat --set runs.1.file=..._PULSES.mat`.
inline std::string EmpsIdentifyArgs(const std::string& spec) {
  return "identify " + Q(Example(spec)) + " --set " + Q("runs.0.file=" + kEmps) + " --set " +
         Q("runs.1.file=" + kPulses);
}

}  // namespace adaptune::cli::testing
