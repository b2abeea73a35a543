// The bad-input corpus: one case per class of malformed input (YAML that must be refused, work
// that is never bounded, usage errors, messages that must name the cause, outputs that must be
// all or nothing). Each case runs a subcommand in a fresh folder holding only its input files and
// asserts the exit code, fragments of the message, and that no output file was written.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

namespace fs = std::filesystem;

struct Case {
  std::string name;
  std::map<std::string, std::string> files;  // input files written into the case's folder
  std::vector<std::string> args;             // "$D" is replaced by the folder
  int code = kExitBadInput;
  std::vector<std::string> messages;  // fragments of stderr ("$D" replaced too)
};

std::string Subst(std::string s, const std::string& dir) {
  for (std::size_t at; (at = s.find("$D")) != std::string::npos;) s.replace(at, 2, dir);
  return s;
}

// The W1 config with `from` replaced by `to` (each must occur once).
std::string W1(const std::vector<std::pair<std::string, std::string>>& edits = {}) {
  std::string text = ReadText(Example("w1_rt_sim.yaml"));
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text;
}

// "a: &a0 [x, x, ...]" levels of a billion-laughs document under `key`.
std::string AliasBomb(const std::string& key) {
  std::string s = key + ":\n  l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int i = 1; i < 9; ++i) {
    s += "  l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) s += (k ? ", *l" : "*l") + std::to_string(i - 1);
    s += "]\n";
  }
  return s;
}

std::string Nested(int depth) {
  std::string s = "description: deep\nplant: ";
  for (int i = 0; i < depth; ++i) s += "[";
  for (int i = 0; i < depth; ++i) s += "]";
  return s + "\n";
}

