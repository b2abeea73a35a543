// Tests of the fitted-parameter file keys of the simulate config (data/sim_config.cc):
// controller.model_parameters_file (every name must belong to the controller model) and
// plant.parameters_file (names the plant does not have are ignored), relative to the config's
// folder, with the inline values overriding the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "data/sim_config.h"

namespace adaptune {
namespace {

class ParametersFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("adaptune_parameters_file_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    Write("fitted.yaml",
          "method: idim\nparameters:\n  P1: {value: 40.5, sigma: 0.1, unit: kg}\n"
          "  P2: {value: 5.5, sigma: .nan}\n  P3: 44\n  P4: {value: 12.5}\n");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::string Config(const std::string& plant_extra, const std::string& controller_extra) {
    return Write("sim.yaml", "plant:\n  model: xy_table\n" + plant_extra +
                                 "controller:\n  type: pd\n  model: mass_coulomb_2\n" +
                                 controller_extra +
                                 "  gains: {omega0_rad_s: 25, beta: 0.7}\n"
                                 "trajectory: {type: xy_table_5_18, cycles: 1}\n"
                                 "sampling: {mode: sampled, rate_hz: 125}\n");
  }
  std::filesystem::path dir_;
};

TEST_F(ParametersFileTest, ControllerAndPlantReadTheFittedValues) {
  const SimulationConfig c =
      LoadSimulationConfig(Config("  parameters_file: fitted.yaml\n  parameters: {P2: 4.0}\n",
                                  "  model_parameters_file: fitted.yaml\n"
                                  "  model_parameters: {P4: 13}\n"));
  EXPECT_EQ(c.controller_model_parameters, (std::vector<double>{40.5, 5.5, 44.0, 13.0}));
  // The plant's P1, P2 (masses) and P3, P4 (Coulomb friction) take the file's values; P2 is
  // overridden inline.
  const auto& names = c.plant->Parameters();
  ASSERT_GE(names.size(), 2u);
  EXPECT_EQ(names[0].name, "P1");
  EXPECT_EQ(c.plant_parameters[0], 40.5);
  EXPECT_EQ(c.plant_parameters[1], 4.0);
}

TEST_F(ParametersFileTest, BadFilesAreNamed) {
  Write("other.yaml", "parameters:\n  M: {value: 1}\n");
  try {
    LoadSimulationConfig(Config("", "  model_parameters_file: other.yaml\n"));
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("other.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("parameters.M: unknown parameter; known: P1, P2, P3, P4"), std::string::npos)
        << m;
  }
  try {
    LoadSimulationConfig(Config("", "  model_parameters_file: missing.yaml\n"));
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("controller.model_parameters_file"), std::string::npos) << m;
    EXPECT_NE(m.find("cannot read the parameter file"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace adaptune
