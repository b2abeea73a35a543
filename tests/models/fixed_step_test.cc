// Tests of models/fixed_step.h: RK4's fourth-order convergence on xdot = -a x, exactness on a
// quadratic, and the derivative of the solution with respect to a through ceres::Jet.
#include "models/fixed_step.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

namespace adaptune {
namespace {

double Decay(int steps) {
  const double a = 3.0, T = 1.0;
  FixedStepRk4<double> rk4(1);
  double x = 1.0;
  rk4.Steps([&](const double* xx, double* dx) { dx[0] = -a * xx[0]; }, T / steps, steps, &x);
  return x;
}

TEST(FixedStepRk4, StabilityPolynomialAndFourthOrder) {
  // One RK4 step on xdot = -a x multiplies x by R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24, z = -a h.
  const double z = -3.0 / 20;
  const double R = 1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24;
  EXPECT_NEAR(Decay(20), std::pow(R, 20), 1e-15);
  const double e1 = std::abs(Decay(100) - std::exp(-3.0));
  const double e2 = std::abs(Decay(200) - std::exp(-3.0));
  EXPECT_NEAR(e1 / e2, 16.0, 0.5);
}

TEST(FixedStepRk4, ExactOnConstantAcceleration) {
  // q'' = -g: q(t) = q0 + v0 t - g t^2 / 2 exactly for any step.
  FixedStepRk4<double> rk4(2);
  double x[2] = {0.3, 1.5};
  const double g = 9.81;
  rk4.Steps(
      [&](const double* xx, double* dx) {
        dx[0] = xx[1];
        dx[1] = -g;
      },
      0.1, 7, x);
  const double t = 0.7;
  EXPECT_NEAR(x[0], 0.3 + 1.5 * t - 0.5 * g * t * t, 1e-13);
  EXPECT_NEAR(x[1], 1.5 - g * t, 1e-13);
}

TEST(FixedStepRk4, JetSensitivity) {
  using J = ceres::Jet<double, 1>;
  const J a(3.0, 0);
  FixedStepRk4<J> rk4(1);
  J x(1.0);
  const int steps = 200;
  rk4.Steps([&](const J* xx, J* dx) { dx[0] = -a * xx[0]; }, 1.0 / steps, steps, &x);
  // d/da exp(-a T) = -T exp(-a T), T = 1.
  EXPECT_NEAR(x.a, std::exp(-3.0), 1e-9);
  EXPECT_NEAR(x.v[0], -std::exp(-3.0), 1e-8);
}

}  // namespace
}  // namespace adaptune
