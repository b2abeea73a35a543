// Tests of the `type: fourier` trajectory section (data/sim_config.cc, docs/config.md): inline
// matrices and a gen_params-style coefficient table give the same trajectory, the Panda
// coefficients of the shared data start at gen_q0 (skipped when the data are absent), and bad
// input is reported with the field, the value and the rule.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "data/sim_config.h"
#include "models/trajectory.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

namespace fs = std::filesystem;

class FourierConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test_cleanup::RemoveWhenTestEnds(fs::temp_directory_path() /
                                            ("adaptune_fourier_" + std::to_string(::getpid())));
    fs::create_directories(dir_);
  }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  std::unique_ptr<Trajectory> Parse(const std::string& yaml) {
    const Field root = LoadYamlText(yaml, "traj.yaml", {});
    return ParseTrajectory(root["trajectory"], dir_.string());
  }
  std::string ParseError(const std::string& yaml) {
    try {
      Parse(yaml);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

const char* kInline =
    "trajectory:\n  type: fourier\n  omega_f_rad_s: 0.5\n  duration_s: 12\n"
    "  q0_rad: [0.1, -0.2]\n"
    "  a_rad_s: [[0.2, -0.1], [0.3, 0.05]]\n"
    "  b_rad_s: [[0.1, 0.4], [-0.2, 0.15]]\n";

TEST_F(FourierConfigTest, InlineMatricesAndCoefficientTableGiveTheSameTrajectory) {
  auto inline_traj = Parse(kInline);
  Write("params.txt", "# a rows, then b rows\n0.2 -0.1\n0.3\t0.05\n\n0.1 0.4\n-0.2 0.15\n");
  Write("q0.txt", "0.1\n-0.2\n");
  auto table_traj = Parse(
      "trajectory: {type: fourier, omega_f_rad_s: 0.5, duration_s: 12, "
      "coefficients_file: params.txt, q0_file: q0.txt}\n");
  ASSERT_EQ(inline_traj->NumAxes(), 2);
  ASSERT_EQ(table_traj->NumAxes(), 2);
  EXPECT_DOUBLE_EQ(table_traj->Duration(), 12.0);
  for (double t : {0.0, 1.3, 7.7}) {
    double q1[2], qd1[2], qdd1[2], q2[2], qd2[2], qdd2[2];
    inline_traj->Evaluate(t, q1, qd1, qdd1);
    table_traj->Evaluate(t, q2, qd2, qdd2);
    for (int j = 0; j < 2; ++j) {
      EXPECT_DOUBLE_EQ(q1[j], q2[j]);
      EXPECT_DOUBLE_EQ(qd1[j], qd2[j]);
      EXPECT_DOUBLE_EQ(qdd1[j], qdd2[j]);
    }
  }
  // q(0) = q0 - sum_l b_l / (l w) for the default q0_is: mean.
  double q[2], qd[2], qdd[2];
  inline_traj->Evaluate(0.0, q, qd, qdd);
  EXPECT_NEAR(q[0], 0.1 - 0.1 / 0.5 - 0.4 / 1.0, 1e-14);
  EXPECT_NEAR(qd[1], 0.3 + 0.05, 1e-14);
}

TEST_F(FourierConfigTest, PandaCoefficientsStartAtGenQ0) {
  const fs::path data = fs::path(ADAPTUNE_SHARED_DATA_DIR) / "franka-panda-gaz2019";
  if (!fs::exists(data / "gen_params.txt") || !fs::exists(data / "gen_q0.txt"))
    GTEST_SKIP() << "shared data not found at " << data;
  auto traj = Parse(
      "trajectory: {type: fourier, omega_f_rad_s: " + std::to_string(0.15 * M_PI) +
      ", duration_s: 21, q0_is: start, coefficients_file: " + (data / "gen_params.txt").string() +
      ", q0_file: " + (data / "gen_q0.txt").string() + "}\n");
  ASSERT_EQ(traj->NumAxes(), 7);
  auto* fourier = dynamic_cast<const FourierTrajectory*>(traj.get());
  ASSERT_NE(fourier, nullptr);
  EXPECT_EQ(fourier->NumHarmonics(), 5);
  // The first logged sample sits at q0 (README); the commanded q(0) is there too.
  std::ifstream log(data / "exciting_traj_positions.txt");
  double q[7], qd[7], qdd[7];
  traj->Evaluate(0.0, q, qd, qdd);
  for (int j = 0; j < 7; ++j) {
    double logged = NAN;
    ASSERT_TRUE(log >> logged);
    EXPECT_NEAR(q[j], logged, 1e-9) << "joint " << j + 1;
    // q'(0) = sum_l a_lj: row j of gen_params.txt.
    EXPECT_NEAR(
        qd[j],
        [&] {
          double s = 0.0;
          for (double a : fourier->Options().a[j]) s += a;
          return s;
        }(),
        1e-14);
  }
}

TEST_F(FourierConfigTest, BadInputNamesFieldValueAndRule) {
  EXPECT_NE(ParseError("trajectory: {type: fourier, q0_rad: [0], a_rad_s: [[1]], "
                       "b_rad_s: [[1]]}\n")
                .find("trajectory.omega_f_rad_s"),
            std::string::npos);
  EXPECT_NE(ParseError("trajectory: {type: fourier, omega_f_rad_s: 1, q0_is: middle, "
                       "q0_rad: [0], a_rad_s: [[1]], b_rad_s: [[1]]}\n")
                .find("trajectory.q0_is = middle; expected mean (q0 is the constant term) or "
                      "start"),
            std::string::npos);
  EXPECT_NE(ParseError("trajectory: {type: fourier, omega_f_rad_s: 1, a_rad_s: [[1]], "
                       "b_rad_s: [[1]]}\n")
                .find("give exactly one of q0_rad"),
            std::string::npos);
  Write("q0.txt", "0.1\n-0.2\n");
  Write("three.txt", "1 2\n3 4\n5 6\n");
  EXPECT_NE(ParseError("trajectory: {type: fourier, omega_f_rad_s: 1, q0_file: q0.txt, "
                       "coefficients_file: three.txt}\n")
                .find("three.txt has 3 rows; expected 2 x 2 (a then b"),
            std::string::npos);
  Write("bad.txt", "1 2\n3 x4\n5 6\n7 8\n");
  EXPECT_NE(ParseError("trajectory: {type: fourier, omega_f_rad_s: 1, q0_file: q0.txt, "
                       "coefficients_file: bad.txt}\n")
                .find("bad.txt:2: 'x4' is not a finite number"),
            std::string::npos);
  EXPECT_NE(ParseError("trajectory: {type: fourier, omega_f_rad_s: 1, q0_file: q0.txt, "
                       "coefficients_file: missing.txt}\n")
                .find("cannot read missing.txt: no such file"),
            std::string::npos);
  EXPECT_NE(ParseError("trajectory: {type: fourier, omega_f_rad_s: 1, q0_rad: [0, 1], "
                       "a_rad_s: [[1], [2]], b_rad_s: [[1]]}\n")
                .find("trajectory: fourier.b.size() = 1; expected 2"),
            std::string::npos);
  EXPECT_NE(ParseError("trajectory: {type: fourier, omega_f_rad_s: 1, q0_rad: [0], "
                       "a_rad_s: [1], b_rad_s: [[1]]}\n")
                .find("a list of n rows (one per joint) of L numbers [rad/s]"),
            std::string::npos);
}

}  // namespace
}  // namespace adaptune
