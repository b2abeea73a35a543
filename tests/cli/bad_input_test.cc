// Bad input: exit code 2 and a message that names the file, the line:col, the field, the value and
// what was expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

namespace fs = std::filesystem;

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = TestDir(); }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes EXAMPLE with `from` replaced by `to` (which must occur once) to bad.yaml and runs
  // `simulate bad.yaml EXTRA...`. Sets text_ and path_.
  CliResult RunEdited(const std::string& example, const std::string& from, const std::string& to,
                      const std::vector<std::string>& extra = {}) {
    text_ = ReadText(Example(example));
    const auto pos = text_.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    EXPECT_EQ(text_.find(from, pos + 1), std::string::npos) << from << " occurs twice";
    if (pos != std::string::npos) text_.replace(pos, from.size(), to);
    path_ = (dir_ / "bad.yaml").string();
    WriteText(path_, text_);
    std::vector<std::string> args{"simulate", path_};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunCli(args);
  }
  // "PATH:LINE:COL" of `needle` (moved `skip` characters on) in the edited text.
  std::string At(const std::string& needle, std::size_t skip = 0) const {
    const std::string lc = LineCol(text_, needle, skip);
    EXPECT_FALSE(lc.empty()) << needle;
    return path_ + ":" + lc;
  }
  static void ExpectBad(const CliResult& r) {
    EXPECT_EQ(r.code, kExitBadInput) << r.out << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_TRUE(Has(r.err, "error: ") || Has(r.err, "adaptune simulate: ")) << r.err;
  }

  fs::path dir_;
  std::string text_, path_;
};

TEST_F(BadInput, UnknownTopLevelFieldNamesFieldKnownFieldsAndLine) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "\ncontroller:", "\ncontroler:");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("controler:") + ": unknown field controler;"));
  EXPECT_TRUE(Has(r.err,
                  "known fields of the top level: controller, description, design, disturbances, "
                  "divergence, duration_s, integrator, log, metrics, observer, plant, sampling, "
                  "seed, trajectory, units"));
}

TEST_F(BadInput, UnknownNestedFieldNamesItsSection) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "omega_rad_s: 25", "omega_rad: 25");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("omega_rad:") + ": unknown field plant.actuators.M.omega_rad;"));
  EXPECT_TRUE(Has(r.err, "known fields of plant.actuators.M: lag, omega_rad_s, saturation, zeta"));
}

TEST_F(BadInput, WrongTypeNamesValueAndExpectation) {
  const CliResult r =
      RunEdited("w1_rt_sim.yaml", "gamma_inv: [3, 3, 3, 500, 500]", "gamma_inv: abc");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("abc") + ": controller.gamma_inv = abc; expected a number"));
}

TEST_F(BadInput, WrongGammaInvLengthNamesCountAndParameters) {
  const CliResult r =
      RunEdited("w1_rt_sim.yaml", "gamma_inv: [3, 3, 3, 500, 500]", "gamma_inv: [3, 3, 3]");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("[3, 3, 3]") + ": controller.gamma_inv = [3, 3, 3]; expected 5 "
                                           "entries (P1, P2, P3, P4, P5)"));
}

TEST_F(BadInput, NegativeGammaInvEntry) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "gamma_inv: [3, 3, 3, 500, 500]",
                                "gamma_inv: [3, -3, 3, 500, 500]");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("-3") + ": controller.gamma_inv[1] = -3; expected >= 0 (the "
                                    "adaptation value of P2)"));
}

TEST_F(BadInput, NonPositiveGainEntry) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "Kd: [300, ", "Kd: [-300, ");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("-300") + ": controller.gains.Kd[0] = -300; expected > 0"));
  const CliResult b = RunEdited("rt_robot_ch3_case1_pd.yaml", "beta: 1,", "beta: 0,");
  ExpectBad(b);
  EXPECT_TRUE(Has(b.err, At("beta: 0,", 6) + ": controller.gains.beta = 0; expected > 0"));
}

TEST_F(BadInput, UnknownPlantModelListsKnownModels) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "  model: rt_robot\n", "  model: rt_robt\n");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("rt_robt") + ": plant.model = rt_robt; expected one of rt_robot, "
                                         "xy_table_flexible, xy_table, xy_table_rig, emps, "
                                         "cart_two_pendulums"));
}

