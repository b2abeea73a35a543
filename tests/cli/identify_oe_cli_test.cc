// End-to-end tests of `adaptune identify` with `method: oe`: the shipped EMPS closed-loop spec
// through the built binary (estimates against the library's documented numbers, the PULSES
// validation, the fitted YAML as its own --expect file and exit 3 when perturbed), --validate for
// an oe spec, bad oe sections (exit 2 with the message) and the synthesised flexible XY-table's
// spring stiffness recovered by the open-loop example.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/app.h"
#include "cli_test_util.h"
#include "emps_cli_util.h"
#include "tests/run_binary.h"

namespace adaptune::cli::testing {
namespace {

std::string EmpsOeArgs() { return EmpsIdentifyArgs("identify_emps_oe.yaml"); }

double Value(const nlohmann::json& report, const std::string& name) {
  for (const auto& p : report["parameters"])
    if (p["name"] == name) return p["value"].get<double>();
  ADD_FAILURE() << "no parameter " << name;
  return std::nan("");
}

TEST(IdentifyOeCliTest, EmpsClosedLoopFromIdimEndToEnd) {
  SKIP_IF_NO_EMPS();
  const auto dir = TestDir();
  const std::string fitted = (dir / "fitted.yaml").string();
  const std::string report = (dir / "report.json").string();
  const auto r = test::RunBinary(EmpsOeArgs() + " -o " + Q(fitted) + " --report " + Q(report) +
                                     " --expect " + Q(Example("expected_emps_oe.yaml")),
                                 true);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Has(r.out, "oe, plant emps, excitation emps_cascade, initial idim: 24841 samples"));
  EXPECT_TRUE(Has(r.out, "initial from idim (model emps): M 95.1089 Fv 203.503"));
  EXPECT_TRUE(Has(r.out, "status: converged"));
  EXPECT_TRUE(Has(r.out, "expected_emps_oe.yaml: all 4 parameters within tolerance"));
  EXPECT_TRUE(HasRegex(r.out, R"(estimation  DATA_EMPS q \(simulated\): relative error 0\.00)"));
  EXPECT_TRUE(HasRegex(r.out, R"(validation  DATA_EMPS_PULSES q \(simulated\): relative error )"));
  const nlohmann::json j = nlohmann::json::parse(ReadText(report));
  EXPECT_EQ(j["method"], "oe");
  EXPECT_EQ(j["status"], "converged");
  // docs/output_error.md: M 95.034, Fv 206.59, Fc 20.166, offset -3.174, position RMS 1.7641 um.
  EXPECT_NEAR(Value(j, "M"), 95.03, 0.003 * 95.03);
  EXPECT_NEAR(Value(j, "Fv"), 206.6, 0.01 * 206.6);
  EXPECT_NEAR(Value(j, "Fc"), 20.17, 0.01 * 20.17);
  EXPECT_NEAR(Value(j, "offset"), -3.17, 0.05);
  // sigma is the HAC one (the position residuals are strongly coloured): a few per cent, several
  // times the classical one, which stays below 1 %.
  EXPECT_EQ(j["sigma_method"], "hac");
  for (const auto& p : j["parameters"]) {
    EXPECT_EQ(p["sigma"], p["sigma_hac"]) << p["name"];
    EXPECT_GT(p["sigma"].get<double>(), p["sigma_classical"].get<double>()) << p["name"];
    EXPECT_LT(p["sigma_pct"].get<double>(), 10.0) << p["name"];
    EXPECT_LT(p["sigma_classical"].get<double>(), 0.01 * std::abs(p["value"].get<double>()))
        << p["name"];
  }
  const auto& est = j["runs"][0]["quality"][0];
  EXPECT_EQ(est["signal"], "DATA_EMPS q");
  // The residual tests (MATLAB resid) against the closed loop's excitation, the reference: the
  // position residual of the estimation run is neither white nor independent of it.
  EXPECT_EQ(est["residual_analysis"]["whiteness"]["lags"], 25);
  EXPECT_FALSE(est["residual_analysis"]["whiteness"]["passes"].get<bool>());
  ASSERT_EQ(est["residual_analysis"]["independence"]["inputs"].size(), 1u);
  EXPECT_EQ(est["residual_analysis"]["independence"]["inputs"][0]["input"], "reference");
  EXPECT_TRUE(j["runs"][1]["quality"][0].contains("residual_analysis"));
  EXPECT_TRUE(HasRegex(r.out, R"(residuals: whiteness FAILS \(25 of 25 lags)")) << r.out;
  EXPECT_GT(est["residual_rms"].get<double>(), 1.70e-6);
  EXPECT_LT(est["residual_rms"].get<double>(), 1.77e-6);
  EXPECT_GT(est["fit_pct"].get<double>(), 99.99);
  EXPECT_EQ(j["runs"][0]["initial_state"]["q_dot"].get<double>(), 0.0);
  // The held-out run simulated with the fitted parameters.
  ASSERT_EQ(j["validation"].size(), 1u);
  EXPECT_EQ(j["validation"][0]["label"], "DATA_EMPS_PULSES");
  EXPECT_GT(j["validation"][0]["fit_pct"].get<double>(), 99.0);
  EXPECT_LT(j["validation"][0]["relative_error_pct"].get<double>(), 1.0);
  EXPECT_EQ(j["runs"][1]["samples"].get<int>(), j["runs"][1]["quality"][0]["samples"].get<int>());
  EXPECT_EQ(j["initial_idim"]["parameters"].size(), 4u);

