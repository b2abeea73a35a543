// `adaptune emit`: the gains of a designed config as YAML, ros2_control parameters and a C header
// carry exactly the values the config resolves to.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "data/sim_config.h"
#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

TEST(DesignEmit, FormatsCarryTheResolvedGains) {
  const auto dir = TestDir();
  const std::string designed = (dir / "xy.yaml").string();
  ASSERT_EQ(RunCli({"design", Example("design_xy_table_5_18.yaml"), "-o", designed, "-q", "--set",
                    "optimizer.max_evaluations=40"})
                .code,
            0);
  const SimulationConfig c = LoadSimulationConfig(designed);
  const Gains& g = c.controller_options.gains;

  const CliResult y = RunCli({"emit", designed, "--format", "yaml"});
  ASSERT_EQ(y.code, 0) << y.err;
  const YAML::Node yn = YAML::Load(y.out);
  EXPECT_EQ(yn["Kp"].as<std::vector<double>>(), g.Kp);
  EXPECT_EQ(yn["Kd"].as<std::vector<double>>(), g.Kd);
  EXPECT_EQ(yn["gamma_inv"].as<std::vector<double>>(), c.controller_options.gamma_inv);
  EXPECT_DOUBLE_EQ(yn["sample_period_s"].as<double>(), 1.0 / 125);

  const CliResult r = RunCli({"emit", designed, "--format", "ros2_control", "--name", "xy"});
  ASSERT_EQ(r.code, 0) << r.err;
  const YAML::Node rn = YAML::Load(r.out)["xy"]["ros__parameters"];
  EXPECT_EQ(rn["dof_names"].as<std::vector<std::string>>(), (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(rn["gains"]["y"]["p"].as<double>(), g.Kp[1]);
  EXPECT_EQ(rn["gains"]["x"]["d"].as<double>(), g.Kd[0]);
  const YAML::Node cm = YAML::Load(r.out)["controller_manager"]["ros__parameters"];
  EXPECT_EQ(cm["update_rate"].as<int>(), 125);
  EXPECT_EQ(cm["xy"]["type"].as<std::string>(), "pid_controller/PidController");

  const std::string header = (dir / "gains.h").string();
  ASSERT_EQ(RunCli({"emit", designed, "--format", "header", "--name", "xy", "-o", header}).code, 0);
  const std::string h = ReadText(header);
  EXPECT_TRUE(Has(h, "#ifndef XY_GAINS_H_"));
  EXPECT_TRUE(Has(h, "static const double xy_Kp[2] = {"));
  EXPECT_TRUE(Has(h, "#define XY_NUM_PARAMETERS 4"));

  EXPECT_EQ(RunCli({"emit", designed, "--format", "matlab"}).code, 2);
}

}  // namespace
}  // namespace adaptune::cli::testing
