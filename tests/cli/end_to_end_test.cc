// The built `adaptune` binary, run as a process: exit codes and output through the shell.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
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

TEST(EndToEnd, ObserverInTheLoopJsonAndLog) {
  const std::string cfg = Quote(Example("xy_table_5_18_adaptive_observer.yaml"));
  const ProcessResult r = RunBinary("simulate " + cfg + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(j.is_object()) << r.out;
  ASSERT_TRUE(j.contains("observer")) << r.out;
  EXPECT_EQ(j["observer"]["type"], "kalman_one_step");
  EXPECT_EQ(j["observer"]["estimate"], "predicted");
  EXPECT_EQ(j["observer"]["axes"][0]["coordinate"], "x");
  EXPECT_EQ(j["observer"]["axes"][0]["input"], "Fx");
  EXPECT_NEAR(j["observer"]["axes"][0]["K"][1].get<double>(), 193.0671845, 1e-6);
  EXPECT_EQ(j["observer"]["axes"][1]["poles"].size(), 2u);
  EXPECT_EQ(j["feedback_error"]["y"]["velocity"]["unit"], "m/s");
  EXPECT_GT(j["feedback_error"]["y"]["velocity"]["rms_error"].get<double>(), 0.0);
  // Without the section: no observer key, the same run otherwise.
  const ProcessResult off = RunBinary("simulate " + cfg + " --set observer= --json");
  ASSERT_EQ(off.code, 0) << off.out;
  EXPECT_FALSE(nlohmann::json::parse(off.out, nullptr, false).contains("observer"));
  // The log holds the fed-back estimates.
  const std::string csv = ::testing::TempDir() + "adaptune_observer_log.csv";
  ASSERT_EQ(RunBinary("simulate " + cfg + " -o " + Quote(csv)).code, 0);
  std::string h;
  {
    std::ifstream in(csv);
    ASSERT_TRUE(in.good()) << csv;
    for (std::string line; std::getline(in, line) && h.size() < 100000;) h += line + "\n";
  }
  std::remove(csv.c_str());
  for (const char* ch : {"x_obs", "x_dot_obs", "y_obs", "y_dot_obs", "x_measured"})
    EXPECT_NE(h.find(ch), std::string::npos) << ch << " not in " << h;
  // A bad observer field is bad input (2) naming the field.
  const ProcessResult bad = RunBinary("simulate " + cfg + " --set observer.axes.x.Q=-3", true);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("observer.axes.x.Q"), std::string::npos) << bad.out;
  // An unstable given predictor is a failure (1) before any run.
  const ProcessResult unstable = RunBinary(
      "simulate " + cfg + " --set " + Quote("observer={type: gains, axes: {x: {K: [-1, 0]}}}"),
      true);
  EXPECT_EQ(unstable.code, 1);
  EXPECT_NE(unstable.out.find("not stable"), std::string::npos) << unstable.out;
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
