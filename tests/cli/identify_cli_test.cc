// End-to-end tests of `adaptune identify`: the EMPS benchmark through the built binary (outputs,
// --json, --expect pass and drift with exit 3, --validate), bad runs and specs (exit 2 with the
// message), a never-moving axis (exit 0 with a warning), and the identify -> simulate pipeline
// through `model_parameters_file:` / `parameters_file:`.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/app.h"
#include "cli_test_util.h"
#include "data/logged_run.h"
#include "data/mat.h"
#include "emps_cli_util.h"
#include "tests/run_binary.h"

namespace adaptune::cli::testing {
namespace {

std::string EmpsArgs() { return EmpsIdentifyArgs("identify_emps_idim.yaml"); }

TEST(IdentifyCliTest, EmpsEndToEndWritesFittedYamlReportAndPassesExpect) {
  SKIP_IF_NO_EMPS();
  const auto dir = TestDir();
  const std::string fitted = (dir / "fitted.yaml").string();
  const std::string report = (dir / "report.json").string();
  const auto r = test::RunBinary(EmpsArgs() + " -o " + Q(fitted) + " --report " + Q(report) +
                                     " --expect " + Q(Example("expected_emps_idim.yaml")),
                                 true);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(HasRegex(r.out, R"(M\s+95\.10893511\s+0\.244004\s+0\.2566\s+kg\s+0\.10848\s)"));
  EXPECT_TRUE(HasRegex(r.out, R"(Fv\s+203\.5034388\s+4\.79095\s+2\.3542\s+N s/m\s+1\.14603\s)"));
  EXPECT_TRUE(Has(r.out, "cross-test  DATA_EMPS_PULSES axis 0: relative error 5.9824 %"));
  EXPECT_TRUE(Has(r.out, "all 4 parameters within tolerance"));
  const std::string y = ReadText(fitted);
  EXPECT_TRUE(Has(y, "sha256: 6cf6814ae14618795da0101aae2bb97ff0c6351b0501b5492751b02b07facf7e"));
  EXPECT_TRUE(Has(y, "  M: {value: 95.10893"));
  EXPECT_TRUE(Has(y, "method: idim"));
  const nlohmann::json j = nlohmann::json::parse(ReadText(report));
  EXPECT_EQ(j["parameters"].size(), 4u);
  EXPECT_NEAR(j["runs"][1]["quality"][0]["relative_error_pct"].get<double>(), 5.982, 5e-4);
  EXPECT_EQ(j["correlation"].size(), 4u);
  EXPECT_EQ(j["rows"].get<int>(), 2480);
  EXPECT_TRUE(j["timings_s"].contains("solve"));
  // The fitted file itself is a valid --expect file.
  const auto again = test::RunBinary(EmpsArgs() + " --expect " + Q(fitted) + " --rtol 1e-12");
  EXPECT_EQ(again.code, 0) << again.out;
}

TEST(IdentifyCliTest, JsonOnStdoutAndDriftExitsThree) {
  SKIP_IF_NO_EMPS();
  const auto dir = TestDir();
  const auto j = test::RunBinary(EmpsArgs() + " --json");
  ASSERT_EQ(j.code, 0);
  const nlohmann::json report = nlohmann::json::parse(j.out);
  EXPECT_EQ(report["method"], "idim");
  WriteText(dir / "drift.yaml", "parameters:\n  M: 95.10893511\n  Fc: {value: 21.0, rtol: 0.01}\n");
  const auto r =
      test::RunBinary(EmpsArgs() + " --expect " + Q((dir / "drift.yaml").string()), true);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(Has(r.out, "Fc = 20.39345274 N; expected 21 +- 0.21 (rtol 0.01, atol 0)"));
  EXPECT_FALSE(Has(r.out, "M = 95"));
}

// The same EMPS data as MAT 7.3 (HDF5) files go through matio, which the binary loads at run time
// only for such files; the estimates are the same as from the MATLAB 5 originals.
TEST(IdentifyCliTest, EmpsAsMat73FilesGiveTheSameEstimates) {
  SKIP_IF_NO_EMPS();
  const auto dir = TestDir();
  const std::string emps73 = (dir / "emps73.mat").string();
  const std::string pulses73 = (dir / "pulses73.mat").string();
  WriteMat(ReadMat(kEmps), emps73, {MatVersion::kMat73});
  WriteMat(ReadMat(kPulses), pulses73, {MatVersion::kMat73});
  const auto r =
      test::RunBinary("identify " + Q(Example("identify_emps_idim.yaml")) + " --set " +
                          Q("runs.0.file=" + emps73) + " --set " + Q("runs.1.file=" + pulses73),
                      true);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(HasRegex(r.out, R"(M\s+95\.10893511\s+0\.244004\s+0\.2566\s+kg\s+0\.10848\s)"))
      << r.out;
  EXPECT_TRUE(Has(r.out, "cross-test  DATA_EMPS_PULSES axis 0: relative error 5.9824 %")) << r.out;
}

TEST(IdentifyCliTest, ValidateFlagAddsACrossTest) {
  SKIP_IF_NO_EMPS();
  const auto dir = TestDir();
  // A spec with only the estimation run; the validation run comes from --validate.
  WriteText(dir / "spec.yaml",
            "model: emps_asymmetric\nruns: [{file: " + kEmps +
                "}]\nchannels: {axes: [{position: qm, force: vir, force_scale: gtau}]}\n"
                "preprocessing: {sample_period_s: 0.001, lowpass: {cutoff_hz: 100}, trim: "
                "{start_samples: 49}, decimate: 10}\n");
  const auto r = RunCli({"identify", (dir / "spec.yaml").string(), "--validate", kPulses});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(HasRegex(r.out, R"(cross-test\s+DATA_EMPS_PULSES.mat axis 0: relative error 5\.36)"))
      << r.out;
  EXPECT_TRUE(HasRegex(r.out, R"(Fv_neg\s+240\.42)"));
}

// A small one-axis CSV run of `n` samples: q = 0.1 sin(2 pi t), f = 2 q'' + 3 q' + sign(q').
std::string WriteRun(const std::filesystem::path& path, int n, bool still = false) {
  LoggedRun run;
  std::vector<double> t(n), q(n), f(n);
  for (int k = 0; k < n; ++k) {
    t[k] = 1e-3 * k;
    const double w = 2.0 * M_PI;
    q[k] = still ? 0.2 : 0.1 * std::sin(w * t[k]);
    const double dq = still ? 0.0 : 0.1 * w * std::cos(w * t[k]);
    f[k] = 2.0 * (still ? 0.0 : -0.1 * w * w * std::sin(w * t[k])) + 3.0 * dq +
           (dq > 0 ? 1.0 : (dq < 0 ? -1.0 : 0.0));
  }
  run.Add("t", "s", t);
  run.Add("q", "m", q);
  run.Add("f", "N", f);
  WriteLoggedRun(run, path.string());
  return path.string();
}

std::string OneAxisSpec(const std::filesystem::path& dir, const std::string& run) {
  const auto path = dir / "spec.yaml";
  WriteText(path, "model: emps\nruns: [{file: " + run +
                      "}]\nchannels: {axes: [{position: q, force: f}]}\n"
                      "preprocessing: {lowpass: {cutoff_hz: 50}, trim: {start_samples: 20, "
                      "end_samples: 20}}\n");
  return path.string();
}

TEST(IdentifyCliTest, ResidualAnalysisIsPrintedAndSeriesAreWrittenAsCsvAndMat) {
  SKIP_IF_NO_EMPS();
  const auto dir = TestDir();
  const std::string csv = (dir / "series.csv").string();
  const std::string mat = (dir / "series.mat").string();
  const std::string report = (dir / "report.json").string();
  const auto r =
      test::RunBinary(EmpsArgs() + " --residuals " + Q(csv) + " --report " + Q(report), true);
  ASSERT_EQ(r.code, 0) << r.out;
  // The existing columns keep their numbers; HAC sigma and the interval follow the unit.
  EXPECT_TRUE(HasRegex(
      r.out,
      R"(M\s+95\.10893511\s+0\.244004\s+0\.2566\s+kg\s+0\.10848\s+\[94\.630696, 95\.587174\])"))
      << r.out;
  EXPECT_TRUE(
      Has(r.out, "sigma: HAC (idim.covariance: hac), Newey-West, Bartlett bandwidth 34 samples"));
  EXPECT_TRUE(
      HasRegex(r.out, R"(residuals: whiteness (ok|FAILS) \(\d+ of 25 lags outside the 99 % band)"))
      << r.out;
  EXPECT_TRUE(Has(r.out, "input independence")) << r.out;
  const LoggedRun series = ReadLoggedRun(csv);
  const nlohmann::json j = nlohmann::json::parse(ReadText(report));
  // 2480 estimation rows and the PULSES cross-test rows.
  EXPECT_EQ(series.NumSamples(), 2480u + j["runs"][1]["rows"].get<std::size_t>());
  EXPECT_EQ(series.Get("validation").values.back(), 1.0);
  EXPECT_EQ(series.Get("residual").unit, "N");
  const auto& p0 = j["parameters"][0];
  EXPECT_GT(p0["sigma_hac"].get<double>(), 0.0);
  EXPECT_EQ(p0["sigma"], p0["sigma_hac"]);
  EXPECT_EQ(j["sigma_method"], "hac");
  EXPECT_EQ(j["runs"][0]["quality"][0]["residual_analysis"]["whiteness"]["lags"], 25);
  EXPECT_TRUE(j["runs"][1]["quality"][0].contains("residual_analysis"));
  // .mat: the same table.
  const auto m = test::RunBinary(EmpsArgs() + " --residuals " + Q(mat));
  ASSERT_EQ(m.code, 0) << m.out;
  const LoggedRun from_mat = ReadLoggedRun(mat);
  EXPECT_EQ(from_mat.Get("predicted").values, series.Get("predicted").values);
  // Another extension is bad input, before anything is written.
  const std::string txt = (dir / "series.txt").string();
  const auto bad = test::RunBinary(
      EmpsArgs() + " --residuals " + Q(txt) + " -o " + Q((dir / "fitted.yaml").string()), true);
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(Has(bad.out, "--residuals " + txt + ": extension '.txt'; expected .csv or .mat"))
      << bad.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "fitted.yaml"));
}

