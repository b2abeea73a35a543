// `--set` overrides, the -o log (.csv, .mat) and determinism of noisy runs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data/logged_run.h"
#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

namespace fs = std::filesystem;

TEST(SimulateSet, SlowMotorLagMakesCh3PdUnstable) {
  CliResult base, slow;
  const nlohmann::json b = SimulateJson({Example("rt_robot_ch3_case1_pd.yaml")}, &base);
  EXPECT_EQ(base.code, kExitOk) << base.err;
  EXPECT_EQ(b["status"], "ok");
  const nlohmann::json s = SimulateJson(
      {Example("rt_robot_ch3_case1_pd.yaml"), "--set", "plant.actuators.M.omega_rad_s=10"}, &slow);
  EXPECT_EQ(slow.code, kExitFailure) << slow.err;
  EXPECT_EQ(s["status"], "diverged");
  EXPECT_TRUE(s["diverged_at_s"].is_number());
}

// The override is the same as editing the file: --set on the 25 rad/s config reproduces the
// 10 rad/s config exactly (apart from the config name).
TEST(SimulateSet, OverrideEqualsEditedConfig) {
  nlohmann::json s = SimulateJson(
      {Example("rt_robot_ch3_case1_pd.yaml"), "--set", "plant.actuators.M.omega_rad_s=10"});
  nlohmann::json f = SimulateJson({Example("rt_robot_ch3_case1_pd_wm10.yaml")});
  ASSERT_TRUE(s.is_object() && f.is_object());
  s.erase("config");
  f.erase("config");
  EXPECT_EQ(s.dump(), f.dump());
}

// List entries by index (controller.gains.Kd.1) equal setting the whole list.
TEST(SimulateSet, ListIndexFormEqualsWholeList) {
  const std::string w1 = Example("w1_rt_sim.yaml");
  const nlohmann::json base = SimulateJson({w1});
  const nlohmann::json by_index = SimulateJson({w1, "--set", "controller.gains.Kd.1=200"});
  const nlohmann::json whole = SimulateJson({w1, "--set", "controller.gains.Kd=[300, 200]"});
  ASSERT_TRUE(base.is_object() && by_index.is_object() && whole.is_object());
  EXPECT_EQ(by_index.dump(), whole.dump());
  EXPECT_NE(MaxError(by_index, "phi"), MaxError(base, "phi"));
  // r is decoupled enough that Kd on phi moves it only a little; phi must change.
  EXPECT_EQ(by_index["status"], "ok");
}

TEST(SimulateSet, SeveralOverridesAndNewEntries) {
  const std::string w1 = Example("w1_rt_sim.yaml");
  // A section absent from the file (metrics) is created by the override.
  CliResult r;
  const nlohmann::json j =
      SimulateJson({w1, "--set", "metrics.window_s=[1.0, 1.4]", "--set", "seed=3"}, &r);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  ASSERT_TRUE(j["metrics"]["r"].contains("window"));
  EXPECT_EQ(j["metrics"]["r"]["window"]["samples"], 401);
}