TEST_F(BadInput, UnknownControllerModelListsRegressors) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "  model: rt_robot   ", "  model: rt_bot   ");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("rt_bot") + ": controller.model = 'rt_bot'; expected one of rt_robot, "
                                        "rt_robot_rigid, mass_coulomb_1"));
}

TEST_F(BadInput, UnknownTrajectoryType) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "type: rt_robot_3_10", "type: rt_robot_3_11");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("rt_robot_3_11") +
                             ": trajectory.type = rt_robot_3_11; expected one of "
                             "rt_robot_3_10, xy_table_4_8, xy_table_5_18, circle"));
}

TEST_F(BadInput, TrajectoryWithWrongAxisCount) {
  const CliResult r =
      RunEdited("w1_rt_sim.yaml", "trajectory: {type: rt_robot_3_10, duration_s: 1.4}",
                "trajectory: {type: constant, q: [0.25], duration_s: 1.4}");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("{type: constant") + ": trajectory = "));
  EXPECT_TRUE(Has(r.err, "expected 2 axes for plant rt_robot (it has 1)"));
}

TEST_F(BadInput, NegativeSamplingPeriod) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "period_s: 0.001", "period_s: -0.001");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("-0.001") + ": sampling.period_s = -0.001; expected > 0 s"));
}

TEST_F(BadInput, UnknownFrictionKindListsKinds) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "kind: coulomb_viscous", "kind: viscous");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("viscous}") + ": plant.friction.r.kind = viscous; expected one of "
                                          "none, coulomb, coulomb_viscous, asymmetric, stribeck, "
                                          "lugre"));
}

TEST_F(BadInput, UnknownFrictionCoordinateListsCoordinates) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "    r: {kind: coulomb_viscous}",
                                "    x: {kind: coulomb_viscous}");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("{kind: coulomb_viscous}") +
                             ": plant.friction.x: unknown coordinate; known: r, phi"));
}

TEST_F(BadInput, UnknownActuatorInputListsInputs) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "    M: {lag: true", "    T: {lag: true");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("{lag: true") + ": plant.actuators.T: unknown input; known: F, M"));
}

TEST_F(BadInput, PlantParameterOutOfRangeNamesTheEntry) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "{P1: 15,", "{P1: -15,");
  ExpectBad(r);
  EXPECT_TRUE(
      Has(r.err, At("-15") + ": plant.parameters.P1 = -15; expected P1 within [0, inf] kg"));
}

TEST_F(BadInput, UnknownInitialEstimateName) {
  const CliResult r = RunEdited("rt_robot_ch3_case2_adaptive_0pct.yaml", "{fraction: 0.0, P4: 10}",
                                "{fraction: 0.0, P9: 10}");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err,
                  "controller.initial_estimates.P9: unknown parameter; known: fraction, P1, "
                  "P2, P3, P4, P5"));
  EXPECT_TRUE(Has(r.err, path_ + ":"));
}

TEST_F(BadInput, PdRejectsAdaptationFields) {
  const CliResult r = RunEdited("rt_robot_ch3_case1_pd.yaml", "  friction_compensation: 0.5",
                                "  gamma_inv: [1, 1, 1, 1, 1]");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, "controller.gamma_inv: belongs to type slotine_li, not pd"));
  EXPECT_TRUE(Has(r.err, path_ + ":"));
}

TEST_F(BadInput, MixedGainFormsAreRejected) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "Lambda: [5, 5]}", "Lambda: [5, 5], beta: 1}");
  ExpectBad(r);
  EXPECT_TRUE(Has(
      r.err, At("beta: 1}", 6) + ": controller.gains.beta: does not belong to this gains form"));
}

TEST_F(BadInput, SectionThatIsNotAMap) {
  const CliResult r =
      RunEdited("w1_rt_sim.yaml", "sampling: {mode: sampled, period_s: 0.001}", "sampling: 0.001");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, At("0.001") + ": sampling = 0.001; expected a map with fields mode, "
                                       "period_s, rate_hz, velocity"));
}

TEST_F(BadInput, YamlSyntaxErrorHasLineNumber) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "gamma_inv: [3, 3, 3, 500, 500]",
                                "gamma_inv: [3, 3, 3, 500, 500");
  ExpectBad(r);
  // yaml-cpp reports where it noticed the problem: the broken line or the next one.
  const std::string lc = LineCol(text_, "gamma_inv: [3, 3, 3, 500, 500");
  const int line = std::stoi(lc.substr(0, lc.find(':')));
  EXPECT_TRUE(HasRegex(r.err, "error: " + std::regex_replace(path_, std::regex("[.]"), "\\.") +
                                  ":(" + std::to_string(line) + "|" + std::to_string(line + 1) +
                                  "):[0-9]+: YAML syntax error: "));
}

