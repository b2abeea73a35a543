// Plant models: autodiff (ceres::Jet) through MechanicalPlant<Model>::DerivativesT and one RK4
// step against central differences, energy conservation of the frictionless RT-robot, the
// flexible XY-table's mass matrix, outputs and feedback weighting (4.10)-(4.11), parameter
// layout, and bad input to MakePlant.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/mechanical_plant.h"
#include "models/plant.h"
#include "models/plant_models.h"
#include "models/plant_registry.h"
#include "tests/models/test_util.h"

namespace adaptune {
namespace {

using test::ThrowsInvalid;

std::vector<std::string> Names(const ParameterList& list) {
  std::vector<std::string> v;
  for (const auto& p : list) v.push_back(p.name);
  return v;
}

// ---------------------------------------------------------------------------------------------
// 1. Autodiff through plant + one RK4 step vs central differences.

constexpr double kRk4StepS = 1e-3;          // RK4 step h [s]
constexpr double kJacobianRelTol = 1e-6;    // relative agreement of autodiff and central diff [-]
constexpr double kJacobianFloorRel = 1e-8;  // noise floor, relative to the largest entry [-]
constexpr double kValueRelTol = 1e-13;      // Jet value part vs the double path [-]
constexpr double kFdRelStep = 3e-3;         // central-difference step relative to |value| [-]
constexpr int kMaxJetDims = 32;             // >= states and >= parameters of every plant
using Jet = ceres::Jet<double, kMaxJetDims>;

// The increment x(t+h) - x(t) of one classic RK4 step of xdot = f(x, u, p) with u held, for any
// scalar T. Differentiating the increment (not x(t+h)) keeps the central differences free of the
// cancellation against x(t).
template <class PlantT, typename T>
std::vector<T> Rk4Increment(const PlantT& plant, const std::vector<T>& x, const std::vector<T>& u,
                            const std::vector<T>& p, double h) {
  const int n = plant.NumStates();
  std::vector<T> k1(n), k2(n), k3(n), k4(n), tmp(n), out(n);
  const T t0(0.0);
  plant.DerivativesT(t0, x.data(), u.data(), p.data(), k1.data());
  for (int i = 0; i < n; ++i) tmp[i] = x[i] + T(0.5 * h) * k1[i];
  plant.DerivativesT(t0, tmp.data(), u.data(), p.data(), k2.data());
  for (int i = 0; i < n; ++i) tmp[i] = x[i] + T(0.5 * h) * k2[i];
  plant.DerivativesT(t0, tmp.data(), u.data(), p.data(), k3.data());
  for (int i = 0; i < n; ++i) tmp[i] = x[i] + T(h) * k3[i];
  plant.DerivativesT(t0, tmp.data(), u.data(), p.data(), k4.data());
  for (int i = 0; i < n; ++i)
    out[i] = T(h / 6.0) * (k1[i] + T(2.0) * k2[i] + T(2.0) * k3[i] + k4[i]);
  return out;
}

// A non-equilibrium test point per plant: positions, velocities (away from zero so that exact
// sign() friction stays on one branch during the step), commands.
struct TestPoint {
  std::vector<double> q, qd, u;
  // Noise floor of the comparison relative to the largest entry [-] (kJacobianFloorRel); the AGV
  // couples its burden to the cart through positions only, so those cross entries are O(h^3)
  // (about 1e-9, 1e-8 of the largest), where central differences are good to only ~1e-5.
  double floor_rel = kJacobianFloorRel;
};
TestPoint PointFor(const std::string& plant) {
  static const std::map<std::string, TestPoint> points = {
      {"rt_robot", {{0.5, 0.3}, {0.4, -0.7}, {10.0, 5.0}}},
      {"xy_table_flexible", {{12.0, 11.8, 40.0}, {5.0, 4.5, -3.0}, {0.05, 0.01}}},
      {"xy_table", {{0.3, 0.2}, {0.5, -0.4}, {30.0, -5.0}}},
      {"xy_table_rig", {{0.3, 0.2999, 0.2, 0.2001}, {0.5, 0.45, -0.4, -0.38}, {40.0, -10.0}}},
      {"emps", {{0.1}, {0.05}, {40.0}}},
      {"cart_two_pendulums", {{0.8, 2.1, 0.5}, {0.6, -0.9, 0.7}, {200.0, -150.0, 100.0}}},
      {"cart_two_pendulums_underactuated",
       {{0.8, 2.1, 0.5}, {0.6, -0.9, 0.7}, {200.0, -150.0, 100.0}}},
      {"agv_omni",
       {{0.3, -0.2, 0.4, -1.0, -2.3}, {0.5, -0.3, 3.0, 0.1, -0.4}, {100.0, -50.0, 80.0}, 1e-7}},
      {"pendulum_sliding_mass", {{0.7, 0.62}, {1.2, -0.3}, {60.0}}},
      {"cart_beam_hamper", {{0.4, -1.2, 0.3}, {0.7, -1.1, 0.5}, {600.0, 150.0, -80.0}}},
  };
  return points.at(plant);
}

struct JacobianCase {
  std::string label;
  std::string plant;
  PlantOptions options;  // empty = defaults
};

std::ostream& operator<<(std::ostream& os, const JacobianCase& c) { return os << c.label; }

std::vector<JacobianCase> JacobianCases() {
  std::vector<JacobianCase> cases;
  for (const auto& name : PlantNames()) {
    // Defaults: exact sign() (derivative 0 away from v = 0), LuGre on the cart, motor lag on the
    // RT-robot's M.
    cases.push_back({name + "_defaults", name, {}});
    // Smoothed sign: tanh(v / width) contributes to the derivative.
    PlantOptions smooth = DefaultPlantOptions(name);
    for (auto& f : smooth.friction) f.smooth_sign_width = 0.3;
    cases.push_back({name + "_smooth_sign", name, smooth});
  }
  {
    // Every friction kind and the harmonic ripple, with lags on both inputs.
    PlantOptions o = DefaultPlantOptions("xy_table");
    FrictionSpec stribeck;
    stribeck.kind = FrictionKind::kStribeck;
    stribeck.shape = StribeckShape::kGaussian;
    stribeck.Fc = 40.0;
    stribeck.Fs = 15.0;
    stribeck.vs = 0.2;
    stribeck.Fv = 8.0;
    stribeck.harmonic = true;
    stribeck.Fh = 6.0;
    stribeck.harmonic_period = 0.2;
    stribeck.harmonic_phase = 0.4;
    stribeck.smooth_sign_width = 0.1;
    FrictionSpec asym;
    asym.kind = FrictionKind::kAsymmetric;
    asym.Fc = 12.0;
    asym.Fv = 3.0;
    asym.Fc_neg = 9.0;
    asym.Fv_neg = 4.0;
    asym.smooth_sign_width = 0.5;
    o.friction = {stribeck, asym};
    ActuatorSpec lag;
    lag.lag = true;
    lag.omega_rad_s = 60.0;
    lag.zeta = 0.5;
    o.actuators = {lag, lag};
    cases.push_back({"xy_table_stribeck_asym_lags", "xy_table", o});
  }
  {
    // LuGre with the Gaussian Stribeck curve on the RT-robot's r.
    PlantOptions o = DefaultPlantOptions("rt_robot");
    FrictionSpec lugre;
    lugre.kind = FrictionKind::kLuGre;
    lugre.shape = StribeckShape::kGaussian;
    lugre.sigma0 = 50.0;
    lugre.sigma1 = 20.0;
    lugre.Fv = 5.0;
    lugre.Fc = 20.0;
    lugre.Fs = 10.0;
    lugre.vs = 0.3;
    o.friction = {lugre, FrictionSpec{}};
    cases.push_back({"rt_robot_lugre_gaussian", "rt_robot", o});
  }
  return cases;
}

class PlantJacobianTest : public testing::TestWithParam<JacobianCase> {};

// Normalised difference |a - b| / max(|a|, |b|, floor).
double RelDiff(double a, double b, double floor) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), floor});
}

