// The force-space MRACs (models/rfpt_mrac.h) and the sliding-mass pendulum plant
// (models/plant_models.h): the fixed point of the novel MRAC, the baseline, the Lyapunov law's
// Euler update, the approximate-model variant, bad input, and the plant's energy conservation.
#include "models/rfpt_mrac.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "models/plant.h"
#include "models/regressors.h"
#include "test_util.h"

namespace adaptune {
namespace {

using test::ThrowsInvalid;

constexpr double kTs = 1e-3;  // control period [s]

MracOptions RigidPendulum(MracOptions::Law law) {
  MracOptions o;
  o.law = law;
  o.model = "pendulum_rigid";
  o.model_parameters = {10.6, 98.1, 0.0};
  o.kinematic.Lambda = {10.0};
  o.axis_names = {"q1"};
  o.axis_units = {"rad"};
  o.axis_force_units = {"N m"};
  if (law == MracOptions::Law::kLyapunov) {
    o.Lambda = {10.0};
    o.Gamma = {500.0};
  }
  return o;
}

int Find(const ControllerSignalList& list, const std::string& name) {
  for (std::size_t i = 0; i < list.size(); ++i)
    if (list[i].name == name) return static_cast<int>(i);
  ADD_FAILURE() << "no signal " << name;
  return 0;
}

// One controller step at the state (q, qd) with the trajectory at the same state.
struct Loop {
  std::unique_ptr<Controller> ctrl;
  std::vector<double> xd, diag;
  double Step(long k, double q, double qd, double qdd_n) {
    const double q_d = q, qd_d = qd;
    double tau = 0.0;
    ctrl->Step({&q, &qd, &q_d, &qd_d, &qdd_n}, {k, k * kTs, kTs}, nullptr, xd.data(), &tau, nullptr,
               diag.data());
    return tau;
  }
};

Loop MakeLoop(const MracOptions& o) {
  Loop l;
  l.ctrl = MakeMrac(o);
  l.xd = l.ctrl->InitialDiscreteState();
  l.diag.assign(l.ctrl->NumDiagnostics(), 0.0);
  return l;
}

TEST(RfptMracTest, QRecalcEqualToQDesLeavesQDefUnchanged) {
  // The plant realises exactly what the reference model predicts: the measured rate grows by
  // T_s qdd_Des each cycle, so Q_Recalc(n-1) = Q_Des(n) (constant target, e = e' = 0) and the
  // deformation's argument is 0: Q_Def stays at Q_Def(n-1) (whatever it is).
  Loop l = MakeLoop(RigidPendulum(MracOptions::Law::kRfpt));
  const int q_def = Find(l.ctrl->DiscreteStates(), "Q_def_q1");
  const double q = 0.4, qdd_n = 2.0, J = 10.6, mgl = 98.1;
  double qd = 0.0;
  const double q_des = J * qdd_n + mgl * std::sin(q);
  EXPECT_DOUBLE_EQ(l.Step(0, q, qd, qdd_n), q_des);  // warm-up: Q_Def(0) = Q_Des(0)
  l.xd[q_def] = q_des + 7.5;                         // any previous deformed force
  for (long k = 1; k < 5; ++k) {
    qd += kTs * qdd_n;
    const double tau = l.Step(k, q, qd, qdd_n);
    EXPECT_NEAR(tau, q_des + 7.5, 1e-9) << k;
    EXPECT_NEAR(l.diag[Find(l.ctrl->Diagnostics(), "Q_recalc_q1")], q_des, 1e-9);
    EXPECT_NEAR(l.diag[Find(l.ctrl->Diagnostics(), "dQ_q1")], 0.0, 1e-9);
  }
  EXPECT_EQ(l.ctrl->Family(), "rfpt");
  EXPECT_TRUE(l.ctrl->IsDiscreteTime());
  EXPECT_EQ(l.ctrl->DiscreteStates()[q_def].unit, "N m");
}

TEST(RfptMracTest, ConvergesToTheForceThatRealisesTheDesiredAcceleration) {
  // True plant: Q = J_true qdd + mgl sin q (J_true = 1.25 J_ref); the loop must find Q* =
  // J_true qdd_Des + mgl sin q, where Q_Recalc = Q_Des; the baseline exerts Q_Des instead.
  for (bool adaptive : {true, false}) {
    MracOptions o = RigidPendulum(MracOptions::Law::kRfpt);
    if (!adaptive) o.deformation = MracOptions::Deformation::kOff;
    Loop l = MakeLoop(o);
    const double J = 10.6, J_true = 13.25, mgl = 98.1, q = 0.3, qdd_n = 1.5;
    double qd = 0.0, tau = 0.0;
    for (long k = 0; k < 400; ++k) {
      tau = l.Step(k, q, qd, qdd_n);
      qd += kTs * (tau - mgl * std::sin(q)) / J_true;
    }
    const double q_des = J * qdd_n + mgl * std::sin(q);
    EXPECT_NEAR(tau, adaptive ? J_true * qdd_n + mgl * std::sin(q) : q_des, 1e-6) << adaptive;
  }
}

TEST(RfptMracTest, TheApproximateModelVariantMapsQDefThroughTheModels) {
  MracOptions o = RigidPendulum(MracOptions::Law::kRfpt);
  o.output = MracOptions::Output::kApproximateModel;
  o.approximate_parameters = {13.0, 120.0, 0.0};
  Loop l = MakeLoop(o);
  const double q = 0.5, qdd_n = 3.0;
  // Cycle 0: Q_Def = Q_Des = J_ref qdd + mgl_ref sin q, so qdd_Def = qdd_Des and
  // Q = J^ qdd_Des + mgl^ sin q.
  EXPECT_NEAR(l.Step(0, q, 0.0, qdd_n), 13.0 * qdd_n + 120.0 * std::sin(q), 1e-12);
}

TEST(MracLyapunovTest, AddsDAndIntegratesGammaTimesS) {
  MracOptions o = RigidPendulum(MracOptions::Law::kLyapunov);
  o.alpha = 2.0;
  Loop l = MakeLoop(o);
  EXPECT_EQ(l.ctrl->Family(), "mrac");
  EXPECT_TRUE(l.ctrl->IsDiscreteTime());
  const int d = Find(l.ctrl->DiscreteStates(), "D_q1");
  // e = 0.01 rad, e' = 0.05 rad/s: s = 0.05 + 10 * 0.01 = 0.15 rad/s.
  const double q = 0.2, qd = 0.1, q_d = q + 0.01, qd_d = qd + 0.05, qdd_n = 0.0;
  double tau = 0.0;
  l.xd[d] = 3.0;
  l.ctrl->Step({&q, &qd, &q_d, &qd_d, &qdd_n}, {0, 0.0, kTs}, nullptr, l.xd.data(), &tau, nullptr,
               l.diag.data());
  const double e_int = kTs * 0.01;
  const double qdd_des = 3 * 10 * 0.05 + 3 * 100 * 0.01 + 1000 * e_int;
  EXPECT_NEAR(tau, 10.6 * qdd_des + 98.1 * std::sin(q) + 3.0, 1e-12);
  EXPECT_NEAR(l.xd[d], 3.0 + kTs * 2.0 * 500.0 * 0.15, 1e-12);
}

TEST(RfptMracTest, BadValuesNameTheFieldTheValueAndTheRule) {
  auto with = [](auto edit) {
    MracOptions o = RigidPendulum(MracOptions::Law::kRfpt);
    edit(o);
    return o;
  };
  auto fails = [&](const MracOptions& o, std::vector<std::string> expected) {
    return ThrowsInvalid([&] { MakeMrac(o); }, expected);
  };
  EXPECT_NO_THROW(MakeMrac(with([](MracOptions&) {})));
  EXPECT_TRUE(fails(with([](MracOptions& o) { o.K = 0.0; }),
                    {"controller.K = 0; expected finite and != 0"}));
  EXPECT_TRUE(
      fails(with([](MracOptions& o) { o.B = 0.5; }), {"controller.B = 0.5; expected +1 or -1"}));
  EXPECT_TRUE(
      fails(with([](MracOptions& o) { o.A = -1e-5; }), {"controller.A = -1e-05; expected > 0"}));
  EXPECT_TRUE(fails(with([](MracOptions& o) { o.model_parameters = {1.0}; }),
                    {"controller.model_parameters = ", "has 1 entries; expected 3"}));
  EXPECT_TRUE(fails(with([](MracOptions& o) { o.output = MracOptions::Output::kApproximateModel; }),
                    {"controller.approximate_parameters = ", "has 0 entries; expected 3"}));
  EXPECT_TRUE(fails(with([](MracOptions& o) { o.model = "nope"; }),
                    {"controller.model = 'nope'; expected one of"}));
  MracOptions ly = RigidPendulum(MracOptions::Law::kLyapunov);
  EXPECT_NO_THROW(MakeMrac(ly));
  ly.Gamma = {-1.0};
  EXPECT_TRUE(fails(ly, {"controller.Gamma = ", "expected entries >= 0"}));
  ly = RigidPendulum(MracOptions::Law::kLyapunov);
  ly.Lambda = {};
  EXPECT_TRUE(fails(ly, {"controller.Lambda = ", "has 0 entries; expected 1 (one per axis)"}));
  ly = RigidPendulum(MracOptions::Law::kLyapunov);
  ly.alpha = 0.0;
  EXPECT_TRUE(fails(ly, {"controller.alpha = 0; expected > 0"}));
}

// Energy of the sliding-mass pendulum (q1, r, q1', r'), q1 from the downward vertical.
double PendulumEnergy(const std::vector<double>& p, const double* x) {
  const double Ip = p[0], mp = p[1], Lp = p[2], ms = p[3], k = p[4], L0 = p[5], g = p[7];
  const double r = x[1];
  return 0.5 * (Ip + mp * Lp * Lp + ms * r * r) * x[2] * x[2] + 0.5 * ms * x[3] * x[3] -
         (mp * Lp + ms * r) * g * std::cos(x[0]) + 0.5 * k * (r - L0) * (r - L0);
}

TEST(PendulumSlidingMassTest, FreeMotionWithoutFrictionConservesEnergy) {
  const auto plant = MakePlant("pendulum_sliding_mass", {});
  ASSERT_EQ(plant->NumStates(), 4);
  ASSERT_EQ(plant->NumInputs(), 1);
  EXPECT_EQ(plant->Inputs()[0].dof, 0);
  std::vector<double> p = plant->NominalParameters();
  ASSERT_EQ(p.size(), 8u);
  p[6] = 0.0;  // b = 0
  std::vector<double> x = {1.1, 0.7, -0.5, 0.4};
  const double e0 = PendulumEnergy(p, x.data());
  const double u[1] = {0.0}, h = 1e-4;
  std::vector<double> k1(4), k2(4), k3(4), k4(4), tmp(4);
  double drift = 0.0, r_min = x[1], r_max = x[1];
  for (int step = 0; step < 20000; ++step) {
    plant->Derivatives(0.0, x.data(), u, p.data(), k1.data());
    for (int i = 0; i < 4; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
    plant->Derivatives(0.0, tmp.data(), u, p.data(), k2.data());
    for (int i = 0; i < 4; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
    plant->Derivatives(0.0, tmp.data(), u, p.data(), k3.data());
    for (int i = 0; i < 4; ++i) tmp[i] = x[i] + h * k3[i];
    plant->Derivatives(0.0, tmp.data(), u, p.data(), k4.data());
    for (int i = 0; i < 4; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    drift = std::max(drift, std::abs(PendulumEnergy(p, x.data()) - e0));
    r_min = std::min(r_min, x[1]);
    r_max = std::max(r_max, x[1]);
  }
  EXPECT_LE(drift, 1e-9 * std::abs(e0));
  EXPECT_GT(r_max - r_min, 0.1);  // the slider did move
}

TEST(PendulumSlidingMassTest, RestStatePutsTheSliderAtItsStaticEquilibrium) {
  const auto plant = MakePlant("pendulum_sliding_mass", {});
  const std::vector<double> x = plant->RestState({0.6});
  ASSERT_EQ(x.size(), 4u);
  EXPECT_DOUBLE_EQ(x[0], 0.6);
  std::vector<double> xdot(4);
  const double u[1] = {98.1 * 0.0 + (10.0 + 5.0 * x[1]) * 9.81 * std::sin(0.6)};
  plant->Derivatives(0.0, x.data(), u, plant->NominalParameters().data(), xdot.data());
  EXPECT_NEAR(xdot[2], 0.0, 1e-12);  // the input holds q1
  EXPECT_NEAR(xdot[3], 0.0, 1e-12);  // the slider is at rest: k (r - L0) = m_s g cos q1
}

}  // namespace
}  // namespace adaptune
