// `adaptune design` on RFPT bases end to end: the AGV acceptance problem (design_agv_rfpt.yaml:
// the designed Kctrl, Actrl at least as good as the source's -4000, 1e-4, with the contraction
// constraint holding), cross-checked by `simulate`; a MIMO design that improves on its start; a
// bad problem refused with exit code 2 and no output file.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

nlohmann::json ReadJson(const std::filesystem::path& path) {
  return nlohmann::json::parse(ReadText(path.string()));
}

// Sum of the outputs' max |e| over the config's metrics window, in units of 1e-3.
double WindowSum(const nlohmann::json& sim, const std::vector<std::string>& outputs) {
  double sum = 0.0;
  for (const auto& o : outputs)
    sum += sim.at("metrics").at(o).at("window").at("max_abs_error").get<double>() / 1e-3;
  return sum;
}

const nlohmann::json& Variable(const nlohmann::json& report, const std::string& name) {
  for (const auto& v : report.at("variables"))
    if (v.at("name") == name) return v;
  throw std::runtime_error("no variable " + name);
}

TEST(DesignRfptCli, AgvDesignIsAtLeastAsGoodAsTheSourcesGains) {
  const auto dir = TestDir();
  const std::string designed = (dir / "agv.yaml").string();
  // A small budget keeps the test short (each evaluation is one 20 s AGV run).
  const CliResult r =
      RunCli({"design", Example("design_agv_rfpt.yaml"), "--set", "optimizer.max_evaluations=16",
              "-o", designed, "--report", (dir / "r.json").string(), "-q"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json rep = ReadJson(dir / "r.json");
  // The start is the source's design.
  EXPECT_EQ(Variable(rep, "K").at("baseline").get<double>(), -4000.0);
  EXPECT_EQ(Variable(rep, "A").at("baseline").get<double>(), 1e-4);
  const double baseline = rep.at("objective").at("baseline").get<double>();
  const double optimum = rep.at("objective").at("optimum").get<double>();
  EXPECT_LE(optimum, baseline);
  EXPECT_TRUE(rep.at("objective").at("feasible").get<bool>());
  // The contraction constraint holds at the optimum (and the estimate is a contraction).
  bool found = false;
  for (const auto& c : rep.at("constraints"))
    if (Has(c.at("name").get<std::string>(), "contraction")) {
      found = true;
      EXPECT_LE(c.at("optimum").get<double>(), 1e-6);
    }
  EXPECT_TRUE(found);
  const double g = rep.at("optimum").at("scenarios").at(0).at("contraction").get<double>();
  EXPECT_GT(g, 0.0);
  EXPECT_LE(g, 0.5 + 1e-6);
  // Cross-check by `simulate`: the source's config and the designed one give the report's
  // baseline and optimum (the problem's window is the configs' metrics window, 5-20 s).
  const std::vector<std::string> outputs{"x", "y", "q3"};
  CliResult sim;
  const nlohmann::json base = SimulateJson({Example("agv_rfpt_adaptive.yaml")}, &sim);
  ASSERT_EQ(sim.code, 0) << sim.err;
  EXPECT_NEAR(WindowSum(base, outputs), baseline, 1e-9 * baseline);
  const nlohmann::json best = SimulateJson({designed}, &sim);
  ASSERT_EQ(sim.code, 0) << sim.err;
  EXPECT_NEAR(WindowSum(best, outputs), optimum, 1e-9 * optimum);
  EXPECT_TRUE(Has(ReadText(designed), "problem_sha256: "));
}

TEST(DesignRfptCli, MimoDesignImprovesOnItsStart) {
  const auto dir = TestDir();
  const auto problem = dir / "mimo.yaml";
  WriteText(problem,
            "base:\n  config: " + Example("cart_two_pendulums_rfpt_mimo_friction.yaml") +
                "\n  set: {duration_s: 3.0}\n"
                "variables:\n"
                "  - {name: K, path: controller.K, lower: 20, upper: 2000, x0: 200, scale: log}\n"
                "  - {name: Lambda, path: controller.kinematic.Lambda, lower: 5, upper: 30, "
                "x0: 15}\n"
                "objective:\n"
                "  window_s: [1, 3]\n"
                "  terms:\n"
                "    - {output: q1, metric: max_abs, over: window, scale: 1.0e-3}\n"
                "    - {output: q2, metric: max_abs, over: window, scale: 1.0e-3}\n"
                "    - {output: q3, metric: max_abs, over: window, scale: 1.0e-3}\n"
                "constraints: {contraction: {max_abs: 0.95, window_s: [0, 1]}}\n"
                "optimizer: {algorithm: cobyla, max_evaluations: 12}\n");
  const std::string designed = (dir / "mimo_designed.yaml").string();
  const CliResult r = RunCli(
      {"design", problem.string(), "-o", designed, "--report", (dir / "r.json").string(), "-q"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json rep = ReadJson(dir / "r.json");
  const double baseline = rep.at("objective").at("baseline").get<double>();
  const double optimum = rep.at("objective").at("optimum").get<double>();
  EXPECT_LT(optimum, 0.5 * baseline);
  EXPECT_TRUE(rep.at("objective").at("feasible").get<bool>());
  // The designed config reproduces the optimum under `simulate` (window 1-3 s via --set).
  CliResult sim;
  const nlohmann::json best = SimulateJson({designed, "--set", "metrics.window_s=[1, 3]"}, &sim);
  ASSERT_EQ(sim.code, 0) << sim.err;
  EXPECT_NEAR(WindowSum(best, {"q1", "q2", "q3"}), optimum, 1e-9 * optimum);
}

// The AGV with a model of half the plant's mass and inertia, no burden spring, no mass-centre
// offset: f' = 1/2, so G' = 1 + A K / 2 = 1 - 2000 A at K = -4000. The max x error of the run
// falls (slightly) as A grows, so the optimum is the constraint's boundary |G'| = max_abs on the
// oscillating side, A = (1 + max_abs) / 2000: with the constrained algorithm (cobyla) and through
// the penalty (bobyqa), from an infeasible start (A = 1e-3, G' = -1).
TEST(DesignRfptCli, ContractionConstraintSetsTheClosedFormBoundary) {
  const auto dir = TestDir();
  const auto problem = dir / "half.yaml";
  WriteText(problem,
            "base:\n  config: " + Example("agv_rfpt_adaptive.yaml") +
                "\n  set:\n"
                "    plant.parameters: {m: 150, Theta_S: 120, cx: 0, cy: 0, mb: 13.5, kb: 0}\n"
                "    controller.model_parameters: {m_hat: 75, Theta_hat: 60}\n"
                "    duration_s: 1.0\n"
                "variables:\n"
                "  - {name: A, path: controller.A, lower: 1.0e-5, upper: 1.0e-3, x0: 1.0e-3, "
                "scale: log}\n"
                "objective: {terms: [{output: x, metric: max_abs, scale: 1.0e-3}]}\n"
                "constraints: {contraction: {max_abs: 0.5, window_s: [0, 0.5]}}\n"
                "optimizer: {algorithm: cobyla, max_evaluations: 40}\n");
  for (const auto& [algorithm, max_abs] : std::vector<std::pair<std::string, double>>{
           {"cobyla", 0.5}, {"cobyla", 0.3}, {"bobyqa", 0.5}}) {
    const auto report = dir / ("r_" + algorithm + std::to_string(max_abs) + ".json");
    const CliResult r =
        RunCli({"design", problem.string(), "--set", "optimizer.algorithm=" + algorithm, "--set",
                "constraints.contraction.max_abs=" + std::to_string(max_abs), "--report",
                report.string(), "-q"});
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    const nlohmann::json rep = ReadJson(report);
    EXPECT_TRUE(rep.at("objective").at("feasible").get<bool>());
    const double a = Variable(rep, "A").at("optimum").get<double>();
    EXPECT_NEAR(a, (1.0 + max_abs) / 2000.0, 0.01 * (1.0 + max_abs) / 2000.0)
        << algorithm << ", max_abs " << max_abs;
  }
}

TEST(DesignRfptCli, SignRuleViolationExitsTwoWithoutOutput) {
  const auto dir = TestDir();
  const auto problem = dir / "bad.yaml";
  WriteText(problem, "base: " + Example("agv_rfpt_adaptive.yaml") +
                         "\nvariables:\n"
                         "  - {name: K, path: controller.K, lower: -5000, upper: 100, x0: -4000}\n"
                         "objective: {terms: [{output: x}]}\n");
  const auto out = dir / "designed.yaml";
  const CliResult r = RunCli({"design", problem.string(), "-o", out.string(), "-q"});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_TRUE(Has(r.err, "bad.yaml:3:"));
  EXPECT_TRUE(Has(r.err, "variables[0].upper"));
  EXPECT_TRUE(Has(r.err, "sign(B K) = -1"));
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace adaptune::cli::testing
