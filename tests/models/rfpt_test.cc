// RFPT controllers (models/rfpt.h) and the omni-wheel AGV plant (models/plant_models.h):
// closed-form fixed points and contraction factors, the direction of the tuning of A, the AGV's
// conservation laws and its inverse model, and bad input.
#include "models/rfpt.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "models/plant.h"
#include "models/plant_registry.h"
#include "models/regressors.h"
#include "models/rfpt_mimo.h"
#include "test_util.h"

namespace adaptune {
namespace {

using test::ThrowsInvalid;

constexpr double kTs = 1e-3;  // control period [s]

TEST(RfptDeformTest, TheSolutionIsAFixedPointAndMinusKIsTheFakeOne) {
  for (auto squash : {RfptOptions::Squash::kTanh, RfptOptions::Squash::kSigmoid}) {
    // f(r*) = target: G(r*) = r*.
    EXPECT_DOUBLE_EQ(RfptDeform(2.5, 7.0, 7.0, -4000.0, 1.0, 1e-4, squash), 2.5);
    // x = -K is a fixed point for any response.
    EXPECT_DOUBLE_EQ(RfptDeform(4000.0, 123.0, -55.0, -4000.0, 1.0, 1e-4, squash), 4000.0);
  }
  EXPECT_DOUBLE_EQ(RfptSigmoid(1.0), 0.5);
  EXPECT_DOUBLE_EQ(RfptSigmoid(-3.0), -0.75);
}

// A one-axis loop driven by hand: the "plant" answers the command Q with the acceleration
// Q / m_true over each cycle, the measured rate integrates it, and the trajectory follows the
// measured state so that e = e' = 0 and the desired acceleration is the nominal one.
struct SyntheticAxis {
  std::unique_ptr<Controller> ctrl;
  std::vector<double> xd, diag;
  double m_true = 2.0;
  double q = 0.0, qd = 0.0;
  // Runs one cycle with nominal acceleration qdd_n; returns the command.
  double Cycle(long k, double qdd_n) {
    const double q_d = q, qd_d = qd;
    double tau = 0.0;
    ctrl->Step({&q, &qd, &q_d, &qd_d, &qdd_n}, {k, k * kTs, kTs}, nullptr, xd.data(), &tau, nullptr,
               diag.data());
    qd += kTs * tau / m_true;  // the response over the cycle
    return tau;
  }
};

SyntheticAxis MakeAxis(double m_hat, double K, double A, bool tune) {
  RfptOptions o;
  o.model = "emps";  // Y a = M r + Fv qd + Fc sign(qd) + offset: only M is non-zero here
  o.model_parameters = {m_hat, 0.0, 0.0, 0.0};
  o.kinematic.Lambda = {10.0};
  o.K = K;
  o.B = 1.0;
  o.A = A;
  o.tune_A = tune;
  SyntheticAxis s;
  s.ctrl = MakeRfpt(o);
  s.xd = s.ctrl->InitialDiscreteState();
  s.diag.assign(s.ctrl->NumDiagnostics(), 0.0);
  return s;
}

// Index of a declared signal by name.
int Find(const ControllerSignalList& list, const std::string& name) {
  for (std::size_t i = 0; i < list.size(); ++i)
    if (list[i].name == name) return static_cast<int>(i);
  ADD_FAILURE() << "no signal " << name;
  return 0;
}

TEST(RfptSisoTest, ConvergesToTheTrueInverseWithTheClosedFormContractionFactor) {
  // f(r) = (m_hat / m_true) r = c r; fixed point r* = target / c; G'(r*) = 1 + A B (r* + K) c.
  const double m_hat = 1.0, m_true = 2.0, c = m_hat / m_true, K = -4000.0, A = 2e-4;
  const double target = 3.0;  // [m/s^2]
  SyntheticAxis s = MakeAxis(m_hat, K, A, false);
  s.m_true = m_true;
  double tau = 0.0;
  for (long k = 0; k < 200; ++k) tau = s.Cycle(k, target);
  const double r_star = target / c;
  const double g_prime = 1.0 + A * (r_star + K) * c;  // 0.6006
  ASSERT_GT(g_prime, 0.0);
  ASSERT_LT(g_prime, 1.0);
  const auto& st = s.ctrl->DiscreteStates();
  EXPECT_NEAR(s.xd[Find(st, "r_axis0")], r_star, 1e-9);
  EXPECT_NEAR(tau, m_true * target, 1e-9);  // the exerted force realises the target
  // The estimate from three successive inputs, before the differences vanish in round-off.
  SyntheticAxis s2 = MakeAxis(m_hat, K, A, false);
  s2.m_true = m_true;
  for (long k = 0; k < 12; ++k) s2.Cycle(k, target);
  EXPECT_NEAR(s2.diag[Find(s2.ctrl->Diagnostics(), "G_est_axis0")], g_prime, 1e-3);
  // The non-adaptive baseline realises only c * target.
  RfptOptions off;
  off.model = "emps";
  off.model_parameters = {m_hat, 0.0, 0.0, 0.0};
  off.kinematic.Lambda = {10.0};
  off.deformation = RfptOptions::Deformation::kOff;
  SyntheticAxis b;
  b.ctrl = MakeRfpt(off);
  b.xd = b.ctrl->InitialDiscreteState();
  b.diag.assign(b.ctrl->NumDiagnostics(), 0.0);
  b.m_true = m_true;
  for (long k = 0; k < 50; ++k) tau = b.Cycle(k, target);
  EXPECT_NEAR(tau / m_true, c * target, 1e-12);
}

TEST(RfptSisoTest, TuningGrowsATooSmallAAndShrinksATooLargeOne) {
  const double m_hat = 1.0, m_true = 2.0, K = -4000.0;
  for (const double A0 : {1e-6, 9e-4}) {
    // A0 = 1e-6: G' = 0.998 (eps ~ -0.002, sluggish); A0 = 9e-4: G' = -0.80 (eps ~ -1.8).
    SyntheticAxis s = MakeAxis(m_hat, K, A0, true);
    s.m_true = m_true;
    // A square-wave target: every step starts a transient whose successive differences shrink
    // by G' (a smoothly moving target would show its own drift instead).
    for (long k = 0; k < 3000; ++k) s.Cycle(k, (k / 50) % 2 == 0 ? 3.0 : 1.0);
    const double A = s.xd[Find(s.ctrl->DiscreteStates(), "A_axis0")];
    if (A0 < 1e-5)
      EXPECT_GT(A, 2.0 * A0);
    else
      EXPECT_LT(A, 0.9 * A0);
  }
}

TEST(RfptOptionsTest, BadValuesNameTheFieldAndTheRule) {
  RfptOptions o;
  o.model = "emps";
  o.model_parameters = {1.0, 0.0, 0.0, 0.0};
  o.kinematic.Lambda = {10.0};
  EXPECT_NO_THROW(MakeRfpt(o));
  RfptOptions bad = o;
  bad.B = 0.5;
  EXPECT_TRUE(ThrowsInvalid([&] { MakeRfpt(bad); }, {"controller.B = 0.5", "+1 or -1"}));
  bad = o;
  bad.kinematic.Lambda = {10.0, 5.0};
  EXPECT_TRUE(ThrowsInvalid([&] { MakeRfpt(bad); }, {"controller.kinematic.Lambda", "expected 1"}));
  bad = o;
  bad.model_parameters = {1.0};
  EXPECT_TRUE(ThrowsInvalid([&] { MakeRfpt(bad); }, {"controller.model_parameters", "expected 4"}));
  bad = o;
  bad.tune_wait_cycles = 2;
  EXPECT_TRUE(ThrowsInvalid([&] { MakeRfpt(bad); }, {"tune_wait_cycles = 2", ">= 3"}));
  bad = o;
  bad.model = "nope";
  EXPECT_TRUE(ThrowsInvalid([&] { MakeRfpt(bad); }, {"controller.model = 'nope'"}));
}

TEST(RfptControllerTest, IsADiscreteTimeLawWithDeclaredStates) {
  RfptOptions o;
  o.model = "agv_omni";
  o.model_parameters = {120.0, 96.0};
  o.kinematic.kind = KinematicBlockOptions::Kind::kPid;
  o.kinematic.P = {50, 50, 50};
  o.kinematic.D = {10, 10, 10};
  o.kinematic.I = {5, 5, 5};
  o.axis_names = {"x", "y", "q3"};
  o.axis_units = {"m", "m", "rad"};
  const auto c = MakeRfpt(o);
  EXPECT_EQ(c->Family(), "rfpt");
  EXPECT_TRUE(c->IsDiscreteTime());
  EXPECT_EQ(c->NumContinuousStates(), 0);
  EXPECT_EQ(c->NumDiscreteStates(), 1 + 3 * kRfptAxisStates);
  EXPECT_EQ(c->NumDiagnostics(), 3 * 4);
  EXPECT_EQ(c->DiscreteStates()[Find(c->DiscreteStates(), "r_q3")].unit, "rad/s^2");
  EXPECT_EQ(c->DiscreteStates()[Find(c->DiscreteStates(), "A_x")].unit, "s^2/m");
  const double q[3] = {0, 0, 0};
  double tau[3];
  EXPECT_THROW(c->Compute({q, q, q, q, q}, nullptr, tau, nullptr), std::logic_error);
}

// The sensitivity estimator's slope (rfpt.md §2.3): dG/dr of one deformation step on a plant
// whose response is f(r) = c r, against central differences of RfptDeform, for both squashing
// functions, at and away from the fixed point; at the fixed point it is 1 + B A (r + K) c.
TEST(RfptDeformSlopeTest, MatchesTheDerivativeOfTheDeformationStep) {
  const double K = -4000, B = 1, A = 1e-4, c = 0.8, target = 2.0;
  for (auto squash : {RfptOptions::Squash::kTanh, RfptOptions::Squash::kSigmoid}) {
    for (double r : {target / c, target / c + 300.0, -150.0}) {
      const double h = 1e-3;
      auto g = [&](double x) { return RfptDeform(x, c * x, target, K, B, A, squash); };
      const double numeric = (g(r + h) - g(r - h)) / (2 * h);
      EXPECT_NEAR(RfptDeformSlope(r, c * r, target, K, B, A, squash, c), numeric, 1e-7) << r;
    }
  }
  const double r_star = target / c;
  EXPECT_NEAR(RfptDeformSlope(r_star, target, target, K, B, A, RfptOptions::Squash::kTanh, c),
              1.0 + B * A * (r_star + K) * c, 1e-15);
}

// --- the MIMO FPT/SVD controller ---------------------------------------------------------------

constexpr double kNewtonTol = 1e-9;  // realised vs desired acceleration after one step [rad/s^2]

// At a grid node, with the interpolation concentrated on it (large gamma), no filter, a tiny K
// (alpha = alpha_max = 1) and a plant whose response is exactly the approximate model's
// f(r) = M^(q)^-1 (M_r r - g^(q)), the Newton step W = J^-1 reaches the desired acceleration in
// one cycle: r1 = r0 + J^-1 (qdd_Des - f(r0)) gives f(r1) = qdd_Des.
TEST(RfptMimoTest, TheNewtonStepSolvesALinearResponseInOneCycle) {
  using R = CartTwoPendulumsRegressor;
  RfptMimoOptions o;
  o.model = R::Name();
  o.model_parameters = {15.552, 8.64, 84.7584, 10.24, 6.4, 62.784, 22.8};
  o.kinematic.Lambda = {15, 15, 15};
  o.K = 1e-9;
  o.gamma = 50.0;
  o.beta = 0.0;
  o.C_cut = 1e-3;  // no singular value is cut at this node
  const auto c = MakeRfptMimo(o);
  const double q[3] = {M_PI / 2, -M_PI / 2, 0.3};  // grid node (pi/2, -pi/2); q3 is symmetric
  using Mat = Eigen::Matrix3d;
  using Vec = Eigen::Vector3d;
  auto model_force = [&](const Vec& acc) {
    const double zero[3] = {0, 0, 0};
    double Y[21];
    R::Compute(q, zero, zero, acc.data(), Y);
    Vec f;
    for (int i = 0; i < 3; ++i) {
      f[i] = 0;
      for (int j = 0; j < 7; ++j) f[i] += Y[i * 7 + j] * o.model_parameters[j];
    }
    return f;
  };
  const Vec g = model_force(Vec::Zero());
  Mat M;
  for (int j = 0; j < 3; ++j) M.col(j) = model_force(Vec::Unit(j)) - g;
  std::vector<double> xd = c->InitialDiscreteState(), diag(c->NumDiagnostics(), 0.0);
  double qd[3] = {0, 0, 0};
  const double target[3] = {2.0, -1.0, 0.5};  // qdd_Des = qdd_N (e = e' = 0) [rad/s^2, m/s^2]
  Vec response = Vec::Zero();
  double alpha_at_1 = 0.0;
  for (long k = 0; k < 3; ++k) {
    const double qd_d[3] = {qd[0], qd[1], qd[2]};
    double tau[3];
    c->Step({q, qd, q, qd_d, target}, {k, k * kTs, kTs}, nullptr, xd.data(), tau, nullptr,
            diag.data());
    response = M.lu().solve(Vec(tau[0], tau[1], tau[2]) - g);
    for (int i = 0; i < 3; ++i) qd[i] += kTs * response[i];
    if (k == 1) alpha_at_1 = diag[0];
    if (k == 0) {
      EXPECT_GT((response - Vec(target[0], target[1], target[2])).norm(), 0.1);
    } else {
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(response[i], target[i], kNewtonTol) << k << " " << i;
    }
  }
  EXPECT_NEAR(alpha_at_1, 1.0, 1e-12);  // alpha = alpha_max tanh(|miss| / K) = 1
}

TEST(RfptMimoTest, BadGridAndFilterValuesNameTheField) {
  RfptMimoOptions o;
  o.model = "cart_two_pendulums";
  o.model_parameters = NominalValues(CartTwoPendulumsRegressor::Parameters());
  o.kinematic.Lambda = {15, 15, 15};
  EXPECT_NO_THROW(MakeRfptMimo(o));
  RfptMimoOptions bad = o;
  bad.beta = 1.0;
  EXPECT_TRUE(ThrowsInvalid([&] { MakeRfptMimo(bad); }, {"controller.beta = 1", "[0, 1)"}));
  bad = o;
  bad.grid_axes = {0, 0};
  EXPECT_TRUE(ThrowsInvalid([&] { MakeRfptMimo(bad); }, {"controller.grid.axes"}));
  bad = o;
  bad.C_cut = 0.0;
  EXPECT_TRUE(ThrowsInvalid([&] { MakeRfptMimo(bad); }, {"controller.C_cut = 0", "> 0"}));
}

// --- the omni-wheel AGV ----------------------------------------------------------------------

constexpr double kConservedRelTol = 1e-9;  // relative drift over 2 s of RK4 at 0.1 ms [-]

TEST(AgvOmniTest, FreeMotionConservesLinearMomentumAndEnergy) {
  const auto plant = MakePlant("agv_omni", {});
  ASSERT_EQ(plant->NumStates(), 10);
  std::vector<double> p = plant->NominalParameters();
  p[8] = 0.0;  // mub: no friction on the burden, so nothing external acts with u = 0
  const double m = p[0], Th = p[1], cx = p[3], cy = p[4], mb = p[5], k = p[6], L0 = p[7], R = p[2];
  auto S_dot = [&](const std::vector<double>& x) {  // actual mass-centre velocity
    const double c3 = std::cos(x[2]), s3 = std::sin(x[2]);
    const double rcx = c3 * cx - s3 * cy, rcy = s3 * cx + c3 * cy;
    return std::array<double, 2>{x[5] - x[7] * rcy, x[6] + x[7] * rcx};
  };
  auto momentum = [&](const std::vector<double>& x) {
    const auto v = S_dot(x);
    return std::array<double, 2>{m * v[0] + mb * x[8], m * v[1] + mb * x[9]};
  };
  auto energy = [&](const std::vector<double>& x) {
    const auto v = S_dot(x);
    const double th = x[2] + 4.0 * M_PI / 3.0;
    const double dx = x[3] - x[0] - R * std::cos(th), dy = x[4] - x[1] - R * std::sin(th);
    const double l = std::hypot(dx, dy);
    return 0.5 * m * (v[0] * v[0] + v[1] * v[1]) + 0.5 * Th * x[7] * x[7] +
           0.5 * mb * (x[8] * x[8] + x[9] * x[9]) + 0.5 * k * (l - L0) * (l - L0);
  };
  std::vector<double> x = {0.3, -0.2, 0.4, -1.0, -2.3, 0.5, -0.3, 0.8, 0.1, -0.4};
  const auto p0 = momentum(x);
  const double e0 = energy(x);
  const double u[3] = {0, 0, 0};
  const double h = 1e-4;
  std::vector<double> k1(10), k2(10), k3(10), k4(10), tmp(10);
  double drift_p = 0, drift_e = 0;
  for (int step = 0; step < 20000; ++step) {
    plant->Derivatives(0.0, x.data(), u, p.data(), k1.data());
    for (int i = 0; i < 10; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
    plant->Derivatives(0.0, tmp.data(), u, p.data(), k2.data());
    for (int i = 0; i < 10; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
    plant->Derivatives(0.0, tmp.data(), u, p.data(), k3.data());
    for (int i = 0; i < 10; ++i) tmp[i] = x[i] + h * k3[i];
    plant->Derivatives(0.0, tmp.data(), u, p.data(), k4.data());
    for (int i = 0; i < 10; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    const auto pm = momentum(x);
    drift_p = std::max(drift_p, std::hypot(pm[0] - p0[0], pm[1] - p0[1]));
    drift_e = std::max(drift_e, std::abs(energy(x) - e0));
  }
  EXPECT_LE(drift_p, kConservedRelTol * std::hypot(p0[0], p0[1]));
  EXPECT_LE(drift_e, kConservedRelTol * e0);
  EXPECT_GT(std::abs(x[2] - 0.4), 0.5);  // it did rotate
}

TEST(AgvOmniTest, TheInverseModelRealisesTheDesiredAccelerationsOfTheSymmetricModel) {
  // Plant = the controller's model: symmetric (c = 0), m = m_hat, Theta = Theta_hat, no burden.
  const auto plant = MakePlant("agv_omni", {});
  std::vector<double> p = plant->NominalParameters();
  p[0] = 120.0;
  p[1] = 96.0;
  p[3] = p[4] = 0.0;
  p[6] = 0.0;  // kb = 0: the burden is detached
  const double a[2] = {120.0, 96.0};
  const double q[5] = {0.2, -0.1, 0.7, -3.0, 1.0}, qd[5] = {0.3, 0.1, -0.4, 0, 0};
  const double acc[3] = {0.8, -1.3, 2.1};  // desired x'', y'' [m/s^2], q3'' [rad/s^2]
  double Y[6], F[3];
  AgvOmniRegressor::Compute(q, qd, qd, acc, Y);
  for (int i = 0; i < 3; ++i) F[i] = Y[2 * i] * a[0] + Y[2 * i + 1] * a[1];
  std::vector<double> x(q, q + 5), xdot(10);
  x.insert(x.end(), qd, qd + 5);
  plant->Derivatives(0.0, x.data(), F, p.data(), xdot.data());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(xdot[5 + i], acc[i], 1e-12) << i;
}

TEST(AgvOmniTest, RestStatePutsTheBurdenUnstretchedOutsideWheelC) {
  const auto plant = MakePlant("agv_omni", {});
  const std::vector<double> x = plant->RestState({0.5, -0.5, 0.3});
  const std::vector<double> p = plant->NominalParameters();
  std::vector<double> xdot(10);
  const double u[3] = {0, 0, 0};
  plant->Derivatives(0.0, x.data(), u, p.data(), xdot.data());
  for (int i = 5; i < 10; ++i) EXPECT_NEAR(xdot[i], 0.0, 1e-12) << plant->StateNames()[i];
}

}  // namespace
}  // namespace adaptune
