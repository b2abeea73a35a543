// Tests of `method: oe` in the identification spec (identify/identify_spec.h): synthesise then
// recover the EMPS plant in open loop from two logged runs written as CSV, the spec path against
// the library's own EMPS closed-loop problem (identify/oe_emps.h) on the measured run, the
// validation simulation, and bad oe sections (file:line, field, value, rule).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "data/logged_run.h"
#include "identify/identify_spec.h"
#include "identify/oe_emps.h"
#include "identify/output_error.h"
#include "tests/identify/identify_test_util.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

const std::string kEmps = std::string(ADAPTUNE_SHARED_DATA_DIR) + "/emps/DATA_EMPS.mat";
const std::string kPulses = std::string(ADAPTUNE_SHARED_DATA_DIR) + "/emps/DATA_EMPS_PULSES.mat";

std::filesystem::path TestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("adaptune_identify_oe_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ::adaptune::test_cleanup::RemoveWhenTestEnds(dir);
  return dir;
}

using identify_testing::ExpectInvalid;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

const FittedParameter& Param(const ParameterFit& fit, const std::string& name) {
  for (const auto& p : fit.parameters)
    if (p.name == name) return p;
  throw std::runtime_error("no parameter " + name);
}

// The true EMPS-like axis of the synthetic runs [kg, N s/m, N, N].
constexpr double kM = 80.0, kFv = 150.0, kFc = 15.0, kOffset = -2.0;

// Simulates the EMPS plant (Coulomb + viscous) under the open-loop force f(t) = a sin(w t) +
// b sin(3.1 w t) for n samples at 1 kHz from q(0) = q0 at rest and writes t, q, f to a CSV.
std::string WriteEmpsRun(const std::filesystem::path& path, double a, double b, double w, double q0,
                         int n) {
  OutputErrorProblem pr;
  pr.plant_model = "emps";
  pr.parameter_values = {{"M", kM}, {"Fv", kFv}, {"Fc", kFc}, {"offset", kOffset}};
  pr.estimate = {{"M"}};
  pr.outputs = {"q"};
  OutputErrorRun run;
  run.sample_period_s = 1e-3;
  std::vector<double> t(n), f(n);
  for (int k = 0; k < n; ++k) {
    t[k] = 1e-3 * k;
    f[k] = a * std::sin(w * t[k]) + b * std::sin(3.1 * w * t[k]);
  }
  run.inputs = {f};
  run.measured = {std::vector<double>(n, 0.0)};
  run.initial_state = {q0, 0.0};
  pr.runs = {run};
  const auto sim = SimulateOutputErrorRuns(pr, OutputErrorOptions{}, {});
  EXPECT_TRUE(sim[0].ok) << sim[0].message;
  LoggedRun log;
  log.Add("t", "s", t);
  log.Add("q", "m", sim[0].simulated[0]);
  log.Add("f", "N", f);
  WriteLoggedRun(log, path.string());
  return path.string();
}

// An open-loop oe spec over runs `files` (estimation), plus `validation` if not empty.
std::string OpenLoopSpec(const std::filesystem::path& dir, const std::vector<std::string>& files,
                         const std::string& validation = "") {
  std::string runs;
  for (std::size_t i = 0; i < files.size(); ++i)
    runs += "  - {file: " + files[i] + ", label: run" + std::to_string(i) + "}\n";
  if (!validation.empty())
    runs += "  - {file: " + validation + ", label: held, role: validation}\n";
  const std::string text =
      "method: oe\n"
      "runs:\n" +
      runs +
      "oe:\n"
      "  plant: {model: emps}\n"
      "  channels:\n"
      "    inputs: {tau: f}\n"
      "    outputs: {q: q}\n"
      "  initial_state: {q: q, q_dot: 0}\n"
      "  estimate:\n"
      "    M: {initial: 100, lower: 1}\n"
      "    Fv: {initial: 200, lower: 0}\n"
      "    Fc: {initial: 10, lower: 0}\n"
      "    offset: {initial: 0, lower: -50, upper: 50}\n";
  const auto path = dir / "spec.yaml";
  std::ofstream(path) << text;
  return path.string();
}

