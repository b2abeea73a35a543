// The cart-beam-hamper plant (rfpt.md §5.2, placeholder model): M(q) and h(q, q') against an
// independent Lagrangian built from the point positions (velocities by forward-mode autodiff,
// the Lagrange derivatives by central differences), energy and horizontal-momentum conservation
// of the frictionless plant with zero input, and the holding torques of the hanging pose.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "models/plant.h"
#include "models/plant_models.h"

namespace adaptune {
namespace {

using Model = CartBeamHamperModel;
using Jet3 = ceres::Jet<double, 1>;

constexpr double kLagrangeMassRelTol = 1e-7;  // M vs d2L/dq'2 by differences, rel. to |M| [-]
constexpr double kLagrangeHRelTol = 1e-6;     // h vs the Lagrange terms, relative to |h| [-]
constexpr double kEnergyRelTol = 1e-9;        // drift of T + V over the run, relative to |T| [-]
constexpr double kMomentumRelTol = 1e-9;      // drift of the horizontal momentum, relative [-]
constexpr double kHoldAccelTol = 1e-12;       // accelerations at the holding torques [rad/s^2]

// The placeholder parameters m_c, m_b, L_b, m_h, L_h, g, perturbed so that equal values cannot
// hide swapped symbols.
const std::vector<double> kP = {27.0, 11.0, 1.7, 18.0, 1.3, 9.81};

// Beam mass centre and hamper position [m] from the mechanism's geometry (rfpt.md §5.2).
template <typename T>
std::array<T, 4> Points(const T* q, const std::vector<double>& p) {
  using std::cos;
  using std::sin;
  const double Lb = p[2], Lh = p[4];
  return {q[2] + T(0.5 * Lb) * cos(q[0]), T(0.5 * Lb) * sin(q[0]),
          q[2] + T(Lb) * cos(q[0]) + T(Lh) * cos(q[0] + q[1]),
          T(Lb) * sin(q[0]) + T(Lh) * sin(q[0] + q[1])};
}

// L = T - V: cart m_c at q3, uniform rod (inertia m_b L_b^2 / 12 about its centre), point mass.
double Lagrangian(const Eigen::Vector3d& q, const Eigen::Vector3d& qd,
                  const std::vector<double>& p) {
  const double mc = p[0], mb = p[1], Lb = p[2], mh = p[3], g = p[5];
  Jet3 qj[3];  // value q, derivative q': the points' Jets carry their velocities
  for (int i = 0; i < 3; ++i) {
    qj[i].a = q[i];
    qj[i].v[0] = qd[i];
  }
  const std::array<Jet3, 4> x = Points(qj, p);
  const double vb2 = x[0].v[0] * x[0].v[0] + x[1].v[0] * x[1].v[0];
  const double vh2 = x[2].v[0] * x[2].v[0] + x[3].v[0] * x[3].v[0];
  const double kinetic = 0.5 * mc * qd[2] * qd[2] + 0.5 * mb * vb2 +
                         0.5 * (mb * Lb * Lb / 12.0) * qd[0] * qd[0] + 0.5 * mh * vh2;
  const double potential = g * (mb * x[1].a + mh * x[3].a);
  return kinetic - potential;
}

void ModelMh(const Eigen::Vector3d& q, const Eigen::Vector3d& qd, const std::vector<double>& p,
             Eigen::Matrix3d* M, Eigen::Vector3d* h) {
  Model::Dynamics(q.data(), qd.data(), p.data(), M, h);
}

TEST(CartBeamHamperTest, MassMatrixAndForcesMatchAnIndependentLagrangian) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), speed(-2.0, 2.0);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  for (int s = 0; s < 20; ++s) {
    const Eigen::Vector3d q(angle(rng), angle(rng), speed(rng));
    const Eigen::Vector3d qd(speed(rng), speed(rng), speed(rng));
    auto L = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return Lagrangian(a, b, kP);
    };
    // M = d2L / dq' dq' (L is quadratic in q': central second differences are exact).
    const double e = 1e-2;
    Eigen::Matrix3d Mfd, Cfd;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        Mfd(i, j) =
            (L(q, qd + e * I.col(i) + e * I.col(j)) - L(q, qd + e * I.col(i) - e * I.col(j)) -
             L(q, qd - e * I.col(i) + e * I.col(j)) + L(q, qd - e * I.col(i) - e * I.col(j))) /
            (4 * e * e);
    // h = (d2L / dq' dq) q' - dL / dq (the Lagrange equation with q'' = 0).
    const double d = 1e-4;
    Eigen::Vector3d dLdq;
    for (int i = 0; i < 3; ++i) {
      dLdq[i] = (L(q + d * I.col(i), qd) - L(q - d * I.col(i), qd)) / (2 * d);
      for (int j = 0; j < 3; ++j)
        Cfd(i, j) =
            (L(q + d * I.col(j), qd + e * I.col(i)) - L(q + d * I.col(j), qd - e * I.col(i)) -
             L(q - d * I.col(j), qd + e * I.col(i)) + L(q - d * I.col(j), qd - e * I.col(i))) /
            (4 * d * e);
    }
    const Eigen::Vector3d hfd = Cfd * qd - dLdq;
    Eigen::Matrix3d M;
    Eigen::Vector3d h;
    ModelMh(q, qd, kP, &M, &h);
    EXPECT_LE((M - Mfd).cwiseAbs().maxCoeff(), kLagrangeMassRelTol * M.cwiseAbs().maxCoeff())
        << "sample " << s << "\nM =\n"
        << M << "\nfrom L:\n"
        << Mfd;
    EXPECT_LE((h - hfd).cwiseAbs().maxCoeff(), kLagrangeHRelTol * h.cwiseAbs().maxCoeff())
        << "sample " << s << "\nh = " << h.transpose() << "\nfrom L: " << hfd.transpose();
    // Symmetric positive definite.
    EXPECT_EQ(M, M.transpose());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvalues().minCoeff(), 0.0);
  }
}

