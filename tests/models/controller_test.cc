// The Slotine-Li / PD controller (models/controller.h): gains, the control and adaptation laws at
// hand-computed points, closed-form error responses of the double integrator (xy_table without
// friction), and bad input to MakeSlotineLi and the gain constructors.
//
// Closed forms. The plant is m e'' = tau per axis (constant or moving target, no friction).
//  - PD (a_hat = 0):  tau = -Kd e' - Kp e  =>  e'' + 2 beta w e' + w^2 e = 0.
//    beta = 1: e = e0 (1 + w t) exp(-w t);  beta = 0.5: under-damped, zeta = 0.5.
//  - Slotine-Li with a_hat = true masses:  tau = m q_r'' - Kd s, q_r'' = q_d'' - Lambda e',
//    s = e' + Lambda e  =>  e'' + (Lambda + 2 beta w) e' + w^2 e = 0 whatever q_d(t) is, with
//    poles -Lambda = -w / (2 beta) and -2 beta w (the thesis's "adaptation off, 100 %" poles -5,
//    -20 for w = 10, beta = 1). So with true masses beta = 0.5 is the critically damped case
//    e0 (1 + w t) exp(-w t), and beta = 1 gives e0 (4/3 exp(-w t / 2) - 1/3 exp(-2 w t)).
//    (The law does not give e'' + 2 beta w e' + w^2 e = 0 with true masses: the feedforward
//    m q_r'' adds the damping m Lambda.)
#include "models/slotine_li.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/plant.h"
#include "models/regressors.h"
#include "models/simulator.h"
#include "models/trajectory.h"
#include "tests/models/test_util.h"

namespace adaptune {
namespace {

using test::ThrowsInvalid;

constexpr double kGainRelTol = 1e-14;  // gain arithmetic [-]
constexpr double kTorqueTolN = 1e-10;  // control law at hand-computed points [N or N m]

// ---------------------------------------------------------------------------------------------
// Gains.

TEST(GainsTest, FromBandwidthThesisRtRobotDesign) {
  // (3.3)-(3.7) at r0 = 1/3 m: inertia (15, 20/3), omega0 = 10 rad/s, beta = 1.
  const Gains g = Gains::FromBandwidth({10.0, 10.0}, {1.0, 1.0}, {15.0, 20.0 / 3.0});
  ASSERT_EQ(g.Kp.size(), 2u);
  EXPECT_NEAR(g.Kp[0], 1500.0, 1500.0 * kGainRelTol);
  EXPECT_NEAR(g.Kp[1], 2000.0 / 3.0, 666.7 * kGainRelTol);  // thesis prints 666
  EXPECT_NEAR(g.Kd[0], 300.0, 300.0 * kGainRelTol);
  EXPECT_NEAR(g.Kd[1], 400.0 / 3.0, 133.4 * kGainRelTol);  // thesis prints 133
  EXPECT_NEAR(g.Lambda[0], 5.0, 5.0 * kGainRelTol);
  EXPECT_NEAR(g.Lambda[1], 5.0, 5.0 * kGainRelTol);
  // App. F: omega0 = 4 * 2 pi, beta = 0.7: Lambda = 17.952 1/s, Kd / P_m = 35.186 1/s.
  const Gains f = Gains::FromBandwidth({8.0 * M_PI}, {0.7}, {46.5});
  EXPECT_NEAR(f.Lambda[0], 17.952, 5e-4);
  EXPECT_NEAR(f.Kd[0] / 46.5, 35.186, 5e-4);
}

TEST(GainsTest, FromKdLambdaAndFromKpKd) {
  const Gains a = Gains::FromKdLambda({300.0, 400.0 / 3.0}, {5.0, 5.0});
  EXPECT_EQ(a.Kp, (std::vector<double>{1500.0, 400.0 / 3.0 * 5.0}));
  const Gains b = Gains::FromKpKd({1500.0, 40.0}, {300.0, 8.0});
  EXPECT_EQ(b.Lambda, (std::vector<double>{5.0, 5.0}));
  EXPECT_EQ(b.Kd, (std::vector<double>{300.0, 8.0}));
}

TEST(GainsTest, BadInputNamesFields) {
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        Gains::FromBandwidth({10.0}, {1.0, 1.0}, {1.0, 2.0});
      },
      {"controller.omega0_rad_s / beta", "1 / 2", "one per axis (2)"}));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        Gains::FromBandwidth({10.0, -1.0}, {1.0, 1.0}, {1.0, 2.0});
      },
      {"controller.omega0_rad_s = [10, -1]", "> 0"}));
  EXPECT_TRUE(
      ThrowsInvalid([] { Gains::FromBandwidth({10.0}, {0.0}, {1.0}); }, {"controller.beta = [0]"}));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        Gains::FromKdLambda({1.0}, {1.0, 2.0});
      },
      {"controller.Kd / Lambda", "1 / 2"}));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        Gains::FromKpKd({1.0, 2.0}, {1.0, 0.0});
      },
      {"controller.Kd = [1, 0]"}));
}