std::vector<Case> Corpus() {
  const std::string w1 = W1();
  const std::string table_traj =
      "trajectory: {type: table, file: traj.csv, time: t, axes: [r, phi]}";
  std::vector<Case> c;
  // --- YAML refused as a whole ---------------------------------------------------------------
  c.push_back({"duplicate_top_level_key",
               {{"cfg.yaml", w1 + "duration_s: 2.0\n"}},
               {"simulate", "$D/cfg.yaml", "-o", "$D/run.csv"},
               kExitBadInput,
               {"$D/cfg.yaml:", ": duplicate key duration_s (first at $D/cfg.yaml:",
                "expected each key once in a map"}});
  c.push_back({"duplicate_nested_key",
               {{"cfg.yaml", W1({{"sampling: {mode: sampled, period_s: 0.001}",
                                  "sampling: {mode: sampled, period_s: 0.001, period_s: 0.01}"}})}},
               {"simulate", "$D/cfg.yaml"},
               kExitBadInput,
               {"duplicate key sampling.period_s"}});
  c.push_back({"alias_bomb",
               {{"cfg.yaml", w1 + AliasBomb("lols")}},
               {"simulate", "$D/cfg.yaml", "-o", "$D/run.csv"},
               kExitBadInput,
               {"$D/cfg.yaml:", "expands to more than 100000 nodes", "alias bomb"}});
  c.push_back({"nesting_too_deep",
               {{"cfg.yaml", Nested(100)}},
               {"simulate", "$D/cfg.yaml"},
               kExitBadInput,
               {"$D/cfg.yaml:", "nested deeper than 64 levels"}});
  c.push_back({"key_that_is_a_list",
               {{"cfg.yaml", w1 + "? [a, b]\n: 1\n"}},
               {"simulate", "$D/cfg.yaml"},
               kExitBadInput,
               {"a key that is a list or map; expected a plain name"}});
  c.push_back({"unknown_key_did_you_mean",
               {{"cfg.yaml", W1({{"\ncontroller:", "\ncontroler:"}})}},
               {"simulate", "$D/cfg.yaml"},
               kExitBadInput,
               {"unknown field controler; known fields of the top level: ",
                "units; did you mean controller?"}});
  c.push_back({"duplicate_key_in_set_value",
               {{"cfg.yaml", w1}},
               {"simulate", "$D/cfg.yaml", "--set", "sampling={period_s: 0.001, period_s: 0.01}"},
               kExitBadInput,
               {"--set sampling", "duplicate key sampling.period_s"}});
  c.push_back({"identify_spec_duplicate_key",
               {{"spec.yaml", ReadText(Example("identify_xy_table_idim.yaml")) + "method: oe\n"}},
               {"identify", "$D/spec.yaml", "-o", "$D/fit.yaml"},
               kExitBadInput,
               {"$D/spec.yaml:", "duplicate key method"}});
  c.push_back(
      {"design_problem_alias_bomb",
       {{"problem.yaml", ReadText(Example("design_rt_robot_w1.yaml")) + AliasBomb("extra")}},
       {"design", "$D/problem.yaml", "-o", "$D/c.yaml", "--report", "$D/r.json"},
       kExitBadInput,
       {"$D/problem.yaml:", "alias bomb"}});
  // --- work that must be bounded ---------------------------------------------------------------
  c.push_back({"huge_duration",
               {{"cfg.yaml", w1}},
               {"simulate", "$D/cfg.yaml", "--set", "duration_s=1e9", "-o", "$D/run.csv"},
               kExitBadInput,
               {"$D/cfg.yaml: the run takes 1e+13 integrator steps (duration_s 1e+09 s / "
                "sampling.period_s 0.001 s x integrator.substeps 10); expected at most 1e+09 "
                "(raise the limit with --max-steps N)"}});
  c.push_back({"huge_substeps",
               {{"cfg.yaml", w1}},
               {"simulate", "$D/cfg.yaml", "--set", "integrator.substeps=2000000000"},
               kExitBadInput,
               {"integrator steps", "--max-steps N"}});
  c.push_back({"tiny_sample_period_log_rows",
               {{"cfg.yaml", w1}},
               {"simulate", "$D/cfg.yaml", "--set", "sampling.period_s=1e-7", "--set",
                "integrator.substeps=1"},
               kExitBadInput,
               {"the simulation log would hold 1.4e+07 rows in memory", "--max-log-rows N"}});
  c.push_back({"max_steps_flag_is_the_limit",
               {{"cfg.yaml", w1}},
               {"simulate", "$D/cfg.yaml", "--max-steps", "1000"},
               kExitBadInput,
               {"the run takes 1.4e+04 integrator steps", "expected at most 1000"}});
  c.push_back({"max_steps_flag_nan",
               {{"cfg.yaml", w1}},
               {"simulate", "$D/cfg.yaml", "--max-steps", "nan"},
               kExitBadInput,
               {"--max-steps", "not a finite number"}});
  c.push_back(
      {"design_work_over_the_limit",
       {},
       {"design", Example("design_rt_robot_w1.yaml"), "--max-steps", "1e6", "-o", "$D/c.yaml"},
       kExitBadInput,
       {"design_rt_robot_w1.yaml: the run takes",
        "6 scenario(s) x "
        "(optimizer.max_evaluations 1600 + 2)",
        "--max-steps N"}});
  // Output error: the fit's simulations are counted before the solver starts (a log at rest is
  // enough; nothing is fitted).
  std::string rest_log = "t,T1_cmd,T3_cmd,phi1_measured,phi2_measured,phi3_measured\n";
  for (int k = 0; k < 3000; ++k) rest_log += std::to_string(k * 1e-3) + ",0,0,0,0,0\n";
  const std::string oe_spec = ReadText(Example("identify_xy_flex_oe.yaml"));
  c.push_back({"identify_oe_work_over_the_limit",
               {{"spec.yaml", oe_spec}, {"xy_flex_log.csv", rest_log}},
               {"identify", "$D/spec.yaml", "--set", "oe.options.max_iterations=100000000", "-o",
                "$D/fitted.yaml", "--report", "$D/r.json"},
               kExitBadInput,
               {"$D/spec.yaml: oe.options: the fit takes about 1.5e+12 integrator steps (1500 "
                "samples in 3 run(s) x substeps 10 x (max_iterations 100000000 + 2) cost "
                "evaluations); expected at most 1e+09 (raise the limit with --max-steps N"}});
  c.push_back({"identify_max_steps_flag_is_the_limit",
               {{"spec.yaml", oe_spec}, {"xy_flex_log.csv", rest_log}},
               {"identify", "$D/spec.yaml", "--max-steps", "1e4", "-o", "$D/fitted.yaml"},
               kExitBadInput,
               {"the fit takes about 1.53e+06 integrator steps", "expected at most 10000"}});
  c.push_back({"design_sample_count",
               {},
               {"design", Example("design_rt_robot_w1.yaml"), "--set",
                "scenarios=[{name: s, samples: {from: x.json, parameters: [P1], count: "
                "2000000000}}]",
                "-o", "$D/c.yaml"},
               kExitBadInput,
               {"(--set scenarios)", "within [1, 10000] samples"}});
  std::string product = "scenarios={product: [";
  for (const char* f : {"a", "b"}) {
    product += std::string(f == std::string("a") ? "" : ", ") + "[";
    for (int i = 0; i <= 100; ++i)
      product += (i ? ", {name: " : "{name: ") + std::string(f) + std::to_string(i) + "}";
    product += "]";
  }
  product += "]}";
  c.push_back({"design_scenario_product",
               {},
               {"design", Example("design_rt_robot_w1.yaml"), "--set", product, "-o", "$D/c.yaml"},
               kExitBadInput,
               {"(--set scenarios): scenarios.product: more than 10000 scenarios (after 2 entries "
                "or factors); expected at most 10000"}});
  c.push_back({"poles_sweep_points",
               {},
               {"poles", Example("w1_rt_sim.yaml"), "--sweep-time", "0:1:2000000000"},
               kExitBadInput,
               {"--sweep-time = '0:1:2000000000'; expected T0:T1:N with 2 <= N <= 100000"}});
  // --- usage errors ----------------------------------------------------------------------------
  c.push_back({"output_folder_missing",
               {{"cfg.yaml", w1}},
               {"simulate", "$D/cfg.yaml", "-o", "$D/missing/run.csv"},
               kExitBadInput,
               {"-o $D/missing/run.csv: cannot write the file there"}});
  c.push_back({"identify_spec_is_a_folder",
               {{"sub/keep", ""}},
               {"identify", "$D/sub"},
               kExitBadInput,
               {"$D/sub"}});
  // --- messages that name the cause ------------------------------------------------------------
  c.push_back({"negative_model_mass_is_not_a_negative_kd",
               {{"cfg.yaml",
                 W1({{"gains: {Kd: [300, 133.33333333333334], Lambda: [5, 5]}",
                      "gains: {omega0_rad_s: 10, beta: 1, working_point: [0.3333333333333333]}\n"
                      "  model_parameters: [-15, 5, 8.333333333333334, 20, 5]"}})}},
               {"simulate", "$D/cfg.yaml"},
               kExitBadInput,
               {"controller.model_parameters: the inertia of axis 0", "expected > 0"}});
  c.push_back({"table_trajectory_names_csv_line_and_channel",
               {{"cfg.yaml", W1({{"trajectory: {type: rt_robot_3_10, duration_s: 1.4}", table_traj},
                                 {"duration_s: 1.4\n", "duration_s: 0.002\n"}})},
                {"traj.csv", "t,r,phi\n0,0.25,0\n0.001,0.25,0\n0.001,0.25,0\n0.003,0.25,0\n"}},
               {"simulate", "$D/cfg.yaml", "-o", "$D/run.csv"},
               kExitBadInput,
               {"$D/traj.csv: channel `t` at sample 3 (line 4): 0.001 <= previous 0.001; "
                "expected strictly increasing time",
                "(the table of trajectory.file, $D/cfg.yaml:"}});
  return c;
}

