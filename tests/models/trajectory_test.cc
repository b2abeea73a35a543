#include "models/trajectory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace adaptune {
namespace {

// Evaluated trajectory sample, one entry per axis.
struct Sample {
  std::vector<double> q, qd, qdd;
};

Sample At(const Trajectory& traj, double t) {
  Sample s;
  s.q.assign(traj.NumAxes(), -999.0);
  s.qd.assign(traj.NumAxes(), -999.0);
  s.qdd.assign(traj.NumAxes(), -999.0);
  traj.Evaluate(t, s.q.data(), s.qd.data(), s.qdd.data());
  return s;
}

// Succeeds when fn throws std::invalid_argument whose message contains `expected`.
testing::AssertionResult ThrowsInvalid(const std::function<void()>& fn,
                                       const std::string& expected) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    if (msg.find(expected) != std::string::npos) return testing::AssertionSuccess();
    return testing::AssertionFailure() << "message \"" << msg << "\" lacks \"" << expected << "\"";
  } catch (...) {
    return testing::AssertionFailure() << "threw something other than std::invalid_argument";
  }
  return testing::AssertionFailure() << "did not throw (expected \"" << expected << "\")";
}

// Checks that every axis is at rest at position `q` at time t.
void ExpectAtRest(const Trajectory& traj, double t, const std::vector<double>& q, double tol) {
  const Sample s = At(traj, t);
  for (int i = 0; i < traj.NumAxes(); ++i) {
    EXPECT_NEAR(s.q[i], q[i], tol) << "axis " << i << " t = " << t;
    EXPECT_EQ(s.qd[i], 0.0) << "axis " << i << " t = " << t;
    EXPECT_EQ(s.qdd[i], 0.0) << "axis " << i << " t = " << t;
  }
}

// ---------------------------------------------------------------------------------------------
// (3.10)

TEST(RtRobotTrajectoryTest, ClosedFormValues) {
  const auto traj = RtRobotTrajectory();
  EXPECT_EQ(traj->NumAxes(), 2);
  EXPECT_EQ(traj->Duration(), 1.4);
  EXPECT_NE(traj->Describe().find("rt_robot_3_10 (thesis eq. 3.10)"), std::string::npos);

  // t = 0: start point (0.25 m, 0 rad) at rest.
  Sample s = At(*traj, 0.0);
  EXPECT_DOUBLE_EQ(s.q[0], 0.25);
  EXPECT_EQ(s.q[1], 0.0);
  EXPECT_EQ(s.qd[0], 0.0);
  EXPECT_EQ(s.qd[1], 0.0);
  EXPECT_EQ(s.qdd[0], 0.0);
  EXPECT_EQ(s.qdd[1], 0.0);

  // t = 0.27 s (the App. B linearisation point): 30-digit reference values (mpmath).
  s = At(*traj, 0.27);
  const double rel = 1e-13;
  EXPECT_NEAR(s.q[0], 0.33407503087874615659, rel * 0.334);   // m
  EXPECT_NEAR(s.q[1], 0.17608633290600262943, rel * 0.176);   // rad
  EXPECT_NEAR(s.qd[0], 0.84399992517322818403, rel * 0.844);  // m/s
  EXPECT_NEAR(s.qd[1], 1.7676693097030325762, rel * 1.77);    // rad/s
  EXPECT_NEAR(s.qdd[0], 4.6752303857519933088, rel * 4.68);   // m/s^2
  EXPECT_NEAR(s.qdd[1], 9.7917796224788248858, rel * 9.79);   // rad/s^2

  // t = 1.0 s: end of the motion, still in the formula branch (sin 2 pi != 0 in double).
  s = At(*traj, 1.0);
  EXPECT_NEAR(s.q[0], 1.0, 1e-15);
  EXPECT_NEAR(s.q[1], M_PI / 2.0, 1e-15);
  EXPECT_NEAR(s.qd[0], 0.0, 1e-15);
  EXPECT_NEAR(s.qd[1], 0.0, 1e-15);
  EXPECT_EQ(s.qdd[0], 1.5 * M_PI * std::sin(2.0 * M_PI * 1.0));
  EXPECT_NE(s.qdd[0], 0.0);
  EXPECT_NEAR(s.qdd[0], 0.0, 1e-14);

  // t = 1.2 s: hold (1 m, pi/2 rad) at rest; t < 0: start point at rest.
  ExpectAtRest(*traj, 1.2, {1.0, M_PI / 2.0}, 0.0);
  ExpectAtRest(*traj, -0.5, {0.25, 0.0}, 0.0);
}

// Benchmark W1 compares to 1e-9 relative: the implementation must be exactly the natural
// evaluation order of (3.10), bit for bit.
TEST(RtRobotTrajectoryTest, NaturalEvaluationOrderBitExact) {
  const auto traj = RtRobotTrajectory();
  for (double t : {0.0, 0.01, 0.27, 0.5, 0.731, 0.999, 1.0}) {
    const Sample s = At(*traj, t);
    EXPECT_EQ(s.q[0], 0.75 * t - 3.0 / (8.0 * M_PI) * std::sin(2.0 * M_PI * t) + 0.25) << t;
    EXPECT_EQ(s.q[1], M_PI / 2.0 * t - 0.25 * std::sin(2.0 * M_PI * t)) << t;
  }
}

TEST(RtRobotTrajectoryTest, InvalidDuration) {
  EXPECT_TRUE(
      ThrowsInvalid([] { RtRobotTrajectory(0.5); }, "rt_robot.duration_s = 0.5; expected >= 1"));
  EXPECT_EQ(RtRobotTrajectory(3.0)->Duration(), 3.0);
}

