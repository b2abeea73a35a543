// Tests of the finite Fourier trajectory (models/trajectory.h, FourierTrajectory): closed-form
// values at t = 0, exact derivatives against central differences, periodicity, the two meanings
// of q0 and the messages for bad options.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/trajectory.h"

namespace adaptune {
namespace {

FourierOptions TwoJointOptions() {
  FourierOptions o;
  o.q0 = {0.3, -1.2};
  o.a = {{0.2, -0.1, 0.05}, {-0.4, 0.3, 0.1}};
  o.b = {{0.1, 0.25, -0.2}, {0.15, -0.05, 0.3}};
  o.omega_f_rad_s = 0.15 * M_PI;
  o.duration_s = 21.0;
  return o;
}

TEST(FourierTrajectoryTest, ValuesAtZeroAreClosedForm) {
  const FourierOptions o = TwoJointOptions();
  const FourierTrajectory traj(o);
  ASSERT_EQ(traj.NumAxes(), 2);
  ASSERT_EQ(traj.NumHarmonics(), 3);
  EXPECT_DOUBLE_EQ(traj.Duration(), 21.0);
  double q[2], qd[2], qdd[2];
  traj.Evaluate(0.0, q, qd, qdd);
  for (int j = 0; j < 2; ++j) {
    // sin = 0, cos = 1: q = q0 - sum b / (l w), q' = sum a, q'' = sum l w b.
    double q_expected = o.q0[j], qd_expected = 0.0, qdd_expected = 0.0;
    for (int l = 0; l < 3; ++l) {
      const double w = (l + 1) * o.omega_f_rad_s;
      q_expected -= o.b[j][l] / w;
      qd_expected += o.a[j][l];
      qdd_expected += w * o.b[j][l];
    }
    EXPECT_NEAR(q[j], q_expected, 1e-14) << j;
    EXPECT_NEAR(qd[j], qd_expected, 1e-14) << j;
    EXPECT_NEAR(qdd[j], qdd_expected, 1e-14) << j;
    EXPECT_NEAR(traj.Constant(j), o.q0[j], 0.0) << j;
  }
}

TEST(FourierTrajectoryTest, StartOffsetPutsQ0AtTimeZeroAndKeepsTheMotion) {
  FourierOptions o = TwoJointOptions();
  const FourierTrajectory mean(o);
  o.offset = FourierOffset::kStart;
  const FourierTrajectory start(o);
  double q[2], qd[2], qdd[2], qm[2], qdm[2], qddm[2];
  start.Evaluate(0.0, q, qd, qdd);
  EXPECT_NEAR(q[0], 0.3, 1e-14);
  EXPECT_NEAR(q[1], -1.2, 1e-14);
  for (double t : {0.0, 1.7, 9.3}) {
    start.Evaluate(t, q, qd, qdd);
    mean.Evaluate(t, qm, qdm, qddm);
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(q[j] - qm[j], start.Constant(j) - o.q0[j], 1e-13);
      EXPECT_DOUBLE_EQ(qd[j], qdm[j]);
      EXPECT_DOUBLE_EQ(qdd[j], qddm[j]);
    }
  }
}

TEST(FourierTrajectoryTest, DerivativesMatchCentralDifferences) {
  const FourierTrajectory traj(TwoJointOptions());
  const double h = 1e-5;
  for (double t : {0.0, 0.37, 4.1, 13.0, 20.9}) {
    double q[2], qd[2], qdd[2], qp[2], qdp[2], qddp[2], qm[2], qdm[2], qddm[2];
    traj.Evaluate(t, q, qd, qdd);
    traj.Evaluate(t + h, qp, qdp, qddp);
    traj.Evaluate(t - h, qm, qdm, qddm);
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(qd[j], (qp[j] - qm[j]) / (2 * h), 1e-8) << "t " << t << " joint " << j;
      EXPECT_NEAR(qdd[j], (qdp[j] - qdm[j]) / (2 * h), 1e-8) << "t " << t << " joint " << j;
    }
  }
}

TEST(FourierTrajectoryTest, PeriodicWithTheFundamentalAndDefaultDurationIsOnePeriod) {
  FourierOptions o = TwoJointOptions();
  o.duration_s = 0.0;
  const FourierTrajectory traj(o);
  const double period = 2.0 * M_PI / o.omega_f_rad_s;
  EXPECT_DOUBLE_EQ(traj.Duration(), period);
  double q[2], qd[2], qdd[2], q2[2], qd2[2], qdd2[2];
  traj.Evaluate(2.5, q, qd, qdd);
  traj.Evaluate(2.5 + period, q2, qd2, qdd2);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(q[j], q2[j], 1e-12);
    EXPECT_NEAR(qd[j], qd2[j], 1e-12);
    EXPECT_NEAR(qdd[j], qdd2[j], 1e-12);
  }
}

void ExpectMessage(const FourierOptions& o, const std::string& text) {
  try {
    FourierTrajectory traj(o);
    FAIL() << "no exception; expected " << text;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(FourierTrajectoryTest, BadOptionsNameFieldValueAndRule) {
  FourierOptions o = TwoJointOptions();
  o.omega_f_rad_s = -1.0;
  ExpectMessage(o, "fourier.omega_f_rad_s = -1; expected > 0");
  o = TwoJointOptions();
  o.b.pop_back();
  ExpectMessage(o, "fourier.b.size() = 1; expected 2 (one row per joint, as q0)");
  o = TwoJointOptions();
  o.a[1].pop_back();
  ExpectMessage(o, "fourier.a[1].size() = 2; expected 3 (L, as fourier.a[0])");
  o = TwoJointOptions();
  o.b[0][2] = NAN;
  ExpectMessage(o, "fourier.b[0][2] = nan; expected finite");
  o = TwoJointOptions();
  o.duration_s = -2.0;
  ExpectMessage(o, "fourier.duration_s = -2; expected 0 (one period) or > 0");
  o = TwoJointOptions();
  o.q0.clear();
  ExpectMessage(o, "fourier.q0.size() = 0; expected >= 1");
}

}  // namespace
}  // namespace adaptune
