// Design evaluations with an observer in the sampled loop: the same numbers as `simulate`,
// scenarios switching the observer on and off, one observer design per distinct observer section,
// and a failed observer design failing the scenario.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "data/sim_config.h"
#include "data/yaml_reader.h"
#include "design/design_evaluator.h"
#include "design/design_problem.h"
#include "design/observer.h"

namespace adaptune {
namespace {

std::string Examples() { return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/"; }

DesignProblem FromText(const std::string& text) {
  return ParseDesignProblem(LoadYamlText(text, "problem.yaml", {}));
}

// The observer XY-table base (App. E observer, 5 um encoders), gains as one variable.
std::string ObserverProblem(const std::string& scenarios) {
  return "base: " + Examples() + "xy_table_5_18_adaptive_observer.yaml\n" + scenarios +
         "variables:\n"
         "  - {name: w0, path: controller.gains.omega0_rad_s, lower: 6.3, upper: 31.4}\n"
         "objective:\n"
         "  window_s: [8, 12]\n"
         "  terms: [{output: x, metric: mean_abs, over: window, scale: 1.0e-3}]\n"
         "optimizer: {algorithm: bobyqa, max_evaluations: 10, threads: 2}\n";
}

// What `adaptune simulate FILE --set ...` runs (cli/simulate.cc): load, observer, simulate.
SimulationSummary SimulateLikeTheCli(const std::string& file,
                                     const std::vector<std::string>& overrides) {
  SimulationConfig c = LoadSimulationConfig(file, overrides);
  if (c.observer.type != ObserverConfig::Type::kNone) {
    const LoopObserverDesign d = DesignLoopObserver(c.observer, c.options.sample_period_s);
    EXPECT_TRUE(d.usable) << d.message;
    c.options.observer = d.spec;
  }
  return Simulate(c.Problem(), c.options);
}

void ExpectSameMetrics(const ScenarioResult& a, const SimulationSummary& b) {
  ASSERT_EQ(a.metrics.size(), b.metrics.size());
  for (std::size_t i = 0; i < a.metrics.size(); ++i) {
    const OutputMetrics &m = a.metrics[i], &n = b.metrics[i];
    EXPECT_EQ(m.name, n.name);
    for (const auto& [e, f] : {std::pair{m.whole, n.whole}, std::pair{m.window, n.window}}) {
      EXPECT_EQ(e.max_abs, f.max_abs) << m.name;  // bit-identical, not near
      EXPECT_EQ(e.mean_abs, f.mean_abs) << m.name;
      EXPECT_EQ(e.rms, f.rms) << m.name;
      EXPECT_EQ(e.samples, f.samples) << m.name;
    }
  }
  EXPECT_EQ(a.peak_command, b.peak_command);
  EXPECT_EQ(a.final_estimates, b.final_estimates);
}

TEST(DesignObserver, EvaluationEqualsSimulateOfTheSameConfig) {
  const DesignProblem p = FromText(ObserverProblem(""));
  const DesignEvaluator ev(p);
  const DesignPointResult r = ev.EvaluateValues(std::vector<double>{20.0});
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_EQ(r.scenarios.size(), 1u);
  EXPECT_TRUE(r.scenarios[0].observer);
  ASSERT_TRUE(r.scenarios[0].Ok()) << r.scenarios[0].message << r.scenarios[0].observer_error;
  ExpectSameMetrics(r.scenarios[0],
                    SimulateLikeTheCli(Examples() + "xy_table_5_18_adaptive_observer.yaml",
                                       {"controller.gains.omega0_rad_s=20"}));
}

TEST(DesignObserver, ScenariosSwitchTheObserverOnAndOff) {
  const DesignProblem p =
      FromText(ObserverProblem("scenarios:\n"
                               "  - {name: on}\n"
                               "  - {name: off, set: {observer: null}}\n"
                               "  - {name: filtered, set: {observer.estimate: filtered}}\n"));
  const DesignEvaluator ev(p);
  const DesignPointResult r = ev.EvaluateValues(p.BaselineValues());
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_EQ(r.scenarios.size(), 3u);
  EXPECT_TRUE(r.scenarios[0].observer);
  EXPECT_FALSE(r.scenarios[1].observer);
  EXPECT_TRUE(r.scenarios[2].observer);
  const std::string base = Examples() + "xy_table_5_18_adaptive_observer.yaml";
  ExpectSameMetrics(r.scenarios[0], SimulateLikeTheCli(base, {}));
  ExpectSameMetrics(r.scenarios[1], SimulateLikeTheCli(base, {"observer="}));
  ExpectSameMetrics(r.scenarios[2], SimulateLikeTheCli(base, {"observer.estimate=filtered"}));
  // Without the observer the controller differentiates quantised positions: a different loop.
  EXPECT_NE(r.scenarios[0].value, r.scenarios[1].value);
  // Two distinct observer sections (predicted, filtered): two designs.
  EXPECT_EQ(ev.NumObserverDesigns(), 2);
}

TEST(DesignObserver, TheObserverIsDesignedOncePerSectionAndSamplePeriod) {
  const DesignProblem p = FromText(ObserverProblem(
      "scenarios:\n"
      "  - {name: nominal}\n"
      "  - {name: heavy, scale: {plant.parameters.P1: 1.2}}\n"  // the plant only: same observer
      "  - {name: fast, set: {sampling.rate_hz: 250}}\n"));     // another sample period
  const DesignEvaluator ev(p);
  const auto results = ev.EvaluateValues(std::vector<std::vector<double>>{{15.0}, {20.0}, {25.0}});
  for (const auto& r : results) {
    ASSERT_TRUE(r.error.empty()) << r.error;
    for (const auto& s : r.scenarios) EXPECT_TRUE(s.Ok()) << s.name;
  }
  EXPECT_EQ(ev.NumObserverDesigns(), 2);
}

TEST(DesignObserver, AFailedObserverDesignFailsTheScenario) {
  // Given gains K = 0: the predictor's poles are those of A (both at z = 1), not stable.
  const DesignProblem p = FromText(ObserverProblem(
      "scenarios:\n"
      "  - {name: good}\n"
      "  - {name: bad, set: {observer: {type: gains, axes: {x: {K: [0, 0]}, y: {K: [0, 0]}}}}}\n"));
  const DesignEvaluator ev(p);
  const DesignPointResult r = ev.EvaluateValues(p.BaselineValues());
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.scenarios[0].Ok());
  EXPECT_FALSE(r.scenarios[1].Ok());
  EXPECT_NE(r.scenarios[1].observer_error.find("observer: axis 0: predictor A - K C is not stable"),
            std::string::npos)
      << r.scenarios[1].observer_error;
  EXPECT_EQ(r.scenarios[1].value, p.objective.diverged_value);
  EXPECT_EQ(r.objective, p.objective.diverged_value);  // worst case
  ASSERT_FALSE(r.constraints.empty());
  EXPECT_EQ(r.constraints[0], 1.0);  // all_stable: one failed scenario
  EXPECT_FALSE(r.feasible);
}

}  // namespace
}  // namespace adaptune