// ---------------------------------------------------------------------------------------------
// (4.8)

TEST(XyTable48TrajectoryTest, ClosedFormValues) {
  const auto traj = XyTable48Trajectory();
  EXPECT_EQ(traj->NumAxes(), 2);
  EXPECT_EQ(traj->Duration(), 1.0);
  EXPECT_NE(traj->Describe().find("4.8"), std::string::npos);
  ExpectAtRest(*traj, 0.0, {0.0, 0.0}, 0.0);
  ExpectAtRest(*traj, -1.0, {0.0, 0.0}, 0.0);
  for (auto [t, x, xd, xdd] : std::vector<std::tuple<double, double, double, double>>{
           {0.25, 0.090845056908104664231, 1.0, 6.2831853071795864769},
           {0.3, 0.14863465427186860415, 1.3090169943749474241, 5.9756643294831118887}}) {
    const Sample s = At(*traj, t);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(s.q[i], x, 1e-15);      // m
      EXPECT_NEAR(s.qd[i], xd, 1e-14);    // m/s
      EXPECT_NEAR(s.qdd[i], xdd, 1e-13);  // m/s^2
    }
  }
  const Sample end = At(*traj, 1.0);
  EXPECT_NEAR(end.q[0], 1.0, 1e-15);
  EXPECT_NEAR(end.qd[0], 0.0, 1e-15);
  ExpectAtRest(*traj, 1.5, {1.0, 1.0}, 0.0);
  EXPECT_TRUE(ThrowsInvalid([] { XyTable48Trajectory(0.0); },
                            "xy_table_4_8.duration_s = 0; expected >= 1"));
}

// ---------------------------------------------------------------------------------------------
// Circle (4.12)

TEST(CircleTrajectoryTest, DefaultsReproduceThesisCircle412) {
  const auto traj = XyTable412Trajectory();
  EXPECT_EQ(traj->NumAxes(), 2);
  EXPECT_EQ(traj->Duration(), 1.0);
  // t = 0: (0.25, 0.5) m moving in +y at pi/2 m/s, acceleration (pi^2, 0) m/s^2.
  Sample s = At(*traj, 0.0);
  EXPECT_DOUBLE_EQ(s.q[0], 0.25);
  EXPECT_DOUBLE_EQ(s.q[1], 0.5);
  EXPECT_NEAR(s.qd[0], 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.qd[1], M_PI / 2.0);
  EXPECT_DOUBLE_EQ(s.qdd[0], M_PI * M_PI);
  EXPECT_NEAR(s.qdd[1], 0.0, 1e-15);
  // x_d = 0.5 - 0.25 cos 2 pi t, y_d = 0.5 + 0.25 sin 2 pi t: mpmath references.
  s = At(*traj, 0.125);
  EXPECT_NEAR(s.q[0], 0.3232233047033631189, 1e-15);
  EXPECT_NEAR(s.q[1], 0.6767766952966368811, 1e-15);
  EXPECT_NEAR(s.qd[0], 1.1107207345395915618, 1e-14);
  EXPECT_NEAR(s.qd[1], 1.1107207345395915618, 1e-14);
  EXPECT_NEAR(s.qdd[0], 6.9788641996388795342, 1e-13);
  EXPECT_NEAR(s.qdd[1], -6.9788641996388795342, 1e-13);
  s = At(*traj, 0.3);
  EXPECT_NEAR(s.q[0], 0.57725424859373685603, 1e-15);
  EXPECT_NEAR(s.q[1], 0.73776412907378839303, 1e-15);
  EXPECT_NEAR(s.qd[0], 1.4939160823707779722, 1e-14);
  EXPECT_NEAR(s.qd[1], -0.48540275968136664434, 1e-14);
  EXPECT_NEAR(s.qdd[0], -3.0498754876943866729, 1e-13);
  EXPECT_NEAR(s.qdd[1], -9.3865515789113610071, 1e-13);
  // Periodic for every t, including beyond Duration() and before 0.
  const Sample a = At(*traj, 0.3 + 5.0);
  const Sample b = At(*traj, 0.3 - 2.0);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(a.q[i], s.q[i], 1e-13);
    EXPECT_NEAR(b.q[i], s.q[i], 1e-13);
  }
}

TEST(CircleTrajectoryTest, CustomCounterclockwise) {
  CircleOptions o;
  o.center_x = 1.0;
  o.center_y = -2.0;
  o.radius = 0.1;
  o.period_s = 4.0;
  o.phase_rad = M_PI / 2.0;
  o.counterclockwise = true;
  o.duration_s = 8.0;
  const auto traj = CircleTrajectory(o);
  EXPECT_EQ(traj->Duration(), 8.0);
  // theta(1 s) = pi: x = 1 + 0.1, y = -2 - 0.1 sin(pi) = -2.
  const Sample s = At(*traj, 1.0);
  EXPECT_NEAR(s.q[0], 1.1, 1e-15);
  EXPECT_NEAR(s.q[1], -2.0, 1e-15);
  EXPECT_NEAR(s.qd[0], 0.0, 1e-15);
  EXPECT_NEAR(s.qd[1], 0.1 * (2.0 * M_PI / 4.0), 1e-15);  // -dir r w cos(pi) with dir = -1
  // Radius is constant.
  for (double t : {0.0, 0.7, 2.9}) {
    const Sample p = At(*traj, t);
    EXPECT_NEAR(std::hypot(p.q[0] - 1.0, p.q[1] + 2.0), 0.1, 1e-15);
  }
}

