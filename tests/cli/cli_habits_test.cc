// CLI habits (issue 13 item 4) and usage errors (issue 14 item 3): "did you mean", option values
// never taken for configs, numeric flags refusing NaN/inf/out-of-range values, unwritable output
// paths as exit 2 before the run, all-or-nothing outputs, distinct setup-error exit code, and the
// pipeline summary naming a step stopped on its budget.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/checks.h"
#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

namespace fs = std::filesystem;

// Exit 2, nothing on stdout, and `needle` on stderr.
void ExpectUsage(const CliResult& r, const std::string& needle) {
  EXPECT_EQ(r.code, kExitBadInput) << r.out << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(Has(r.err, needle));
}

TEST(DidYouMean, MisspelledSubcommand) {
  const CliResult r = RunCli({"simulat", Example("w1_rt_sim.yaml")});
  ExpectUsage(r, "error: unknown subcommand 'simulat'; did you mean simulate?");
  ExpectUsage(RunCli({"pipline", "x.yaml"}), "did you mean pipeline?");
  // Nothing near: no suggestion.
  EXPECT_FALSE(Has(RunCli({"frobnicate"}).err, "did you mean"));
}

TEST(DidYouMean, MisspelledFlag) {
  ExpectUsage(RunCli({"simulate", Example("w1_rt_sim.yaml"), "--jsn"}),
              "error: unknown option --jsn of simulate; did you mean --json?");
  ExpectUsage(RunCli({"design", Example("design_rt_robot_w1.yaml"), "--reprot=r.json"}),
              "unknown option --reprot of design; did you mean --report?");
  ExpectUsage(
      RunCli({"poles", Example("poles_app_f_x.yaml"), "--at", "0.01", "--sampel-period", "0.001"}),
      "did you mean --sample-period?");
}

TEST(EmitHelpers, EditDistanceAndNearest) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(EditDistance("", "abc"), 3u);
  EXPECT_EQ(Nearest("identfy", {"simulate", "identify", "design"}), "identify");
  EXPECT_EQ(Nearest("xyz", {"simulate", "identify", "design"}), "");
}

