// Design with RFPT bases (design/rfpt_design.h): the least-squares contraction estimate on
// synthesised sequences (closed form) and through the evaluator on a loop whose contraction
// factor is known in closed form; the sign rule and the other refusals, each message asserted.
#include "design/rfpt_design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "data/yaml_reader.h"
#include "design/design_evaluator.h"
#include "design/design_problem.h"

namespace adaptune {
namespace {

std::string Examples() { return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/"; }

DesignProblem FromText(const std::string& text) {
  return ParseDesignProblem(LoadYamlText(text, "problem.yaml", {}));
}

void ExpectThrowsWith(const std::string& text, const std::vector<std::string>& needles) {
  try {
    FromText(text);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    for (const auto& needle : needles)
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
          << "'" << needle << "' not in: " << e.what();
  }
}

// A log with channels t (1 ms rows) and the given series.
SimulationLog Log(const std::vector<std::string>& names,
                  const std::vector<std::vector<double>>& series) {
  SimulationLog log;
  log.names = {"t"};
  log.columns.emplace_back();
  for (std::size_t n = 0; n < series[0].size(); ++n) log.columns[0].push_back(1e-3 * n);
  for (std::size_t k = 0; k < names.size(); ++k) {
    log.names.push_back(names[k]);
    log.columns.push_back(series[k]);
  }
  return log;
}

// r(n) = r* + c G^n converges to a fixed point with factor G: the estimate is G exactly.
TEST(RfptContraction, GeometricSequenceGivesItsFactor) {
  for (double G : {0.7, 0.05, -0.6}) {
    std::vector<double> r;
    for (int n = 0; n < 40; ++n) r.push_back(3.0 + 2.0 * std::pow(G, n));
    EXPECT_NEAR(EstimateContraction(Log({"r_x"}, {r}), {{"r_x"}}, {}), std::abs(G), 1e-12)
        << "G = " << G;
  }
}

// A converged iteration whose fixed point drifts: the raw per-cycle ratio is ~1 and spikes
// where the drift's increments cross zero; the least-squares ratio is dominated by the start-up
// residual and stays near G.
TEST(RfptContraction, DriftAndTinyDenominatorsDoNotDominate) {
  const double G = 0.5;
  std::vector<double> r;
  double x = 10.0;  // residual
  for (int n = 0; n < 5000; ++n) {
    const double target = 1e-3 * std::sin(2e-3 * n);  // the moving fixed point
    r.push_back(target + x);
    x *= G;
  }
  std::vector<double> raw;
  for (std::size_t n = 2; n < r.size(); ++n)
    raw.push_back((r[n] - r[n - 1]) / (r[n - 1] - r[n - 2]));
  std::vector<double> sorted = raw;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_NEAR(sorted[sorted.size() / 2], 1.0, 1e-2);  // the median reads the drift
  double spike = 0.0;
  for (double v : raw) spike = std::max(spike, std::abs(v));
  EXPECT_GT(spike, 10.0);
  EXPECT_NEAR(EstimateContraction(Log({"r_x"}, {r}), {{"r_x"}}, {}), G, 1e-3);
  // A window after the start-up sees only the drift: no contraction is visible there.
  EXPECT_NEAR(EstimateContraction(Log({"r_x"}, {r}), {{"r_x"}}, {1.0, 5.0}), 1.0, 1e-2);
}

// Groups: one estimate per group (the largest |G| wins); a vector group pools its channels;
// a missing channel or a window without rows gives NaN.
TEST(RfptContraction, GroupsWindowsAndMissingChannels) {
  std::vector<double> a, b;
  for (int n = 0; n < 30; ++n) {
    a.push_back(std::pow(0.3, n));
    b.push_back(std::pow(-0.8, n));
  }
  const SimulationLog log = Log({"r_a", "r_b"}, {a, b});
  EXPECT_NEAR(EstimateContraction(log, {{"r_a"}, {"r_b"}}, {}), 0.8, 1e-12);
  const double pooled = EstimateContraction(log, {{"r_a", "r_b"}}, {});
  EXPECT_LT(pooled, 0.8);  // the MIMO estimate of the vector iteration
  EXPECT_TRUE(std::isnan(EstimateContraction(log, {{"r_c"}}, {})));
  EXPECT_TRUE(std::isnan(EstimateContraction(log, {{"r_a"}}, {100.0, 200.0})));
}

// The AGV without the burden's spring and without the mass-centre offset, with a model of half
// the plant's mass and inertia: the response derivative is f' = 1/2 on every axis, so the
// component-wise law's contraction factor is G' = 1 + A B (r + K) f' ~ 1 + A K / 2 (|r| << |K|).
std::string HalfModelAgv(double A) {
  return "base:\n  config: " + Examples() +
         "agv_rfpt_adaptive.yaml\n"
         "  set:\n"
         "    plant.parameters: {m: 150, Theta_S: 120, cx: 0, cy: 0, mb: 13.5, kb: 0}\n"
         "    controller.model_parameters: {m_hat: 75, Theta_hat: 60}\n"
         "    duration_s: 1.0\n"
         "variables:\n"
         "  - {name: A, path: controller.A, lower: 1.0e-5, upper: 1.0e-3, x0: " +
         std::to_string(A) +
         ", scale: log}\n"
         "objective: {terms: [{output: x}]}\n"
         "constraints: {contraction: {max_abs: 0.9, window_s: [0, 0.5]}}\n";
}

TEST(RfptContraction, EvaluatorRecoversTheClosedFormFactor) {
  for (double A : {1e-4, 5e-4, 7.5e-4}) {
    const DesignProblem p = FromText(HalfModelAgv(A));
    const DesignEvaluator ev(p);
    const DesignPointResult r = ev.EvaluateValues(p.BaselineValues());
    ASSERT_TRUE(r.scenarios[0].Ok()) << r.scenarios[0].message;
    const double expected = std::abs(1.0 + A * -4000.0 / 2.0);
    EXPECT_NEAR(r.scenarios[0].contraction, expected, 0.03) << "A = " << A;
    // The constraint c = max|G'| / 0.9 - 1 (the last one).
    EXPECT_DOUBLE_EQ(r.constraints.back(), r.scenarios[0].contraction / 0.9 - 1.0);
  }
  EXPECT_EQ(DesignEvaluator(FromText(HalfModelAgv(1e-4))).ConstraintNames().back(),
            "contraction |G'_est| <= 0.9 over [0, 0.5] s");
}

std::string AgvProblem(const std::string& variables, const std::string& constraints = "") {
  return "base: " + Examples() + "agv_rfpt_adaptive.yaml\nvariables:\n" + variables +
         "objective: {terms: [{output: x}]}\n" + constraints;
}

TEST(RfptDesignProblem, SignRuleOnKctrl) {
  // B = +1 in the base: K must stay negative over the whole range.
  ExpectThrowsWith(
      AgvProblem("  - {name: K, path: controller.K, lower: -5000, upper: 100, x0: -4000}\n"),
      {"problem.yaml:", "variables[0].upper", "[-5000, 100]", "sign(B K) = -1", "controller.B = 1",
       "give upper < 0"});
  // B = -1: K must stay positive.
  ExpectThrowsWith(
      "base:\n  config: " + Examples() +
          "agv_rfpt_adaptive.yaml\n  set: {controller.B: -1, controller.K: 4000}\nvariables:\n"
          "  - {name: K, path: controller.K, lower: -10, upper: 8000, x0: 4000}\n"
          "objective: {terms: [{output: x}]}\n",
      {"variables[0].lower", "controller.B = -1", "give lower > 0"});
  // A consistent range is accepted.
  EXPECT_NO_THROW(FromText(
      AgvProblem("  - {name: K, path: controller.K, lower: -20000, upper: -1000, x0: -4000}\n")));
}

TEST(RfptDesignProblem, BctrlIsNotAVariable) {
  ExpectThrowsWith(AgvProblem("  - {name: B, path: controller.B, lower: -1, upper: 1, x0: 1}\n"),
                   {"variables[0].path", "controller.B (Bctrl) is +1 or -1", "sign rule"});
}

TEST(RfptDesignProblem, EveryBoundMustBuild) {
  ExpectThrowsWith(
      AgvProblem("  - {name: A, path: controller.A, lower: 0, upper: 1e-3, x0: 1e-4}\n"),
      {"variables[0].lower", "A = 0 (its lower bound)", "controller.A = 0", "expected > 0"});
  // The MIMO law's K is a positive scale (no sign rule), refused through its own check.
  ExpectThrowsWith("base: " + Examples() +
                       "cart_two_pendulums_rfpt_mimo_friction.yaml\nvariables:\n"
                       "  - {name: K, path: controller.K, lower: -10, upper: 1000, x0: 200}\n"
                       "objective: {terms: [{output: q1}]}\n",
                   {"variables[0].lower", "controller.K = -10", "expected > 0"});
}

TEST(RfptDesignProblem, PoleConstraintsAreRefusedWithTheReason) {
  ExpectThrowsWith(
      AgvProblem("  - {name: A, path: controller.A, lower: 1e-5, upper: 1e-3, x0: 1e-4}\n",
                 "constraints: {poles: [{at_s: [1], stable: true}]}\n"),
      {"constraints.poles", "controller.type = rfpt", "discrete-time law",
       "continuous-time Jacobian", "constraints.contraction"});
}

TEST(RfptDesignProblem, ContractionNeedsAFixedPointIteration) {
  ExpectThrowsWith(
      "base: " + Examples() +
          "rt_robot_ch3_case2_adaptive_0pct.yaml\nvariables:\n"
          "  - {name: b, path: controller.gains.beta, lower: 0.3, upper: 2, x0: 1}\n"
          "objective: {terms: [{output: r}]}\n"
          "constraints: {contraction: {max_abs: 0.9}}\n",
      {"constraints.contraction", "controller.type = slotine_li", "no fixed-point iteration"});
  ExpectThrowsWith(
      "base: " + Examples() +
          "agv_rfpt_nonadaptive.yaml\nvariables:\n"
          "  - {name: P, path: controller.kinematic.P, lower: 10, upper: 100, x0: 50}\n"
          "objective: {terms: [{output: x}]}\n"
          "constraints: {contraction: {max_abs: 0.9}}\n",
      {"constraints.contraction", "non-adaptive baseline (deformation: none)"});
  ExpectThrowsWith(
      AgvProblem("  - {name: A, path: controller.A, lower: 1e-5, upper: 1e-3, x0: 1e-4}\n",
                 "constraints: {contraction: {max_abs: 1.5}}\n"),
      {"constraints.contraction.max_abs", "in (0, 1]"});
  ExpectThrowsWith(
      AgvProblem("  - {name: A, path: controller.A, lower: 1e-5, upper: 1e-3, x0: 1e-4}\n",
                 "constraints: {contraction: {max_abs: 0.9, window_s: [30, 40]}}\n"),
      {"constraints.contraction.window_s", "duration_s = 20"});
}

// Each family's deformed-input channels.
TEST(RfptDesignProblem, ContractionChannelsPerFamily) {
  auto channels = [](const std::string& base) {
    return FromText("base: " + Examples() + base +
                    "\nvariables:\n"
                    "  - {name: L, path: controller.kinematic.Lambda, lower: 5, upper: 30, x0: "
                    "15}\n"
                    "objective: {terms: [{output: q1}]}\n"
                    "constraints: {contraction: {max_abs: 0.9}}\n")
        .constraints.contraction.channels;
  };
  const auto mimo = channels("cart_two_pendulums_rfpt_mimo_friction.yaml");
  ASSERT_EQ(mimo.size(), 1u);
  EXPECT_EQ(mimo[0], (std::vector<std::string>{"r_q1", "r_q2", "r_q3"}));
  EXPECT_EQ(channels("cart_two_pendulums_underactuated_rfpt.yaml"),
            (std::vector<std::vector<std::string>>{{"r_q3"}}));
  EXPECT_EQ(channels("pendulum_sliding_mass_mrac_rfpt.yaml"),
            (std::vector<std::vector<std::string>>{{"Q_def_q1"}}));
  EXPECT_THROW(channels("pendulum_sliding_mass_mrac_lyapunov.yaml"), ConfigError);
  const auto agv =
      FromText(AgvProblem("  - {name: A, path: controller.A, lower: 1e-5, upper: 1e-3}\n",
                          "constraints: {contraction: {max_abs: 0.9}}\n"))
          .constraints.contraction.channels;
  EXPECT_EQ(agv, (std::vector<std::vector<std::string>>{{"r_x"}, {"r_y"}, {"r_q3"}}));
}

}  // namespace
}  // namespace adaptune