TEST(CircleTrajectoryTest, InvalidOptions) {
  CircleOptions o;
  o.period_s = -1.0;
  EXPECT_TRUE(ThrowsInvalid([&] { CircleTrajectory(o); }, "circle.period_s = -1; expected > 0"));
  o = {};
  o.radius = 0.0;
  EXPECT_TRUE(ThrowsInvalid([&] { CircleTrajectory(o); }, "circle.radius = 0; expected > 0"));
  o = {};
  o.center_y = NAN;
  EXPECT_TRUE(
      ThrowsInvalid([&] { CircleTrajectory(o); }, "circle.center_y = nan; expected finite"));
  o = {};
  o.duration_s = -3.0;
  EXPECT_TRUE(ThrowsInvalid([&] { CircleTrajectory(o); }, "circle.duration_s = -3; expected"));
}

// ---------------------------------------------------------------------------------------------
// Sine and (5.18)

TEST(SineTrajectoryTest, PerAxisValues) {
  SineOptions o;
  o.axes = {{0.5, 2.0, 1.5, 0.25, Waveform::kSine},
            {-1.0, 0.3, 0.5, 0.0, Waveform::kCosine},
            {3.0, 1.0, 0.0, 0.0, Waveform::kSine}};
  const auto traj = SineTrajectory(o);
  EXPECT_EQ(traj->NumAxes(), 3);
  EXPECT_DOUBLE_EQ(traj->Duration(), 2.0);  // 1 / smallest nonzero frequency (0.5 Hz)
  const double t = 0.4;
  const Sample s = At(*traj, t);
  const double w0 = 2.0 * M_PI * 1.5, th0 = w0 * t + 0.25;
  EXPECT_NEAR(s.q[0], 0.5 + 2.0 * std::sin(th0), 1e-15);
  EXPECT_NEAR(s.qd[0], 2.0 * w0 * std::cos(th0), 1e-13);
  EXPECT_NEAR(s.qdd[0], -2.0 * w0 * w0 * std::sin(th0), 1e-12);
  const double w1 = M_PI, th1 = w1 * t;
  EXPECT_NEAR(s.q[1], -1.0 + 0.3 * std::cos(th1), 1e-15);
  EXPECT_NEAR(s.qd[1], -0.3 * w1 * std::sin(th1), 1e-15);
  EXPECT_NEAR(s.qdd[1], -0.3 * w1 * w1 * std::cos(th1), 1e-14);
  EXPECT_EQ(s.q[2], 3.0);  // frequency 0: constant offset + amplitude sin(0)
  EXPECT_EQ(s.qd[2], 0.0);
  EXPECT_EQ(s.qdd[2], 0.0);
}

TEST(SineTrajectoryTest, AxesWithTheSameAngleMatchTheirSeparateEvaluation) {
  // Axes 0, 2 and 3 share frequency and phase (their sin/cos are evaluated once), axis 4 differs
  // only by the sign of a zero phase; each axis must equal the same axis evaluated alone, bit
  // for bit.
  SineOptions o;
  o.axes = {{0.5, 2.0, 0.3, 0.25, Waveform::kSine},
            {-1.0, 0.3, 0.7, 0.0, Waveform::kCosine},
            {0.0, -1.5, 0.3, 0.25, Waveform::kCosine},
            {1.0, 0.5, 0.3, 0.25, Waveform::kSine},
            {0.0, 1.0, 0.7, -0.0, Waveform::kSine}};
  const auto traj = SineTrajectory(o);
  for (double t : {0.0, 0.37, 1.0, 4.2, 9.99}) {
    const Sample all = At(*traj, t);
    for (std::size_t i = 0; i < o.axes.size(); ++i) {
      SineOptions one;
      one.axes = {o.axes[i]};
      const Sample alone = At(*SineTrajectory(one), t);
      EXPECT_EQ(std::memcmp(&all.q[i], &alone.q[0], sizeof(double)), 0) << "q" << i << " t " << t;
      EXPECT_EQ(std::memcmp(&all.qd[i], &alone.qd[0], sizeof(double)), 0) << i << " t " << t;
      EXPECT_EQ(std::memcmp(&all.qdd[i], &alone.qdd[0], sizeof(double)), 0) << i << " t " << t;
    }
  }
}

TEST(SineTrajectoryTest, InvalidOptions) {
  SineOptions o;
  EXPECT_TRUE(ThrowsInvalid([&] { SineTrajectory(o); }, "sine.axes.size() = 0; expected >= 1"));
  o.axes.resize(2);
  o.axes[1].frequency_hz = -2.0;
  EXPECT_TRUE(
      ThrowsInvalid([&] { SineTrajectory(o); }, "sine.axes[1].frequency_hz = -2; expected >= 0"));
  o.axes[1].frequency_hz = 1.0;
  o.axes[0].amplitude = INFINITY;
  EXPECT_TRUE(
      ThrowsInvalid([&] { SineTrajectory(o); }, "sine.axes[0].amplitude = inf; expected finite"));
  o.axes[0].amplitude = 1.0;
  o.duration_s = -1.0;
  EXPECT_TRUE(ThrowsInvalid([&] { SineTrajectory(o); }, "sine.duration_s = -1; expected"));
  o.duration_s = 0.0;
  o.axes[0].frequency_hz = o.axes[1].frequency_hz = 0.0;
  EXPECT_TRUE(ThrowsInvalid([&] { SineTrajectory(o); }, "sine.duration_s = 0; expected > 0"));
}

