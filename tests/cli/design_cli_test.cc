// `adaptune design` end to end: the acceptance problems in data/examples/design_*.yaml, the
// designed config loading back into simulate and poles, byte-identical output for the same
// problem and seed, and bad-input messages with exit code 2.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/cli/cli_test_util.h"
#include "tests/run_binary.h"

namespace adaptune::cli::testing {
namespace {

nlohmann::json ReadJson(const std::filesystem::path& path) {
  return nlohmann::json::parse(ReadText(path.string()));
}

// The optimum value of a variable in a design report.
double Optimum(const nlohmann::json& report, const std::string& name) {
  for (const auto& v : report.at("variables"))
    if (v.at("name") == name) return v.at("optimum").get<double>();
  ADD_FAILURE() << "no variable " << name;
  return NAN;
}

TEST(DesignCli, XyFlexWeightingFindsAboutFortyPercentMotor) {
  const auto dir = TestDir();
  const std::string designed = (dir / "weighting.yaml").string();
  const CliResult r =
      RunCli({"design", Example("design_xy_flex_weighting.yaml"), "-o", designed, "--report",
              (dir / "r.json").string(), "--markdown", (dir / "r.md").string(), "-q"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(Has(r.out, "W_m"));
  const nlohmann::json rep = ReadJson(dir / "r.json");
  const double wm = Optimum(rep, "W_m");
  // Thesis §4.4: the smallest maximum x error at about 40 % motor / 60 % end effector.
  EXPECT_GT(wm, 0.35);
  EXPECT_LT(wm, 0.45);
  // The designed config loads into simulate unchanged and reproduces the report's optimum.
  CliResult sim;
  const nlohmann::json j = SimulateJson({designed}, &sim);
  ASSERT_EQ(sim.code, 0) << sim.err;
  const double x_ee = MaxError(j, "x_ee");
  EXPECT_NEAR(x_ee / 0.01, rep.at("objective").at("optimum").get<double>(), 1e-12);
  // A cross-check by direct simulation: 10 points either side give larger errors.
  for (double w : {wm - 0.1, wm + 0.1}) {
    const nlohmann::json k =
        SimulateJson({designed, "--set", "controller.motor_weight=" + std::to_string(w), "--set",
                      "controller.end_effector_weight=" + std::to_string(1 - w)});
    EXPECT_GT(MaxError(k, "x_ee"), x_ee) << "W_m = " << w;
  }
  // ... and into poles.
  const CliResult poles = RunCli({"poles", designed, "--at", "0.5", "--mode", "pd"});
  EXPECT_EQ(poles.code, 0) << poles.err;
  // Provenance and the Markdown report.
  const std::string text = ReadText(designed);
  EXPECT_TRUE(Has(text, "problem_sha256: "));
  EXPECT_TRUE(Has(text, "algorithm: cobyla"));
  EXPECT_TRUE(Has(ReadText((dir / "r.md").string()), "## Objective history"));
  EXPECT_GE(rep.at("history").size(), 2u);
}

TEST(DesignCli, SameProblemAndSeedGiveByteIdenticalConfig) {
  const auto dir = TestDir();
  const std::string a = (dir / "a.yaml").string(), b = (dir / "b.yaml").string();
  // One run in-process, one through the built binary.
  ASSERT_EQ(RunCli({"design", Example("design_xy_table_5_18.yaml"), "-o", a, "-q", "--set",
                    "optimizer.max_evaluations=60"})
                .code,
            0);
  const test::ProcessResult p =
      test::RunBinary("design '" + Example("design_xy_table_5_18.yaml") + "' -o '" + b +
                      "' -q --set optimizer.max_evaluations=60");
  ASSERT_EQ(p.code, 0) << p.out;
  const std::string ta = ReadText(a);
  EXPECT_FALSE(ta.empty());
  EXPECT_EQ(ta, ReadText(b));
}

TEST(DesignCli, BadInputNamesFileAndLineAndExitsTwo) {
  const auto dir = TestDir();
  const std::string head = "base: " + Example("xy_flex_4_4_pd_weight_40_60.yaml") + "\n";
  const std::string objective = "objective: {terms: [{output: x_ee}]}\n";
  struct Case {
    std::string name, variables, extra, expect;
  };
  const std::vector<Case> cases = {
      {"unknown_key",
       "variables:\n  - {name: W_m, path: controller.motor_weight, lower: 0, upper: 1}\n",
       "optimizer: {algoritm: cobyla}\n", ":5:"},
      {"bad_path",
       "variables:\n  - {name: W_m, path: controller.motor_weigth, lower: 0, upper: 1, x0: 0.5}\n",
       "", ":3:"},
      {"reversed",
       "variables:\n  - {name: W_m, path: controller.motor_weight, lower: 1, upper: 0}\n", "",
       "variables[0].upper = 0; expected a finite number > lower (1)"},
      {"x0_outside",
       "variables:\n  - {name: W_m, path: controller.motor_weight, lower: 0, upper: 1, x0: 2}\n",
       "", "variables[0].x0 = 2; expected x0 within [lower, upper] = [0, 1]"},
  };
  for (const Case& c : cases) {
    const auto file = dir / (c.name + ".yaml");
    WriteText(file, head + c.variables + objective + c.extra);
    const test::ProcessResult p = test::RunBinary("design '" + file.string() + "' -q", true);
    EXPECT_EQ(p.code, 2) << c.name << ": " << p.out;
    EXPECT_TRUE(Has(p.out, file.string() + ":")) << c.name;
    EXPECT_TRUE(Has(p.out, c.expect)) << c.name;
  }
  // The unknown key is named with the known ones; the bad path with the base's message.
  const CliResult u = RunCli({"design", (dir / "unknown_key.yaml").string(), "-q"});
  EXPECT_TRUE(Has(u.err, "algoritm"));
  const CliResult b = RunCli({"design", (dir / "bad_path.yaml").string(), "-q"});
  EXPECT_TRUE(Has(b.err, "does not fit the base config"));
  EXPECT_TRUE(Has(b.err, "motor_weigth"));
}

// An objective window after the end of the run scores nothing: it is bad input (exit 2, the
// message names the window and the run), also when the scenarios run on two threads (an error
// thrown on a worker thread reaches the caller).
TEST(DesignCli, ObjectiveWindowOutsideTheRunIsBadInputOnAnyThreadCount) {
  for (const char* threads : {"optimizer.threads=1", "optimizer.threads=2"}) {
    const test::ProcessResult p =
        test::RunBinary("design '" + Example("design_xy_table_5_18.yaml") +
                            "' -q --set 'objective.window_s=[20, 24]' --set " + threads,
                        true);
    EXPECT_EQ(p.code, 2) << threads << ": " << p.out;
    EXPECT_TRUE(Has(p.out, "objective.window_s = [20.000000, 24.000000] s holds no sample"))
        << threads << ": " << p.out;
  }
}

TEST(DesignCli, JsonReportOnStdout) {
  const CliResult r = RunCli({"design", Example("design_rt_robot_pd_rms_smooth.yaml"), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("optimizer").at("algorithm"), "bobyqa");
  EXPECT_EQ(j.at("variables").size(), 2u);
  EXPECT_EQ(j.at("optimum").at("scenarios").at(0).at("name"), "base");
  EXPECT_LT(j.at("objective").at("optimum").get<double>(),
            j.at("objective").at("baseline").get<double>());
  EXPECT_EQ(j.at("history").size(), j.at("optimizer").at("evaluations").get<std::size_t>());
}

TEST(DesignCli, NoFeasibleDesignExitsOneAndWritesNoConfig) {
  const auto dir = TestDir();
  const std::string designed = (dir / "never.yaml").string();
  // |lambda| <= 1 rad/s is out of reach for any gains in the bounds.
  const CliResult r =
      RunCli({"design", Example("design_xy_table_5_18.yaml"), "-o", designed, "--report",
              (dir / "r.json").string(), "-q", "--set", "optimizer.max_evaluations=20", "--set",
              "constraints.poles.0.max_abs_rad_s=1"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_TRUE(Has(r.err, "no usable feasible design"));
  EXPECT_FALSE(std::filesystem::exists(designed));
  EXPECT_FALSE(ReadJson(dir / "r.json").at("objective").at("feasible").get<bool>());
}

// Long (about 30 s on 2 cores): 8 cobyla starts, 1600 evaluations of 6 simulations each.
TEST(DesignCliLong, RtRobotW1BeatsTheHandTunedDesignByFortyPercent) {
  const auto dir = TestDir();
  const std::string designed = (dir / "rt.yaml").string();
  const CliResult r = RunCli({"design", Example("design_rt_robot_w1.yaml"), "-o", designed,
                              "--report", (dir / "r.json").string(), "-q"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json rep = ReadJson(dir / "r.json");
  // The baseline is the thesis's hand-tuned design; its worst case is est0/plus20.
  EXPECT_NEAR(rep.at("objective").at("baseline").get<double>(), 0.125552, 1e-6);
  const double ratio = rep.at("objective").at("ratio").get<double>();
  RecordProperty("worst_case_ratio", std::to_string(ratio));
  EXPECT_LE(ratio, 0.60);
  EXPECT_TRUE(rep.at("optimum").at("feasible").get<bool>());
  for (const auto& c : rep.at("constraints")) EXPECT_LE(c.at("optimum").get<double>(), 1e-6);
  // The designed config's own pole check: |lambda| <= 25 rad/s at t = 0.27 s without the lag.
  const CliResult poles =
      RunCli({"poles", designed, "--at", "0.27", "--no-actuator-states", "--json"});
  ASSERT_EQ(poles.code, 0) << poles.err;
  // Named: a range-for over .at() of the temporary would read the destroyed JSON.
  const nlohmann::json poles_json = nlohmann::json::parse(poles.out);
  for (const auto& p : poles_json.at("poles"))
    EXPECT_LE(p.at("natural_frequency_rad_s").get<double>(), 25.0 * (1 + 1e-6));
}

TEST(DesignCli, XyTableBeatsTheThesisDesignWithinTheChatteringLimit) {
  const auto dir = TestDir();
  const std::string designed = (dir / "xy.yaml").string();
  const CliResult r = RunCli({"design", Example("design_xy_table_5_18.yaml"), "-o", designed,
                              "--report", (dir / "r.json").string(), "-q"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json rep = ReadJson(dir / "r.json");
  EXPECT_LT(rep.at("objective").at("ratio").get<double>(), 0.5);
  for (const char* w : {"omega0_x_rad_s", "omega0_y_rad_s"})
    EXPECT_LE(Optimum(rep, w), 2 * M_PI * 5 + 1e-12) << w;
  // Cross-check by simulation: the third-cycle mean |e| of both axes, designed vs the thesis's
  // design (both with the velocity from differences).
  const auto third_cycle = [](const nlohmann::json& j) {
    return j.at("metrics").at("x").at("window").at("mean_abs_error").get<double>() +
           j.at("metrics").at("y").at("window").at("mean_abs_error").get<double>();
  };
  const double designed_mae = third_cycle(SimulateJson({designed}));
  const double thesis_mae = third_cycle(SimulateJson(
      {Example("xy_table_5_18_adaptive.yaml"), "--set", "sampling.velocity=difference"}));
  EXPECT_LT(designed_mae, thesis_mae);
  EXPECT_NEAR(thesis_mae / 1e-3, rep.at("objective").at("baseline").get<double>(), 1e-9);
}

}  // namespace
}  // namespace adaptune::cli::testing

namespace adaptune::cli::testing {
namespace {

// The run metrics of a design report's scenario equal those `simulate --json` prints, bit for bit.
void ExpectReportMatchesSimulate(const nlohmann::json& scenario, const nlohmann::json& sim) {
  for (const auto& m : scenario.at("metrics")) {
    const std::string out = m.at("output");
    const nlohmann::json& s = sim.at("metrics").at(out);
    EXPECT_EQ(m.at("run").at("max_abs").get<double>(), s.at("max_abs_error").get<double>()) << out;
    EXPECT_EQ(m.at("run").at("mean_abs").get<double>(), s.at("mean_abs_error").get<double>())
        << out;
    EXPECT_EQ(m.at("run").at("rms").get<double>(), s.at("rms_error").get<double>()) << out;
    EXPECT_EQ(m.at("window").at("mean_abs").get<double>(),
              s.at("window").at("mean_abs_error").get<double>())
        << out;
  }
}

TEST(DesignCli, XyTableWithObserverBeatsTheThesisDesignWithinTheChatteringLimit) {
  const auto dir = TestDir();
  const std::string designed = (dir / "xy_observer.yaml").string();
  const CliResult r = RunCli({"design", Example("design_xy_table_5_18_observer.yaml"), "-o",
                              designed, "--report", (dir / "r.json").string(), "-q"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json rep = ReadJson(dir / "r.json");
  const double ratio = rep.at("objective").at("ratio").get<double>();
  EXPECT_LT(ratio, 0.6);
  for (const char* w : {"omega0_x_rad_s", "omega0_y_rad_s"})
    EXPECT_LE(Optimum(rep, w), 2 * M_PI * 5 + 1e-12) << w;
  EXPECT_TRUE(rep.at("optimum").at("scenarios").at(0).at("observer").get<bool>());
  // The baseline is the thesis's design with the same observer and encoders, and the report's
  // numbers are those of `simulate` (which designs the same observer) for both points.
  CliResult sim;
  const nlohmann::json thesis =
      SimulateJson({Example("xy_table_5_18_adaptive_observer.yaml")}, &sim);
  ASSERT_EQ(sim.code, 0) << sim.err;
  ASSERT_TRUE(thesis.contains("observer"));
  ExpectReportMatchesSimulate(rep.at("baseline").at("scenarios").at(0), thesis);
  const nlohmann::json optimum = SimulateJson({designed}, &sim);
  ASSERT_EQ(sim.code, 0) << sim.err;
  ASSERT_TRUE(optimum.contains("observer"));
  ExpectReportMatchesSimulate(rep.at("optimum").at("scenarios").at(0), optimum);
  const auto third_cycle = [](const nlohmann::json& j) {
    return j.at("metrics").at("x").at("window").at("mean_abs_error").get<double>() +
           j.at("metrics").at("y").at("window").at("mean_abs_error").get<double>();
  };
  EXPECT_LT(third_cycle(optimum), third_cycle(thesis));
  EXPECT_NEAR(third_cycle(optimum) / third_cycle(thesis), ratio, 1e-12);
}

}  // namespace
}  // namespace adaptune::cli::testing

namespace adaptune::cli::testing {
namespace {

// simulate -> identify -> design: scenarios drawn from the identification's covariance.
TEST(DesignCli, ScenariosSampledFromAnIdentificationReport) {
  const auto dir = TestDir();
  ASSERT_EQ(RunCli({"simulate", Example("identify_xy_table_sim.yaml"), "-o",
                    (dir / "xy_table_log.csv").string()})
                .code,
            0);
  WriteText(dir / "spec.yaml", ReadText(Example("identify_xy_table_idim.yaml")));
  const CliResult id =
      RunCli({"identify", (dir / "spec.yaml").string(), "-o", (dir / "fitted.yaml").string(),
              "--report", (dir / "report.json").string()});
  ASSERT_EQ(id.code, 0) << id.err;
  WriteText(dir / "problem.yaml",
            "base: " + Example("xy_table_5_18_adaptive_observer.yaml") +
                "\n"
                "scenarios:\n"
                "  - {name: nominal}\n"
                "  - {samples: {from: report.json, parameters: [P1, P2, P3, P4], count: 6, "
                "seed: 2}}\n"
                "variables:\n"
                "  - {name: w0, path: controller.gains.omega0_rad_s, lower: 6.3, upper: 31.4}\n"
                "objective:\n"
                "  window_s: [8, 12]\n"
                "  terms: [{output: x, metric: mean_abs, over: window, scale: 1.0e-3}]\n"
                "optimizer: {algorithm: bobyqa, max_evaluations: 4}\n");
  const auto run = [&](const std::string& name) {
    const CliResult r = RunCli(
        {"design", (dir / "problem.yaml").string(), "--report", (dir / name).string(), "-q"});
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    return ReadJson(dir / name);
  };
  const nlohmann::json a = run("a.json"), b = run("b.json");
  EXPECT_EQ(a.at("scenario_changes"), b.at("scenario_changes"));  // seeded
  const nlohmann::json id_report = ReadJson(dir / "report.json");
  const nlohmann::json& changes = a.at("scenario_changes");
  ASSERT_EQ(changes.size(), 7u);
  EXPECT_EQ(changes.at(1).at("name"), "sample0");
  EXPECT_EQ(changes.at(6).at("name"), "sample5");
  // Every draw is a plant parameter within 6 sigma of the fit (about 1e-9 to fail by chance).
  for (std::size_t k = 1; k < changes.size(); ++k) {
    const auto& set = changes.at(k).at("set");
    ASSERT_EQ(set.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      const std::string s = set.at(i);
      const auto& p = id_report.at("parameters").at(i);
      const std::string prefix = "plant.parameters." + p.at("name").get<std::string>() + "=";
      ASSERT_EQ(s.rfind(prefix, 0), 0u) << s;
      const double v = std::stod(s.substr(prefix.size()));
      EXPECT_NEAR(v, p.at("value").get<double>(), 6 * p.at("sigma").get<double>()) << s;
      EXPECT_NE(v, p.at("value").get<double>()) << s;
    }
    EXPECT_EQ(a.at("baseline").at("scenarios").at(k).at("status"), "ok");
  }
}

}  // namespace
}  // namespace adaptune::cli::testing

namespace adaptune::cli::testing {
namespace {

// Corner scenarios: the robust XY-table problem (reduced budget) beats the thesis design's worst
// case, and each corner's report numbers are those of `simulate` with the corner's changes.
TEST(DesignCli, RobustXyTableOverParameterCorners) {
  const auto dir = TestDir();
  const std::string designed = (dir / "robust.yaml").string();
  const CliResult r = RunCli({"design", Example("design_xy_table_5_18_observer_robust.yaml"), "-o",
                              designed, "--report", (dir / "r.json").string(), "-q", "--set",
                              "optimizer.max_evaluations=120"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json rep = ReadJson(dir / "r.json");
  EXPECT_EQ(rep.at("scenarios"), (nlohmann::json{"nominal", "all+20%", "all-20%"}));
  EXPECT_LT(rep.at("objective").at("ratio").get<double>(), 0.8);
  const nlohmann::json& changes = rep.at("scenario_changes");
  ASSERT_EQ(changes.size(), 3u);
  const nlohmann::json& up = changes.at(1).at("set");
  ASSERT_EQ(up.size(), 4u);
  EXPECT_EQ(up.at(0), "plant.parameters.P1=55.799999999999997");  // 46.5 kg x 1.2
  EXPECT_EQ(up.at(3), "plant.parameters.P4=18");                  // 15 N x 1.2
  for (std::size_t k = 1; k < 3; ++k) {
    std::vector<std::string> args = {designed};
    for (const auto& a : changes.at(k).at("set")) {
      args.push_back("--set");
      args.push_back(a.get<std::string>());
    }
    CliResult sim;
    const nlohmann::json j = SimulateJson(args, &sim);
    ASSERT_EQ(sim.code, 0) << sim.err;
    ExpectReportMatchesSimulate(rep.at("optimum").at("scenarios").at(k), j);
  }
}

}  // namespace
}  // namespace adaptune::cli::testing

namespace adaptune::cli::testing {
namespace {

TEST(DesignCli, AFailedObserverDesignIsReportedAndNoDesignIsWritten) {
  const auto dir = TestDir();
  WriteText(dir / "problem.yaml",
            "base: " + Example("xy_table_5_18_adaptive_observer.yaml") +
                "\n"
                "scenarios:\n"
                "  - {name: good}\n"
                "  - {name: bad, set: {observer: {type: gains, axes: {x: {K: [0, 0]}, "
                "y: {K: [0.5, 10]}}}}}\n"
                "variables:\n"
                "  - {name: w0, path: controller.gains.omega0_rad_s, lower: 6.3, upper: 31.4}\n"
                "objective:\n"
                "  terms: [{output: x, metric: max_abs}]\n"
                "optimizer: {algorithm: bobyqa, max_evaluations: 3}\n");
  const std::string designed = (dir / "none.yaml").string();
  const CliResult r = RunCli({"design", (dir / "problem.yaml").string(), "--json", "-o", designed});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(designed));
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& bad = j.at("baseline").at("scenarios").at(1);
  EXPECT_EQ(bad.at("status"), "observer_failed");
  EXPECT_TRUE(bad.at("observer").get<bool>());
  EXPECT_NE(bad.at("message").get<std::string>().find("axis 0: predictor A - K C is not stable"),
            std::string::npos)
      << bad;
  EXPECT_EQ(j.at("baseline").at("scenarios").at(0).at("status"), "ok");
}

}  // namespace
}  // namespace adaptune::cli::testing
