// The `disturbances:` section of the simulate config (data/sim_config.cc): parsed values, bad
// input reported with file:line, field, value and rule, and its effect on the XY-table example.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "data/yaml_reader.h"

namespace adaptune {
namespace {

const std::string kBase =
    "plant:\n"
    "  model: xy_table\n"
    "controller:\n"
    "  type: pd\n"
    "  model: mass_coulomb_2\n"
    "  gains: {omega0_rad_s: 25, beta: 0.7}\n"
    "trajectory: {type: xy_table_5_18, cycles: 1}\n"
    "sampling: {mode: sampled, rate_hz: 125}\n";

SimulationConfig Parse(const std::string& extra) {
  return ParseSimulationConfig(LoadYamlText(kBase + extra, "d.yaml", {}));
}

std::string ErrorOf(const std::string& extra) {
  try {
    Parse(extra);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SimConfigDisturbanceTest, ReadsEveryShape) {
  const SimulationConfig c = Parse(
      "disturbances:\n"
      "  - {input: Fx, shape: step, force_N: 20, start_s: 1.0, end_s: 1.5}\n"
      "  - {input: Fy, shape: constant, force_N: -3}\n"
      "  - {input: Fy, shape: sine, amplitude_N: 2, frequency_hz: 5, phase_rad: 0.5, "
      "offset_N: 1, start_s: 0.2}\n"
      "  - {input: Fx, shape: pulse_train, force_N: 4, period_s: 0.2, duty: 0.3}\n");
  const auto& d = c.options.disturbances;
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d[0].input, 0);
  EXPECT_EQ(d[0].shape, DisturbanceSpec::Shape::kStep);
  EXPECT_EQ(d[0].value, 20.0);
  EXPECT_EQ(d[0].start_s, 1.0);
  EXPECT_EQ(d[0].end_s, 1.5);
  EXPECT_EQ(d[1].input, 1);
  EXPECT_EQ(d[1].value, -3.0);
  EXPECT_EQ(d[1].start_s, 0.0);
  EXPECT_EQ(d[2].shape, DisturbanceSpec::Shape::kSine);
  EXPECT_EQ(d[2].amplitude, 2.0);
  EXPECT_EQ(d[2].frequency_hz, 5.0);
  EXPECT_EQ(d[2].phase_rad, 0.5);
  EXPECT_EQ(d[2].offset, 1.0);
  EXPECT_EQ(d[3].shape, DisturbanceSpec::Shape::kPulseTrain);
  EXPECT_EQ(d[3].period_s, 0.2);
  EXPECT_EQ(d[3].duty, 0.3);
  EXPECT_TRUE(Parse("").options.disturbances.empty());
}

TEST(SimConfigDisturbanceTest, BadInputNamesFileLineFieldAndRule) {
  EXPECT_EQ(ErrorOf("disturbances: [{input: Fx, shape: ramp, force_N: 1}]"),
            "d.yaml:9:35: disturbances[0].shape = ramp; expected one of constant, step, sine, "
            "pulse_train");
  EXPECT_EQ(ErrorOf("disturbances: [{input: Fx, shape: step, start_s: 1, end_s: 2}]"),
            "d.yaml:9:16: disturbances[0]: missing force_N (shape step, input Fx)");
  EXPECT_EQ(ErrorOf("disturbances: [{input: Fx, shape: step, force_N: 5, start_s: 2, end_s: 1}]"),
            "d.yaml:9:72: disturbances[0].end_s = 1; expected > start_s (2)");
  EXPECT_EQ(ErrorOf("disturbances: [{input: Fz, shape: constant, force_N: 1}]"),
            "d.yaml:9:24: disturbances[0].input = Fz; expected one of the plant inputs: Fx, Fy");
  EXPECT_EQ(ErrorOf("disturbances: [{input: Fx, shape: constant, torque_N_m: 1}]"),
            "d.yaml:9:57: disturbances[0].torque_N_m: input Fx is linear (N); give force_N");
  const std::string typo = ErrorOf(
      "disturbances: [{input: Fx, shape: constant, force_N: 1, "
      "end_s: 3}]");
  EXPECT_NE(typo.find("d.yaml:9:"), std::string::npos) << typo;
  EXPECT_NE(typo.find("end_s"), std::string::npos) << typo;
  EXPECT_EQ(ErrorOf("disturbances: {input: Fx}"),
            "d.yaml:9:15: disturbances = {input: Fx}; expected a list of maps "
            "(disturbances (entry))");
  EXPECT_EQ(ErrorOf("units: {length: mm, force: mN}\n"
                    "disturbances: [{input: Fx, shape: constant, force_N: 1}]"),
            "d.yaml:10:15: disturbances: disturbance values are SI (force_N, torque_N_m); not "
            "available with units: mm/mN");
}

TEST(SimConfigDisturbanceTest, RotaryInputTakesTorque) {
  const std::string rt =
      "plant: {model: rt_robot}\n"
      "controller: {type: slotine_li, model: rt_robot, gains: {Kd: [300, 133], Lambda: [5, 5]}, "
      "gamma_inv: [3, 3, 3, 500, 500]}\n"
      "trajectory: {type: rt_robot_3_10}\n";
  const SimulationConfig c = ParseSimulationConfig(LoadYamlText(
      rt + "disturbances: [{input: M, shape: constant, torque_N_m: 2.5}]\n", "rt.yaml", {}));
  ASSERT_EQ(c.options.disturbances.size(), 1u);
  EXPECT_EQ(c.options.disturbances[0].input, 1);
  EXPECT_EQ(c.options.disturbances[0].value, 2.5);
  try {
    ParseSimulationConfig(LoadYamlText(
        rt + "disturbances: [{input: M, shape: constant, force_N: 2.5}]\n", "rt.yaml", {}));
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("disturbances[0].force_N: input M is rotary (N m); give "
                                         "torque_N_m"),
              std::string::npos)
        << e.what();
  }
}

// The XY-table PD example (thesis (5.18), 3 cycles) with a 30 N step on Fx over [4, 4.5) s: the
// error grows during the step and is back to the undisturbed level in the third cycle.
TEST(SimConfigDisturbanceTest, StepOnTheXyTableExampleDegradesThenRecovers) {
  const std::string example =
      std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/xy_table_5_18_pd.yaml";
  const SimulationConfig base = LoadSimulationConfig(example);
  const SimulationConfig dist = LoadSimulationConfig(
      example, {"disturbances=[{input: Fx, shape: step, force_N: 30, start_s: 4.0, end_s: 4.5}]"});
  const SimulationSummary a = Simulate(base.Problem(), base.options);
  const SimulationSummary b = Simulate(dist.Problem(), dist.options);
  ASSERT_TRUE(a.IsUsable() && b.IsUsable());
  // The deviation of e_x from the undisturbed run: about d / Kp = 30 N / (m omega0^2) =
  // 30 / (46.5 * 25.13^2) = 1.0 mm during the step, and it decays once the step ends.
  auto deviation = [&](double t0, double t1) {
    const auto& t = a.log.columns[0];
    std::size_t col = 0;
    while (a.log.names[col] != "e_x") ++col;
    std::size_t col_b = 0;
    while (b.log.names[col_b] != "e_x") ++col_b;
    double m = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t0 && t[k] <= t1)
        m = std::max(m, std::abs(b.log.columns[col_b][k] - a.log.columns[col][k]));
    return m;
  };
  const double during = deviation(4.0, 5.0), before = deviation(0.0, 3.99),
               late = deviation(8.0, 12.0);
  std::printf("max |e_x - e_x undisturbed|: before %.3g m, [4, 5] s %.3g m, [8, 12] s %.3g m\n",
              before, during, late);
  EXPECT_EQ(before, 0.0);
  EXPECT_GT(during, 0.5e-3);
  EXPECT_LT(late, 0.01 * during);
  // y is not disturbed (the axes are decoupled).
  EXPECT_EQ(b.metrics[1].whole.max_abs, a.metrics[1].whole.max_abs);
}

}  // namespace
}  // namespace adaptune