// (5.18) App. F reference: x_d(0.01) = 650.0740 mm, x_d' = 14.8020 mm/s, x_d'' = 1479.7102 mm/s^2
// (printed to 1e-4 mm, so the tolerance is half a unit of the last digit: 5e-8 m).
TEST(XyTable518TrajectoryTest, ThesisAppendixFValuesInMetres) {
  const auto traj = XyTable518Trajectory(3);
  EXPECT_EQ(traj->NumAxes(), 2);
  EXPECT_DOUBLE_EQ(traj->Duration(), 12.0);
  EXPECT_NE(traj->Describe().find("5.18"), std::string::npos);
  const Sample s = At(*traj, 0.01);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(s.q[i], 650.0740e-3, 5e-8);     // m
    EXPECT_NEAR(s.qd[i], 14.8020e-3, 5e-8);     // m/s
    EXPECT_NEAR(s.qdd[i], 1479.7102e-3, 5e-8);  // m/s^2
  }
  // M - R cos(2 pi f t): 0.65 m at t = 0, 0.95 m at 1 s, 0.65 m at 2 s; hold 0.65 m after 12 s.
  EXPECT_NEAR(At(*traj, 0.0).q[0], 0.65, 1e-15);
  EXPECT_NEAR(At(*traj, 1.0).q[1], 0.95, 1e-15);
  EXPECT_NEAR(At(*traj, 2.0).q[0], 0.65, 1e-15);
  ExpectAtRest(*traj, 12.0, {0.65, 0.65}, 1e-15);
  ExpectAtRest(*traj, 20.0, {0.65, 0.65}, 1e-15);
  ExpectAtRest(*traj, -1.0, {0.65, 0.65}, 1e-15);
  // The single-cycle configuration.
  const SineOptions o = XyTable518SineOptions();
  ASSERT_EQ(o.axes.size(), 2u);
  EXPECT_EQ(o.duration_s, 4.0);
  EXPECT_EQ(o.axes[0].offset, 0.8);
  EXPECT_EQ(o.axes[0].amplitude, -0.15);
  EXPECT_EQ(o.axes[0].frequency_hz, 0.5);
  EXPECT_EQ(o.axes[0].waveform, Waveform::kCosine);
  EXPECT_TRUE(
      ThrowsInvalid([] { XyTable518Trajectory(0); }, "xy_table_5_18.cycles = 0; expected >= 1"));
}

// ---------------------------------------------------------------------------------------------
// Quintic, constant

TEST(QuinticTrajectoryTest, EndpointsMidpointAndHold) {
  QuinticOptions o;
  o.q0 = {0.0, 1.0};
  o.q1 = {2.0, -1.0};
  o.duration_s = 2.0;
  const auto traj = QuinticTrajectory(o);
  EXPECT_EQ(traj->NumAxes(), 2);
  EXPECT_EQ(traj->Duration(), 2.0);
  ExpectAtRest(*traj, 0.0, o.q0, 0.0);
  ExpectAtRest(*traj, -1.0, o.q0, 0.0);
  ExpectAtRest(*traj, 2.0, o.q1, 0.0);
  ExpectAtRest(*traj, 5.0, o.q1, 0.0);
  // s = 1/2: halfway, peak velocity 15/8 delta / T, zero acceleration.
  Sample s = At(*traj, 1.0);
  EXPECT_NEAR(s.q[0], 1.0, 1e-15);
  EXPECT_NEAR(s.q[1], 0.0, 1e-15);
  EXPECT_NEAR(s.qd[0], 1.875 * 2.0 / 2.0, 1e-15);
  EXPECT_NEAR(s.qd[1], 1.875 * -2.0 / 2.0, 1e-15);
  EXPECT_NEAR(s.qdd[0], 0.0, 1e-15);
  // s = 1/4: 10/64 - 15/256 + 6/1024 = 0.103515625.
  s = At(*traj, 0.5);
  EXPECT_NEAR(s.q[0], 2.0 * 0.103515625, 1e-15);
}

TEST(QuinticTrajectoryTest, ContinuousAtStartAndEnd) {
  QuinticOptions o;
  o.q0 = {0.3};
  o.q1 = {-0.7};
  o.duration_s = 0.5;
  const auto traj = QuinticTrajectory(o);
  const double eps = 1e-7;  // s
  for (double tb : {0.0, 0.5}) {
    const Sample a = At(*traj, tb - eps);
    const Sample b = At(*traj, tb + eps);
    // Position error is O(eps^3), velocity O(eps^2), acceleration O(eps) (coefficients <= 2e3).
    EXPECT_NEAR(a.q[0], b.q[0], 1e-15) << tb;     // m
    EXPECT_NEAR(a.qd[0], b.qd[0], 1e-10) << tb;   // m/s
    EXPECT_NEAR(a.qdd[0], b.qdd[0], 1e-3) << tb;  // m/s^2
  }
}

TEST(QuinticTrajectoryTest, InvalidOptions) {
  QuinticOptions o;
  EXPECT_TRUE(ThrowsInvalid([&] { QuinticTrajectory(o); }, "quintic.q0.size() = 0; expected >= 1"));
  o.q0 = {0.0, 1.0};
  o.q1 = {1.0};
  EXPECT_TRUE(ThrowsInvalid([&] { QuinticTrajectory(o); },
                            "quintic.q1.size() = 1; expected 2 (= quintic.q0.size())"));
  o.q1 = {1.0, NAN};
  EXPECT_TRUE(ThrowsInvalid([&] { QuinticTrajectory(o); }, "quintic.q1[1] = nan; expected finite"));
  o.q1 = {1.0, 2.0};
  o.duration_s = 0.0;
  EXPECT_TRUE(ThrowsInvalid([&] { QuinticTrajectory(o); }, "quintic.duration_s = 0; expected > 0"));
}

