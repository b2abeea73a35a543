// `adaptune excite` (cli/excite.cc): the Panda design beats the paper's coefficients and keeps
// every limit on the 1 kHz check grid, re-checked here from the written CSV table (skipped when
// the shared data are absent); a synthetic baseline always; the coefficients file loads as a
// `type: fourier` trajectory that reproduces the table; the closed-loop check (the Panda plant
// tracking the design) keeps every limit, and a limit above closed_loop.max_usage exits 1 naming
// it; bad input exits 2 naming the field and writes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "data/csv.h"
#include "data/serial_chain_io.h"
#include "data/sim_config.h"
#include "data/yaml_reader.h"
#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

namespace fs = std::filesystem;

const std::string kPandaDh = std::string(ADAPTUNE_SOURCE_DIR) + "/data/robots/panda_dh.yaml";

// Checks the CSV table against the chain's limits and against the coefficients file: the rows
// are the trajectory of the written coefficients, and no sample exceeds a limit.
void CheckOutputs(const fs::path& csv, const fs::path& coefficients, int expected_rows) {
  const LoggedRun run = ReadCsv(csv.string());
  const Field root = LoadYamlFile(coefficients.string(), {});
  const std::unique_ptr<Trajectory> traj = ParseTrajectory(root["trajectory"], "");
  const SerialChain chain(LoadDhChain(kPandaDh));
  ASSERT_EQ(traj->NumAxes(), 7);
  const Channel* t = run.Find("t");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->unit, "s");
  EXPECT_EQ(static_cast<int>(t->values.size()), expected_rows);
  EXPECT_EQ(run.Find("qdd7")->unit, "rad/s^2");
  double q[7], qd[7], qdd[7];
  for (size_t k = 0; k < t->values.size(); k += 97) {
    traj->Evaluate(t->values[k], q, qd, qdd);
    for (int j = 0; j < 7; ++j) {
      const std::string n = std::to_string(j + 1);
      EXPECT_NEAR(run.Find("q" + n)->values[k], q[j], 1e-12);
      EXPECT_NEAR(run.Find("qd" + n)->values[k], qd[j], 1e-12);
      EXPECT_NEAR(run.Find("qdd" + n)->values[k], qdd[j], 1e-12);
    }
  }
  for (int j = 0; j < 7; ++j) {
    const JointLimits& l = chain.Description().joints[static_cast<size_t>(j)].limits;
    const std::string n = std::to_string(j + 1);
    for (size_t k = 0; k < t->values.size(); ++k) {
      ASSERT_GE(run.Find("q" + n)->values[k], l.lower) << "joint " << n << " sample " << k;
      ASSERT_LE(run.Find("q" + n)->values[k], l.upper) << "joint " << n << " sample " << k;
      ASSERT_LE(std::abs(run.Find("qd" + n)->values[k]), l.velocity) << "joint " << n;
      ASSERT_LE(std::abs(run.Find("qdd" + n)->values[k]), l.acceleration) << "joint " << n;
    }
  }
}

// "cond, unit-norm columns   BASELINE   OPTIMISED" of the summary.
std::pair<double, double> Conditions(const std::string& out) {
  const auto pos = out.find("cond (objective's)");
  EXPECT_NE(pos, std::string::npos) << out;
  std::istringstream in(out.substr(pos + std::string("cond (objective's)").size()));
  double baseline = NAN, optimised = NAN;
  in >> baseline >> optimised;
  return {baseline, optimised};
}

// The usage table [%] printed after `header`: per joint, the baseline's pos vel acc tau (when
// there is a baseline) then the design's.
std::vector<std::vector<double>> UsageRows(const std::string& out, const std::string& header,
                                           int joints) {
  const auto pos = out.find(header);
  EXPECT_NE(pos, std::string::npos) << out;
  std::istringstream in(out.substr(pos));
  std::string line;
  while (std::getline(in, line) && line.find("joint ") == std::string::npos) {
  }
  std::vector<std::vector<double>> rows;
  for (int j = 0; j < joints && std::getline(in, line); ++j) {
    std::istringstream cells(line);
    double index = 0;
    cells >> index;
    EXPECT_EQ(index, j + 1) << line;
    rows.emplace_back();
    for (double v; cells >> v;) rows.back().push_back(v);
  }
  return rows;
}

// Every closed-loop usage is at most `limit` % and the largest above `floor` % (the check
// measured a moving arm).
void ExpectClosedLoopWithin(const std::string& out, double limit, double floor, int columns) {
  const auto rows = UsageRows(out, "closed-loop check:", 7);
  ASSERT_EQ(rows.size(), 7u) << out;
  double largest = 0.0;
  for (const auto& row : rows) {
    ASSERT_EQ(static_cast<int>(row.size()), columns) << out;
    for (double v : row) {
      EXPECT_LE(v, limit) << out;
      largest = std::max(largest, v);
    }
  }
  EXPECT_GT(largest, floor) << out;
}

