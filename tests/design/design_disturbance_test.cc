// A design scenario that sets a whole `disturbances:` list (a step force on the XY-table's x
// axis): the scenario evaluates, and its metrics equal `simulate` of the same config with the
// disturbance.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "data/sim_config.h"
#include "data/yaml_reader.h"
#include "design/design_evaluator.h"
#include "design/design_problem.h"
#include "models/simulator.h"

namespace adaptune {
namespace {

constexpr char kDisturbance[] = "[{input: Fx, shape: step, force_N: 30, start_s: 4.0, end_s: 4.5}]";

TEST(DesignDisturbanceTest, ScenarioMetricsEqualSimulateWithTheDisturbance) {
  const std::string example =
      std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/xy_table_5_18_pd.yaml";
  const std::string text = "base: " + example +
                           "\n"
                           "scenarios:\n"
                           "  - {name: nominal}\n"
                           "  - {name: push_x, set: {disturbances: " +
                           kDisturbance +
                           "}}\n"
                           "variables:\n"
                           "  - {name: beta, path: controller.gains.beta, lower: 0.3, upper: 2, "
                           "x0: 0.7}\n"
                           "objective:\n"
                           "  terms:\n"
                           "    - {output: x, metric: max_abs, scale: 1.0e-3}\n";
  const DesignProblem p = ParseDesignProblem(LoadYamlText(text, "problem.yaml", {}));
  ASSERT_EQ(p.scenarios.size(), 2u);
  const SimulationConfig built = BuildConfig(p, p.BaselineValues(), &p.scenarios[1]);
  ASSERT_EQ(built.options.disturbances.size(), 1u);
  EXPECT_EQ(built.options.disturbances[0].value, 30.0);

  const DesignEvaluator evaluator(p);
  const DesignPointResult r = evaluator.EvaluateValues(p.BaselineValues());
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_EQ(r.scenarios.size(), 2u);
  ASSERT_TRUE(r.scenarios[0].Ok() && r.scenarios[1].Ok()) << r.scenarios[1].message;

  const SimulationConfig plain = LoadSimulationConfig(example);
  const SimulationConfig pushed =
      LoadSimulationConfig(example, {std::string("disturbances=") + kDisturbance});
  const SimulationSummary a = Simulate(plain.Problem(), plain.options);
  const SimulationSummary b = Simulate(pushed.Problem(), pushed.options);
  for (std::size_t j = 0; j < b.metrics.size(); ++j) {
    EXPECT_EQ(r.scenarios[0].metrics[j].whole.max_abs, a.metrics[j].whole.max_abs) << j;
    EXPECT_EQ(r.scenarios[1].metrics[j].whole.max_abs, b.metrics[j].whole.max_abs) << j;
    EXPECT_EQ(r.scenarios[1].metrics[j].whole.rms, b.metrics[j].whole.rms) << j;
    EXPECT_EQ(r.scenarios[1].metrics[j].window.mean_abs, b.metrics[j].window.mean_abs) << j;
  }
  // The disturbance changes the x error (rms over the run), not y.
  EXPECT_NE(r.scenarios[1].metrics[0].whole.rms, r.scenarios[0].metrics[0].whole.rms);
  EXPECT_EQ(r.scenarios[1].metrics[1].whole.rms, r.scenarios[0].metrics[1].whole.rms);
}

}  // namespace
}  // namespace adaptune
