// The closed-loop check of an excitation (design/excitation_check.h): with the controller's
// estimates at the plant's values the simulated Panda follows the trajectory, so the closed-loop
// usages agree with the trajectory's own (EvaluateExcitation on the control instants) to the
// tracking error; the plant starts on the trajectory; from wrong estimates the commanded
// torques differ; usages above max_usage are named with their limit and instant; configs the
// check cannot take are refused naming why.
#include "design/excitation_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "data/serial_chain_io.h"
#include "data/yaml_reader.h"
#include "models/base_parameters.h"

namespace adaptune {
namespace {

const std::string kSource = ADAPTUNE_SOURCE_DIR;
const std::string kConfig = kSource + "/data/examples/panda_slotine_li_excitation.yaml";

SerialChain Panda() { return SerialChain(LoadDhChain(kSource + "/data/robots/panda_dh.yaml")); }

// Three harmonics of 0.1 Hz about the range midpoints, q(0) = q0, fixed-seed amplitudes.
FourierOptions Trajectory(const SerialChain& chain, double amplitude) {
  FourierOptions f;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (const auto& j : chain.Description().joints) {
    f.q0.push_back(0.5 * (j.limits.lower + j.limits.upper));
    f.a.emplace_back();
    f.b.emplace_back();
    for (int l = 0; l < 3; ++l) {
      f.a.back().push_back(u(rng));
      f.b.back().push_back(u(rng));
    }
  }
  f.omega_f_rad_s = 2.0 * M_PI / 10.0;
  f.duration_s = 4.0;
  f.offset = FourierOffset::kStart;
  return f;
}

TEST(ExcitationCheckTest, ExactEstimatesReproduceTheTrajectorysUsage) {
  const SerialChain chain = Panda();
  const FourierOptions f = Trajectory(chain, 0.3);
  const SimulationConfig c =
      LoadClosedLoopConfig(kConfig, f, chain, {"controller.initial_estimates.fraction=1"});
  // The plant starts on the trajectory; the run lasts as long as it.
  const FourierTrajectory traj(f);
  std::vector<double> q(7), qd(7), qdd(7);
  traj.Evaluate(0.0, q.data(), qd.data(), qdd.data());
  ASSERT_EQ(c.options.initial_state.size(), 14u);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(c.options.initial_state[static_cast<size_t>(j)], q[static_cast<size_t>(j)]);
    EXPECT_EQ(c.options.initial_state[static_cast<size_t>(7 + j)], qd[static_cast<size_t>(j)]);
  }
  EXPECT_EQ(c.options.duration_s, 4.0);

  const ClosedLoopCheck check = CheckClosedLoop(c, chain);
  ASSERT_TRUE(check.simulated) << check.message;
  EXPECT_EQ(check.num_instants, 4001);
  EXPECT_DOUBLE_EQ(check.sample_rate_hz, 1000.0);
  const BaseParameters base = ComputeBaseParameters(chain);  // friction columns included
  const ExcitationMetrics own = EvaluateExcitation(chain, base, traj, SampleInstants(4.0, 1000.0),
                                                   {}, ExcitationColumnScaling::kUnitNorm);
  ASSERT_EQ(check.usage.size(), 7u);
  double worst[4] = {0, 0, 0, 0};
  for (size_t j = 0; j < 7; ++j) {
    const JointLimitUsage &a = check.usage[j], &b = own.usage[j];
    EXPECT_GT(b.velocity, 0.05) << "joint " << j + 1;  // the trajectory moves every joint
    worst[0] = std::max(worst[0], std::abs(a.position - b.position));
    worst[1] = std::max(worst[1], std::abs(a.velocity - b.velocity));
    worst[2] = std::max(worst[2], std::abs(a.acceleration - b.acceleration));
    worst[3] = std::max(worst[3], std::abs(a.torque - b.torque));
  }
  EXPECT_LT(worst[0], 1e-3);
  EXPECT_LT(worst[1], 5e-3);
  EXPECT_LT(worst[2], 2e-2);
  EXPECT_LT(worst[3], 1e-3);
  RecordProperty("worst_position", std::to_string(worst[0]));
  RecordProperty("worst_velocity", std::to_string(worst[1]));
  RecordProperty("worst_acceleration", std::to_string(worst[2]));
  RecordProperty("worst_torque", std::to_string(worst[3]));
  EXPECT_TRUE(check.Passed());
  EXPECT_TRUE(check.Exceeded(chain).empty());

  // A usage above max_usage is named with its limit and instant.
  const double tight = 0.5 * check.MaxUsage();
  const std::vector<std::string> lines = check.Exceeded(chain, tight);
  ASSERT_FALSE(lines.empty());
  EXPECT_FALSE(check.Passed(tight));
  EXPECT_NE(lines[0].find("% of "), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find(" at t = "), std::string::npos) << lines[0];
  EXPECT_EQ(lines[0].rfind("joint ", 0), 0u) << lines[0];
}

TEST(ExcitationCheckTest, WrongEstimatesChangeTheCommandedTorques) {
  const SerialChain chain = Panda();
  const FourierOptions f = Trajectory(chain, 0.3);
  const ClosedLoopCheck exact = CheckClosedLoop(
      LoadClosedLoopConfig(kConfig, f, chain, {"controller.initial_estimates.fraction=1"}), chain);
  const ClosedLoopCheck half = CheckClosedLoop(LoadClosedLoopConfig(kConfig, f, chain), chain);
  ASSERT_TRUE(exact.simulated && half.simulated);
  double change = 0.0;
  for (size_t j = 0; j < 7; ++j)
    change = std::max(change, std::abs(half.usage[j].torque - exact.usage[j].torque));
  EXPECT_GT(change, 0.01);
  // Without torque limits the torque usage is not measured.
  const ClosedLoopCheck no_torque = CheckClosedLoop(LoadClosedLoopConfig(kConfig, f, chain), chain,
                                                    /*torque=*/false);
  for (const auto& u : no_torque.usage) EXPECT_EQ(u.torque, 0.0);
}

TEST(ExcitationCheckTest, ConfigsTheCheckCannotTakeAreRefused) {
  const SerialChain chain = Panda();
  const FourierOptions f = Trajectory(chain, 0.1);
  auto message = [&](const std::string& config, const std::vector<std::string>& overrides) {
    try {
      LoadClosedLoopConfig(config, f, chain, overrides);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(
      message(kSource + "/data/examples/w1_rt_sim.yaml", {})
          .find("needs plant.model serial_chain with 7 joints (those of panda); got rt_robot"),
      std::string::npos);
  // A chain of another size: the design's trajectory does not fit it (named by the override).
  EXPECT_NE(
      message(kSource + "/data/examples/two_link_slotine_li.yaml", {}).find("(--set trajectory)"),
      std::string::npos);
  EXPECT_NE(message(kConfig, {"sampling.mode=continuous"}).find("needs sampling.mode sampled"),
            std::string::npos);
  EXPECT_NE(
      message(kConfig, {"sampling.velocity=difference"}).find("feeds the true plant state back"),
      std::string::npos);
  // The trajectory replaced is the design's: a bad one is named by the override.
  FourierOptions short_q0 = f;
  short_q0.q0.pop_back();
  try {
    LoadClosedLoopConfig(kConfig, short_q0, chain);
    ADD_FAILURE() << "accepted a 6-joint q0";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--set trajectory"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adaptune