TEST(ExciteCliTest, PandaBeatsThePaperCoefficientsWithinEveryLimit) {
  const fs::path data = fs::path(ADAPTUNE_SHARED_DATA_DIR) / "franka-panda-gaz2019";
  if (!fs::exists(data / "gen_params.txt")) GTEST_SKIP() << "shared data not found at " << data;
  const fs::path dir = TestDir();
  const CliResult r =
      RunCli({"excite", Example("excite_panda.yaml"), "-o", (dir / "traj.csv").string(),
              "--coefficients", (dir / "coef.yaml").string(), "--expect-improvement", "--set",
              "baseline.coefficients_file=" + (data / "gen_params.txt").string(), "--set",
              "baseline.q0_file=" + (data / "gen_q0.txt").string(), "--set",
              "optimizer.max_evaluations=600", "--set", "output_rate_hz=100"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto [baseline, optimised] = Conditions(r.out);
  EXPECT_LT(optimised, baseline) << r.out;
  EXPECT_NE(r.out.find("--expect-improvement: cond below the baseline's"), std::string::npos);
  CheckOutputs(dir / "traj.csv", dir / "coef.yaml", 2101);
  // The shipped spec's closed-loop check: the Panda plant under adaptive Slotine-Li tracking the
  // design and the paper's trajectory keeps every datasheet limit.
  ExpectClosedLoopWithin(r.out, 100.0, 80.0, 8);
  // Constraint refinement: on the 1 kHz check grid the design keeps the 95 % margins.
  for (const auto& row : UsageRows(r.out, "limit usage [%] on the check grid", 7))
    for (size_t k = 4; k < row.size(); ++k) EXPECT_LE(row[k], 95.0) << r.out;
}

// A spec on the Panda DH table with a small synthetic baseline (no shared data needed).
std::string SyntheticSpec(const std::string& extra) {
  return "chain: {dh: " + kPandaDh +
         "}\n"
         "trajectory: {harmonics: 2, omega_f_rad_s: 0.6283185307179586, duration_s: 10}\n"
         "sample_rate_hz: 4\ncheck_rate_hz: 100\noutput_rate_hz: 50\n"
         "optimizer: {max_evaluations: 300}\n"
         "baseline:\n  type: fourier\n  omega_f_rad_s: 0.6283185307179586\n  duration_s: 10\n"
         "  q0_is: start\n  q0_rad: [0, 0, 0, -1.5, 0, 1.8, 0]\n"
         "  a_rad_s: [[0.05, -0.02], [0.03, 0.04], [-0.05, 0.01], [0.02, 0.03], [0.04, -0.03], "
         "[-0.02, 0.05], [0.03, 0.02]]\n"
         "  b_rad_s: [[0.02, 0.03], [-0.04, 0.01], [0.03, -0.02], [0.05, 0.02], [-0.01, 0.04], "
         "[0.03, -0.03], [0.02, 0.05]]\n" +
         extra;
}

TEST(ExciteCliTest, SyntheticBaselineIsBeatenAndOutputsReloadAsFourier) {
  const fs::path dir = TestDir();
  WriteText(dir / "spec.yaml", SyntheticSpec(""));
  const CliResult r =
      RunCli({"excite", (dir / "spec.yaml").string(), "-o", (dir / "traj.csv").string(),
              "--coefficients", (dir / "coef.yaml").string(), "--expect-improvement"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto [baseline, optimised] = Conditions(r.out);
  EXPECT_LT(optimised, baseline) << r.out;
  CheckOutputs(dir / "traj.csv", dir / "coef.yaml", 501);
}

// The closed-loop check on the synthetic spec: the Panda of panda_slotine_li_excitation.yaml
// (estimates at the plant's values) tracks the design within every limit (exit 0, files
// written); with a max_usage below what the loop uses, the limits it exceeds are named, exit 1,
// and nothing is written.
TEST(ExciteCliTest, ClosedLoopCheckNamesAnExceededLimitAndExitsOne) {
  const fs::path dir = TestDir();
  const std::string csv = (dir / "traj.csv").string(), coef = (dir / "coef.yaml").string();
  WriteText(dir / "spec.yaml",
            SyntheticSpec("closed_loop:\n  config: " + Example("panda_slotine_li_excitation.yaml") +
                          "\n  set: [\"controller.initial_estimates.fraction=1\"]\n"));
  const std::vector<std::string> args = {
      "excite", (dir / "spec.yaml").string(), "-o", csv, "--coefficients", coef};
  const CliResult ok = RunCli(args);
  ASSERT_EQ(ok.code, 0) << ok.out << ok.err;
  ExpectClosedLoopWithin(ok.out, 100.0, 10.0, 8);
  EXPECT_TRUE(fs::exists(csv) && fs::exists(coef));
  EXPECT_NE(ReadText(coef).find("in the closed loop"), std::string::npos);
  fs::remove(csv);
  fs::remove(coef);

  std::vector<std::string> tight = args;
  tight.insert(tight.end(), {"--set", "closed_loop.max_usage=0.05"});
  const CliResult r = RunCli(tight);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("closed-loop check: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" limit(s) exceeded (allowed 5 %): joint "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" at t = "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(csv) || fs::exists(coef));
}

TEST(ExciteCliTest, BadInputExitsTwoNamingTheFieldAndWritesNothing) {
  const fs::path dir = TestDir();
  const std::string csv = (dir / "traj.csv").string(), coef = (dir / "coef.yaml").string();
  auto run = [&](const std::string& extra, const std::vector<std::string>& more = {}) {
    WriteText(dir / "spec.yaml", SyntheticSpec(extra));
    std::vector<std::string> args = {
        "excite", (dir / "spec.yaml").string(), "-o", csv, "--coefficients", coef};
    args.insert(args.end(), more.begin(), more.end());
    return RunCli(args);
  };
  struct Case {
    std::string extra;
    std::vector<std::string> more;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"objective: cond\n", {}, "objective = cond; expected condition_number or neg_log_det"},
      {"column_scaling: mm\n", {}, "column_scaling = mm; expected unit_norm"},
      {"limits: {velocity_margin: 1.5}\n", {}, "limits.velocity_margin = 1.5; expected a fraction"},
      {"",
       {"--set", "optimizer.algorithm=bobyqa"},
       "optimizer.algorithm = bobyqa; expected cobyla"},
      {"",
       {"--set", "baseline.q0_rad=[0, 0]"},
       "fourier.a.size() = 7; expected 2 (one row per joint, as q0)"},
      {"", {"--set", "trajectory.harmonics=0"}, "trajectory.harmonics = 0; expected >= 1"},
      {"",
       {"--set", "chain.dh=/nonexistent/arm.yaml"},
       "cannot read /nonexistent/arm.yaml: no such file"},
      {"sample_rate_hz: -1\n", {}, "duplicate"},  // the spec already has it: a YAML error
      {"closed_loop: {config: " + Example("w1_rt_sim.yaml") + "}\n",
       {},
       "the closed-loop check of an excitation needs plant.model serial_chain with 7 joints"},
      {"closed_loop: {config: /nonexistent/loop.yaml}\n",
       {},
       "cannot read /nonexistent/loop.yaml: no such file"},
      {"closed_loop: {config: " + Example("panda_pd.yaml") + ", max_usage: 0}\n",
       {},
       "closed_loop.max_usage = 0; expected > 0"},
      {"constraint_refinement: {rounds: -1}\n",
       {},
       "constraint_refinement.rounds = -1; expected >= 0"},
  };
  for (const Case& c : cases) {
    const CliResult r = run(c.extra, c.more);
    EXPECT_EQ(r.code, 2) << c.message << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(csv) || fs::exists(coef)) << c.message;
  }
  // The paper's coefficients absent: a clear message, exit 2, nothing written.
  WriteText(dir / "spec.yaml",
            "chain: {dh: " + kPandaDh +
                "}\nbaseline: {type: fourier, omega_f_rad_s: 0.47, q0_is: start, "
                "coefficients_file: /nonexistent/gen_params.txt, q0_file: /nonexistent/q0.txt}\n");
  const CliResult missing = RunCli({"excite", (dir / "spec.yaml").string(), "-o", csv});
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("baseline.q0_file"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("cannot read /nonexistent/q0.txt: no such file"), std::string::npos)
      << missing.err;
  EXPECT_FALSE(fs::exists(csv));
  // --expect-improvement needs a baseline.
  WriteText(dir / "spec.yaml", "chain: {dh: " + kPandaDh + "}\n");
  const CliResult no_baseline =
      RunCli({"excite", (dir / "spec.yaml").string(), "--expect-improvement"});
  EXPECT_EQ(no_baseline.code, 2);
  EXPECT_NE(no_baseline.err.find("--expect-improvement needs a `baseline:` section"),
            std::string::npos)
      << no_baseline.err;
}

}  // namespace
}  // namespace adaptune::cli::testing
