// Closed-loop output error through a simulated serial arm (`oe.plant.model: serial_chain`,
// `excitation: joint_pd`, docs/output_error.md): the two-link arm's log synthesised by the
// project's simulator under its PD law, four parameters started 20-30 % off and recovered; the
// base-parameter file of the chain as the fixed values; bad chain sections naming the field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include "data/chain_plant_config.h"
#include "data/logged_run.h"
#include "data/sim_config.h"
#include "data/yaml_reader.h"
#include "identify/identify_spec.h"
#include "models/serial_chain_plant.h"
#include "models/simulator.h"
#include "tests/identify/identify_test_util.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

using identify_testing::ExpectInvalid;

const std::string kSource = ADAPTUNE_SOURCE_DIR;
const std::string kChain = kSource + "/data/robots/two_link_dh.yaml";

std::filesystem::path TestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("adaptune_oe_chain_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ::adaptune::test_cleanup::RemoveWhenTestEnds(dir);
  return dir;
}

// The shipped two-link log (data/examples/identify_two_link_sim.yaml) simulated and written as
// `dir`/two_link_log.csv.
void WriteTwoLinkLog(const std::filesystem::path& dir) {
  const SimulationConfig cfg =
      LoadSimulationConfig(kSource + "/data/examples/identify_two_link_sim.yaml");
  const SimulationSummary sim = Simulate(cfg.Problem(), cfg.options);
  ASSERT_EQ(sim.status, SimulationStatus::kOk) << sim.message;
  LoggedRun log;
  for (std::size_t c = 0; c < sim.log.names.size(); ++c)
    log.Add(sim.log.names[c], sim.log.units[c], sim.log.columns[c]);
  WriteLoggedRun(log, (dir / "two_link_log.csv").string());
}

// The shipped oe spec with the chain's absolute path, written next to the log.
std::string WriteSpec(const std::filesystem::path& dir, const std::string& extra_plant = "") {
  std::ifstream in(kSource + "/data/examples/identify_two_link_oe.yaml");
  std::string text(std::istreambuf_iterator<char>(in), {});
  const std::string rel = "../robots/two_link_dh.yaml";
  text.replace(text.find(rel), rel.size(), kChain + extra_plant);
  const std::string path = (dir / "spec.yaml").string();
  std::ofstream(path) << text;
  return path;
}

const FittedParameter& Param(const ParameterFit& fit, const std::string& name) {
  for (const auto& p : fit.parameters)
    if (p.name == name) return p;
  throw std::runtime_error("no parameter " + name);
}

// The true values: the DH description's (Izz about the joint axis: I_com + m cx^2).
const std::map<std::string, double> kTrue = {
    {"mcx_2", 0.4}, {"Izz_2", 0.053333 + 1.0 * 0.4 * 0.4}, {"fv_1", 0.5}, {"fc_2", 0.1}};

void ExpectRecovered(const IdentificationResult& res) {
  ASSERT_TRUE(res.IsSolutionUsable()) << res.SolverMessage();
  for (const auto& [name, value] : kTrue) {
    const FittedParameter& p = Param(res.oe.fit, name);
    EXPECT_FALSE(p.fixed) << name;
    EXPECT_NEAR(p.value, value, 0.01 * value) << name;
    // The estimate's sigma: finite, positive and well below the 1 % tolerance (noise-free log).
    EXPECT_GT(p.sigma, 0.0) << name;
    EXPECT_LT(p.sigma, 1e-3 * value) << name;
    std::cout << "  " << name << " = " << p.value << " +- " << p.sigma << " " << p.unit << " (true "
              << value << ", start " << p.initial << ")\n";
  }
  // Every other parameter is held.
  EXPECT_TRUE(Param(res.oe.fit, "m_2").fixed);
  EXPECT_EQ(Param(res.oe.fit, "fv_2").value, 0.2);
}

TEST(OutputErrorChainTest, TwoLinkArmParametersRecoveredInClosedLoop) {
  const auto dir = TestDir();
  WriteTwoLinkLog(dir);
  const IdentifySpec spec = LoadIdentifySpec(WriteSpec(dir));
  EXPECT_EQ(spec.oe.excitation, OeExcitation::kJointPd);
  EXPECT_EQ(spec.oe.plant->NumDof(), 2);
  const IdentificationResult res = RunIdentification(spec);
  ExpectRecovered(res);
  // The simulated angles match the logged ones to well below 0.1 mrad.
  int angles = 0;
  for (const auto& q : res.oe.fit.quality) {
    if (q.signal != "q1" && q.signal != "q2") continue;
    EXPECT_LT(q.residual_rms, 1e-4) << q.signal;
    ++angles;
  }
  EXPECT_EQ(angles, 2);
}

// The chain's base parameters and friction as a fitted-parameter file (as `identify -o` writes
// for the chain's idim fit) give the fixed values: the true ones, so the fit recovers the same.
TEST(OutputErrorChainTest, ParametersFileGivesTheFixedValues) {
  const auto dir = TestDir();
  WriteTwoLinkLog(dir);
  const Field doc =
      LoadYamlText("plant: {model: serial_chain, chain: " + kChain + "}\n", "plant.yaml", {});
  const ChainPlantConfig chain = ParseChainPlant(doc["plant"], "");
  const std::unique_ptr<Plant> plant = MakeSerialChainPlant(chain.chain, {});
  const std::vector<double> beta =
      chain.model->BaseOf(ChainFullParameters(*plant, plant->NominalParameters()));
  std::ofstream out(dir / "base.yaml");
  out << "parameters:\n";
  for (std::size_t k = 0; k < chain.model->parameters.size(); ++k)
    out << "  " << chain.model->parameters[k].name << ": {value: " << std::to_string(beta[k])
        << "}\n";
  out.close();
  const IdentifySpec spec =
      LoadIdentifySpec(WriteSpec(dir, "\n    parameters_file: " + (dir / "base.yaml").string()));
  EXPECT_NEAR(spec.oe.parameter_values.at("fv_2"), 0.2, 1e-6);
  ExpectRecovered(RunIdentification(spec));
}

TEST(OutputErrorChainTest, BadChainSectionsNameTheField) {
  const auto dir = TestDir();
  std::ofstream(dir / "two_link_log.csv") << "";  // the spec checks that its runs exist
  const std::string spec = WriteSpec(dir);
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.estimate.m_3={}"}); },
                {"oe.estimate.m_3", "unknown parameter of plant serial_chain", "Izz_2", "fc_2"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.pd.Kp=[1, 2, 3]"}); },
                {"oe.pd.Kp", "2 gains (one per input)"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.channels.reference={q1: axis0_desired}"}); },
                {"oe.channels.reference", "over every coordinate (q1, q2)"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.excitation=open_loop"}); },
                {"oe.pd", "absent unless excitation: joint_pd"});
  ExpectInvalid([&] { LoadIdentifySpec(spec, {"oe.plant.chain=no_such_arm.urdf"}); },
                {"oe.plant.chain", "no_such_arm.urdf", "no such file"});
}

}  // namespace
}  // namespace adaptune