// ---------------------------------------------------------------------------------------------
// Control and adaptation laws at a point.

SlotineLiOptions W1Options() {
  SlotineLiOptions o;
  o.model = "rt_robot";
  o.gains = Gains::FromKdLambda({300.0, 400.0 / 3.0}, {5.0, 5.0});
  o.gamma_inv = {3, 3, 3, 500, 500};
  o.a_hat0 = {0, 0, 0, 10, 0};
  return o;
}

TEST(SlotineLiLawTest, RtRobotTorqueAndAdaptationByHand) {
  const auto ctrl = MakeSlotineLi(W1Options());
  EXPECT_EQ(ctrl->Name(), "rt_robot");
  EXPECT_EQ(ctrl->NumAxes(), 2);
  EXPECT_EQ(ctrl->Family(), "slotine_li");
  EXPECT_EQ(ctrl->NumContinuousStates(), 5);
  EXPECT_EQ(ctrl->NumDiscreteStates(), 0);
  EXPECT_FALSE(ctrl->IsDiscreteTime());
  EXPECT_EQ(ctrl->ContinuousStates()[3].LogName(), "P4_hat");
  EXPECT_EQ(ctrl->InitialContinuousState(), (std::vector<double>{0, 0, 0, 10, 0}));
  const double q[2] = {0.6, 0.4}, qd[2] = {0.5, -0.8};
  const double q_d[2] = {0.55, 0.45}, qd_d[2] = {0.7, -0.6}, qdd_d[2] = {2.0, -3.0};
  const double a_hat[5] = {14.0, 4.0, 9.0, 18.0, 6.0};
  double tau[2], adot[5];
  ctrl->Compute({q, qd, q_d, qd_d, qdd_d}, a_hat, tau, adot);

  // By hand, slotine-li.md §0/§1.
  const double lam = 5.0, Kd[2] = {300.0, 400.0 / 3.0};
  double s[2], rr_d[2], rr_dd[2];
  for (int i = 0; i < 2; ++i) {
    const double e = q[i] - q_d[i], ed = qd[i] - qd_d[i];
    s[i] = ed + lam * e;
    rr_d[i] = qd_d[i] - lam * e;
    rr_dd[i] = qdd_d[i] - lam * ed;
  }
  const double r = q[0], rd = qd[0], phid = qd[1];
  const double Y[2][5] = {
      {rr_dd[0] - r * phid * rr_d[1], phid * rr_d[1], 0.0, 1.0 /* sign(r') */, rd},
      {r * r * rr_dd[1] + r * phid * rr_d[0] + r * rd * rr_d[1],
       -2.0 * r * rr_dd[1] - phid * rr_d[0] - rd * rr_d[1], rr_dd[1], 0.0, 0.0}};
  const double gamma_inv[5] = {3, 3, 3, 500, 500};
  for (int i = 0; i < 2; ++i) {
    double ya = 0.0;
    for (int j = 0; j < 5; ++j) ya += Y[i][j] * a_hat[j];
    EXPECT_NEAR(tau[i], ya - Kd[i] * s[i], kTorqueTolN) << i;
  }
  for (int j = 0; j < 5; ++j) {
    const double expected = -gamma_inv[j] * (Y[0][j] * s[0] + Y[1][j] * s[1]);
    EXPECT_NEAR(adot[j], expected, 1e-10 * std::max(1.0, std::abs(expected))) << j;
  }
  EXPECT_EQ(adot[2], -3.0 * Y[1][2] * s[1]);  // P3 only adapts from the phi axis

  // adapt = false: same torque, frozen estimates.
  SlotineLiOptions frozen = W1Options();
  frozen.adapt = false;
  double tau2[2], adot2[5];
  MakeSlotineLi(frozen)->Compute({q, qd, q_d, qd_d, qdd_d}, a_hat, tau2, adot2);
  EXPECT_EQ(tau2[0], tau[0]);
  EXPECT_EQ(tau2[1], tau[1]);
  for (double v : adot2) EXPECT_EQ(v, 0.0);
}

