// The built `adaptune` binary, run as a process: exit codes and output through the shell.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/cli_test_util.h"
#include "tests/run_binary.h"

namespace adaptune::cli::testing {
namespace {

// 'TEXT' for the shell (appended piecewise: GCC 12 warns falsely on "'" + std::string).
std::string Quote(const std::string& text) {
  std::string q = "'";
  q += text;
  q += "'";
  return q;
}

using adaptune::test::ProcessResult;
using adaptune::test::RunBinary;

TEST(EndToEnd, W1RunsAndPrintsJson) {
  const ProcessResult r = RunBinary("simulate " + Quote(Example("w1_rt_sim.yaml")) + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(j.is_object()) << r.out;
  EXPECT_NEAR(j["metrics"]["r"]["max_abs_error"].get<double>(), 3.286715025553566e-02, 1e-10);
}

TEST(EndToEnd, ExitCodes) {
  EXPECT_EQ(RunBinary("--version").code, 0);
  EXPECT_EQ(RunBinary("simulate " + Quote(Example("rt_robot_ch3_case1_pd.yaml"))).code, 0);
  EXPECT_EQ(RunBinary("simulate " + Quote(Example("rt_robot_ch3_case1_pd_wm10.yaml"))).code, 1);
  EXPECT_EQ(
      RunBinary("simulate " + Quote(Example("w1_rt_sim.yaml")) + " --set sampling.period_s=-1")
          .code,
      2);
  EXPECT_EQ(RunBinary("simulate --no-such-option").code, 2);
  EXPECT_EQ(RunBinary("").code, 2);
}

TEST(EndToEnd, SystemReportsExitStatus) {
  const std::string command = Quote(ADAPTUNE_CLI_PATH) + " simulate " +
                              Quote(Example("xy_flex_4_6_sampled_10hz.yaml")) + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
}

}  // namespace
}  // namespace adaptune::cli::testing