TEST(SimulateOutput, CsvReadsBackWithChannelsUnitsAndSamples) {
  const fs::path dir = TestDir();
  const std::string csv = (dir / "w1.csv").string();
  const CliResult r = RunCli({"simulate", Example("w1_rt_sim.yaml"), "-o", csv});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_TRUE(Has(r.out, "log written to " + csv));
  const LoggedRun run = ReadLoggedRun(csv);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"t", "s"},       {"axis0_desired", "m"}, {"axis1_desired", "rad"}, {"r", "m"},
      {"phi", "rad"},   {"e_r", "m"},           {"e_phi", "rad"},         {"F_cmd", "N"},
      {"M_cmd", "N m"}, {"P1_hat", "kg"},       {"P2_hat", "kg m"},       {"P3_hat", "kg m^2"},
      {"P4_hat", "N"},  {"P5_hat", "N s/m"}};
  ASSERT_EQ(run.channels.size(), expected.size()) << ::testing::PrintToString(run.ChannelNames());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(run.channels[i].name, expected[i].first);
    EXPECT_EQ(run.channels[i].unit, expected[i].second) << expected[i].first;
  }
  ASSERT_EQ(run.NumSamples(), 1401u);
  EXPECT_NO_THROW(run.Validate("t"));
  const auto& t = run.Get("t").values;
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_NEAR(t.back(), 1.4, 1e-12);
  // The log holds the errors the metrics are computed from.
  double max_er = 0;
  for (double e : run.Get("e_r").values) max_er = std::max(max_er, std::abs(e));
  EXPECT_NEAR(max_er, 3.286715025553566e-02, 1e-12);
  // The estimates start at initial_estimates and end at final_estimates.
  EXPECT_EQ(run.Get("P4_hat").values.front(), 10.0);
  EXPECT_NEAR(run.Get("P1_hat").values.back(), 4.426641751504055, 1e-9);
  // e = y - desired.
  for (std::size_t k = 0; k < run.NumSamples(); k += 100)
    EXPECT_DOUBLE_EQ(run.Get("e_phi").values[k],
                     run.Get("phi").values[k] - run.Get("axis1_desired").values[k]);
  fs::remove_all(dir);
}

TEST(SimulateOutput, MatReadsBackLikeCsv) {
  const fs::path dir = TestDir();
  const std::string csv = (dir / "w1.csv").string(), mat = (dir / "w1.mat").string();
  ASSERT_EQ(RunCli({"simulate", Example("w1_rt_sim.yaml"), "-o", csv}).code, kExitOk);
  const CliResult r = RunCli({"simulate", Example("w1_rt_sim.yaml"), "-o", mat});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const LoggedRun a = ReadLoggedRun(csv), b = ReadLoggedRun(mat);
  ASSERT_EQ(a.ChannelNames(), b.ChannelNames());
  ASSERT_EQ(b.NumSamples(), 1401u);
  for (std::size_t i = 0; i < a.channels.size(); ++i) {
    EXPECT_EQ(a.channels[i].unit, b.channels[i].unit) << a.channels[i].name;
    EXPECT_EQ(a.channels[i].values, b.channels[i].values) << a.channels[i].name;
  }
  fs::remove_all(dir);
}

TEST(SimulateOutput, SensorsAddMeasuredChannels) {
  const fs::path dir = TestDir();
  const std::string csv = (dir / "rig.csv").string();
  const CliResult r = RunCli({"simulate", Example("xy_table_rig_5_18_adaptive.yaml"), "-o", csv});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const LoggedRun run = ReadLoggedRun(csv);
  for (const char* name : {"xm_measured", "xs_measured", "ym_measured", "ys_measured"}) {
    ASSERT_NE(run.Find(name), nullptr) << name;
    EXPECT_EQ(run.Find(name)->unit, "m");
  }
  // 5 um encoders: the measured motor position is a multiple of the resolution.
  const double q = run.Get("xm_measured").values[500];
  EXPECT_NEAR(q / 5e-6, std::round(q / 5e-6), 1e-6);
  fs::remove_all(dir);
}

TEST(SimulateOutput, DivergedRunWritesLogUpToDivergence) {
  const fs::path dir = TestDir();
  const std::string csv = (dir / "wm10.csv").string();
  CliResult r;
  const nlohmann::json j =
      SimulateJson({Example("rt_robot_ch3_case1_pd_wm10.yaml"), "-o", csv}, &r);
  EXPECT_EQ(r.code, kExitFailure);
  ASSERT_TRUE(fs::exists(csv));
  const LoggedRun run = ReadLoggedRun(csv);
  // Logged up to the divergence (a finite error beyond the bound: that sample is logged too).
  const double t_div = j["diverged_at_s"].get<double>();
  EXPECT_LE(run.Get("t").values.back(), t_div + 1e-12);
  EXPECT_GT(run.Get("t").values.back(), t_div - 0.01);
  EXPECT_LT(t_div, 3.0);
  fs::remove_all(dir);
}