TEST(IdentifyCliTest, BadRunsExitTwoWithTheReason) {
  const auto dir = TestDir();
  const std::string good = WriteRun(dir / "good.csv", 3000);
  const std::string spec = OneAxisSpec(dir, good);
  const auto ok = RunCli({"identify", spec});
  EXPECT_EQ(ok.code, 0) << ok.err;

  auto missing = RunCli({"identify", spec, "--set", "channels.axes.0.force=tau"});
  EXPECT_EQ(missing.code, 2);
  EXPECT_TRUE(Has(missing.err,
                  "good.csv: channels.axes.0.force = 'tau': no such channel "
                  "(channels: t, q, f)"));

  // Non-monotonic time: swap two time stamps in the CSV text.
  std::string text = ReadText(good);
  const std::size_t a = text.find("\n0.0050000000000000001,");
  ASSERT_NE(a, std::string::npos) << text.substr(0, 300);
  text.replace(a + 1, 21, "0.0030000000000000001");
  WriteText(dir / "back.csv", text);
  const auto back = RunCli({"identify", spec, "--run", (dir / "back.csv").string()});
  EXPECT_EQ(back.code, 2);
  EXPECT_TRUE(Has(back.err, "back.csv: channel `t` at sample 6"));
  EXPECT_TRUE(Has(back.err, "strictly increasing"));

  std::string nan_text = ReadText(good);
  const std::size_t b = nan_text.find("\n0.01,");
  ASSERT_NE(b, std::string::npos);
  const std::size_t c = nan_text.find(',', b + 6);
  nan_text.replace(b + 6, c - (b + 6), "nan");
  WriteText(dir / "nan.csv", nan_text);
  const auto nan = RunCli({"identify", spec, "--run", (dir / "nan.csv").string()});
  EXPECT_EQ(nan.code, 2);
  EXPECT_TRUE(Has(nan.err, "nan.csv: channel `q` at sample 11"));

  const std::string tiny = WriteRun(dir / "tiny.csv", 30);
  const auto shortrun = RunCli({"identify", spec, "--run", tiny});
  EXPECT_EQ(shortrun.code, 2);
  EXPECT_TRUE(Has(shortrun.err, "tiny.csv: 30 samples; expected at least 45"));

  const auto no_file = RunCli({"identify", spec, "--run", (dir / "absent.csv").string()});
  EXPECT_EQ(no_file.code, 2);
  EXPECT_TRUE(Has(no_file.err, "--run = '"));
  EXPECT_TRUE(Has(no_file.err, "no such file"));

  const auto typo = RunCli({"identify", spec, "--set", "preprocessing.decimat=10"});
  EXPECT_EQ(typo.code, 2);
  EXPECT_TRUE(Has(typo.err, "decimat"));
}