PlantOptions Frictionless() {
  PlantOptions o;
  o.friction.assign(3, FrictionSpec{});
  o.actuators.assign(3, ActuatorSpec{});
  return o;
}

TEST(CartBeamHamperTest, ZeroInputConservesEnergyAndHorizontalMomentumOver2sRk4h1em4) {
  const auto plant = MakePlant("cart_beam_hamper", Frictionless());
  ASSERT_EQ(plant->NumStates(), 6);
  const std::vector<double>& p = kP;
  auto energy_momentum = [&](const std::vector<double>& x, double* momentum) {
    const Eigen::Vector3d q(x[0], x[1], x[2]), qd(x[3], x[4], x[5]);
    Eigen::Matrix3d M;
    Eigen::Vector3d h;
    ModelMh(q, qd, p, &M, &h);
    *momentum = (M * qd)[2];  // q3 is cyclic and unforced
    const std::array<double, 4> pts = Points(x.data(), p);
    return 0.5 * qd.dot(M * qd) + p[5] * (p[1] * pts[1] + p[3] * pts[3]);
  };
  std::vector<double> x = {0.3, -1.0, 0.0, 1.5, -2.0, 0.4};
  double l0 = 0.0;
  const double e0 = energy_momentum(x, &l0);
  const double t0 = 0.5 * Eigen::Vector3d(x[3], x[4], x[5]).squaredNorm() * p[3];  // energy scale
  const double u[3] = {0.0, 0.0, 0.0};
  const double dt = 1e-4;
  std::vector<double> k1(6), k2(6), k3(6), k4(6), tmp(6);
  double max_de = 0.0, max_dl = 0.0, min_q1 = x[0], max_q1 = x[0];
  for (int step = 0; step < 20000; ++step) {
    plant->Derivatives(0.0, x.data(), u, p.data(), k1.data());
    for (int i = 0; i < 6; ++i) tmp[i] = x[i] + 0.5 * dt * k1[i];
    plant->Derivatives(0.0, tmp.data(), u, p.data(), k2.data());
    for (int i = 0; i < 6; ++i) tmp[i] = x[i] + 0.5 * dt * k2[i];
    plant->Derivatives(0.0, tmp.data(), u, p.data(), k3.data());
    for (int i = 0; i < 6; ++i) tmp[i] = x[i] + dt * k3[i];
    plant->Derivatives(0.0, tmp.data(), u, p.data(), k4.data());
    for (int i = 0; i < 6; ++i) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    double l = 0.0;
    max_de = std::max(max_de, std::abs(energy_momentum(x, &l) - e0));
    max_dl = std::max(max_dl, std::abs(l - l0));
    min_q1 = std::min(min_q1, x[0]);
    max_q1 = std::max(max_q1, x[0]);
  }
  EXPECT_LE(max_de, kEnergyRelTol * t0) << "E0 = " << e0 << " J";
  EXPECT_LE(max_dl, kMomentumRelTol * std::max(1.0, std::abs(l0))) << "p3(0) = " << l0;
  // Not a trivial motion: the unsupported beam falls through a large angle.
  EXPECT_GT(max_q1 - min_q1, 1.0);
}

// Beam horizontal (q1 = 0), hamper hanging (q2 = -pi/2), at rest: Q1 = g (m_b / 2 + m_h) L_b
// holds it, Q2 = Q3 = 0; the accelerations vanish.
TEST(CartBeamHamperTest, HoldingTorqueOfTheHangingPoseIsGravityMomentOfBeamAndHamper) {
  const auto plant = MakePlant("cart_beam_hamper", Frictionless());
  const std::vector<double>& p = kP;
  const std::vector<double> x = {0.0, -M_PI / 2, 0.7, 0.0, 0.0, 0.0};
  const double u[3] = {p[5] * (0.5 * p[1] + p[3]) * p[2], 0.0, 0.0};
  std::vector<double> xdot(6);
  plant->Derivatives(0.0, x.data(), u, p.data(), xdot.data());
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(xdot[i], 0.0, kHoldAccelTol) << i;
  // Without Q1 the beam falls (q1'' < 0).
  const double none[3] = {0.0, 0.0, 0.0};
  plant->Derivatives(0.0, x.data(), none, p.data(), xdot.data());
  EXPECT_LT(xdot[3], -1.0);
}

}  // namespace
}  // namespace adaptune