TEST(ConstantTrajectoryTest, HoldsEverywhere) {
  const auto traj = ConstantTrajectory({1.5, -2.0}, 0.25);
  EXPECT_EQ(traj->Duration(), 0.25);
  for (double t : {-1.0, 0.0, 0.1, 7.0}) ExpectAtRest(*traj, t, {1.5, -2.0}, 0.0);
  EXPECT_TRUE(ThrowsInvalid([] { ConstantTrajectory({}, 1.0); }, "constant.q.size() = 0"));
  EXPECT_TRUE(ThrowsInvalid([] { ConstantTrajectory({1.0}, -2.0); },
                            "constant.duration_s = -2; expected > 0"));
}

// ---------------------------------------------------------------------------------------------
// Piecewise

std::unique_ptr<Trajectory> Quintic(std::vector<double> q0, std::vector<double> q1, double T) {
  QuinticOptions o;
  o.q0 = std::move(q0);
  o.q1 = std::move(q1);
  o.duration_s = T;
  return QuinticTrajectory(o);
}

std::unique_ptr<Trajectory> ThreeSegmentPiecewise() {
  std::vector<std::unique_ptr<Trajectory>> segs;
  segs.push_back(Quintic({0.0, 0.0}, {1.0, 0.5}, 1.0));
  segs.push_back(ConstantTrajectory({1.0, 0.5}, 0.5));
  segs.push_back(Quintic({1.0, 0.5}, {-0.2, 0.0}, 2.0));
  return PiecewiseTrajectory(std::move(segs));
}

TEST(PiecewiseTrajectoryTest, LocalTimeAndDuration) {
  const auto traj = ThreeSegmentPiecewise();
  EXPECT_EQ(traj->NumAxes(), 2);
  EXPECT_DOUBLE_EQ(traj->Duration(), 3.5);
  // Segment 2 starts at 1.5 s: its local time 1 s (its midpoint) is global 2.5 s.
  const auto seg = Quintic({1.0, 0.5}, {-0.2, 0.0}, 2.0);
  const Sample a = At(*traj, 2.5);
  const Sample b = At(*seg, 1.0);
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(a.q[i], b.q[i]);
    EXPECT_DOUBLE_EQ(a.qd[i], b.qd[i]);
    EXPECT_DOUBLE_EQ(a.qdd[i], b.qdd[i]);
  }
  ExpectAtRest(*traj, -0.5, {0.0, 0.0}, 0.0);
  ExpectAtRest(*traj, 3.5, {-0.2, 0.0}, 1e-15);
  ExpectAtRest(*traj, 9.0, {-0.2, 0.0}, 1e-15);
}

TEST(PiecewiseTrajectoryTest, SineSegmentUsesLocalTime) {
  std::vector<std::unique_ptr<Trajectory>> segs;
  segs.push_back(ConstantTrajectory({0.0}, 0.75));
  SineOptions o;
  o.axes = {{0.0, 1.0, 2.0, 0.0, Waveform::kSine}};
  segs.push_back(SineTrajectory(o));
  const auto traj = PiecewiseTrajectory(std::move(segs));
  EXPECT_DOUBLE_EQ(traj->Duration(), 1.25);
  const Sample s = At(*traj, 0.75 + 0.1);
  EXPECT_NEAR(s.q[0], std::sin(2.0 * M_PI * 2.0 * 0.1), 1e-14);
  EXPECT_NEAR(s.qd[0], 4.0 * M_PI * std::cos(2.0 * M_PI * 2.0 * 0.1), 1e-12);
}

TEST(PiecewiseTrajectoryTest, ContinuousAtSegmentBoundaries) {
  const auto traj = ThreeSegmentPiecewise();
  const double eps = 1e-7;  // s
  for (double tb : {1.0, 1.5, 3.5}) {
    const Sample a = At(*traj, tb - eps);
    const Sample b = At(*traj, tb + eps);
    const Sample c = At(*traj, tb);
    for (int i = 0; i < 2; ++i) {
      // Quintic ends: jumps of O(eps^3) m, O(eps^2) m/s, O(eps) m/s^2 with coefficients < 100.
      EXPECT_NEAR(a.q[i], b.q[i], 1e-14) << tb;
      EXPECT_NEAR(a.qd[i], b.qd[i], 1e-11) << tb;
      EXPECT_NEAR(a.qdd[i], b.qdd[i], 1e-5) << tb;
      EXPECT_NEAR(c.q[i], b.q[i], 1e-14) << tb;
    }
  }
}

TEST(PiecewiseTrajectoryTest, InvalidSegments) {
  EXPECT_TRUE(ThrowsInvalid([] { PiecewiseTrajectory({}); },
                            "piecewise.segments.size() = 0; expected >= 1"));
  {
    std::vector<std::unique_ptr<Trajectory>> segs;
    segs.push_back(ConstantTrajectory({0.0, 0.0}, 1.0));
    segs.push_back(ConstantTrajectory({0.0, 0.0, 0.0}, 1.0));
    EXPECT_TRUE(ThrowsInvalid([&] { PiecewiseTrajectory(std::move(segs)); },
                              "piecewise.segments[1].NumAxes() = 3; expected 2"));
  }
  {
    std::vector<std::unique_ptr<Trajectory>> segs;
    segs.push_back(ConstantTrajectory({0.0}, 1.0));
    segs.push_back(nullptr);
    EXPECT_TRUE(ThrowsInvalid([&] { PiecewiseTrajectory(std::move(segs)); },
                              "piecewise.segments[1] = null"));
  }
}

// ---------------------------------------------------------------------------------------------
// Repeated

