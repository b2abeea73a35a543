// `adaptune poles` end to end: the built binary on the App. F example, JSON keys, exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "tests/run_binary.h"
#include "tests/temp_cleanup.h"

namespace {

using adaptune::test::RunBinary;

std::string Example(const std::string& name) {
  return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/" + name;
}

TEST(PolesCli, JsonHasDocumentedKeys) {
  const auto r = RunBinary("poles " + Example("poles_app_f_x.yaml") + " --at 0.01 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key :
       {"\"poles\"", "\"re\"", "\"im\"", "\"natural_frequency_rad_s\"", "\"natural_frequency_hz\"",
        "\"damping_ratio\"", "\"time_constant_s\"", "\"kind\"", "\"stable\"",
        "\"max_response_frequency_hz\"", "\"recommended_sampling_hz\"", "\"with_observer\"",
        "\"without_observer\"", "\"t_s\"", "\"mode\": \"adaptive\""})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  EXPECT_NE(r.out.find("-33.11"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("-2.07"), std::string::npos) << r.out;
}

TEST(PolesCli, TableMarkdownAndSweep) {
  auto r = RunBinary("poles " + Example("poles_app_b.yaml") +
                     " --at 0.27 --mode adaptation-off --no-actuator-states");
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("-20.0007"), std::string::npos) << r.out;
  r = RunBinary("poles " + Example("poles_app_f_y.yaml") + " --at 0.01 --mode pd --markdown");
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("| pole [rad/s] |"), std::string::npos) << r.out;
  r = RunBinary("poles " + Example("poles_app_f_x.yaml") + " --at 0 --sweep-time 0:1:3 --json");
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(r.out.front(), '[') << r.out;
}

TEST(PolesCli, BadInputExitsTwo) {
  EXPECT_EQ(RunBinary("poles " + Example("poles_app_f_x.yaml") + " --at 0.01 --mode fast").code, 2);
  EXPECT_EQ(RunBinary("poles " + Example("poles_app_f_x.yaml")).code, 2);  // --at missing
  EXPECT_EQ(RunBinary("poles " + Example("poles_app_f_x.yaml") +
                      " --at 0.01 --set controller.gamma_inv=[1,2]")
                .code,
            2);
  EXPECT_EQ(RunBinary("poles " + Example("poles_app_f_x.yaml") + " --at 0 --sweep-time 0:1").code,
            2);
}

}  // namespace

namespace {

TEST(PolesCli, SampledJsonAndTable) {
  auto r =
      RunBinary("poles " + Example("xy_flex_4_6_sampled_10hz.yaml") + " --at 0.5 --sampled --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key : {"\"sampled\"", "\"z_re\"", "\"z_im\"", "\"z_abs\"", "\"s_re\"",
                          "\"sample_period_s\": 0.1", "\"max_abs\""})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  r = RunBinary("poles " + Example("poles_app_f_x.yaml") + " --at 0.01 --sample-period 0.008");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("T = 0.008 s (125 Hz): stable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ln(z)/T [rad/s]"), std::string::npos) << r.out;
  r = RunBinary("poles " + Example("poles_app_f_x.yaml") + " --at 0.01 --sample-period -1", true);
  EXPECT_EQ(r.code, 2) << r.out;
}

TEST(PolesCli, AtIsRequiredUnlessSweepTime) {
  auto r = RunBinary("poles " + Example("poles_app_f_x.yaml"), true);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--at"), std::string::npos) << r.out;
  r = RunBinary("poles " + Example("poles_app_f_x.yaml") + " --sweep-time 0:1:3");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("t = 0.5 s"), std::string::npos) << r.out;
}

// A discrete-time law: the sampled-loop map's JSON keys, the sweep, and the exit codes of a
// time outside the run (2) and of a run that diverges before it (1), with the reason.
TEST(PolesCli, DiscreteTimeLawSampledMap) {
  auto r = RunBinary("poles " + Example("pendulum_sliding_mass_mrac_rfpt.yaml") + " --at 2 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key :
       {"\"analysis\": \"sampled_loop_map\"", "\"controller_type\": \"rfpt_mrac\"", "\"z_abs\"",
        "\"z_angle_rad\"", "\"s_re\"", "\"natural_frequency_rad_s\"", "\"damping_ratio\"",
        "\"shares\"", "\"spectral_radius\"", "\"stable\": true", "\"role\": \"not_fed_back\"",
        "\"contraction\"", "\"G\"", "\"inputs\"", "\"cannot_say\"", "\"k\": 2000"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  r = RunBinary("poles " + Example("agv_rfpt_adaptive.yaml") + " --sweep-time 1:3:2 --markdown");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("### t = 3 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| z | \\|z\\| | angle [rad] |"), std::string::npos) << r.out;
  r = RunBinary("poles " + Example("agv_rfpt_adaptive.yaml") + " --at 30", true);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--at = 30 s; expected a time in [0, 19.998] s"), std::string::npos)
      << r.out;
  r = RunBinary("poles " + Example("agv_rfpt_adaptive.yaml") + " --at 19 --set controller.A=5e-3",
                true);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("the simulated run diverged at t = "), std::string::npos) << r.out;
  const auto dir = std::filesystem::temp_directory_path() / "adaptune_poles_cli_z_plane";
  adaptune::test_cleanup::RemoveWhenTestEnds(dir);
  r = RunBinary("poles " + Example("agv_rfpt_adaptive.yaml") + " --at 1 --plot " + dir.string(),
                true);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "poles_z_plane.svg")) << r.out;
}

}  // namespace