TEST(SlotineLiLawTest, ZeroEstimatesArePd) {
  SlotineLiOptions o = W1Options();
  o.adapt = false;
  const auto ctrl = MakeSlotineLi(o);
  const double a_hat[5] = {0, 0, 0, 0, 0};
  const double Kp[2] = {1500.0, 400.0 / 3.0 * 5.0}, Kd[2] = {300.0, 400.0 / 3.0};
  for (double k : {-1.0, 0.3, 2.0}) {
    const double q[2] = {0.6 * k, 0.4}, qd[2] = {0.5, -0.8 * k};
    const double q_d[2] = {0.55, 0.45 * k}, qd_d[2] = {0.7 * k, -0.6}, qdd_d[2] = {2.0, -3.0};
    double tau[2], adot[5];
    ctrl->Compute({q, qd, q_d, qd_d, qdd_d}, a_hat, tau, adot);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(tau[i], -Kd[i] * (qd[i] - qd_d[i]) - Kp[i] * (q[i] - q_d[i]), kTorqueTolN);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Closed-form responses of the frictionless XY-table (double integrator per axis).

constexpr double kClosedFormTolM = 1e-10;    // simulated error vs closed form [m] (e0 ~ 1e-2 m)
constexpr double kMx = 46.5, kMy = 4.3;      // xy_table masses [kg]
constexpr double kWx = 10.0, kWy = 17.0;     // bandwidths per axis [rad/s] (different on purpose)
constexpr double kE0x = 0.01, kE0y = -0.02;  // initial position errors [m]

std::unique_ptr<Plant> FrictionlessTable() {
  PlantOptions o;
  o.friction = {FrictionSpec{}, FrictionSpec{}};
  o.actuators = {ActuatorSpec{}, ActuatorSpec{}};
  return MakePlant("xy_table", o);
}

std::vector<double> Column(const SimulationLog& log, const std::string& name) {
  for (std::size_t c = 0; c < log.names.size(); ++c)
    if (log.names[c] == name) return log.columns[c];
  ADD_FAILURE() << "no log channel " << name;
  return {};
}

// Simulates the table from (q_d(0) + e0) at q_d'(0) in continuous mode (RK4, 1e-4 s) and compares
// e(t) per axis with `closed(axis, w, e0, t)`.
void CheckClosedForm(double beta, bool true_masses, const Trajectory& traj,
                     const std::function<double(double w, double e0, double t)>& closed) {
  const auto plant = FrictionlessTable();
  SlotineLiOptions c;
  c.model = "mass_coulomb_2";
  c.gains = Gains::FromBandwidth({kWx, kWy}, {beta, beta}, {kMx, kMy});
  c.gamma_inv = {0, 0, 0, 0};
  c.a_hat0 = true_masses ? std::vector<double>{kMx, kMy, 0, 0} : std::vector<double>{0, 0, 0, 0};
  c.adapt = false;
  const auto ctrl = MakeSlotineLi(c);
  SimulationOptions o;
  o.mode = ControlMode::kContinuous;
  o.step_s = 1e-4;
  o.duration_s = 1.5;
  o.log_every = 10;
  double q0[2], qd0[2], qdd0[2];
  traj.Evaluate(0.0, q0, qd0, qdd0);
  o.initial_state = {q0[0] + kE0x, q0[1] + kE0y, qd0[0], qd0[1]};
  const SimulationSummary sum = Simulate({plant.get(), {}, ctrl.get(), &traj}, o);
  ASSERT_EQ(sum.status, SimulationStatus::kOk) << sum.message;
  const auto t = Column(sum.log, "t");
  const auto ex = Column(sum.log, "e_x");
  const auto ey = Column(sum.log, "e_y");
  ASSERT_EQ(t.size(), 1501u);
  double max_dev = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double dx = std::abs(ex[k] - closed(kWx, kE0x, t[k]));
    const double dy = std::abs(ey[k] - closed(kWy, kE0y, t[k]));
    max_dev = std::max({max_dev, dx, dy});
    ASSERT_LE(dx, kClosedFormTolM) << "x at t = " << t[k] << " s: " << ex[k];
    ASSERT_LE(dy, kClosedFormTolM) << "y at t = " << t[k] << " s: " << ey[k];
  }
  EXPECT_LE(max_dev, kClosedFormTolM);
  EXPECT_NEAR(ex[0], kE0x, 1e-15);
  // The response is not trivially zero at the end either: compare a middle sample.
  EXPECT_GT(std::abs(ex[100]), 1e-4);
}

double CriticallyDamped(double w, double e0, double t) {
  return e0 * (1.0 + w * t) * std::exp(-w * t);
}
double UnderDampedHalf(double w, double e0, double t) {  // zeta = 0.5, e'(0) = 0
  const double zeta = 0.5, wd = w * std::sqrt(1.0 - zeta * zeta);
  return e0 * std::exp(-zeta * w * t) *
         (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
}
double TrueMassesBetaOne(double w, double e0, double t) {  // poles -w/2, -2w, e'(0) = 0
  return e0 * (4.0 / 3.0 * std::exp(-0.5 * w * t) - 1.0 / 3.0 * std::exp(-2.0 * w * t));
}

TEST(ClosedFormTest, PdBetaOneIsCriticallyDampedWithinTolM) {
  const auto traj = ConstantTrajectory({0.3, 0.4}, 1.5);
  CheckClosedForm(1.0, false, *traj, CriticallyDamped);
}

TEST(ClosedFormTest, PdBetaHalfIsUnderDampedWithinTolM) {
  const auto traj = ConstantTrajectory({0.3, 0.4}, 1.5);
  CheckClosedForm(0.5, false, *traj, UnderDampedHalf);
  // Overshoot exists (e changes sign): exp(-pi zeta / sqrt(1 - zeta^2)) = 16.3 %.
  EXPECT_LT(UnderDampedHalf(kWx, kE0x, M_PI / (kWx * std::sqrt(0.75))), -0.16 * kE0x);
}

TEST(ClosedFormTest, TrueMassesBetaHalfIsCriticallyDampedWithinTolM) {
  const auto traj = ConstantTrajectory({0.3, 0.4}, 1.5);
  CheckClosedForm(0.5, true, *traj, CriticallyDamped);
}

TEST(ClosedFormTest, TrueMassesBetaOnePolesMinusLambdaAndMinus2BetaW) {
  const auto traj = ConstantTrajectory({0.3, 0.4}, 1.5);
  CheckClosedForm(1.0, true, *traj, TrueMassesBetaOne);
}

TEST(ClosedFormTest, TrueMassesSameErrorDynamicsOnAMovingTrajectory) {
  // Exact model compensation: the error obeys the same ODE while tracking a sine.
  SineOptions s;
  s.axes = {SineAxis{0.5, 0.2, 0.8, 0.3, Waveform::kSine},
            SineAxis{0.4, -0.1, 1.3, 0.0, Waveform::kCosine}};
  const auto traj = SineTrajectory(s);
  CheckClosedForm(0.5, true, *traj, CriticallyDamped);
  CheckClosedForm(1.0, true, *traj, TrueMassesBetaOne);
}

// ---------------------------------------------------------------------------------------------
// Bad input.

TEST(MakeSlotineLiTest, WrongSizesNameFieldAndExpectedSize) {
  SlotineLiOptions o = W1Options();
  o.gamma_inv = {3, 3, 3};
  EXPECT_TRUE(ThrowsInvalid([&] { MakeSlotineLi(o); }, {"controller.gamma_inv = [3, 3, 3]",
                                                        "3 entries", "expected 5", "rt_robot"}));
  o = W1Options();
  o.a_hat0 = {1, 2};
  EXPECT_TRUE(ThrowsInvalid([&] { MakeSlotineLi(o, "scenario.controller"); },
                            {"scenario.controller.initial_estimates", "expected 5"}));
  o = W1Options();
  o.gains.Kd = {300.0};
  EXPECT_TRUE(ThrowsInvalid([&] { MakeSlotineLi(o); }, {"controller.Kd", "expected 2"}));
  o = W1Options();
  o.gains.Lambda = {5.0, 5.0, 5.0};
  EXPECT_TRUE(ThrowsInvalid([&] { MakeSlotineLi(o); }, {"controller.Lambda", "expected 2"}));
}

TEST(MakeSlotineLiTest, BadValuesAndUnknownModel) {
  SlotineLiOptions o = W1Options();
  o.gamma_inv = {3, 3, -3, 500, 500};
  EXPECT_TRUE(ThrowsInvalid([&] { MakeSlotineLi(o); },
                            {"controller.gamma_inv = [3, 3, -3, 500, 500]", ">= 0"}));
  o = W1Options();
  o.gains.Kd = {300.0, 0.0};
  EXPECT_TRUE(ThrowsInvalid([&] { MakeSlotineLi(o); }, {"controller.Kd = [300, 0]", "> 0"}));
  o = W1Options();
  o.a_hat0 = {0, 0, NAN, 10, 0};
  EXPECT_TRUE(ThrowsInvalid([&] { MakeSlotineLi(o); },
                            {"controller.initial_estimates", "expected finite"}));
  o = W1Options();
  o.model = "scara";
  EXPECT_TRUE(ThrowsInvalid(
      [&] { MakeSlotineLi(o); },
      {"controller.model = 'scara'", "rt_robot_rigid", "mass_coulomb_3", "cart_two_pendulums"}));
  EXPECT_TRUE(ThrowsInvalid([] { RegressorParameters("scara", "controller.model"); },
                            {"controller.model = 'scara'"}));
  EXPECT_TRUE(ThrowsInvalid(
      [] {
        DesignInertia("rt_robot", {1.0, 2.0}, {0.3});
      },
      {"controller.model_parameters = [1, 2]", "expected 5"}));
}

}  // namespace
}  // namespace adaptune