TEST(IdentifyOeTest, RecoversEmpsParametersFromTwoOpenLoopRunsAndValidates) {
  const auto dir = TestDir();
  const std::string a = WriteEmpsRun(dir / "a.csv", 300.0, 80.0, 2.0 * M_PI * 0.5, 0.1, 4000);
  const std::string b = WriteEmpsRun(dir / "b.csv", 200.0, 120.0, 2.0 * M_PI * 0.8, -0.05, 3000);
  const std::string c = WriteEmpsRun(dir / "c.csv", 250.0, 60.0, 2.0 * M_PI * 0.3, 0.0, 3000);
  const IdentifySpec spec = LoadIdentifySpec(OpenLoopSpec(dir, {a, b}, c));
  EXPECT_EQ(spec.method, "oe");
  EXPECT_FALSE(spec.has_idim_model);
  const IdentificationResult res = RunIdentification(spec);
  ASSERT_TRUE(res.IsSolutionUsable()) << res.SolverMessage();
  EXPECT_EQ(res.Fit().method, "oe");
  EXPECT_EQ(res.oe.num_residuals, 7000);
  // Noise-free data from the same RK4 simulation: the truth is the exact optimum.
  EXPECT_NEAR(Param(res.Fit(), "M").value, kM, 1e-6 * kM);
  EXPECT_NEAR(Param(res.Fit(), "Fv").value, kFv, 1e-6 * kFv);
  EXPECT_NEAR(Param(res.Fit(), "Fc").value, kFc, 1e-5 * kFc);
  EXPECT_NEAR(Param(res.Fit(), "offset").value, kOffset, 1e-5);
  ASSERT_EQ(res.runs.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(res.runs[i].quality.size(), 1u) << i;
    EXPECT_LT(res.runs[i].quality[0].residual_rms, 1e-9) << i;  // [m]
    EXPECT_GT(res.runs[i].quality[0].fit_pct, 99.9999) << i;
  }
  EXPECT_EQ(res.runs[2].quality[0].signal, "held q");
  EXPECT_EQ(res.runs[2].rows, 3000);
  EXPECT_EQ(res.runs[1].initial_state, (std::vector<double>{-0.05, 0.0}));

  // The validation figures are those of the simulated output: a wrong mass shows in them.
  IdentifySpec off = spec;
  off.runs.pop_back();
  off.oe.estimate = {{"Fv", 200.0}};
  off.oe.parameter_values["M"] = 0.5 * kM;
  off.runs.push_back(spec.runs[2]);
  const IdentificationResult bad = RunIdentification(off);
  ASSERT_TRUE(bad.IsSolutionUsable());
  EXPECT_GT(bad.runs[2].quality[0].relative_error_pct, 1.0);
  EXPECT_LT(bad.runs[2].quality[0].fit_pct, 99.0);

  // Report and fitted YAML carry the method and the validation figures.
  const std::string json = ReportJson(spec, res);
  EXPECT_NE(json.find("\"method\": \"oe\""), std::string::npos);
  EXPECT_NE(json.find("\"validation\""), std::string::npos);
  const std::string yaml = FittedParametersYaml(spec, res);
  EXPECT_NE(yaml.find("method: oe\nplant: emps\nexcitation: open_loop\ninitial: given\n"),
            std::string::npos)
      << yaml;
}

TEST(IdentifyOeTest, WindowsMakeSegmentsAndInitialStatesAreEstimated) {
  const auto dir = TestDir();
  const std::string a = WriteEmpsRun(dir / "a.csv", 300.0, 80.0, 2.0 * M_PI * 0.5, 0.1, 4000);
  IdentifySpec spec = LoadIdentifySpec(OpenLoopSpec(dir, {a, a}));
  spec.runs[0].selection.window_start_s = 0.5;
  spec.runs[0].selection.window_end_s = 1.5;
  spec.runs[1].selection.window_start_s = 2.0;
  spec.runs[1].selection.window_end_s = 3.0;
  // The segments start in motion; their state (q at the sample, q_dot = 0) is only a guess.
  spec.oe.estimate_initial_state = {"q", "q_dot"};
  const IdentificationResult res = RunIdentification(spec);
  ASSERT_TRUE(res.IsSolutionUsable()) << res.SolverMessage();
  EXPECT_EQ(res.runs[0].rows, 1001);
  EXPECT_NEAR(Param(res.Fit(), "M").value, kM, 1e-4 * kM);
  EXPECT_NEAR(Param(res.Fit(), "Fv").value, kFv, 1e-4 * kFv);
  EXPECT_NEAR(Param(res.Fit(), "Fc").value, kFc, 1e-3 * kFc);
  // The fitted initial velocity is the true one: q' at t = 0.5 s, from the logged q.
  const LoggedRun log = ReadLoggedRun(a);
  const auto& q = log.Get("q").values;
  EXPECT_NEAR(res.runs[0].initial_state[1], (q[501] - q[499]) / 2e-3, 1e-3);
}