// Central difference of the vector function f at v with step h, Richardson-extrapolated
// ((4 D(h/2) - D(h)) / 3, error O(h^4)) so that a moderate step keeps rounding noise small.
template <class F>
std::vector<double> CentralDifference(const F& f, double v, double h) {
  auto diff = [&](double step) {
    const std::vector<double> fp = f(v + step), fm = f(v - step);
    std::vector<double> d(fp.size());
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = (fp[i] - fm[i]) / (2.0 * step);
    return d;
  };
  const std::vector<double> d1 = diff(h), d2 = diff(0.5 * h);
  std::vector<double> d(d1.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = (4.0 * d2[i] - d1[i]) / 3.0;
  return d;
}

template <class PlantT>
void CheckRk4Jacobians(const PlantT& plant, const TestPoint& pt) {
  const int n = plant.NumDof(), nx = plant.NumStates(), np = plant.NumParams();
  const int nu = plant.NumInputs();
  ASSERT_LE(nx, kMaxJetDims);
  ASSERT_LE(np, kMaxJetDims);
  ASSERT_EQ(static_cast<int>(pt.q.size()), n);
  ASSERT_EQ(static_cast<int>(pt.u.size()), nu);

  std::vector<double> x(nx, 0.0);
  for (int j = 0; j < n; ++j) {
    x[j] = pt.q[j];
    x[n + j] = pt.qd[j];
  }
  for (int i = 0; i < nu; ++i) {
    const int so = plant.LagStateOffset(i);
    if (so < 0) continue;
    x[so] = 0.8 * pt.u[i];      // applied input (lags behind the command)
    x[so + 1] = 3.0 * pt.u[i];  // its rate
  }
  for (int j = 0; j < n; ++j) {
    const int zo = plant.LuGreStateOffset(j);
    if (zo >= 0) x[zo] = (j % 2 ? -1.0 : 1.0) * (0.2 + 0.1 * j);  // bristle deflection
  }
  std::vector<double> p = plant.NominalParameters();
  const std::vector<double> u = pt.u;
  const std::vector<double> dx = Rk4Increment(plant, x, u, p, kRk4StepS);
  // Precondition: no velocity reaches zero (friction branches fixed over the step).
  for (int j = 0; j < n; ++j) {
    ASSERT_GT((x[n + j] + dx[n + j]) * x[n + j], 0.0) << "velocity " << j << " changed sign";
  }

  auto to_jets = [](const std::vector<double>& v, bool seed) {
    std::vector<Jet> j(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) j[i] = seed ? Jet(v[i], i) : Jet(v[i]);
    return j;
  };
  const std::vector<Jet> ju = to_jets(u, false);

  // Compares autodiff `ad` and central differences `fd` of the increment entry by entry, relative
  // to the entry; the floor (kJacobianFloorRel of the largest entry) absorbs the rounding noise
  // of the differences in entries that are (nearly) zero.
  auto compare = [&](const Eigen::MatrixXd& ad, const Eigen::MatrixXd& fd,
                     const std::vector<std::string>& wrt) {
    const double floor = pt.floor_rel * ad.cwiseAbs().maxCoeff();
    int strict = 0;  // entries compared purely relatively
    for (int i = 0; i < ad.rows(); ++i)
      for (int k = 0; k < ad.cols(); ++k) strict += std::abs(ad(i, k)) > floor;
    EXPECT_GT(strict, 0);
    for (int i = 0; i < ad.rows(); ++i)
      for (int k = 0; k < ad.cols(); ++k)
        EXPECT_LE(RelDiff(ad(i, k), fd(i, k), floor), kJacobianRelTol)
            << "d " << plant.StateNames()[i] << "(t+h) / d " << wrt[k] << ": autodiff " << ad(i, k)
            << ", central difference " << fd(i, k);
  };

  // d x(t+h) / d x(t) = I + d increment / d x(t).
  {
    const std::vector<Jet> out =
        Rk4Increment(plant, to_jets(x, true), ju, to_jets(p, false), kRk4StepS);
    Eigen::MatrixXd ad(nx, nx), fd(nx, nx);
    for (int i = 0; i < nx; ++i) {
      EXPECT_NEAR(out[i].a, dx[i], kValueRelTol * std::max(1.0, std::abs(dx[i]))) << i;
      for (int k = 0; k < nx; ++k) ad(i, k) = out[i].v[k];
    }
    for (int k = 0; k < nx; ++k) {
      const double h = kFdRelStep * std::max(std::abs(x[k]), 1e-2);
      const auto d = CentralDifference(
          [&](double v) {
            std::vector<double> xv = x;
            xv[k] = v;
            return Rk4Increment(plant, xv, u, p, kRk4StepS);
          },
          x[k], h);
      for (int i = 0; i < nx; ++i) fd(i, k) = d[i];
    }
    std::vector<std::string> wrt;
    for (const auto& s : plant.StateNames()) wrt.push_back(s + "(t)");
    compare(ad, fd, wrt);
    // The step couples states (the Jacobian is not the identity plus trivial h terms only).
    EXPECT_GT(ad.cwiseAbs().maxCoeff(), 1e-4);
  }
  // d x(t+h) / d p = d increment / d p.
  {
    const std::vector<Jet> out =
        Rk4Increment(plant, to_jets(x, false), ju, to_jets(p, true), kRk4StepS);
    Eigen::MatrixXd ad(nx, np), fd(nx, np);
    for (int i = 0; i < nx; ++i)
      for (int k = 0; k < np; ++k) ad(i, k) = out[i].v[k];
    for (int k = 0; k < np; ++k) {
      const double h = kFdRelStep * std::max(std::abs(p[k]), 1e-3);
      const auto d = CentralDifference(
          [&](double v) {
            std::vector<double> pv = p;
            pv[k] = v;
            return Rk4Increment(plant, x, u, pv, kRk4StepS);
          },
          p[k], h);
      for (int i = 0; i < nx; ++i) fd(i, k) = d[i];
    }
    // Columns have different units: compare sensitivities to a relative parameter change.
    for (int k = 0; k < np; ++k) {
      const double scale = std::max(std::abs(p[k]), 1e-3);
      ad.col(k) *= scale;
      fd.col(k) *= scale;
    }
    compare(ad, fd, Names(plant.Parameters()));
    // Every parameter influences the step (no parameter silently ignored by the Jet path).
    for (int k = 0; k < np; ++k)
      EXPECT_GT(ad.col(k).cwiseAbs().maxCoeff(), 0.0) << plant.Parameters()[k].name;
  }
}

TEST_P(PlantJacobianTest, Rk4StepJacobianMatchesCentralDifferencesRelTol1em6) {
  const JacobianCase& c = GetParam();
  const auto plant = MakePlant(c.plant, c.options);
  VisitPlant(*plant, [&](const auto& concrete) { CheckRk4Jacobians(concrete, PointFor(c.plant)); });
}

INSTANTIATE_TEST_SUITE_P(AllPlants, PlantJacobianTest, testing::ValuesIn(JacobianCases()),
                         [](const testing::TestParamInfo<JacobianCase>& info) {
                           return info.param.label;
                         });

TEST(PlantJacobianCoverageTest, EveryRegisteredPlantHasATestPoint) {
  for (const auto& name : PlantNames()) {
    EXPECT_NO_THROW(PointFor(name)) << name;
    const auto plant = MakePlant(name, {});
    EXPECT_EQ(plant->Name(), name);
    const TestPoint pt = PointFor(name);
    EXPECT_EQ(static_cast<int>(pt.q.size()), plant->NumDof()) << name;
    EXPECT_EQ(static_cast<int>(pt.u.size()), plant->NumInputs()) << name;
  }
}

// ---------------------------------------------------------------------------------------------
// 2. Energy conservation: frictionless RT-robot without motor lag, zero input.

constexpr double kEnergyRelTol = 1e-9;    // relative drift of the kinetic energy [-]
constexpr double kMomentumRelTol = 1e-9;  // relative drift of the angular momentum [-]

TEST(RtRobotEnergyTest, FrictionlessZeroInputConservesKineticEnergyOver2sRk4h1em4) {
  PlantOptions o;
  o.friction = {FrictionSpec{}, FrictionSpec{}};
  o.actuators = {ActuatorSpec{}, ActuatorSpec{}};
  const auto plant = MakePlant("rt_robot", o);
  ASSERT_EQ(plant->NumStates(), 4);
  ASSERT_EQ(plant->NumParams(), 3);
  const std::vector<double> p = plant->NominalParameters();
  const double P1 = p[0], P2 = p[1], P3 = p[2];
  auto inertia = [&](double r) { return P3 - 2.0 * P2 * r + P1 * r * r; };
  auto energy = [&](const std::vector<double>& x) {  // [J]
    return 0.5 * (P1 * x[2] * x[2] + inertia(x[0]) * x[3] * x[3]);
  };
  auto momentum = [&](const std::vector<double>& x) {  // angular momentum [kg m^2/s]
    return inertia(x[0]) * x[3];
  };

  std::vector<double> x = {0.5, 0.0, 0.3, 1.0};  // r [m], phi [rad], r' [m/s], phi' [rad/s]
  const double e0 = energy(x), l0 = momentum(x);
  const double u[2] = {0.0, 0.0};
  const double h = 1e-4;
  std::vector<double> k1(4), k2(4), k3(4), k4(4), tmp(4);
  double max_drift = 0.0, max_momentum_drift = 0.0;
  for (int step = 0; step < 20000; ++step) {
    plant->Derivatives(0.0, x.data(), u, p.data(), k1.data());
    for (int i = 0; i < 4; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
    plant->Derivatives(0.0, tmp.data(), u, p.data(), k2.data());
    for (int i = 0; i < 4; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
    plant->Derivatives(0.0, tmp.data(), u, p.data(), k3.data());
    for (int i = 0; i < 4; ++i) tmp[i] = x[i] + h * k3[i];
    plant->Derivatives(0.0, tmp.data(), u, p.data(), k4.data());
    for (int i = 0; i < 4; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    max_drift = std::max(max_drift, std::abs(energy(x) - e0));
    max_momentum_drift = std::max(max_momentum_drift, std::abs(momentum(x) - l0));
  }
  EXPECT_LE(max_drift, kEnergyRelTol * e0) << "E0 = " << e0 << " J";
  EXPECT_LE(max_momentum_drift, kMomentumRelTol * std::abs(l0));
  // The motion is not trivial: r moved outwards and energy went from phi' into r'.
  EXPECT_GT(x[0], 0.6);
  EXPECT_GT(std::abs(0.5 * P1 * x[2] * x[2] - 0.5 * P1 * 0.09), 0.1 * e0);
}

// ---------------------------------------------------------------------------------------------
// 5. Flexible XY-table (C.1), outputs and feedback weighting (4.10)-(4.11).

using Flex = XyTableFlexibleModel;
constexpr double kMassRelTol = 1e-12;  // [-], symmetric entries and reduced P1
constexpr double kOutputTolM = 1e-15;  // end-effector output [m]

TEST(XyTableFlexibleTest, MassMatrixSymmetricPositiveDefiniteForYFrom0To1m) {
  const std::vector<double> p = NominalValues(Flex::Parameters());
  // Reduced model (4.1): P1 = J1 + (m1 + m2 + me + my) r_x^2 = 2.34e-3 kg m^2.
  const double reduced_p1 = 2.34e-3;
  int points = 0;
  for (int iy = 0; iy <= 20; ++iy) {
    const double y = iy / 20.0;                   // [m]
    for (double deflection : {-0.5, 0.0, 0.3}) {  // phi1 - phi2 [rad]
      const double q[3] = {20.0 + deflection, 20.0, y / Flex::kRy};
      const double qd[3] = {1.0, -2.0, 3.0};
      Eigen::Matrix3d M;
      Eigen::Vector3d h;
      Flex::Dynamics(q, qd, p.data(), &M, &h);
      EXPECT_LE((M - M.transpose()).cwiseAbs().maxCoeff(), kMassRelTol * M.cwiseAbs().maxCoeff())
          << "y = " << y;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << "y = " << y << ", deflection " << deflection;
      Eigen::LLT<Eigen::Matrix3d> llt(M);
      EXPECT_EQ(llt.info(), Eigen::Success) << "y = " << y;
      // Rigid x motion (phi1' = phi2' = 1) carries all x masses, whatever the y position.
      const Eigen::Vector3d rigid_x(1.0, 1.0, 0.0);
      EXPECT_NEAR(rigid_x.dot(M * rigid_x), reduced_p1, kMassRelTol * reduced_p1) << "y = " << y;
      // The y motor sees J3 + me r_y^2 = 2.80e-4 kg m^2 (reduced P2).
      EXPECT_NEAR(M(2, 2), 2.80e-4, kMassRelTol * 2.8e-4);
      // The coupling M23 vanishes without spring deflection.
      if (deflection == 0.0) {
        EXPECT_EQ(M(1, 2), 0.0);
      }
      ++points;
    }
  }
  EXPECT_EQ(points, 63);
}

TEST(XyTableFlexibleTest, MassMatrixAndForcesMatchPrintedC1AtAPoint) {
  // slotine-li.md §2, (C.1) with b = l = 1 m, r_x = r_y = 0.01 m and the nominal masses.
  const double m1 = 3.8, m2 = 3.8, me = 2.3, my = 8.5, J1 = 5e-4, J3 = 5e-5, k = 0.2;
  const double b = 1.0, lam = 1.0, rx = 0.01, ry = 0.01;
  const double q[3] = {30.5, 30.0, 40.0}, qd[3] = {2.0, -1.0, 3.0};
  const double rho = q[2] * ry / b, rx2 = rx * rx, g = ry * rx2 / (b * b);
  Eigen::Matrix3d expected_M;
  expected_M(0, 0) = J1 + (m1 + my * lam * lam / 3 + me * rho * rho) * rx2;
  expected_M(0, 1) = (my * lam / 2 - my * lam * lam / 3 + me * rho - me * rho * rho) * rx2;
  expected_M(1, 1) =
      (m2 + my - my * lam + my * lam * lam / 3 + me - 2 * me * rho + me * rho * rho) * rx2;
  expected_M(1, 2) = me * (q[0] - q[1]) * (ry / b) * rx2;
  expected_M(2, 2) = J3 + me * ry * ry;
  expected_M(0, 2) = 0.0;
  expected_M(1, 0) = expected_M(0, 1);
  expected_M(2, 0) = 0.0;
  expected_M(2, 1) = expected_M(1, 2);
  const double dphi = qd[0] - qd[1], defl = q[0] - q[1];
  const Eigen::Vector3d expected_h(2 * me * (q[2] * ry) * g * dphi * qd[2] + k * defl,
                                   2 * me * (b - q[2] * ry) * g * dphi * qd[2] - k * defl,
                                   -me * (q[2] * ry) * g * dphi * dphi);
  const std::vector<double> p = NominalValues(Flex::Parameters());
  Eigen::Matrix3d M;
  Eigen::Vector3d h;
  Flex::Dynamics(q, qd, p.data(), &M, &h);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(M(i, j), expected_M(i, j), kMassRelTol * expected_M.cwiseAbs().maxCoeff())
          << "M(" << i << "," << j << ")";
    EXPECT_NEAR(h[i], expected_h[i], 1e-14) << "h" << i;
  }
  EXPECT_GT(std::abs(M(1, 2)), 1e-6);  // the coupling is present at this deflection
}

TEST(XyTableFlexibleTest, EndEffectorOutputIsRxTimesPhi2PlusRhoDeflection) {
  const auto plant = MakePlant("xy_table_flexible", {});
  ASSERT_EQ(plant->NumOutputs(), 4);
  EXPECT_EQ(plant->Outputs()[1].name, "x_ee");
  const std::vector<double> p = plant->NominalParameters();
  for (const auto& q : std::vector<std::vector<double>>{
           {10.0, 9.0, 0.0}, {10.0, 9.0, 100.0}, {30.0, 31.5, 40.0}, {-5.0, -4.0, 75.0}}) {
    std::vector<double> x(plant->NumStates(), 0.0);
    std::copy(q.begin(), q.end(), x.begin());
    std::vector<double> y(4);
    plant->EvalOutputs(x.data(), p.data(), y.data());
    const double rho = q[2] * 0.01 / 1.0;                                 // phi3 r_y / b
    EXPECT_NEAR(y[0], 0.01 * q[0], kOutputTolM);                          // x_motor
    EXPECT_NEAR(y[1], 0.01 * (q[1] + rho * (q[0] - q[1])), kOutputTolM);  // x_ee
    EXPECT_NEAR(y[2], 0.01 * q[2], kOutputTolM);                          // y
    EXPECT_NEAR(y[3], 0.01 * q[1], kOutputTolM);                          // x_slide2
  }
  // At y = b the end effector is over slide 1, at y = 0 over slide 2.
  std::vector<double> x(plant->NumStates(), 0.0), y(4);
  x[0] = 10.0;
  x[1] = 9.0;
  x[2] = 100.0;
  plant->EvalOutputs(x.data(), p.data(), y.data());
  EXPECT_NEAR(y[1], 0.10, kOutputTolM);
  x[2] = 0.0;
  plant->EvalOutputs(x.data(), p.data(), y.data());
  EXPECT_NEAR(y[1], 0.09, kOutputTolM);
}

TEST(XyTableFlexibleTest, MotorOnlyFeedbackIsPhi1) {
  const auto plant = MakePlant("xy_table_flexible", {});
  const double q[3] = {12.0, 11.5, 60.0}, qd[3] = {2.0, -1.0, 7.0};
  double qc[2], qcd[2];
  plant->Feedback(q, qd, FeedbackOptions{1.0, 0.0}, qc, qcd);
  EXPECT_EQ(qc[0], 12.0);
  EXPECT_EQ(qcd[0], 2.0);
  EXPECT_EQ(qc[1], 60.0);
  EXPECT_EQ(qcd[1], 7.0);
  // 40 % motor / 60 % end effector: the weighted mean (4.10).
  plant->Feedback(q, qd, FeedbackOptions{0.4, 0.6}, qc, qcd);
  const double phi1e = 11.5 + 0.6 * 0.5;
  EXPECT_NEAR(qc[0], 0.4 * 12.0 + 0.6 * phi1e, 1e-13);
  EXPECT_EQ(qc[1], 60.0);
  // Weights need not sum to 1: (2, 3) is the same as (0.4, 0.6).
  double qc2[2], qcd2[2];
  plant->Feedback(q, qd, FeedbackOptions{2.0, 3.0}, qc2, qcd2);
  EXPECT_NEAR(qc2[0], qc[0], 1e-13);
  EXPECT_NEAR(qcd2[0], qcd[0], 1e-13);
}

constexpr double kRateTolRadS = 1e-6;  // finite-difference rate vs reported rate [rad/s]

TEST(XyTableFlexibleTest, EndEffectorFeedbackRateIsTimeDerivativeAlongTrajectory) {
  // Without Coulomb friction the trajectory is smooth (no acceleration jumps at v = 0), so
  // central differences of phi1e are accurate to O(dt^2).
  PlantOptions o = DefaultPlantOptions("xy_table_flexible");
  o.friction.assign(3, FrictionSpec{});
  const auto plant = MakePlant("xy_table_flexible", o);
  const std::vector<double> p = plant->NominalParameters();
  const FeedbackOptions ee{0.0, 1.0};
  // Start with spring deflection and y moving, so rho' (phi1 - phi2) matters.
  std::vector<double> x = {20.0, 19.7, 30.0, 3.0, 1.0, 25.0};
  ASSERT_EQ(plant->NumStates(), 6);
  const double h = 1e-5;  // RK4 step [s]
  const int steps = 20000;
  std::vector<double> phi1e(steps + 1), rate(steps + 1), missing_term(steps + 1);
  std::vector<double> k1(6), k2(6), k3(6), k4(6), tmp(6);
  auto command = [](double t, double* u) {
    u[0] = 0.02 * std::sin(20.0 * t);
    u[1] = 0.01 * std::cos(13.0 * t);
  };
  for (int s = 0;; ++s) {
    double qc[2], qcd[2];
    plant->Feedback(x.data(), x.data() + 3, ee, qc, qcd);
    phi1e[s] = qc[0];
    rate[s] = qcd[0];
    missing_term[s] = x[5] * 0.01 * (x[0] - x[1]);  // rho' (phi1 - phi2)
    if (s == steps) break;
    const double t = s * h;
    double u0[2], uh[2], u1[2];
    command(t, u0);
    command(t + 0.5 * h, uh);
    command(t + h, u1);
    plant->Derivatives(t, x.data(), u0, p.data(), k1.data());
    for (int i = 0; i < 6; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
    plant->Derivatives(t, tmp.data(), uh, p.data(), k2.data());
    for (int i = 0; i < 6; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
    plant->Derivatives(t, tmp.data(), uh, p.data(), k3.data());
    for (int i = 0; i < 6; ++i) tmp[i] = x[i] + h * k3[i];
    plant->Derivatives(t, tmp.data(), u1, p.data(), k4.data());
    for (int i = 0; i < 6; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  double max_err = 0.0, max_missing = 0.0;
  for (int s = 2; s <= steps - 2; s += 10) {
    const double fd = (phi1e[s + 2] - phi1e[s - 2]) / (4.0 * h);
    max_err = std::max(max_err, std::abs(fd - rate[s]));
    max_missing = std::max(max_missing, std::abs(missing_term[s]));
  }
  EXPECT_LE(max_err, kRateTolRadS);
  // The rho' term is far above the tolerance (the test would catch its loss).
  EXPECT_GT(max_missing, 1000.0 * kRateTolRadS);
}

// ---------------------------------------------------------------------------------------------
// Parameter and state layout.

TEST(PlantLayoutTest, RtRobotDefaultsHaveP1ToP5AndMotorLag) {
  const auto plant = MakePlant("rt_robot", {});
  EXPECT_EQ(Names(plant->Parameters()),
            (std::vector<std::string>{"P1", "P2", "P3", "P4", "P5", "omega_M", "zeta_M"}));
  const std::vector<double> p = plant->NominalParameters();
  const std::vector<double> expected = {15.0, 5.0, 25.0 / 3.0, 20.0, 5.0, 25.0, std::sqrt(0.5)};
  ASSERT_EQ(p.size(), expected.size());
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(p[i], expected[i], 1e-15) << i;
  EXPECT_EQ(plant->StateNames(), (std::vector<std::string>{"r", "phi", "r_dot", "phi_dot",
                                                           "M_applied", "M_applied_dot"}));
  EXPECT_EQ(plant->Parameters()[4].unit, "N s/m");
  EXPECT_EQ(plant->Parameters()[5].unit, "rad/s");
}

TEST(PlantLayoutTest, CartLuGreParametersAndStatesPerAxis) {
  const auto plant = MakePlant("cart_two_pendulums", {});
  const auto names = Names(plant->Parameters());
  ASSERT_EQ(names.size(), 6u + 18u);
  EXPECT_EQ(names[6], "sigma0_q1");
  EXPECT_EQ(names[11], "vs_q1");
  EXPECT_EQ(names[18], "sigma0_q3");
  EXPECT_EQ(plant->Parameters()[7].unit, "N m s/rad");  // sigma1 on a rotation
  EXPECT_EQ(plant->Parameters()[19].unit, "N s/m");     // sigma1 on the cart
  EXPECT_EQ(plant->Parameters()[18].unit, "N/m");       // sigma0 on the cart
  EXPECT_EQ(plant->NumStates(), 9);
  EXPECT_EQ(plant->StateNames()[6], "z_q1");
  EXPECT_EQ(plant->StateNames()[8], "z_q3");
}

TEST(PlantLayoutTest, RestStatePlacesFlexibleTableAtTaskPosition) {
  const auto plant = MakePlant("xy_table_flexible", {});
  const auto x = plant->RestState({0.25, 0.5});
  ASSERT_EQ(x.size(), 6u);
  EXPECT_NEAR(x[0], 25.0, 1e-12);
  EXPECT_NEAR(x[1], 25.0, 1e-12);
  EXPECT_NEAR(x[2], 50.0, 1e-12);
  for (int i = 3; i < 6; ++i) EXPECT_EQ(x[i], 0.0);
  EXPECT_TRUE(ThrowsInvalid([&] { plant->RestState({0.1}); },
                            {"initial position", "1 values", "expected 2"}));
}

// ---------------------------------------------------------------------------------------------
// 8. Bad input.

TEST(MakePlantTest, UnknownNameListsKnownPlants) {
  std::vector<std::string> expected = {"plant.model = 'nope'"};
  for (const auto& n : PlantNames()) expected.push_back(n);
  EXPECT_TRUE(ThrowsInvalid([] { MakePlant("nope", {}); }, expected));
  EXPECT_TRUE(ThrowsInvalid([] { MakePlant("nope", {}, "scenario.plant"); },
                            {"scenario.plant = 'nope'", "rt_robot", "cart_two_pendulums"}));
  EXPECT_TRUE(ThrowsInvalid([] { DefaultPlantOptions("nope"); }, {"'nope'", "xy_table_rig"}));
}

TEST(MakePlantTest, WrongNumberOfFrictionOrActuatorEntries) {
  PlantOptions o;
  o.friction = {FrictionSpec{}};
  EXPECT_TRUE(ThrowsInvalid([&] { MakePlant("rt_robot", o); },
                            {"plant.friction", "1 entries", "expected one per DOF (2)"}));
  PlantOptions a;
  a.actuators = {ActuatorSpec{}, ActuatorSpec{}, ActuatorSpec{}};
  EXPECT_TRUE(ThrowsInvalid([&] { MakePlant("xy_table", a); },
                            {"plant.actuators", "3 entries", "expected one per input (2)"}));
}

TEST(MakePlantTest, InvalidFrictionAndActuatorValuesNameFieldAndValue) {
  PlantOptions o = DefaultPlantOptions("cart_two_pendulums");
  o.friction[2].sigma0 = 0.0;
  EXPECT_TRUE(ThrowsInvalid([&] { MakePlant("cart_two_pendulums", o); },
                            {"plant.friction.q3.sigma0 = 0", "> 0"}));
  PlantOptions lag = DefaultPlantOptions("rt_robot");
  lag.actuators[1].omega_rad_s = -3.0;
  EXPECT_TRUE(ThrowsInvalid([&] { MakePlant("rt_robot", lag); },
                            {"plant.actuators.M.omega_rad_s = -3", "> 0"}));
  PlantOptions sat = DefaultPlantOptions("xy_table");
  sat.actuators[0].saturation = -1.0;
  EXPECT_TRUE(
      ThrowsInvalid([&] { MakePlant("xy_table", sat); }, {"plant.actuators.Fx.saturation = -1"}));
  PlantOptions names = DefaultPlantOptions("xy_table");
  names.friction[1].names = {"a", "b"};
  EXPECT_TRUE(ThrowsInvalid([&] { MakePlant("xy_table", names); },
                            {"friction on y", "2 parameter names", "expected 1"}));
}

}  // namespace
}  // namespace adaptune