// A repeatable option takes one value per occurrence: the config after `--set K=V` is the
// config, not a second override (it used to be swallowed: "configs is required").
TEST(OptionValues, ConfigAfterSetIsTheConfig) {
  const std::string w1 = Example("w1_rt_sim.yaml");
  CliResult r;
  const nlohmann::json j = SimulateJson({"--set", "seed=3", w1}, &r);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(j.at("config"), w1);
  // And an option value that names a file is never a config: two configs, one override.
  r = RunCli({"simulate", w1, "--set", "seed=3", w1, "--json"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("runs").size(), 2u);
}

TEST(NumericFlags, NanInfAndOutOfRangeAreExitTwo) {
  const std::string pipe = Example("pipeline_xy_table.yaml");
  const std::string poles = Example("poles_app_f_x.yaml");
  const fs::path dir = TestDir();
  const std::string out = (dir / "out").string();
  ExpectUsage(RunCli({"pipeline", pipe, "-d", out, "--rtol", "nan"}),
              "--rtol: value 'nan' is not a finite number; expected a finite number >= 0");
  ExpectUsage(RunCli({"pipeline", pipe, "-d", out, "--rtol", "-0.1"}),
              "--rtol: value '-0.1' is out of range; expected a finite number >= 0");
  ExpectUsage(RunCli({"pipeline", pipe, "-d", out, "--expect-objective", "inf"}),
              "--expect-objective: value 'inf' is not a finite number; expected a finite number");
  ExpectUsage(RunCli({"pipeline", pipe, "-d", out, "--expect-objective", "NaN"}),
              "--expect-objective: value 'NaN' is not a finite number");
  ExpectUsage(RunCli({"identify", Example("identify_xy_table_idim.yaml"), "--rtol", "inf"}),
              "--rtol: value 'inf' is not a finite number");
  ExpectUsage(
      RunCli({"poles", poles, "--at", "0.01", "--mode", "pd", "--pd-friction-compensation", "nan"}),
      "--pd-friction-compensation: value 'nan' is not a finite number; expected a finite "
      "number >= 0");
  ExpectUsage(RunCli({"poles", poles, "--at", "0.01", "--mode", "pd", "--pd-friction-compensation",
                      "-0.5"}),
              "--pd-friction-compensation: value '-0.5' is out of range");
  ExpectUsage(RunCli({"poles", poles, "--at", "nan"}), "--at: value 'nan' is not a finite number");
  ExpectUsage(RunCli({"poles", poles, "--at", "0.01", "--sampled", "--sample-period", "inf"}),
              "--sample-period: value 'inf' is not a finite number; expected a finite number > 0");
  ExpectUsage(RunCli({"poles", poles, "--at", "0.01", "--sweep-gamma", "0", "--gamma-factor", "1"}),
              "--gamma-factor: value '1' is out of range; expected a finite number > 1");
  ExpectUsage(
      RunCli({"poles", poles, "--at", "0.01", "--sweep-gamma", "0", "--gamma-start", "1e999"}),
      "--gamma-start: value '1e999' is not a finite number");
  ExpectUsage(
      RunCli({"poles", poles, "--at", "0.01", "--sweep-gamma", "0", "--max-control-shift", "0"}),
      "--max-control-shift: value '0' is out of range; expected a finite number > 0");
  EXPECT_FALSE(fs::exists(out));
}

TEST(Help, EveryNumericOptionNamesItsUnit) {
  const CliResult p = RunCli({"poles", "--help"});
  ASSERT_EQ(p.code, kExitOk);
  EXPECT_TRUE(HasRegex(p.out, "--at[^\\n]*\\n?[^\\n]*\\[s\\]"));
  EXPECT_TRUE(Has(p.out, "sample period T [s]"));
  EXPECT_TRUE(Has(p.out, "fraction [-]"));
  EXPECT_TRUE(Has(p.out, "T0, T1 [s]"));
  EXPECT_TRUE(Has(p.out, "factor [-]"));
  const CliResult i = RunCli({"identify", "--help"});
  EXPECT_TRUE(Has(i.out, "relative tolerance [-]"));
  const CliResult q = RunCli({"pipeline", "--help"});
  EXPECT_TRUE(Has(q.out, "relative tolerance [-]"));
  EXPECT_TRUE(Has(q.out, "4 setup error"));
}

// An output path that cannot be written is a usage error, found before the run.
TEST(OutputPaths, MissingFolderDirectoryAndSymlinkLoopAreExitTwo) {
  const fs::path dir = TestDir();
  const std::string missing = (dir / "no_such_folder" / "c.yaml").string();
  ExpectUsage(RunCli({"design", Example("design_rt_robot_w1.yaml"), "-o", missing}),
              "-o " + missing + ": cannot write the file there: the folder " +
                  (dir / "no_such_folder").string());
  ExpectUsage(RunCli({"emit", Example("w1_rt_sim.yaml"), "-o", dir.string()}),
              "-o " + dir.string() + ": cannot write the file there: it is a folder");
  fs::create_symlink(dir / "loop_b", dir / "loop_a");
  fs::create_symlink(dir / "loop_a", dir / "loop_b");
  const std::string loop = (dir / "loop_a").string();
  ExpectUsage(RunCli({"emit", Example("w1_rt_sim.yaml"), "-o", loop}),
              "-o " + loop + ": cannot write the file there: Too many levels of symbolic links");
  ExpectUsage(RunCli({"simulate", Example("w1_rt_sim.yaml"), "-o",
                      (dir / "no_such_folder" / "run.csv").string()}),
              "cannot write the file there");
  EXPECT_FALSE(fs::exists(dir / "no_such_folder"));
  EXPECT_TRUE(fs::is_symlink(dir / "loop_a"));
}

// design: the reports and the controller config are written together or not at all.
TEST(OutputPaths, DesignWritesNoOutputWhenOneCannotBeWritten) {
  const fs::path dir = TestDir();
  const CliResult r = RunCli({"design", Example("design_rt_robot_w1.yaml"), "--report",
                              (dir / "r.json").string(), "--markdown", (dir / "r.md").string(),
                              "-o", (dir / "missing" / "c.yaml").string(), "-q"});
  ExpectUsage(r, "cannot write the file there");
  EXPECT_TRUE(fs::is_empty(dir)) << "outputs left behind";
}

TEST(OutputPaths, WriteAllOrNothingLeavesNothingOnFailure) {
  const fs::path dir = TestDir();
  const std::vector<OutputFile> files = {{(dir / "a.txt").string(), "a\n"},
                                         {(dir / "b.txt").string(), "b\n"},
                                         {(dir / "missing" / "c.txt").string(), "c\n"}};
  try {
    WriteAllOrNothing(files);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(Has(e.what(), "cannot write " + files[2].path));
    EXPECT_TRUE(Has(e.what(), "no output written"));
  }
  EXPECT_TRUE(fs::is_empty(dir));
  WriteAllOrNothing({files[0], files[1]});
  EXPECT_EQ(ReadText(files[0].path), "a\n");
  EXPECT_EQ(ReadText(files[1].path), "b\n");
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename());
  EXPECT_EQ(names.size(), 2u);
}

// "could not load the solver module" is a setup error (4), distinct from "no feasible design"
// (1), and no output is written.
TEST(ExitCodes, MissingSolverModuleIsSetupErrorFour) {
  const fs::path dir = TestDir();
  const std::string out = (dir / "c.yaml").string();
  const std::string cmd = "env ADAPTUNE_SOLVERS_MODULE=" + (dir / "no_such_module.so").string() +
                          " " + ADAPTUNE_CLI_PATH + " design '" +
                          Example("design_rt_robot_w1.yaml") + "' -q -o '" + out + "' 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string text;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) text += buf;
  const int status = ::pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), kExitSetup) << text;
  EXPECT_TRUE(Has(text, "error: setup: cannot load the optimiser module"));
  EXPECT_TRUE(Has(text, "no_such_module.so"));
  EXPECT_FALSE(fs::exists(dir / "no_such_module.so"));
}

// The summary line says when the design step stopped on its evaluation budget.
TEST(PipelineSummary, DesignStoppedOnItsBudget) {
  const fs::path dir = TestDir();
  const CliResult r = RunCli({"pipeline", Example("pipeline_xy_table.yaml"), "-d", dir.string(),
                              "--set", "design:optimizer.max_evaluations=20"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_TRUE(HasRegex(r.out,
                       "design +ok +[0-9.]+ s  stopped on its budget \\(max "
                       "evaluations/time: 20 evaluations, [0-9.e-]+ s\\), not converged; "
                       "objective"));
}

}  // namespace
}  // namespace adaptune::cli::testing