  const std::string y = ReadText(fitted);
  EXPECT_TRUE(Has(y, "method: oe\nplant: emps\nexcitation: emps_cascade\ninitial: idim\n"));
  EXPECT_TRUE(Has(y, "  M: {value: 95.0"));
  // The fitted file is its own --expect file (the fit is deterministic) ...
  const auto same = test::RunBinary(EmpsOeArgs() + " --expect " + Q(fitted) + " --rtol 1e-12");
  EXPECT_EQ(same.code, 0) << same.out;
  EXPECT_TRUE(Has(same.out, "all 4 parameters within tolerance"));
  // ... and a perturbed copy drifts: exit 3 naming the parameter.
  std::string perturbed = y;
  const auto at = perturbed.find("  Fc: {value: ");
  ASSERT_NE(at, std::string::npos);
  perturbed.replace(at + 14, 2, "21");  // 20.1... -> 21.1...
  WriteText(dir / "perturbed.yaml", perturbed);
  const auto drift = test::RunBinary(
      EmpsOeArgs() + " --expect " + Q((dir / "perturbed.yaml").string()) + " --rtol 1e-3", true);
  EXPECT_EQ(drift.code, 3) << drift.out;
  EXPECT_TRUE(HasRegex(drift.out, R"(perturbed\.yaml: Fc = 20\.1\d+ N; expected 21\.1)"))
      << drift.out;
  EXPECT_FALSE(Has(drift.out, "M = 95"));
}

TEST(IdentifyOeCliTest, ValidateFlagSimulatesTheHeldOutRun) {
  SKIP_IF_NO_EMPS();
  const auto dir = TestDir();
  // The shipped spec without its validation run; PULSES comes from --validate.
  std::string text = ReadText(Example("identify_emps_oe.yaml"));
  const auto line = text.find("  - {file: ../shared/data/emps/DATA_EMPS_PULSES.mat");
  ASSERT_NE(line, std::string::npos);
  text.erase(line, text.find('\n', line) - line + 1);
  WriteText(dir / "spec.yaml", text);
  const auto r = RunCli({"identify", (dir / "spec.yaml").string(), "--set", "runs.0.file=" + kEmps,
                         "--validate", kPulses, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["validation"].size(), 1u);
  EXPECT_EQ(j["validation"][0]["signal"], "DATA_EMPS_PULSES.mat q");
  EXPECT_GT(j["validation"][0]["fit_pct"].get<double>(), 99.0);
  EXPECT_GT(j["validation"][0]["relative_error_pct"].get<double>(), 0.0);
  EXPECT_EQ(j["runs"][1]["role"], "validation");
}

TEST(IdentifyOeCliTest, EmpsAsymmetricFrictionFromTheAsymmetricIdim) {
  SKIP_IF_NO_EMPS();
  const auto r = RunCli({"identify", Example("identify_emps_oe_asymmetric.yaml"), "--set",
                         "runs.0.file=" + kEmps, "--set", "runs.1.file=" + kPulses, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  // idim's values carried over by name (identify_emps_idim_asymmetric.yaml: M 95.154, ...).
  EXPECT_NEAR(j["initial_idim"]["parameters"][0]["value"].get<double>(), 95.154, 1e-3);
  // docs/output_error.md, asymmetric: M 95.02, Fv+ 172.1, Fc+ 19.72, Fv- 244.9, Fc- 20.30,
  // position RMS 1.439 um (below the symmetric model's 1.764 um).
  EXPECT_NEAR(Value(j, "M"), 95.02, 0.003 * 95.02);
  EXPECT_NEAR(Value(j, "Fv_pos"), 172.1, 0.01 * 172.1);
  EXPECT_NEAR(Value(j, "Fc_pos"), 19.72, 0.01 * 19.72);
  EXPECT_NEAR(Value(j, "Fv_neg"), 244.9, 0.01 * 244.9);
  EXPECT_NEAR(Value(j, "Fc_neg"), 20.30, 0.01 * 20.30);
  EXPECT_EQ(Value(j, "offset"), 0.0);
  const double rms = j["runs"][0]["quality"][0]["residual_rms"].get<double>();
  EXPECT_GT(rms, 1.40e-6);
  EXPECT_LT(rms, 1.48e-6);
}

std::vector<std::string> XyArgs(const std::string& log) {
  return {"identify", Example("identify_xy_flex_oe.yaml"),
          "--set",    "runs.0.file=" + log,
          "--set",    "runs.1.file=" + log,
          "--set",    "runs.2.file=" + log};
}

TEST(IdentifyOeCliTest, BadOeSectionsExitTwoWithTheReason) {
  // Any existing file passes the spec's path check; the spec is rejected before it is read.
  const std::vector<std::string> base = XyArgs(Example("identify_xy_flex_sim.yaml"));
  auto with = [&](const std::string& set) {
    std::vector<std::string> a = base;
    a.push_back("--set");
    a.push_back(set);
    return RunCli(a);
  };
  const auto typo = with("oe.estimat={}");
  EXPECT_EQ(typo.code, 2);
  EXPECT_TRUE(Has(typo.err, "unknown field oe.estimat"));
  const auto name = with("oe.estimate.kk={}");
  EXPECT_EQ(name.code, 2);
  EXPECT_TRUE(Has(name.err,
                  "oe.estimate.kk: unknown parameter of plant xy_table_flexible; known: m1, m2, "
                  "me, my, J1, J3, k, W1, W2, W3"));
  const auto bounds = with("oe.estimate.k.initial=5");
  EXPECT_EQ(bounds.code, 2);
  EXPECT_TRUE(Has(bounds.err,
                  "oe.estimate.k.initial = 5; expected an initial value within "
                  "[0.01, 2] N m/rad"));
  const auto input = with("oe.channels.inputs={T1: T1_cmd}");
  EXPECT_EQ(input.code, 2);
  EXPECT_TRUE(Has(input.err, "expected a channel for every plant input (T1, T3)"));
  // A spec line in the file: its own line and column.
  const auto dir = TestDir();
  std::string text = ReadText(Example("identify_xy_flex_oe.yaml"));
  text += "  windows: 3\n";
  WriteText(dir / "bad.yaml", text);
  std::vector<std::string> a = base;
  a[1] = (dir / "bad.yaml").string();
  const auto key = RunCli(a);
  EXPECT_EQ(key.code, 2);
  EXPECT_TRUE(Has(key.err, "bad.yaml:" + LineCol(text, "windows") + ": unknown field oe.windows"));
}

TEST(IdentifyOeCliTest, XyTableSpringStiffnessRecoveredFromTheSynthesisedLog) {
  const auto dir = TestDir();
  const std::string log = (dir / "xy_flex_log.csv").string();
  const auto sim =
      test::RunBinary("simulate " + Q(Example("identify_xy_flex_sim.yaml")) + " -o " + Q(log));
  ASSERT_EQ(sim.code, 0) << sim.out;
  WriteText(dir / "expected.yaml", "parameters:\n  k: {value: 0.2, rtol: 0.02}   # N m/rad\n");
  std::vector<std::string> args = XyArgs(log);
  for (const char* a : {"--expect", "", "--json"}) args.push_back(a);
  args[args.size() - 2] = (dir / "expected.yaml").string();
  const auto r = RunCli(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const double k = Value(j, "k");
  EXPECT_NEAR(k, 0.2, 0.02 * 0.2);
  double sigma = 0;
  for (const auto& p : j["parameters"])
    if (p["name"] == "k") sigma = p["sigma"].get<double>();
  EXPECT_GT(sigma, 0.0);
  EXPECT_LT(std::abs(k - 0.2), 4.0 * sigma + 1e-3 * 0.2);
  ASSERT_EQ(j["runs"].size(), 3u);
  for (const auto& run : j["runs"]) {
    EXPECT_EQ(run["samples"].get<int>(), 500);
    for (const auto& q : run["quality"]) {
      EXPECT_LT(q["residual_rms"].get<double>(), 2e-5);  // m
      // Open loop: the residual tests run against the plant's inputs.
      ASSERT_TRUE(q.contains("residual_analysis")) << q;
      EXPECT_GE(q["residual_analysis"]["independence"]["inputs"].size(), 1u);
    }
  }
  // A wrong spring stiffness is caught by --expect.
  WriteText(dir / "wrong.yaml", "parameters:\n  k: {value: 0.25, rtol: 0.02}\n");
  args[args.size() - 2] = (dir / "wrong.yaml").string();
  const auto wrong = RunCli(args);
  EXPECT_EQ(wrong.code, 3);
  EXPECT_TRUE(Has(wrong.err, "k = 0.19999"));
}

}  // namespace
}  // namespace adaptune::cli::testing
