// In-process runs of `adaptune`: version, help, and the W1 benchmark's reference numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

void ExpectRelNear(double actual, double expected, double rel) {
  EXPECT_LE(std::abs(actual - expected), rel * std::abs(expected))
      << "actual " << actual << ", expected " << expected;
}

TEST(CliApp, VersionPrintsNameAndVersion) {
  const CliResult r = RunCli({"--version"});
  EXPECT_EQ(r.code, kExitOk);
  EXPECT_TRUE(Has(r.out, "adaptune "));
  EXPECT_TRUE(HasRegex(r.out, "^adaptune [0-9]+\\.[0-9]+\\.[0-9]+\n$"));
}

TEST(CliApp, HelpListsSimulateAndExitCodes) {
  const CliResult r = RunCli({"--help"});
  EXPECT_EQ(r.code, kExitOk);
  EXPECT_TRUE(Has(r.out, "simulate"));
  EXPECT_TRUE(Has(r.out, "Exit codes"));
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(CliApp, SimulateHelpHasExampleAndOptions) {
  const CliResult r = RunCli({"simulate", "--help"});
  EXPECT_EQ(r.code, kExitOk);
  EXPECT_TRUE(Has(r.out, "Example"));
  EXPECT_TRUE(Has(r.out, "--set"));
  EXPECT_TRUE(Has(r.out, "--json"));
  EXPECT_TRUE(Has(r.out, "-o,--output"));
}

TEST(CliApp, NoSubcommandIsUsageError) {
  const CliResult r = RunCli({});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(Has(r.err, "subcommand"));
}

TEST(CliApp, SimulateWithoutConfigIsUsageError) {
  const CliResult r = RunCli({"simulate"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(Has(r.err, "configs is required"));
}

// Benchmark W1 (shared benchmarks.md): reference max errors and the final P1 estimate.
TEST(SimulateW1, JsonReproducesReferenceNumbers) {
  CliResult r;
  const nlohmann::json j = SimulateJson({Example("w1_rt_sim.yaml")}, &r);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  ASSERT_TRUE(j.is_object()) << r.out;
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_EQ(j.at("message"), "ok");
  EXPECT_TRUE(j.at("diverged_at_s").is_null());
  EXPECT_NEAR(j.at("simulated_s").get<double>(), 1.4, 1e-12);
  EXPECT_EQ(j.at("plant"), "rt_robot");
  EXPECT_EQ(j.at("controller").at("type"), "slotine_li");
  EXPECT_EQ(j.at("controller").at("model"), "rt_robot");
  ExpectRelNear(MaxError(j, "r"), 3.286715025553566e-02, 1e-9);
  ExpectRelNear(MaxError(j, "phi"), 7.918723644599979e-02, 1e-9);
  ExpectRelNear(j.at("final_estimates").at("P1").get<double>(), 4.426641751504055, 1e-9);
  for (const char* out : {"r", "phi"}) {
    const auto& m = j.at("metrics").at(out);
    EXPECT_EQ(m.at("samples"), 1401) << out;
    EXPECT_GT(m.at("mean_abs_error").get<double>(), 0.0);
    EXPECT_LE(m.at("mean_abs_error").get<double>(), m.at("rms_error").get<double>());
    EXPECT_LE(m.at("rms_error").get<double>(), m.at("max_abs_error").get<double>());
    EXPECT_FALSE(m.contains("window"));
  }
  EXPECT_EQ(j.at("metrics").at("r").at("unit"), "m");
  EXPECT_EQ(j.at("metrics").at("phi").at("unit"), "rad");
  EXPECT_EQ(j.at("final_estimates").size(), 5u);
  for (const char* p : {"P1", "P2", "P3", "P4", "P5"})
    EXPECT_TRUE(j["final_estimates"].contains(p));
  EXPECT_GT(j.at("peak_command").at("F").get<double>(), 0.0);
  EXPECT_GT(j.at("peak_command").at("M").get<double>(), 0.0);
  // 1400 periods x 10 RK4 steps x 4 stages.
  EXPECT_EQ(j.at("derivative_evaluations"), 56000);
}

TEST(SimulateW1, TextReportShowsMetricsAndEstimates) {
  const CliResult r = RunCli({"simulate", Example("w1_rt_sim.yaml")});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_TRUE(Has(r.out, "status: ok"));
  EXPECT_TRUE(Has(r.out, "sampled at 1000 Hz, RK4 x10, 1.4 s"));
  EXPECT_TRUE(HasRegex(r.out, "\n  r +m +0\\.03287 "));
  EXPECT_TRUE(HasRegex(r.out, "\n  phi +rad +0\\.07919 "));
  EXPECT_TRUE(Has(r.out, "final estimates: P1 = 4.427 kg;"));
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(SimulateWindow, WindowMetricsAppearInJsonAndText) {
  CliResult r;
  const nlohmann::json j = SimulateJson({Example("xy_table_5_18_pd.yaml")}, &r);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const auto& w = j.at("metrics").at("x").at("window");
  // [8, 12] s at 125 Hz, both ends included.
  EXPECT_EQ(w.at("samples"), 501);
  EXPECT_LE(w.at("max_abs_error").get<double>(), MaxError(j, "x"));
  const CliResult t = RunCli({"simulate", Example("xy_table_5_18_pd.yaml")});
  EXPECT_TRUE(Has(t.out, "max|e| in window"));
}

TEST(SimulateMulti, JsonRunsArrayAndComparisonTable) {
  CliResult r;
  const nlohmann::json j = SimulateJson(
      {Example("rt_robot_ch3_case1_pd.yaml"), Example("rt_robot_ch3_case1_pd_wm10.yaml")}, &r);
  EXPECT_EQ(r.code, kExitFailure);
  ASSERT_TRUE(j.contains("runs")) << r.out;
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_EQ(j["runs"][0]["status"], "ok");
  EXPECT_EQ(j["runs"][1]["status"], "diverged");
  EXPECT_EQ(j["runs"][0]["config"], Example("rt_robot_ch3_case1_pd.yaml"));
  EXPECT_TRUE(Has(r.err, "rt_robot_ch3_case1_pd_wm10.yaml: closed loop unstable"));

  const CliResult t = RunCli({"simulate", Example("rt_robot_ch3_case1_pd.yaml"),
                              Example("rt_robot_ch3_case2_adaptive_0pct.yaml")});
  EXPECT_EQ(t.code, kExitOk) << t.err;
  EXPECT_TRUE(Has(t.out, "comparison (max|e| over the run; 'unstable' = diverged):"));
  EXPECT_TRUE(Has(t.out, "r [m]"));
  EXPECT_TRUE(Has(t.out, "phi [rad]"));
}

}  // namespace
}  // namespace adaptune::cli::testing
