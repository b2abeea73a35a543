// `adaptune pipeline`: the XY-table example end to end (simulate -> identify -> design -> emit ->
// poles), reproducibility, a failing step stopping the pipeline with its exit code, and bad
// pipeline files.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>
#include <vector>

#include "data/sha256.h"
#include "data/sim_config.h"
#include "tests/cli/cli_test_util.h"
#include "tests/run_binary.h"

namespace adaptune::cli::testing {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kAllOutputs = {"log.csv",
                                              "fitted.yaml",
                                              "identify_report.json",
                                              "controller.yaml",
                                              "design_report.json",
                                              "design_report.md",
                                              "controller_gains.yaml",
                                              "controller.ros2.yaml",
                                              "controller.h",
                                              "poles.json",
                                              "pipeline_report.json"};

std::string Quote(const std::string& s) { return "'" + s + "'"; }

nlohmann::json ReadJson(const fs::path& path) {
  return nlohmann::json::parse(ReadText(path.string()), nullptr, /*allow_exceptions=*/false);
}

// name -> value of a fitted-parameter YAML.
std::map<std::string, double> Fitted(const fs::path& path) {
  std::map<std::string, double> out;
  const YAML::Node n = YAML::LoadFile(path.string());
  for (const auto& kv : n["parameters"])
    out[kv.first.as<std::string>()] = kv.second["value"].as<double>();
  return out;
}

const nlohmann::json& StepOf(const nlohmann::json& report, const std::string& name) {
  for (const auto& s : report.at("steps"))
    if (s.at("name") == name) return s;
  static const nlohmann::json none;
  return none;
}

TEST(Pipeline, XyTableExampleEndToEnd) {
  const fs::path dir = TestDir() / "out";
  const test::ProcessResult p = test::RunBinary(
      "pipeline " + Quote(Example("pipeline_xy_table.yaml")) + " -d " + Quote(dir.string()), true);
  ASSERT_EQ(p.code, 0) << p.out;
  for (const auto& name : kAllOutputs) EXPECT_TRUE(fs::is_regular_file(dir / name)) << name;
  EXPECT_TRUE(Has(p.out, "== pipeline "));
  EXPECT_TRUE(HasRegex(p.out, "identify +ok"));

  // The report: every step ok, each output with the sha256 of the file as it is now.
  const nlohmann::json report = ReadJson(dir / "pipeline_report.json");
  ASSERT_TRUE(report.is_object());
  EXPECT_EQ(report["status"], "ok");
  EXPECT_EQ(report["exit_code"], 0);
  EXPECT_TRUE(report["failed_step"].is_null());
  ASSERT_EQ(report["steps"].size(), 5u);
  const std::vector<std::string> order = {"simulate", "identify", "design", "emit", "poles"};
  for (std::size_t i = 0; i < order.size(); ++i) {
    const nlohmann::json& s = report["steps"][i];
    EXPECT_EQ(s["name"], order[i]);
    EXPECT_EQ(s["status"], "ok") << s.dump(2);
    EXPECT_EQ(s["exit_code"], 0);
    EXPECT_GE(s["time_s"].get<double>(), 0.0);
    EXPECT_FALSE(s["commands"].empty());
    for (const auto& o : s["outputs"])
      EXPECT_EQ(o["sha256"], Sha256FileHex((dir / o["file"].get<std::string>()).string()))
          << o["file"];
  }
  EXPECT_EQ(StepOf(report, "emit")["outputs"].size(), 3u);

  // The fit recovers the synthesised table (P1..P4 = 46.5 kg, 4.3 kg, 50 N, 15 N) and passed
  // the example's --expect check.
  const std::map<std::string, double> fitted = Fitted(dir / "fitted.yaml");
  ASSERT_EQ(fitted.size(), 4u);
  EXPECT_NEAR(fitted.at("P1"), 46.5, 0.465);
  EXPECT_NEAR(fitted.at("P2"), 4.3, 0.086);
  EXPECT_NEAR(fitted.at("P3"), 50.0, 0.5);
  EXPECT_NEAR(fitted.at("P4"), 15.0, 0.15);
  EXPECT_EQ(StepOf(report, "identify")["figures"]["expect"]["result"], "within tolerance");

  // The designed controller uses the fitted model (and the design simulated the fitted plant),
  // and it loads back into simulate and poles.
  const SimulationConfig c = LoadSimulationConfig((dir / "controller.yaml").string());
  const std::vector<double> expected = {fitted.at("P1"), fitted.at("P2"), fitted.at("P3"),
                                        fitted.at("P4")};
  EXPECT_EQ(c.controller_model_parameters, expected);
  EXPECT_EQ(c.plant_parameters, expected);
  EXPECT_EQ(c.controller_type, "pd");
  const CliResult sim = RunCli({"simulate", (dir / "controller.yaml").string(), "--json"});
  EXPECT_EQ(sim.code, 0) << sim.err;
  const nlohmann::json sj = nlohmann::json::parse(sim.out, nullptr, false);
  ASSERT_TRUE(sj.is_object()) << sim.out;
  EXPECT_EQ(sj["status"], "ok");

  // The design improved on its baseline and met the example's objective bound.
  const nlohmann::json design = ReadJson(dir / "design_report.json");
  ASSERT_TRUE(design.is_object());
  EXPECT_TRUE(design["objective"]["feasible"].get<bool>());
  EXPECT_LT(design["objective"]["optimum"].get<double>(),
            design["objective"]["baseline"].get<double>());
  EXPECT_LE(design["objective"]["optimum"].get<double>(), 3.0);
  EXPECT_EQ(StepOf(report, "design")["figures"]["objective"], design["objective"]);

  // Emitted gains are those the controller config resolves to; poles at both times, stable.
  const YAML::Node gains = YAML::LoadFile((dir / "controller_gains.yaml").string());
  EXPECT_EQ(gains["Kp"].as<std::vector<double>>(), c.controller_options.gains.Kp);
  EXPECT_TRUE(Has(ReadText((dir / "controller.h").string()), "static const double xy_table_pd_Kp"));
  const YAML::Node ros = YAML::LoadFile((dir / "controller.ros2.yaml").string());
  EXPECT_EQ(ros["xy_table_pd"]["ros__parameters"]["gains"]["x"]["p"].as<double>(),
            c.controller_options.gains.Kp[0]);
  const nlohmann::json poles = ReadJson(dir / "poles.json");
  ASSERT_TRUE(poles.is_object());
  ASSERT_EQ(poles["analyses"].size(), 2u);
  EXPECT_EQ(poles["analyses"][0]["t_s"], 0.01);
  EXPECT_EQ(poles["analyses"][1]["t_s"], 1.0);
  for (const auto& a : poles["analyses"]) {
    EXPECT_TRUE(a["stable"].get<bool>());
    EXPECT_EQ(a["mode"], "pd");
  }

  // Same input, another folder and in-process: a byte-identical controller config and fit.
  const fs::path dir2 = dir.parent_path() / "again";
  const CliResult again =
      RunCli({"pipeline", Example("pipeline_xy_table.yaml"), "-d", dir2.string(), "--json"});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(ReadText((dir2 / "controller.yaml").string()),
            ReadText((dir / "controller.yaml").string()));
  EXPECT_EQ(Fitted(dir2 / "fitted.yaml"), fitted);
  EXPECT_EQ(ReadText((dir2 / "log.csv").string()), ReadText((dir / "log.csv").string()));
  // --json prints the report that was written.
  EXPECT_EQ(again.out, ReadText((dir2 / "pipeline_report.json").string()));
}

// A design that cannot be feasible (|lambda| <= 1 rad/s with omega0 >= 2 pi): the pipeline
// stops with the design's exit code 1, after the design reports and before any later output;
// an earlier run's later outputs in the folder are removed first.
TEST(Pipeline, FailingStepStopsWithItsExitCode) {
  const fs::path dir = TestDir();
  for (const auto& stale : {"controller.yaml", "controller.h", "poles.json"})
    WriteText(dir / stale, "from an earlier run\n");
  WriteText(dir / "notes.txt", "not a pipeline output\n");
  const CliResult r =
      RunCli({"pipeline", Example("pipeline_xy_table.yaml"), "-d", dir.string(), "--set",
              "design:constraints.poles=[{at_s: [0.01], mode: pd, design_model_plant: true, "
              "max_abs_rad_s: 1.0}]",
              "--set", "design:optimizer.max_evaluations=10"});
  EXPECT_EQ(r.code, kExitFailure) << r.err;
  EXPECT_TRUE(Has(r.err, "design: no usable feasible design")) << r.err;
  for (const auto& name : {"log.csv", "fitted.yaml", "identify_report.json", "design_report.json",
                           "design_report.md", "pipeline_report.json"})
    EXPECT_TRUE(fs::is_regular_file(dir / name)) << name;
  for (const auto& name : {"controller.yaml", "controller_gains.yaml", "controller.ros2.yaml",
                           "controller.h", "poles.json"})
    EXPECT_FALSE(fs::exists(dir / name)) << name;
  EXPECT_TRUE(fs::is_regular_file(dir / "notes.txt"));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();

  const nlohmann::json report = ReadJson(dir / "pipeline_report.json");
  ASSERT_TRUE(report.is_object());
  EXPECT_EQ(report["exit_code"], 1);
  EXPECT_EQ(report["failed_step"], "design");
  EXPECT_EQ(StepOf(report, "identify")["status"], "ok");
  EXPECT_EQ(StepOf(report, "design")["status"], "failed");
  EXPECT_TRUE(Has(StepOf(report, "design")["messages"].get<std::string>(), "no usable feasible"));
  EXPECT_EQ(StepOf(report, "emit")["status"], "not_run");
  EXPECT_EQ(StepOf(report, "poles")["status"], "not_run");
  EXPECT_TRUE(StepOf(report, "poles")["exit_code"].is_null());
}

// --expect forwards to identify: parameters that drifted stop the pipeline with 3 before design.
TEST(Pipeline, IdentifyDriftExitsThree) {
  const fs::path dir = TestDir();
  WriteText(dir / "expected.yaml", "rtol: 0.001\nparameters:\n  P1: 40\n  P2: 4.3\n");
  const CliResult r =
      RunCli({"pipeline", Example("pipeline_xy_table.yaml"), "-d", (dir / "out").string(),
              "--expect", (dir / "expected.yaml").string()});
  EXPECT_EQ(r.code, kExitRegression) << r.err;
  EXPECT_TRUE(HasRegex(r.err, "P1 = 46\\.5[0-9]+ kg; expected 40")) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "fitted.yaml"));
  EXPECT_FALSE(fs::exists(dir / "out" / "controller.yaml"));
  const nlohmann::json report = ReadJson(dir / "out" / "pipeline_report.json");
  EXPECT_EQ(report["failed_step"], "identify");
  EXPECT_EQ(StepOf(report, "identify")["status"], "regression");
  EXPECT_EQ(StepOf(report, "identify")["figures"]["expect"]["result"], "drift");
}

