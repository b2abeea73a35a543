// The thesis claims (slotine-li.md §1, §2) as reproduced by the example configs, through the
// command line's exit codes and JSON.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

nlohmann::json RunOk(const std::string& example) {
  CliResult r;
  nlohmann::json j = SimulateJson({Example(example)}, &r);
  EXPECT_EQ(r.code, kExitOk) << example << "\n" << r.err;
  EXPECT_TRUE(j.is_object()) << example << "\n" << r.out;
  if (j.is_object()) {
    EXPECT_EQ(j.value("status", ""), "ok") << example;
  }
  return j;
}

// Ch. 3, omega_m = 25 rad/s: both adaptive cases track better than PD (case 1) on r and phi.
TEST(ThesisCh3, AdaptiveBeatsPdAtOmega25) {
  const nlohmann::json pd = RunOk("rt_robot_ch3_case1_pd.yaml");
  const nlohmann::json a0 = RunOk("rt_robot_ch3_case2_adaptive_0pct.yaml");
  const nlohmann::json a70 = RunOk("rt_robot_ch3_case3_adaptive_70pct.yaml");
  for (const char* out : {"r", "phi"}) {
    EXPECT_LT(MaxError(a0, out), MaxError(pd, out)) << out;
    EXPECT_LT(MaxError(a70, out), MaxError(pd, out)) << out;
  }
  // Adaptation on but the estimates do not reach the true values in one run.
  EXPECT_GT(std::abs(a0["final_estimates"]["P1"].get<double>() - 15.0), 1.0);
}

// Ch. 3, omega_m = 10 rad/s: all three loops are unstable (exit 1, status diverged).
TEST(ThesisCh3, AllLoopsDivergeAtOmega10) {
  for (const char* example :
       {"rt_robot_ch3_case1_pd_wm10.yaml", "rt_robot_ch3_case2_adaptive_0pct_wm10.yaml",
        "rt_robot_ch3_case3_adaptive_70pct_wm10.yaml"}) {
    CliResult r;
    const nlohmann::json j = SimulateJson({Example(example)}, &r);
    EXPECT_EQ(r.code, kExitFailure) << example;
    ASSERT_TRUE(j.is_object()) << example << "\n" << r.out;
    EXPECT_EQ(j["status"], "diverged") << example;
    ASSERT_TRUE(j["diverged_at_s"].is_number()) << example;
    const double t = j["diverged_at_s"].get<double>();
    EXPECT_GT(t, 0.0);
    EXPECT_LE(t, 3.0);
    EXPECT_NEAR(j["simulated_s"].get<double>(), t, 1e-9) << example;
    EXPECT_TRUE(Has(j["message"].get<std::string>(), "closed loop unstable"));
    EXPECT_TRUE(Has(r.err, example));
  }
}

// §4.6: 100 Hz sampling is close to continuous control; 10 Hz is unstable.
TEST(ThesisCh4, SampledAt100HzMatchesContinuous) {
  const nlohmann::json cont = RunOk("xy_flex_4_5_circle_adaptive_0pct.yaml");
  const nlohmann::json s100 = RunOk("xy_flex_4_6_sampled_100hz.yaml");
  for (const char* out : {"x_ee", "y"}) {
    const double c = MaxError(cont, out), s = MaxError(s100, out);
    EXPECT_LE(std::abs(s - c), 0.10 * c) << out << ": continuous " << c << ", 100 Hz " << s;
  }
}

TEST(ThesisCh4, SampledAt10HzDiverges) {
  CliResult r;
  const nlohmann::json j = SimulateJson({Example("xy_flex_4_6_sampled_10hz.yaml")}, &r);
  EXPECT_EQ(r.code, kExitFailure);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_TRUE(j["diverged_at_s"].is_number());
}

TEST(ThesisCh4, SampledAt20HzStaysStable) { RunOk("xy_flex_4_6_sampled_20hz.yaml"); }

// §4.4: 40 % motor / 60 % end-effector feedback gives a smaller x_ee error than motor only.
TEST(ThesisCh4, WeightingBeatsMotorOnlyFeedback) {
  const nlohmann::json w4060 = RunOk("xy_flex_4_4_pd_weight_40_60.yaml");
  const nlohmann::json motor = RunOk("xy_flex_4_3_motor_feedback_w10.yaml");
  EXPECT_LT(MaxError(w4060, "x_ee"), MaxError(motor, "x_ee"));
}

// §4.5: adaptive from 100 % estimates tracks the circle better than PD.
TEST(ThesisCh4, AdaptiveBeatsPdOnCircle) {
  const nlohmann::json pd = RunOk("xy_flex_4_5_circle_pd.yaml");
  const nlohmann::json a100 = RunOk("xy_flex_4_5_circle_adaptive_100pct.yaml");
  EXPECT_LT(MaxError(a100, "x_ee"), MaxError(pd, "x_ee"));
  EXPECT_LT(MaxError(a100, "y"), MaxError(pd, "y"));
}

// Every example loads and runs: exit 0 (ok) or 1 (diverged), never 2, and the JSON agrees.
TEST(Examples, EveryExampleLoadsAndRuns) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples")) {
    if (entry.path().extension() != ".yaml") continue;
    // observer_*.yaml are `adaptune observer` inputs, not simulation configs.
    if (entry.path().filename().string().rfind("observer_", 0) == 0) continue;
    // identify_*.yaml (except the *_sim.yaml data generators) are `adaptune identify` specs and
    // expected_*.yaml its --expect files.
    const std::string name = entry.path().filename().string();
    if (name.rfind("expected_", 0) == 0) continue;
    if (name.rfind("identify_", 0) == 0 && !name.ends_with("_sim.yaml")) continue;
    // design_*.yaml are `adaptune design` problems (tests/cli/design_cli_test.cc).
    if (name.rfind("design_", 0) == 0) continue;
    // pipeline_*.yaml are `adaptune pipeline` files and their --expect files.
    if (name.rfind("pipeline_", 0) == 0) continue;
    // excite_*.yaml are `adaptune excite` specs (tests/cli/excite_cli_test.cc).
    if (name.rfind("excite_", 0) == 0) continue;
    const std::string path = entry.path().string();
    // Examples that read the shared data set beside the project run only where it is.
    if (ReadText(path).find("/shared/data/") != std::string::npos &&
        !std::filesystem::exists(ADAPTUNE_SHARED_DATA_DIR))
      continue;
    ++count;
    CliResult r;
    const nlohmann::json j = SimulateJson({path}, &r);
    EXPECT_TRUE(r.code == kExitOk || r.code == kExitFailure) << path << ": " << r.code << "\n"
                                                             << r.err;
    ASSERT_TRUE(j.is_object()) << path << "\n" << r.out << r.err;
    EXPECT_EQ(j["status"], r.code == kExitOk ? "ok" : "diverged") << path;
    EXPECT_FALSE(j["metrics"].empty()) << path;
    EXPECT_GT(j["derivative_evaluations"].get<long>(), 0) << path;
  }
  EXPECT_GE(count, 23);
}

}  // namespace
}  // namespace adaptune::cli::testing