TEST(RepeatedTrajectoryTest, PeriodicWithHoldAfterLastCycle) {
  const auto traj = RepeatedTrajectory(Quintic({0.0}, {1.0}, 0.8), 3);
  EXPECT_DOUBLE_EQ(traj->Duration(), 2.4);
  for (double t : {0.0, 0.13, 0.5, 0.79}) {
    const Sample a = At(*traj, t);
    for (int k = 1; k < 3; ++k) {
      const Sample b = At(*traj, t + k * 0.8);
      EXPECT_NEAR(a.q[0], b.q[0], 1e-12) << t << " cycle " << k;
      EXPECT_NEAR(a.qd[0], b.qd[0], 1e-11) << t << " cycle " << k;
      EXPECT_NEAR(a.qdd[0], b.qdd[0], 1e-10) << t << " cycle " << k;
    }
  }
  // 3 * 0.8 = 2.4000000000000004 in double: the hold starts at Duration() exactly.
  ExpectAtRest(*traj, traj->Duration(), {1.0}, 0.0);
  ExpectAtRest(*traj, 100.0, {1.0}, 0.0);
  ExpectAtRest(*traj, -0.1, {0.0}, 0.0);
  EXPECT_NE(traj->Describe().find("3 x 0.8 s cycles"), std::string::npos);
}

TEST(RepeatedTrajectoryTest, XyTable518IsPeriodicAcrossCycles) {
  const auto traj = XyTable518Trajectory(3);
  for (double t : {0.01, 0.9, 2.5, 3.99}) {
    const Sample a = At(*traj, t);
    for (int k = 1; k < 3; ++k) {
      const Sample b = At(*traj, t + 4.0 * k);
      EXPECT_NEAR(a.q[0], b.q[0], 1e-13);      // m
      EXPECT_NEAR(a.qd[0], b.qd[0], 1e-13);    // m/s
      EXPECT_NEAR(a.qdd[0], b.qdd[0], 1e-12);  // m/s^2
    }
  }
  // Smooth across the cycle boundary at 4 s because the 4 s cycle holds two full periods.
  const Sample a = At(*traj, 4.0 - 1e-9);
  const Sample b = At(*traj, 4.0);
  EXPECT_NEAR(a.q[0], b.q[0], 1e-12);
  EXPECT_NEAR(a.qd[0], b.qd[0], 1e-8);
  EXPECT_NEAR(a.qdd[0], b.qdd[0], 1e-8);
}

TEST(RepeatedTrajectoryTest, InvalidArguments) {
  EXPECT_TRUE(ThrowsInvalid([] { RepeatedTrajectory(nullptr, 2); }, "repeated.cycle = null"));
  EXPECT_TRUE(ThrowsInvalid([] { RepeatedTrajectory(ConstantTrajectory({0.0}, 1.0), 0); },
                            "repeated.cycles = 0; expected >= 1"));
}

// ---------------------------------------------------------------------------------------------
// Table

TEST(TableTrajectoryTest, NaturalSplineReproducesSampledSine) {
  // f = sin(2 pi t) on [0, 1] sampled with h = 0.025 s; f'' = 0 at both ends, so the natural end
  // conditions are exact and the classical bounds hold: |e| <= 5/384 h^4 |f''''|,
  // |e'| <= 1/24 h^3 |f''''|, |e''| <= 3/8 h^2 |f''''|, |f''''| = (2 pi)^4 (units m, m/s, m/s^2).
  const int n = 41;
  const double h = 1.0 / (n - 1);
  std::vector<double> t(n), q(n);
  for (int k = 0; k < n; ++k) {
    t[k] = k * h;
    q[k] = std::sin(2.0 * M_PI * t[k]);
  }
  const auto traj = TableTrajectory(t, {q});
  EXPECT_EQ(traj->NumAxes(), 1);
  EXPECT_DOUBLE_EQ(traj->Duration(), 1.0);
  const double f4 = std::pow(2.0 * M_PI, 4);
  const double bound_q = 5.0 / 384.0 * std::pow(h, 4) * f4;  // ~7.9e-6 m
  const double bound_qd = 1.0 / 24.0 * std::pow(h, 3) * f4;  // ~1.0e-3 m/s
  const double bound_qdd = 3.0 / 8.0 * h * h * f4;           // ~0.37 m/s^2
  double max_e = 0.0, max_ed = 0.0, max_edd = 0.0;
  for (int j = 0; j <= 1000; ++j) {
    const double tj = j * 1e-3;
    const Sample s = At(*traj, tj);
    const double w = 2.0 * M_PI;
    max_e = std::max(max_e, std::abs(s.q[0] - std::sin(w * tj)));
    max_ed = std::max(max_ed, std::abs(s.qd[0] - w * std::cos(w * tj)));
    max_edd = std::max(max_edd, std::abs(s.qdd[0] + w * w * std::sin(w * tj)));
  }
  EXPECT_LE(max_e, bound_q);
  EXPECT_LE(max_ed, bound_qd);
  EXPECT_LE(max_edd, bound_qdd);
  // At the first sample the spline's own velocity is returned (not rest); before it, rest.
  EXPECT_NEAR(At(*traj, 0.0).qd[0], 2.0 * M_PI, bound_qd);
  ExpectAtRest(*traj, -0.1, {0.0}, 0.0);
  ExpectAtRest(*traj, 1.5, {q.back()}, 0.0);
}