TEST(IdentifyOeTest, SpecMatchesTheLibraryEmpsProblem) {
  if (!std::filesystem::exists(kEmps) || !std::filesystem::exists(kPulses))
    GTEST_SKIP() << "EMPS data not found under " << ADAPTUNE_SHARED_DATA_DIR;
  // From the library's starting values, the spec's problem is the library's problem.
  const IdentifySpec spec =
      LoadIdentifySpec(std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/identify_emps_oe.yaml",
                       {"runs.0.file=" + kEmps, "runs.1.file=" + kPulses, "oe.initial=given",
                        "oe.plant.parameters={M: 95.109, Fv: 203.50, Fc: 20.393, offset: -3.165}"});
  IdentifySpec est = spec;
  est.runs.pop_back();
  const IdentificationResult res = RunIdentification(est);
  const OutputErrorSummary lib =
      FitOutputError(MakeEmpsOutputErrorProblem(ReadLoggedRun(kEmps)), OutputErrorOptions{});
  ASSERT_TRUE(res.IsSolutionUsable());
  ASSERT_TRUE(lib.IsSolutionUsable());
  EXPECT_EQ(res.oe.iterations, lib.iterations);
  for (const char* n : {"M", "Fv", "Fc", "offset"}) {
    EXPECT_EQ(Param(res.Fit(), n).value, Param(lib.fit, n).value) << n;
    EXPECT_EQ(Param(res.Fit(), n).sigma, Param(lib.fit, n).sigma) << n;
  }
  EXPECT_EQ(res.runs[0].quality[0].residual_rms, lib.fit.quality[0].residual_rms);
}

TEST(IdentifyOeTest, BadOeSectionsNameFileLineAndRule) {
  const auto dir = TestDir();
  const std::string a = WriteEmpsRun(dir / "a.csv", 300.0, 80.0, 2.0 * M_PI * 0.5, 0.1, 500);
  const std::string spec = OpenLoopSpec(dir, {a});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.estimat={}"}); },
                {"spec.yaml", "oe.estimat", "unknown"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.estimate.Mass={}"}); },
                {"oe.estimate.Mass", "unknown parameter of plant emps", "M, offset, Fc, Fv"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.estimate.M.initial=-5"}); },
                {"oe.estimate.M.initial = -5", "within [1, inf] kg"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.estimate.Fc={lower: 30}"}); },
                {"spec.yaml (--set oe.estimate.Fc)", "within [30, inf] N (initial 20.3)"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.channels.outputs={x: q}"}); },
                {"oe.channels.outputs.x", "unknown output; known: q"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.initial_state.v=0"}); },
                {"oe.initial_state.v", "unknown state of plant emps; known: q, q_dot"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.excitation=closed"}); },
                {"oe.excitation = closed", "one of open_loop, emps_cascade"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.excitation=emps_cascade"}); },
                {"oe.channels.inputs", "absent with excitation: emps_cascade"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.initial=idim"}); },
                {"oe.initial = idim", "idim needs the top-level model"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.options.substeps=0"}); },
                {"(--set oe.options.substeps): oe.options.substeps = 0; expected >= 1"});
  // In the file itself, the message gives the line and column.
  std::ofstream(dir / "bad.yaml") << ReadText(spec) << "  options: {substep: 2}\n";
  ExpectInvalid([&] { LoadIdentifySpec((dir / "bad.yaml").string()); },
                {"bad.yaml:15:13: unknown field oe.options.substep"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.plant.model=emp"}); }, {"oe.plant.model"});
  // Missing channel: found when the run is read, naming the file.
  const IdentifySpec s = LoadIdentifySpec(spec, {"oe.channels.outputs.q=qm"});
  ExpectInvalid([&] { RunIdentification(s); },
                {"a.csv: oe.channels.outputs.q = 'qm': no such channel (channels: t, q, f)"});
}

}  // namespace
}  // namespace adaptune