TEST(SimulateOutput, FailingRunLeavesNoFile) {
  const fs::path dir = TestDir();
  const fs::path bad = dir / "bad.yaml";
  std::string text = ReadText(Example("w1_rt_sim.yaml"));
  const auto pos = text.find("gamma_inv: [3, 3, 3, 500, 500]");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 30, "gamma_inv: [3, 3]");
  WriteText(bad, text);
  for (const char* ext : {".csv", ".mat"}) {
    const fs::path out = dir / (std::string("run") + ext);
    const CliResult r = RunCli({"simulate", bad.string(), "-o", out.string()});
    EXPECT_EQ(r.code, kExitBadInput);
    EXPECT_FALSE(fs::exists(out)) << out;
  }
  // A bad -o name is rejected before the run, and nothing is written.
  const CliResult r =
      RunCli({"simulate", Example("w1_rt_sim.yaml"), "-o", (dir / "run.txt").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(Has(r.err, "run.txt"));
  EXPECT_TRUE(Has(r.err, ".csv or .mat"));
  // A directory that does not exist: bad input, not a simulation failure, found before the run.
  const CliResult d =
      RunCli({"simulate", Example("w1_rt_sim.yaml"), "-o", (dir / "no/such/dir/run.csv").string()});
  EXPECT_EQ(d.code, kExitBadInput);
  EXPECT_TRUE(Has(d.err, "cannot write the file there: the folder "));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1)
      << "only bad.yaml";
  fs::remove_all(dir);
}

// Sensor noise comes from the seeded generator: two runs are byte-identical, another seed differs.
TEST(SimulateDeterminism, NoisyRunsAreByteIdentical) {
  const fs::path dir = TestDir();
  const std::vector<std::string> noise = {Example("w1_rt_sim.yaml"),
                                          "--set",
                                          "plant.sensors.r.noise_std=1e-4",
                                          "--set",
                                          "plant.sensors.phi.noise_std=2e-4",
                                          "--set",
                                          "plant.sensors.phi.resolution=1e-4",
                                          "--set",
                                          "plant.sensors.r.velocity_noise_std=1e-3"};
  auto run = [&](const std::string& csv, const std::vector<std::string>& extra) {
    std::vector<std::string> args{"simulate"};
    args.insert(args.end(), noise.begin(), noise.end());
    args.insert(args.end(), extra.begin(), extra.end());
    args.insert(args.end(), {"--json", "-o", csv});
    CliResult r = RunCli(args);
    EXPECT_EQ(r.code, kExitOk) << r.err;
    return r.out;
  };
  const std::string a_csv = (dir / "a.csv").string(), b_csv = (dir / "b.csv").string(),
                    c_csv = (dir / "c.csv").string();
  const std::string a = run(a_csv, {}), b = run(b_csv, {}), c = run(c_csv, {"--set", "seed=2"});
  EXPECT_EQ(a, b);
  EXPECT_EQ(ReadText(a_csv), ReadText(b_csv));
  EXPECT_FALSE(ReadText(a_csv).empty());
  EXPECT_NE(a, c);
  // The noise is really applied: the run differs from the noiseless W1, and the log has the
  // measured channels.
  const nlohmann::json noisy = nlohmann::json::parse(a);
  EXPECT_NE(MaxError(noisy, "r"), MaxError(SimulateJson({Example("w1_rt_sim.yaml")}), "r"));
  const LoggedRun log = ReadLoggedRun(a_csv);
  ASSERT_NE(log.Find("phi_measured"), nullptr);
  EXPECT_EQ(log.Find("phi_measured")->unit, "rad");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace adaptune::cli::testing