TEST(IdentifyCliTest, NeverMovingAxisIsARankDeficiencyWarningNotAFailure) {
  const auto dir = TestDir();
  const std::string still = WriteRun(dir / "still.csv", 3000, true);
  const auto r = RunCli({"identify", OneAxisSpec(dir, still), "-o", (dir / "f.yaml").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Has(r.err, "never moves"));
  EXPECT_TRUE(Has(r.err, "rank deficiency"));
  EXPECT_TRUE(Has(r.err, "sigma = NaN for M, Fv, Fc"));
  EXPECT_TRUE(HasRegex(r.out, R"(M\s+\S+\s+nan)"));
  EXPECT_TRUE(Has(ReadText((dir / "f.yaml").string()), "identifiable: false"));
}

TEST(IdentifyCliTest, FittedParametersFeedSimulate) {
  const auto dir = TestDir();
  const std::string log = (dir / "xy_table_log.csv").string();
  const auto sim =
      test::RunBinary("simulate " + Q(Example("identify_xy_table_sim.yaml")) + " -o " + Q(log));
  ASSERT_EQ(sim.code, 0) << sim.out;
  const std::string fitted = (dir / "fitted.yaml").string();
  const auto id = test::RunBinary("identify " + Q(Example("identify_xy_table_idim.yaml")) +
                                  " --set " + Q("runs.0.file=" + log) + " -o " + Q(fitted));
  ASSERT_EQ(id.code, 0) << id.out;

  // A PD + full friction compensation config whose controller model comes from the fit.
  const std::string base =
      "plant:\n  model: xy_table\n  parameters_file: fitted.yaml\n"
      "controller:\n  type: pd\n  model: mass_coulomb_2\n  %MODEL%\n"
      "  gains: {omega0_rad_s: 25.132741228718345, beta: 0.7}\n  friction_compensation: 1.0\n"
      "trajectory: {type: xy_table_5_18, cycles: 1}\nsampling: {mode: sampled, rate_hz: 1000}\n";
  auto with = [&](const std::string& model) {
    std::string s = base;
    s.replace(s.find("%MODEL%"), 7, model);
    return s;
  };
  WriteText(dir / "from_file.yaml", with("model_parameters_file: fitted.yaml"));
  const auto from_file = RunCli({"simulate", (dir / "from_file.yaml").string(), "--json"});
  ASSERT_EQ(from_file.code, 0) << from_file.err;
  // The same values written inline give the same closed loop.
  const nlohmann::json fit =
      nlohmann::json::parse(RunCli({"identify", Example("identify_xy_table_idim.yaml"), "--set",
                                    "runs.0.file=" + log, "--json"})
                                .out);
  std::string inline_params = "model_parameters: {";
  std::string plant_params;
  for (const auto& p : fit["parameters"]) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "%s: %.17g", p["name"].get<std::string>().c_str(),
                  p["value"].get<double>());
    inline_params += std::string(inline_params.back() == '{' ? "" : ", ") + buf;
  }
  inline_params += "}";
  std::string inline_cfg = with(inline_params);
  // The plant's parameters P1, P2 (masses) and P3, P4 (its Coulomb friction) share the names.
  const double p1 = fit["parameters"][0]["value"];
  inline_cfg.replace(inline_cfg.find("parameters_file: fitted.yaml"), 28,
                     inline_params.substr(std::string("model_").size()));
  WriteText(dir / "inline.yaml", inline_cfg);
  const auto inline_run = RunCli({"simulate", (dir / "inline.yaml").string(), "--json"});
  ASSERT_EQ(inline_run.code, 0) << inline_run.err;
  const auto a = nlohmann::json::parse(from_file.out), b = nlohmann::json::parse(inline_run.out);
  EXPECT_EQ(a["metrics"], b["metrics"]);
  EXPECT_NEAR(p1, 46.5, 0.465);

  // A parameter the controller model does not have is an error naming the file.
  WriteText(dir / "wrong.yaml", "parameters:\n  Q7: {value: 1}\n");
  WriteText(dir / "bad.yaml", with("model_parameters_file: wrong.yaml"));
  const auto bad = RunCli({"simulate", (dir / "bad.yaml").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(Has(bad.err, "wrong.yaml"));
  EXPECT_TRUE(Has(bad.err, "unknown parameter; known: P1, P2, P3, P4"));
}

}  // namespace
}  // namespace adaptune::cli::testing