// --expect-objective: a designed objective above the bound exits 3 after the design's outputs,
// before emit.
TEST(Pipeline, DesignObjectiveCheckExitsThree) {
  const fs::path dir = TestDir();
  const CliResult r = RunCli({"pipeline", Example("pipeline_xy_table.yaml"), "-d", dir.string(),
                              "--expect-objective", "0.5"});
  EXPECT_EQ(r.code, kExitRegression) << r.err;
  EXPECT_TRUE(HasRegex(r.err, "design_pipeline_xy_table.yaml: objective [0-9.]+; expected <= 0.5"))
      << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "controller.yaml"));
  EXPECT_FALSE(fs::exists(dir / "controller.h"));
  EXPECT_FALSE(fs::exists(dir / "poles.json"));
  EXPECT_EQ(ReadJson(dir / "pipeline_report.json")["failed_step"], "design");
}

// A step's bad input (here a misspelt identify spec field given as identify:KEY=VALUE) is exit 2
// with the step's own message.
TEST(Pipeline, BadStepInputExitsTwo) {
  const fs::path dir = TestDir();
  const CliResult r = RunCli({"pipeline", Example("pipeline_xy_table.yaml"), "-d", dir.string(),
                              "--set", "identify:preprocesing.decimate=5"});
  EXPECT_EQ(r.code, kExitBadInput) << r.err;
  EXPECT_TRUE(Has(r.err, "identify_xy_table_idim.yaml (--set preprocesing"));
  EXPECT_TRUE(Has(r.err, "unknown field preprocesing")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "fitted.yaml"));
  EXPECT_EQ(ReadJson(dir / "pipeline_report.json")["steps"][1]["status"], "bad_input");
}