TEST(TableTrajectoryTest, NaturalSplineIsExactForLinearAndTwoSamples) {
  const auto traj = TableTrajectory({0.0, 0.2, 0.5, 1.1, 1.3},
                                    {{1.0, 1.4, 2.0, 3.2, 3.6}, {0.0, -0.2, -0.5, -1.1, -1.3}});
  for (double t : {0.0, 0.1, 0.45, 0.77, 1.3}) {
    const Sample s = At(*traj, t);
    EXPECT_NEAR(s.q[0], 1.0 + 2.0 * t, 1e-14);
    EXPECT_NEAR(s.qd[0], 2.0, 1e-13);
    EXPECT_NEAR(s.qdd[0], 0.0, 1e-12);
    EXPECT_NEAR(s.q[1], -t, 1e-14);
    EXPECT_NEAR(s.qd[1], -1.0, 1e-13);
  }
  const auto two = TableTrajectory({0.5, 1.5}, {{2.0, 4.0}});
  EXPECT_DOUBLE_EQ(At(*two, 1.0).q[0], 3.0);
  EXPECT_DOUBLE_EQ(At(*two, 1.0).qd[0], 2.0);
}

// Cubic q = 1 + 2t - 3t^2 + 0.5t^3 on non-uniform samples: cubic Hermite reproduces q and q'
// exactly, linear interpolation reproduces q'' = -6 + 3t exactly.
double Cubic(double t) { return 1.0 + 2.0 * t - 3.0 * t * t + 0.5 * t * t * t; }
double CubicD(double t) { return 2.0 - 6.0 * t + 1.5 * t * t; }
double CubicDd(double t) { return -6.0 + 3.0 * t; }

TEST(TableTrajectoryTest, HermiteReproducesCubicExactly) {
  const std::vector<double> t = {0.0, 0.3, 0.7, 1.5, 2.0};
  std::vector<double> q, qd, qdd;
  for (double tk : t) {
    q.push_back(Cubic(tk));
    qd.push_back(CubicD(tk));
    qdd.push_back(CubicDd(tk));
  }
  const auto with_acc = TableTrajectory(t, {q}, {qd}, {qdd});
  const auto without_acc = TableTrajectory(t, {q}, {qd});
  for (const Trajectory* traj : {with_acc.get(), without_acc.get()}) {
    for (int j = 0; j <= 200; ++j) {
      const double tj = j * 0.01;
      const Sample s = At(*traj, tj);
      EXPECT_NEAR(s.q[0], Cubic(tj), 1e-14) << tj;
      EXPECT_NEAR(s.qd[0], CubicD(tj), 1e-13) << tj;
      EXPECT_NEAR(s.qdd[0], CubicDd(tj), 1e-12) << tj;
    }
  }
}

TEST(TableTrajectoryTest, InvalidInputs) {
  EXPECT_TRUE(ThrowsInvalid([] { TableTrajectory({0.0}, {{1.0}}); },
                            "table.t.size() = 1; expected >= 2 samples"));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        TableTrajectory({0.0, 0.5, 0.3}, {{1.0, 2.0, 3.0}});
      },
      "table.t[2] = 0.3; expected > table.t[1] = 0.5 (strictly increasing)"));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        TableTrajectory({0.0, 0.5, 0.5}, {{1.0, 2.0, 3.0}});
      },
      "table.t[2] = 0.5; expected > table.t[1] = 0.5"));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        TableTrajectory({0.0, NAN}, {{1.0, 2.0}});
      },
      "table.t[1] = nan; expected finite"));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        TableTrajectory({-1.0, 0.0}, {{1.0, 2.0}});
      },
      "table.t[0] = -1; expected >= 0"));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        TableTrajectory({0.0, 1.0}, {});
      },
      "table.q.size() = 0; expected >= 1"));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        TableTrajectory({0.0, 1.0, 2.0}, {{1.0, 2.0, 3.0}, {1.0, 2.0}});
      },
      "table.q[1].size() = 2; expected 3 (= table.t.size())"));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        TableTrajectory({0.0, 1.0, 2.0}, {{1.0, 2.0, INFINITY}});
      },
      "table.q[0][2] = inf; expected finite"));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        TableTrajectory({0.0, 1.0}, {{1.0, 2.0}}, {{0.0, 0.0}, {0.0}});
      },
      "table.qd.size() = 2; expected 1 (one array per axis)"));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        TableTrajectory({0.0, 1.0}, {{1.0, 2.0}}, {{0.0}});
      },
      "table.qd[0].size() = 1; expected 2"));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        TableTrajectory({0.0, 1.0}, {{1.0, 2.0}}, {}, {{0.0, 0.0}});
      },
      "table.qd.size() = 0; expected 1 when table.qdd is given"));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        TableTrajectory({0.0, 1.0}, {{1.0, 2.0}}, {{0.0, 0.0}}, {{0.0, NAN}});
      },
      "table.qdd[0][1] = nan; expected finite"));
}

// ---------------------------------------------------------------------------------------------
// Derivatives against central differences, for every trajectory type.

struct DerivativeCase {
  std::string name;
  std::function<std::unique_ptr<Trajectory>()> make;
  std::vector<double> times;  // s, away from kinks (hold starts, table knots)
};

void PrintTo(const DerivativeCase& c, std::ostream* os) { *os << c.name; }

class DerivativeTest : public testing::TestWithParam<DerivativeCase> {};

// Central differences with h = 1e-5 s: truncation h^2/6 |q'''| plus rounding ~eps |q| / h stay
// below 1e-6 (1 + |value|) for these trajectories (tolerance in m/s or rad/s for q', m/s^2 or
// rad/s^2 for q'').
TEST_P(DerivativeTest, MatchesCentralDifferences) {
  const auto traj = GetParam().make();
  const double h = 1e-5;
  for (double t : GetParam().times) {
    const Sample s = At(*traj, t);
    const Sample p = At(*traj, t + h);
    const Sample m = At(*traj, t - h);
    for (int i = 0; i < traj->NumAxes(); ++i) {
      const double fd_v = (p.q[i] - m.q[i]) / (2.0 * h);
      const double fd_a = (p.qd[i] - m.qd[i]) / (2.0 * h);
      EXPECT_NEAR(s.qd[i], fd_v, 1e-6 * (1.0 + std::abs(s.qd[i]))) << "axis " << i << " t " << t;
      EXPECT_NEAR(s.qdd[i], fd_a, 1e-6 * (1.0 + std::abs(s.qdd[i]))) << "axis " << i << " t " << t;
    }
  }
}

