// Design problems: parsing (scenarios, variables, messages), the evaluator against direct
// simulation and pole analysis, determinism, the designed config, SHA-256.
#include "design/design_problem.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "data/sha256.h"
#include "data/sim_config.h"
#include "data/yaml_reader.h"
#include "design/design_evaluator.h"
#include "design/design_run.h"
#include "design/gains.h"
#include "models/simulator.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

std::string Examples() { return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/"; }

DesignProblem FromText(const std::string& text) {
  return ParseDesignProblem(LoadYamlText(text, "problem.yaml", {}));
}

// The W1 RT-robot base with (omega0, beta) gains and the six scenarios of the example.
std::string RtProblem(const std::string& extra_variables = "",
                      const std::string& objective = "aggregate: worst_case") {
  return "base:\n  config: " + Examples() +
         "w1_rt_sim.yaml\n"
         "  set:\n"
         "    controller.gains: {omega0_rad_s: 10, beta: 1, working_point: "
         "[0.3333333333333333]}\n"
         "scenarios:\n"
         "  product:\n"
         "    - - {name: est0, set: {controller.initial_estimates: {fraction: 0.0, P4: 10}}}\n"
         "      - {name: est70, set: {controller.initial_estimates: {fraction: 0.7, P4: 10}}}\n"
         "    - - {name: nominal}\n"
         "      - {name: plus20, scale: {plant.parameters.P1: 1.2, plant.parameters.P2: 1.2}}\n"
         "variables:\n"
         "  - {name: w0, path: controller.gains.omega0_rad_s, lower: 4, upper: 25}\n"
         "  - {name: g_f, path: [controller.gamma_inv.3, controller.gamma_inv.4], lower: 1, "
         "upper: 1.0e5, x0: 500, scale: log}\n" +
         extra_variables +
         "objective:\n"
         "  " +
         objective +
         "\n"
         "  terms: [{output: r, metric: max_abs}, {output: phi, metric: max_abs}]\n"
         "optimizer: {algorithm: cobyla, max_evaluations: 10, threads: 2}\n";
}

void ExpectThrowsWith(const std::string& text, const std::string& needle) {
  try {
    FromText(text);
    FAIL() << "expected a ConfigError containing '" << needle << "'";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// `at: all` scores the error between the control instants too: the evaluator's term values are
// the figures of a direct simulation (inter-sample metrics on), and `at: instants` those of the
// control instants alone.
TEST(DesignProblem, TermAtAllScoresTheMotionBetweenTheControlInstants) {
  const std::string text =
      "base:\n  config: " + Examples() +
      "w1_rt_sim.yaml\n"
      "  set: {sampling.period_s: 0.02}\n"
      "variables:\n"
      "  - {name: g_f, path: [controller.gamma_inv.3, controller.gamma_inv.4], lower: 1, "
      "upper: 1.0e5, x0: 500, scale: log}\n"
      "objective:\n"
      "  terms: [{output: r, metric: max_abs, at: all}, {output: phi, metric: rms}]\n"
      "optimizer: {algorithm: cobyla, max_evaluations: 10, threads: 1}\n";
  const DesignProblem p = FromText(text);
  ASSERT_EQ(p.objective.terms.size(), 2u);
  EXPECT_TRUE(p.objective.terms[0].inter_sample);
  EXPECT_FALSE(p.objective.terms[1].inter_sample);
  const DesignPointResult r = DesignEvaluator(p).EvaluateValues(p.BaselineValues());
  ASSERT_EQ(r.scenarios.size(), 1u);
  SimulationConfig c = BuildConfig(p, p.BaselineValues(), &p.scenarios[0]);
  c.options.inter_sample_metrics = true;
  const SimulationSummary sum = Simulate(c.Problem(), c.options);
  ASSERT_TRUE(sum.IsUsable()) << sum.message;
  EXPECT_EQ(r.scenarios[0].term_values[0], sum.metrics[0].inter_sample.max_abs);
  EXPECT_EQ(r.scenarios[0].term_values[1], sum.metrics[1].whole.rms);
  EXPECT_GT(sum.metrics[0].inter_sample.samples, sum.metrics[0].whole.samples);
  ExpectThrowsWith(
      "base:\n  config: " + Examples() +
          "w1_rt_sim.yaml\n"
          "variables: [{name: g, path: controller.gamma_inv.3, lower: 1, upper: 10, x0: 5}]\n"
          "objective: {terms: [{output: r, at: between}]}\n",
      "expected instants (the control instants) or all");
}

TEST(DesignProblem, ProductScenariosNamesAndScaledValues) {
  const DesignProblem p = FromText(RtProblem());
  ASSERT_EQ(p.scenarios.size(), 4u);
  EXPECT_EQ(p.scenarios[0].name, "est0/nominal");
  EXPECT_EQ(p.scenarios[1].name, "est0/plus20");
  EXPECT_EQ(p.scenarios[3].name, "est70/plus20");
  // Scale factors act on the base's values: P1 = 15 -> 18, P2 = 5 -> 6; P3 stays.
  const SimulationConfig c = BuildConfig(p, p.BaselineValues(), &p.scenarios[3]);
  EXPECT_DOUBLE_EQ(c.plant_parameters[0], 18.0);
  EXPECT_DOUBLE_EQ(c.plant_parameters[1], 6.0);
  EXPECT_DOUBLE_EQ(c.plant_parameters[2], 8.333333333333334);
  EXPECT_DOUBLE_EQ(c.controller_options.a_hat0[0], 0.7 * 15.0);
  EXPECT_DOUBLE_EQ(c.controller_options.a_hat0[3], 10.0);
  // x0 of w0 comes from the base (10); g_f is log-scaled.
  EXPECT_DOUBLE_EQ(p.variables[0].x0, 10.0);
  EXPECT_TRUE(p.variables[1].log_scale);
  EXPECT_DOUBLE_EQ(p.variables[1].ToCoordinate(1000.0), 3.0);
}

TEST(DesignProblem, VariablesReachTheGainHelperAndGammaEntries) {
  const DesignProblem p = FromText(RtProblem());
  const SimulationConfig c = BuildConfig(p, {12.0, 2000.0}, nullptr);
  // (3.7) at r0 = 1/3: I = (P1, P3 - 2 P2 r0 + P1 r0^2).
  const double i1 = 8.333333333333334 - 2 * 5 / 3.0 + 15 / 9.0;
  const Gains g = Gains::FromBandwidth({12, 12}, {1, 1}, {15, i1});
  EXPECT_DOUBLE_EQ(c.controller_options.gains.Kp[0], g.Kp[0]);
  EXPECT_NEAR(c.controller_options.gains.Kd[1], g.Kd[1], 1e-12);
  EXPECT_EQ(c.controller_options.gamma_inv, (std::vector<double>{3, 3, 3, 2000, 2000}));
}

TEST(DesignProblem, ComplementPathGivesEndEffectorWeight) {
  const DesignProblem p = FromText("base: " + Examples() +
                                   "xy_flex_4_4_pd_weight_40_60.yaml\n"
                                   "variables:\n"
                                   "  - {name: W_m, path: controller.motor_weight, "
                                   "complement_path: controller.end_effector_weight, lower: 0, "
                                   "upper: 1}\n"
                                   "objective: {terms: [{output: x_ee}]}\n");
  EXPECT_DOUBLE_EQ(p.variables[0].x0, 0.4);
  const SimulationConfig c = BuildConfig(p, {0.25}, nullptr);
  EXPECT_DOUBLE_EQ(c.options.feedback.motor_weight, 0.25);
  EXPECT_DOUBLE_EQ(c.options.feedback.end_effector_weight, 0.75);
}

TEST(DesignProblem, FrictionCompensationFractionOfAPd) {
  // PD: the frozen estimates are the fraction times the model's friction entries (P4, P5).
  const DesignProblem p = FromText("base: " + Examples() +
                                   "rt_robot_ch3_case1_pd.yaml\n"
                                   "variables:\n"
                                   "  - {name: f, path: controller.friction_compensation, lower: "
                                   "0, upper: 1}\n"
                                   "objective: {terms: [{output: r}]}\n");
  EXPECT_DOUBLE_EQ(p.variables[0].x0, 0.5);
  const SimulationConfig c = BuildConfig(p, {0.8}, nullptr);
  EXPECT_EQ(c.controller_options.a_hat0, (std::vector<double>{0, 0, 0, 0.8 * 20, 0.8 * 5}));
}

TEST(DesignProblem, BadInputNamesFileLineAndRule) {
  // Unknown key (typo) at the top level and inside a variable.
  ExpectThrowsWith(RtProblem() + "optimiser: {}\n", "problem.yaml:");
  ExpectThrowsWith(RtProblem() + "optimiser: {}\n", "optimiser");
  ExpectThrowsWith(RtProblem("  - {name: b, path: controller.gains.beta, lower: 0.1, upper: 3, "
                             "x_0: 1}\n"),
                   "x_0");
  // A path the base config does not accept: named with the variable's line.
  ExpectThrowsWith(RtProblem("  - {name: b, path: controller.gains.bet, lower: 0.1, upper: 3, "
                             "x0: 1}\n"),
                   "problem.yaml:14:");
  ExpectThrowsWith(RtProblem("  - {name: b, path: controller.gains.bet, lower: 0.1, upper: 3, "
                             "x0: 1}\n"),
                   "does not fit the base config");
  // Bounds reversed.
  ExpectThrowsWith(RtProblem("  - {name: b, path: controller.gains.beta, lower: 3, upper: 0.1, "
                             "x0: 1}\n"),
                   "variables[2].upper = 0.1; expected a finite number > lower (3)");
  // x0 outside the bounds.
  ExpectThrowsWith(RtProblem("  - {name: b, path: controller.gains.beta, lower: 0.5, upper: 3, "
                             "x0: 4}\n"),
                   "variables[2].x0 = 4; expected x0 within [lower, upper] = [0.5, 3]");
  // A bad aggregate.
  ExpectThrowsWith(RtProblem("", "aggregate: worst"),
                   "aggregate = worst; expected one of worst_case, weighted_mean");
}

TEST(DesignProblem, BaseErrorsNameTheirOwnFileAndLine) {
  // Inline base: the path is prefixed with base.
  ExpectThrowsWith(
      "base: {plant: {model: rt_robot}, controller: {model: rt_robot, gains: {Kd: 1, Lambda: 1}, "
      "gamma_inv: [1, 1, 1, 1, 1]}, trajectory: {type: rt_robot_3_10}, duraton_s: 1}\n"
      "variables: [{path: controller.gamma_inv.0, lower: 1, upper: 10}]\n"
      "objective: {terms: [{output: r}]}\n",
      "problem.yaml:1:155: unknown field base.duraton_s; known fields of base:");
  // A base file with a typo on its line 3, named by the problem's base line.
  const std::string base = (std::filesystem::temp_directory_path() /
                            ("adaptune_design_bad_base_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  ::adaptune::test_cleanup::RemoveWhenTestEnds(base);
  {
    std::ofstream out(base);
    out << "plant: {model: rt_robot}\ncontroller: {model: rt_robot, gains: {Kd: 1, Lambda: 1}, "
           "gamma_inv: [1, 1, 1, 1, 1]}\ntrajectori: {type: rt_robot_3_10}\n";
  }
  ExpectThrowsWith("base: " + base +
                       "\nvariables: [{path: controller.gamma_inv.0, lower: 1, upper: 10}]\n"
                       "objective: {terms: [{output: r}]}\n",
                   "problem.yaml:1:7: base: the base config is invalid: " + base +
                       ":3:1: unknown field trajectori");
  std::filesystem::remove(base);
}

TEST(DesignEvaluator, MatchesTheW1ReferenceAndDirectSimulation) {
  const DesignProblem p = FromText(RtProblem());
  const DesignEvaluator ev(p);
  const DesignPointResult r = ev.EvaluateValues(p.BaselineValues());
  ASSERT_TRUE(r.error.empty()) << r.error;
  // est0/nominal is benchmark W1: J(x0) = err_r + err_phi (benchmarks.md W2).
  EXPECT_NEAR(r.scenarios[0].value, 3.286715025553566e-02 + 7.918723644599979e-02, 1e-12);
  // Every scenario against a direct simulation of the same config.
  double worst = 0;
  for (std::size_t s = 0; s < p.scenarios.size(); ++s) {
    const SimulationConfig c = BuildConfig(p, p.BaselineValues(), &p.scenarios[s]);
    const SimulationSummary sum = Simulate(c.Problem(), c.options);
    ASSERT_TRUE(sum.IsUsable());
    const double j = sum.metrics[0].whole.max_abs + sum.metrics[1].whole.max_abs;
    EXPECT_DOUBLE_EQ(r.scenarios[s].value, j) << p.scenarios[s].name;
    worst = std::max(worst, j);
  }
  EXPECT_DOUBLE_EQ(r.objective, worst);
  ASSERT_EQ(r.constraints.size(), 1u);  // all_stable
  EXPECT_EQ(r.constraints[0], -1.0);
  EXPECT_TRUE(r.feasible);
}

TEST(DesignEvaluator, WeightedMeanAggregate) {
  const DesignProblem worst = FromText(RtProblem());
  const DesignProblem mean = FromText(RtProblem("", "aggregate: weighted_mean"));
  const DesignPointResult a = DesignEvaluator(worst).EvaluateValues(worst.BaselineValues());
  const DesignPointResult b = DesignEvaluator(mean).EvaluateValues(mean.BaselineValues());
  double sum = 0;
  for (const auto& s : a.scenarios) sum += s.value;
  EXPECT_NEAR(b.objective, sum / 4, 1e-15);
  EXPECT_GT(a.objective, b.objective);
}

TEST(DesignEvaluator, ThreadCountDoesNotChangeResults) {
  DesignProblem p = FromText(RtProblem());
  const std::vector<std::vector<double>> points = {{10, 500}, {14, 50}, {6, 5000}};
  p.threads = 1;
  const auto one = DesignEvaluator(p).EvaluateValues(points);
  p.threads = 2;
  const auto two = DesignEvaluator(p).EvaluateValues(points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(one[i].objective, two[i].objective);
    for (std::size_t s = 0; s < one[i].scenarios.size(); ++s)
      EXPECT_EQ(one[i].scenarios[s].value, two[i].scenarios[s].value);
  }
}

TEST(DesignEvaluator, DivergedScenarioScoresThePenaltyAndViolatesStability) {
  // With a 3 rad/s motor lag and omega0 = 25 rad/s the RT-robot loop blows up.
  const DesignProblem p = FromText(RtProblem() + "constraints: {all_stable: true}\n");
  DesignProblem q = p;
  for (auto& s : q.scenarios) s.assignments.push_back("plant.actuators.M.omega_rad_s=3");
  const DesignPointResult r = DesignEvaluator(q).EvaluateValues({25, 500});
  EXPECT_EQ(r.objective, q.objective.diverged_value);
  EXPECT_GT(r.constraints[0], 0.0);
  EXPECT_FALSE(r.feasible);
}

TEST(DesignEvaluator, PoleConstraintMatchesClosedFormPdPoles) {
  // PD on the XY-table design model: poles -omega0 (beta +- sqrt(beta^2 - 1)), so for beta < 1
  // |lambda| = omega0 and zeta = beta.
  const DesignProblem p =
      FromText("base: " + Examples() +
               "xy_table_5_18_pd.yaml\n"
               "variables:\n"
               "  - {name: w0, path: controller.gains.omega0_rad_s, lower: 5, upper: 40}\n"
               "  - {name: beta, path: controller.gains.beta, lower: 0.2, upper: 2}\n"
               "objective: {terms: [{output: x, metric: rms}]}\n"
               "constraints:\n"
               "  poles: [{at_s: [0.01], mode: pd, design_model_plant: true, max_abs_rad_s: 30, "
               "min_damping: 0.6}]\n");
  const DesignEvaluator ev(p);
  ASSERT_EQ(ev.NumConstraints(), 3);
  const DesignPointResult r = ev.EvaluateValues({20.0, 0.5});
  ASSERT_TRUE(r.poles[0].ok) << r.poles[0].error;
  EXPECT_NEAR(r.poles[0].max_abs_rad_s, 20.0, 1e-9);
  EXPECT_NEAR(r.constraints[1], 20.0 / 30.0 - 1.0, 1e-9);
  EXPECT_NEAR(r.constraints[2], 0.6 - 0.5, 1e-9);
  EXPECT_FALSE(r.feasible);
  const std::vector<std::complex<double>> closed = DesignModelPdPoles(20.0, 0.5);
  EXPECT_NEAR(std::abs(closed[0]), r.poles[0].max_abs_rad_s, 1e-9);
}

TEST(DesignConfig, WritesALoadableConfigWithProvenance) {
  const DesignProblem p = FromText(RtProblem());
  DesignRunSummary s;
  s.baseline_values = p.BaselineValues();
  s.optimum_values = {12.5, 1234.5};
  s.baseline.objective = 0.2;
  s.optimum.objective = 0.1;
  const std::string text = DesignedConfigYaml(p, s, {"problem.yaml", Sha256Hex("x"), "adaptune"});
  EXPECT_NE(text.find("problem_sha256: " + Sha256Hex("x")), std::string::npos);
  const SimulationConfig back = ParseSimulationConfig(LoadYamlText(text, "designed.yaml", {}));
  const SimulationConfig direct = BuildConfig(p, s.optimum_values, nullptr);
  EXPECT_EQ(back.controller_options.gains.Kp, direct.controller_options.gains.Kp);
  EXPECT_EQ(back.controller_options.gains.Kd, direct.controller_options.gains.Kd);
  EXPECT_EQ(back.controller_options.gamma_inv, direct.controller_options.gamma_inv);
  EXPECT_EQ(DesignedConfigYaml(p, s, {"problem.yaml", Sha256Hex("x"), "adaptune"}), text);
}

}  // namespace
}  // namespace adaptune