class BadInputCorpus : public ::testing::TestWithParam<Case> {};

TEST_P(BadInputCorpus, ExitCodeMessageAndNoOutput) {
  const Case& k = GetParam();
  const fs::path dir = TestDir();
  const std::string d = dir.string();
  std::set<std::string> inputs;
  for (const auto& [name, text] : k.files) {
    fs::create_directories((dir / name).parent_path());
    WriteText(dir / name, text);
    inputs.insert((dir / name).string());
    for (fs::path p = (dir / name).parent_path(); p != dir; p = p.parent_path())
      inputs.insert(p.string());
  }
  std::vector<std::string> args;
  for (const auto& a : k.args) args.push_back(Subst(a, d));
  const CliResult r = RunCli(args);
  EXPECT_EQ(r.code, k.code) << r.err;
  for (const auto& m : k.messages) EXPECT_TRUE(Has(r.err, Subst(m, d)));
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_TRUE(inputs.count(e.path().string())) << "output left behind: " << e.path();
}

INSTANTIATE_TEST_SUITE_P(Cases, BadInputCorpus, ::testing::ValuesIn(Corpus()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return info.param.name;
                         });

// Anchors and aliases within the limits are good input: the same run as the values written out.
TEST(YamlAliases, WithinTheLimitsAreAccepted) {
  const fs::path dir = TestDir();
  WriteText(dir / "alias.yaml", W1({{"trajectory: {type: rt_robot_3_10, duration_s: 1.4}",
                                     "trajectory: {type: rt_robot_3_10, duration_s: &d 1.4}"},
                                    {"\nduration_s: 1.4", "\nduration_s: *d"}}));
  CliResult a, b;
  const nlohmann::json ja = SimulateJson({(dir / "alias.yaml").string()}, &a);
  const nlohmann::json jb = SimulateJson({Example("w1_rt_sim.yaml")}, &b);
  ASSERT_EQ(a.code, kExitOk) << a.err;
  ASSERT_EQ(b.code, kExitOk) << b.err;
  EXPECT_EQ(ja.at("metrics"), jb.at("metrics"));
}

// A path that is a folder, a symlink loop and a folder that does not exist, for every output
// flag of a command that writes several files: nothing is written, exit 2.
TEST(BadInputOutputs, EveryUnwritableOutputIsAUsageErrorAndNothingIsWritten) {
  const fs::path dir = TestDir();
  fs::create_directories(dir / "folder.json");
  fs::create_symlink(dir / "loop.json", dir / "loop.json");
  const std::string good = (dir / "c.yaml").string();
  for (const std::string& bad : {(dir / "folder.json").string(), (dir / "loop.json").string(),
                                 (dir / "none" / "r.json").string()}) {
    const CliResult r = RunCli(
        {"design", Example("design_xy_flex_weighting.yaml"), "-q", "-o", good, "--report", bad});
    EXPECT_EQ(r.code, kExitBadInput) << bad << "\n" << r.err;
    EXPECT_TRUE(Has(r.err, "--report " + bad + ": cannot write the file there"));
    EXPECT_FALSE(fs::exists(good));
  }
}

}  // namespace
}  // namespace adaptune::cli::testing