// The fitted values reach the design base whatever form the problem's `base` has: a file name,
// {config, set} (the example) or an inline config.
TEST(Pipeline, FittedParametersReachEveryBaseForm) {
  const fs::path dir = TestDir();
  const std::string base_file = Example("xy_table_5_18_pd.yaml");
  const std::string rest =
      "variables:\n"
      "  - {name: beta, path: controller.gains.beta, lower: 0.5, upper: 2.0, x0: 0.7}\n"
      "objective: {terms: [{output: x, metric: rms}]}\n"
      "optimizer: {algorithm: sbplx, max_evaluations: 4}\n";
  std::string inline_base = "base:\n";  // the base file's text, indented under base:
  std::istringstream lines(ReadText(base_file));
  for (std::string line; std::getline(lines, line);) inline_base += "  " + line + "\n";
  const std::vector<std::pair<std::string, std::string>> forms = {
      {"scalar", "base: " + base_file + "\n"},
      {"inline", inline_base},
  };
  for (const auto& [name, base] : forms) {
    SCOPED_TRACE(name);
    WriteText(dir / ("problem_" + name + ".yaml"), base + rest);
    WriteText(dir / ("pipeline_" + name + ".yaml"),
              "simulate: {config: " + Example("identify_xy_table_sim.yaml") +
                  "}\n"
                  "identify: {spec: " +
                  Example("identify_xy_table_idim.yaml") +
                  "}\n"
                  "design:\n"
                  "  problem: problem_" +
                  name + ".yaml\n  fitted_parameters: [controller]\n");
    const fs::path out = dir / name;
    const CliResult r =
        RunCli({"pipeline", (dir / ("pipeline_" + name + ".yaml")).string(), "-d", out.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::map<std::string, double> fitted = Fitted(out / "fitted.yaml");
    const SimulationConfig c = LoadSimulationConfig((out / "controller.yaml").string());
    EXPECT_EQ(
        c.controller_model_parameters,
        (std::vector<double>{fitted.at("P1"), fitted.at("P2"), fitted.at("P3"), fitted.at("P4")}));
    // fitted_parameters: [controller]: the plant keeps the base's values.
    EXPECT_EQ(c.plant_parameters, (std::vector<double>{46.5, 4.3, 50, 15}));
  }
}

TEST(Pipeline, DefaultOutputFolderIsNamedAfterThePipeline) {
  const fs::path dir = TestDir();
  WriteText(dir / "only_poles.yaml", "poles:\n  config: " + Example("xy_table_5_18_pd.yaml") +
                                         "\n  at_s: 0.5\n  mode: pd\n");
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  const CliResult r = RunCli({"pipeline", "only_poles.yaml"});
  fs::current_path(cwd);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "only_poles" / "poles.json"));
  EXPECT_TRUE(fs::is_regular_file(dir / "only_poles" / "pipeline_report.json"));
  EXPECT_FALSE(fs::exists(dir / "only_poles" / "controller.yaml"));
}