std::vector<DerivativeCase> DerivativeCases() {
  std::vector<DerivativeCase> cases;
  cases.push_back(
      {"RtRobot310", [] { return RtRobotTrajectory(); }, {-0.3, 0.05, 0.27, 0.5, 0.9, 1.3}});
  cases.push_back({"XyTable48", [] { return XyTable48Trajectory(); }, {-0.5, 0.1, 0.5, 0.99, 1.5}});
  cases.push_back(
      {"Circle412", [] { return XyTable412Trajectory(); }, {-0.4, 0.0, 0.125, 0.7, 3.3}});
  cases.push_back({"CircleCustom",
                   [] {
                     CircleOptions o;
                     o.center_x = 1.0;
                     o.radius = 0.1;
                     o.period_s = 2.5;
                     o.phase_rad = 0.3;
                     o.counterclockwise = true;
                     return CircleTrajectory(o);
                   },
                   {0.0, 0.4, 1.9}});
  cases.push_back({"Sine",
                   [] {
                     SineOptions o;
                     o.axes = {{0.5, 2.0, 1.5, 0.25, Waveform::kSine},
                               {-1.0, 0.3, 0.5, 0.0, Waveform::kCosine},
                               {3.0, 1.0, 0.0, 0.0, Waveform::kSine},
                               {0.0, 0.01, 3.0, 1.0, Waveform::kCosine}};
                     return SineTrajectory(o);
                   },
                   {-0.2, 0.0, 0.33, 1.7}});
  cases.push_back({"XyTable518",
                   [] { return XyTable518Trajectory(3); },
                   {0.01, 1.7, 4.0, 5.3, 8.0, 11.99, 13.0}});
  cases.push_back({"Quintic",
                   [] {
                     return Quintic({0.0, 1.0, -3.0}, {2.0, -1.0, 5.0}, 2.0);
                   },
                   {-1.0, 0.1, 0.7, 1.0, 1.9, 2.5}});
  cases.push_back({"Constant", [] { return ConstantTrajectory({1.0, 2.0}, 1.0); }, {0.0, 0.5}});
  cases.push_back({"Piecewise",
                   [] { return ThreeSegmentPiecewise(); },
                   {0.5, 1.2, 2.7, 3.2}});  // q''' jumps at the boundaries (see continuity test)
  cases.push_back({"RepeatedCircle",
                   [] { return RepeatedTrajectory(XyTable412Trajectory(), 2); },
                   {0.3, 1.0, 1.6}});
  cases.push_back({"TableSpline",
                   [] {
                     std::vector<double> t, q0, q1;
                     for (int k = 0; k <= 20; ++k) {
                       t.push_back(0.1 * k);
                       q0.push_back(std::sin(2.0 * t.back()));
                       q1.push_back(std::exp(-t.back()));
                     }
                     return TableTrajectory(t, {q0, q1});
                   },
                   {0.01, 0.33, 1.07, 1.91, 1.99}});
  cases.push_back({"TableHermite",
                   [] {
                     std::vector<double> t = {0.0, 0.4, 0.9, 1.2, 2.0}, q, qd;
                     for (double tk : t) {
                       q.push_back(std::cos(3.0 * tk));
                       qd.push_back(-3.0 * std::sin(3.0 * tk));
                     }
                     return TableTrajectory(t, {q}, {qd});
                   },
                   {0.2, 0.61, 1.5}});
  cases.push_back({"TableHermiteCubicWithAcc",
                   [] {
                     std::vector<double> t = {0.0, 0.3, 0.7, 1.5, 2.0}, q, qd, qdd;
                     for (double tk : t) {
                       q.push_back(Cubic(tk));
                       qd.push_back(CubicD(tk));
                       qdd.push_back(CubicDd(tk));
                     }
                     return TableTrajectory(t, {q}, {qd}, {qdd});
                   },
                   {0.1, 0.3, 1.0, 1.8}});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(AllTrajectories, DerivativeTest, testing::ValuesIn(DerivativeCases()),
                         [](const testing::TestParamInfo<DerivativeCase>& info) {
                           return info.param.name;
                         });

TEST(TrajectoryDescribeTest, OneLineEach) {
  std::vector<std::unique_ptr<Trajectory>> all;
  all.push_back(RtRobotTrajectory());
  all.push_back(XyTable48Trajectory());
  all.push_back(XyTable412Trajectory());
  all.push_back(XyTable518Trajectory(3));
  all.push_back(ThreeSegmentPiecewise());
  all.push_back(TableTrajectory({0.0, 1.0}, {{0.0, 1.0}}));
  for (const auto& traj : all) {
    const std::string d = traj->Describe();
    EXPECT_FALSE(d.empty());
    EXPECT_EQ(d.find('\n'), std::string::npos) << d;
  }
  EXPECT_EQ(all[0]->Describe(),
            "rt_robot_3_10 (thesis eq. 3.10), 2 axes (r m, phi rad), 1 s motion + hold, duration "
            "1.4 s");
  EXPECT_NE(all[2]->Describe().find("xy_table_4_12 (thesis eq. 4.12)"), std::string::npos);
  EXPECT_NE(all[3]->Describe().find("0.8 - 0.15 cos(2 pi 0.5 Hz t)"), std::string::npos);
}

}  // namespace
}  // namespace adaptune