TEST_F(BadInput, TopLevelNotAMap) {
  path_ = (dir_ / "list.yaml").string();
  WriteText(path_, "- 1\n- 2\n");
  const CliResult r = RunCli({"simulate", path_});
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, path_ + ": expected a YAML mapping at the top level"));
}

TEST_F(BadInput, MissingConfigFile) {
  const std::string missing = (dir_ / "missing.yaml").string();
  const CliResult r = RunCli({"simulate", missing});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(Has(r.err, missing));
}

TEST_F(BadInput, MalformedSet) {
  const std::string w1 = Example("w1_rt_sim.yaml");
  CliResult r = RunCli({"simulate", w1, "--set", "controller.gains.beta"});
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err,
                  "--set 'controller.gains.beta': expected KEY=VALUE, e.g. "
                  "controller.gains.beta=0.7"));
  r = RunCli({"simulate", w1, "--set", "=1"});
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, "expected KEY=VALUE"));
  r = RunCli({"simulate", w1, "--set", "controller..type=pd"});
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, "empty path component"));
  r = RunCli({"simulate", w1, "--set", "controller.gains.Kd=[1,"});
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, "--set controller.gains.Kd: value '[1,' is not valid YAML"));
  r = RunCli({"simulate", w1, "--set", "controller.gains.Kd.2=1"});
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, w1 + ": --set controller.gains.Kd.2: index 2 out of range (size 2)"));
  r = RunCli({"simulate", w1, "--set", "controller.gains.Kd.x=1"});
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, "'x' is not a list index"));
  // Below a scalar: bad input (exit 2), not an internal yaml-cpp error.
  r = RunCli({"simulate", w1, "--set", "controller.type.x=1"});
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err,
                  "--set controller.type.x: controller.type is a value ('slotine_li'), "
                  "not a map or list"));
}

// A bad value given by --set is reported as coming from the override, not from line 1 of the file.
TEST_F(BadInput, BadValueFromSetNamesTheOverride) {
  const std::string w1 = Example("w1_rt_sim.yaml");
  CliResult r = RunCli({"simulate", w1, "--set", "controller.gamma_inv=abc"});
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, w1 + " (--set controller.gamma_inv): controller.gamma_inv = abc; "
                              "expected a number"));
  r = RunCli({"simulate", w1, "--set", "controller.gamma_inv.4=-1"});
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, w1 + " (--set controller.gamma_inv.4): controller.gamma_inv[4] = -1; "
                              "expected >= 0 (the adaptation value of P5)"));
  r = RunCli({"simulate", w1, "--set", "plant.sensors.r.noise_std=-1"});
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, w1 + " (--set plant.sensors.r.noise_std): plant.sensors.r.noise_std = "
                              "-1; expected >= 0"));
  r = RunCli({"simulate", w1, "--set", "controler.type=pd"});
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, w1 + " (--set controler.type): unknown field controler;"));
  EXPECT_FALSE(Has(r.err, ":1:1:"));
}

TEST_F(BadInput, OutputWithTwoConfigs) {
  const std::string w1 = Example("w1_rt_sim.yaml");
  const std::string out = (dir_ / "run.csv").string();
  const CliResult r = RunCli({"simulate", w1, w1, "-o", out});
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, "-o/--output takes one config, got 2"));
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(BadInput, SampledRk4TakesSubstepsOrStepNotBoth) {
  const CliResult r = RunEdited("w1_rt_sim.yaml", "integrator: {method: rk4, substeps: 10}",
                                "integrator: {method: rk4, substeps: 10, step_s: 1.0e-5}");
  ExpectBad(r);
  EXPECT_TRUE(Has(r.err, "integrator.step_s: sampled RK4 takes substeps or step_s, not both"));
}

// step_s in sampled RK4 mode sets the plant step (it used to be ignored silently).
TEST(SimulateIntegrator, SampledStepSetsSubsteps) {
  const CliResult r = RunCli({"simulate", Example("xy_flex_4_6_sampled_100hz.yaml")});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_TRUE(Has(r.out, "sampled at 100 Hz, RK4 x100, 3 s"));
}

}  // namespace
}  // namespace adaptune::cli::testing