struct BadCase {
  BadCase(std::string n, std::string y, std::string w, std::string m,
          std::vector<std::string> e = {})
      : name(std::move(n)),
        yaml(std::move(y)),
        needle(std::move(w)),
        message(std::move(m)),
        extra(std::move(e)) {}
  std::string name;
  std::string yaml;                // the pipeline file (EX/ = the examples folder)
  std::string needle;              // where the message points, found in `yaml` ("" = no line)
  std::string message;             // expected text of the message
  std::vector<std::string> extra;  // more arguments
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class PipelineBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(PipelineBadInput, ExitsTwoNamingFileAndLine) {
  const BadCase& c = GetParam();
  const fs::path dir = TestDir();
  const std::string file = (dir / "p.yaml").string();
  const auto expand = [](std::string text) {
    for (std::string::size_type at; (at = text.find("EX/")) != std::string::npos;)
      text.replace(at, 3, Example(""));
    return text;
  };
  const std::string yaml = expand(c.yaml);
  WriteText(file, yaml);
  std::vector<std::string> args = {"pipeline", file, "-d", (dir / "out").string()};
  args.insert(args.end(), c.extra.begin(), c.extra.end());
  const CliResult r = RunCli(args);
  EXPECT_EQ(r.code, kExitBadInput) << r.err;
  if (!c.needle.empty()) {
    const std::string where = file + ":" + LineCol(yaml, expand(c.needle));
    EXPECT_TRUE(Has(r.err, where)) << r.err;
  }
  EXPECT_TRUE(Has(r.err, c.message));
  // Nothing is run or written for a bad pipeline file.
  EXPECT_FALSE(fs::exists(dir / "out"));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PipelineBadInput,
    ::testing::Values(
        BadCase{"UnknownStep", "simulate: {config: EX/identify_xy_table_sim.yaml}\nidentfy: {}\n",
                "identfy",
                "unknown field identfy; known fields of the top level: description, "
                "design, emit, identify, poles, simulate"},
        BadCase{"UnknownStepKey",
                "design:\n  problem: EX/design_pipeline_xy_table.yaml\n  sets: {}\n", "sets",
                "unknown field design.sets; known fields of design: expect_objective_max, "
                "fitted_parameters, problem, set"},
        BadCase{"MissingFile", "design:\n  problem: nosuch.yaml\n", "nosuch",
                "design.problem: no such file"},
        BadCase{"BadFormat",
                "emit:\n  config: EX/xy_table_5_18_pd.yaml\n  formats: [yaml, matlab]\n", "matlab",
                "emit.formats[1] = matlab; expected one of yaml, ros2_control, header"},
        BadCase{"FittedWithoutIdentify",
                "design:\n  problem: EX/design_pipeline_xy_table.yaml\n  fitted_parameters: "
                "[controller]\n",
                "[controller]",
                "takes the identify step's fitted parameters; there is no identify"},
        BadCase{"FittedBadDestination",
                "identify: {spec: EX/identify_xy_table_idim.yaml}\ndesign:\n  problem: "
                "EX/design_pipeline_xy_table.yaml\n  fitted_parameters: [controller, actuator]\n",
                "actuator", "expected controller (controller.model_parameters) or plant"},
        BadCase{"LogFieldWithoutSimulate",
                "identify: {spec: EX/identify_xy_table_idim.yaml, log_field: runs.0.file}\n",
                "runs.0.file", "there is no simulate step"},
        BadCase{"PolesWithoutTimes", "poles:\n  config: EX/xy_table_5_18_pd.yaml\n", "config",
                "at_s (the frozen times [s]) is required"},
        BadCase{"PolesBadMode",
                "poles: {config: EX/xy_table_5_18_pd.yaml, at_s: [0.1], mode: fast}\n", "fast",
                "poles.mode = fast; expected one of pd, adaptation-off, adaptive"},
        BadCase{"NegativeRtol", "identify: {spec: EX/identify_xy_table_idim.yaml, rtol: -0.5}\n",
                "-0.5", "identify.rtol = -0.5; expected >= 0"},
        BadCase{"PolesNegativeTime", "poles: {config: EX/xy_table_5_18_pd.yaml, at_s: [0.1, -1]}\n",
                "-1", "poles.at_s[1] = -1; expected >= 0 s"},
        BadCase{"StepNotAMap", "simulate: EX/identify_xy_table_sim.yaml\n",
                "EX/identify_xy_table_sim", "expected a map with fields config, log_format, set"},
        BadCase{"EmitWithoutController", "emit:\n  formats: [header]\n", "formats",
                "without a design step, give the controller config as config: FILE"},
        BadCase{"ConfigWithDesign",
                "design: {problem: EX/design_pipeline_xy_table.yaml}\npoles: {config: "
                "EX/xy_table_5_18_pd.yaml, at_s: 0.1}\n",
                "EX/xy_table_5_18_pd", "not with a design step"},
        BadCase{"NoSteps", "description: nothing\n", "", "no steps; give at least one of"},
        BadCase{"UnknownStepInSet",
                "poles: {config: EX/xy_table_5_18_pd.yaml, at_s: 0.1}\n",
                "",
                "--set 'nosuch:a=1': unknown step 'nosuch'",
                {"--set", "nosuch:a=1"}},
        BadCase{"SetForAbsentStep",
                "poles: {config: EX/xy_table_5_18_pd.yaml, at_s: 0.1}\n",
                "",
                "has no design step",
                {"--set", "design:a=1"}},
        BadCase{"ExpectWithoutIdentify",
                "poles: {config: EX/xy_table_5_18_pd.yaml, at_s: 0.1}\n",
                "",
                "has no identify step",
                {"--expect", Example("pipeline_xy_table_expected.yaml")}}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; });

}  // namespace
}  // namespace adaptune::cli::testing
