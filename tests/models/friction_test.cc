// Friction models (models/friction.h): values of every kind at given velocities, LuGre steady
// state for both Stribeck shapes, the smooth-sign limit, the position-harmonic ripple, parameter
// names and units, and validation messages.
#include "models/friction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/actuator.h"
#include "models/scalar.h"
#include "tests/models/test_util.h"

namespace adaptune {
namespace {

constexpr double kForceTolN = 1e-12;       // closed-form friction values [N]
constexpr double kSteadyStateTolN = 1e-9;  // LuGre force after settling [N]

using test::ThrowsInvalid;

// A parameter block padded with zeros to the largest block (6 + ripple), so that the compiler's
// bounds analysis of the inlined switch over all kinds sees no out-of-range read.
std::vector<double> Padded(std::vector<double> p) {
  p.resize(8, 0.0);
  return p;
}

// Friction force from the spec's nominal parameter block.
double Force(const FrictionSpec& spec, double v, double q = 0.0, double z = 0.0,
             double* zdot = nullptr) {
  const std::vector<double> nominal = NominalValues(spec.Parameters("x", "N", "m/s"));
  EXPECT_EQ(static_cast<int>(nominal.size()), spec.NumParams());
  const std::vector<double> p = Padded(nominal);
  double zd = 0.0;
  const double f = FrictionForce<double>(spec, q, v, z, p.data(), &zd);
  if (zdot) *zdot = zd;
  return f;
}

TEST(FrictionValueTest, NoneIsZero) {
  FrictionSpec f;
  EXPECT_EQ(f.NumParams(), 0);
  EXPECT_EQ(Force(f, 3.0), 0.0);
  EXPECT_EQ(Force(f, -3.0), 0.0);
}

TEST(FrictionValueTest, Coulomb) {
  FrictionSpec f;
  f.kind = FrictionKind::kCoulomb;
  f.Fc = 3.0;
  EXPECT_NEAR(Force(f, 0.5), 3.0, kForceTolN);
  EXPECT_NEAR(Force(f, -2.0), -3.0, kForceTolN);
  EXPECT_EQ(Force(f, 0.0), 0.0);  // sign(0) = 0 (W1 convention)
  EXPECT_NEAR(Force(f, 1e-300), 3.0, kForceTolN);
}

TEST(FrictionValueTest, CoulombViscous) {
  FrictionSpec f;
  f.kind = FrictionKind::kCoulombViscous;
  f.Fc = 2.0;
  f.Fv = 0.5;
  EXPECT_NEAR(Force(f, 0.4), 2.0 + 0.5 * 0.4, kForceTolN);
  EXPECT_NEAR(Force(f, -1.0), -2.5, kForceTolN);
  EXPECT_EQ(Force(f, 0.0), 0.0);
  // The force comes from the parameter block, not from the spec's nominal fields.
  const std::vector<double> p = Padded({7.0, 1.0});
  EXPECT_NEAR(FrictionForce<double>(f, 0.0, 2.0, 0.0, p.data(), nullptr), 9.0, kForceTolN);
}

TEST(FrictionValueTest, AsymmetricUsesPositiveAndNegativeBranches) {
  FrictionSpec f;
  f.kind = FrictionKind::kAsymmetric;
  f.Fc = 3.0;
  f.Fv = 1.0;
  f.Fc_neg = 5.0;
  f.Fv_neg = 2.0;
  EXPECT_EQ(f.NumParams(), 4);
  EXPECT_NEAR(Force(f, 0.5), 3.0 + 1.0 * 0.5, kForceTolN);
  EXPECT_NEAR(Force(f, -0.5), -5.0 + 2.0 * -0.5, kForceTolN);
  EXPECT_NEAR(Force(f, -2.0), -9.0, kForceTolN);
  EXPECT_EQ(Force(f, 0.0), 0.0);
}

TEST(FrictionValueTest, StribeckExponentialAndGaussian) {
  FrictionSpec f;
  f.kind = FrictionKind::kStribeck;
  f.Fc = 1.0;
  f.Fs = 0.5;
  f.vs = 0.1;
  f.Fv = 0.2;
  EXPECT_NEAR(Force(f, 0.1), 1.0 + 0.5 * std::exp(-1.0) + 0.02, kForceTolN);
  EXPECT_NEAR(Force(f, -0.2), -(1.0 + 0.5 * std::exp(-2.0)) - 0.04, kForceTolN);
  EXPECT_NEAR(Force(f, 1e-12), 1.5, 1e-9);  // static level Fc + Fs at v -> 0+
  f.shape = StribeckShape::kGaussian;
  EXPECT_NEAR(Force(f, 0.1), 1.0 + 0.5 * std::exp(-1.0) + 0.02, kForceTolN);
  EXPECT_NEAR(Force(f, 0.2), 1.0 + 0.5 * std::exp(-4.0) + 0.04, kForceTolN);
  EXPECT_NEAR(Force(f, -0.3), -(1.0 + 0.5 * std::exp(-9.0)) - 0.06, kForceTolN);
}

TEST(FrictionValueTest, LuGreTransientFormula) {
  FrictionSpec f;
  f.kind = FrictionKind::kLuGre;
  f.sigma0 = 1e4;
  f.sigma1 = 50.0;
  f.Fv = 2.0;
  f.Fc = 10.0;
  f.Fs = 5.0;
  f.vs = 0.2;
  const double v = 0.3, z = 4e-4;
  double zdot = 0.0;
  const double F = Force(f, v, 0.0, z, &zdot);
  const double g = 10.0 + 5.0 * std::exp(-0.3 / 0.2);
  const double dz = v - 1e4 * v * z / g;
  EXPECT_NEAR(zdot, dz, 1e-15);
  EXPECT_NEAR(F, 1e4 * z + 50.0 * dz + 2.0 * v, kForceTolN);
  // At rest the bristles act as a spring: F = sigma0 z, dz/dt = 0.
  EXPECT_NEAR(Force(f, 0.0, 0.0, z, &zdot), 1e4 * z, kForceTolN);
  EXPECT_EQ(zdot, 0.0);
}

// Integrates dz/dt = v - sigma0 |v| z / g(v) at constant v from z = 0 until settled (RK4, 40 time
// constants) and returns the friction force then.
double LuGreSettledForce(const FrictionSpec& f, double v, double* zdot_end) {
  const std::vector<double> p = Padded(NominalValues(f.Parameters("x", "N", "m/s")));
  auto zdot = [&](double z) {
    double d = 0.0;
    FrictionForce<double>(f, 0.0, v, z, p.data(), &d);
    return d;
  };
  // Time constant g / (sigma0 |v|) <= (Fc + Fs) / (sigma0 |v|).
  const double tau = (f.Fc + f.Fs) / (f.sigma0 * std::abs(v));
  const double h = tau / 20.0;
  double z = 0.0;
  for (int i = 0; i < 800; ++i) {
    const double k1 = zdot(z), k2 = zdot(z + 0.5 * h * k1), k3 = zdot(z + 0.5 * h * k2),
                 k4 = zdot(z + h * k3);
    z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  double d = 0.0;
  const double F = FrictionForce<double>(f, 0.0, v, z, p.data(), &d);
  *zdot_end = d;
  return F;
}

TEST(FrictionLuGreTest, SteadyStateIsStribeckCurvePlusViscousForBothShapes) {
  for (StribeckShape shape : {StribeckShape::kExponential, StribeckShape::kGaussian}) {
    FrictionSpec f;
    f.kind = FrictionKind::kLuGre;
    f.shape = shape;
    f.sigma0 = 1e4;
    f.sigma1 = 50.0;
    f.Fv = 2.0;
    f.Fc = 10.0;
    f.Fs = 5.0;
    f.vs = 0.2;
    for (double v : {0.05, -0.3, 0.2, 1.5, -2.0}) {
      double zdot = 1.0;
      const double F = LuGreSettledForce(f, v, &zdot);
      const double stribeck = shape == StribeckShape::kExponential
                                  ? std::exp(-std::abs(v) / f.vs)
                                  : std::exp(-(v / f.vs) * (v / f.vs));
      const double expected = (f.Fc + f.Fs * stribeck) * (v > 0 ? 1.0 : -1.0) + f.Fv * v;
      EXPECT_NEAR(F, expected, kSteadyStateTolN)
          << "v = " << v << " m/s, shape " << static_cast<int>(shape);
      EXPECT_NEAR(zdot, 0.0, 1e-9) << "v = " << v;
      // The static Stribeck friction also matches.
      FrictionSpec st = f;
      st.kind = FrictionKind::kStribeck;
      const std::vector<double> p = Padded({f.Fc, f.Fs, f.vs, f.Fv});
      EXPECT_NEAR(FrictionForce<double>(st, 0.0, v, 0.0, p.data(), nullptr), expected, kForceTolN);
    }
  }
}

TEST(FrictionSmoothSignTest, TanhApproachesSignAsWidthShrinks) {
  FrictionSpec f;
  f.kind = FrictionKind::kCoulomb;
  f.Fc = 4.0;
  f.smooth_sign_width = 0.1;
  EXPECT_NEAR(Force(f, 0.1), 4.0 * std::tanh(1.0), kForceTolN);
  EXPECT_NEAR(Force(f, -0.05), -4.0 * std::tanh(0.5), kForceTolN);
  EXPECT_EQ(Force(f, 0.0), 0.0);
  // Converges to Fc sign(v) at fixed v as the width -> 0, monotonically.
  double previous = 1e300;
  for (double width : {1e-1, 1e-2, 1e-3, 1e-4}) {
    f.smooth_sign_width = width;
    const double gap = std::abs(Force(f, 1e-3) - 4.0);
    EXPECT_LT(gap, previous) << width;
    previous = gap;
  }
  EXPECT_NEAR(previous, 4.0 * (1.0 - std::tanh(10.0)), kForceTolN);  // width 1e-4 at v = 1e-3
  f.smooth_sign_width = 1e-9;
  EXPECT_NEAR(Force(f, 1e-3), 4.0, kForceTolN);
  EXPECT_NEAR(Force(f, -1e-3), -4.0, kForceTolN);
  // Scalar helpers.
  EXPECT_EQ(SmoothSign(-2.0, 0.0), -1.0);
  EXPECT_EQ(SmoothSign(0.0, 0.0), 0.0);
  EXPECT_EQ(Sign(3.0), 1.0);
  EXPECT_EQ(Abs(-3.0), 3.0);
}

TEST(FrictionHarmonicTest, RippleValueOnTopOfCoulombAndAlone) {
  FrictionSpec f;
  f.kind = FrictionKind::kCoulomb;
  f.Fc = 2.0;
  f.harmonic = true;
  f.Fh = 1.0;
  f.harmonic_period = 0.5;
  f.harmonic_phase = 0.3;
  EXPECT_EQ(f.NumParams(), 2);
  const double q = 0.1;
  const double ripple = 1.0 * (1.0 + std::cos(2.0 * M_PI * q / 0.5 + 0.3)) / 2.0;
  EXPECT_NEAR(Force(f, 0.2, q), 2.0 + ripple, kForceTolN);
  EXPECT_NEAR(Force(f, -0.2, q), -(2.0 + ripple), kForceTolN);
  // Where cos(...) = -1 the ripple vanishes; where cos = +1 it is Fh.
  const double q_min = (M_PI - 0.3) * 0.5 / (2.0 * M_PI);
  EXPECT_NEAR(Force(f, 1.0, q_min), 2.0, kForceTolN);
  EXPECT_NEAR(Force(f, 1.0, q_min + 0.25), 3.0, kForceTolN);
  // Periodic in q with the given period.
  EXPECT_NEAR(Force(f, 1.0, q + 3 * 0.5), Force(f, 1.0, q), 1e-12);
  // Ripple alone (kind none): one parameter, Fh_<dof>.
  FrictionSpec alone;
  alone.harmonic = true;
  alone.Fh = 0.8;
  alone.harmonic_period = 2.0;
  const auto params = alone.Parameters("y", "N", "m/s");
  ASSERT_EQ(params.size(), 1u);
  EXPECT_EQ(params[0].name, "Fh_y");
  EXPECT_NEAR(Force(alone, 0.5, 0.5), 0.8 * (1.0 + std::cos(M_PI / 2.0)) / 2.0, kForceTolN);
  EXPECT_EQ(Force(alone, 0.0, 0.5), 0.0);
}

std::vector<std::string> NamesOf(const ParameterList& list) {
  std::vector<std::string> v;
  for (const auto& p : list) v.push_back(p.name);
  return v;
}
std::vector<std::string> UnitsOf(const ParameterList& list) {
  std::vector<std::string> v;
  for (const auto& p : list) v.push_back(p.unit);
  return v;
}

TEST(FrictionParametersTest, NamesUnitsAndOrderPerKind) {
  FrictionSpec cv;
  cv.kind = FrictionKind::kCoulombViscous;
  cv.Fc = 20.0;
  cv.Fv = 5.0;
  auto list = cv.Parameters("r", "N", "m/s");
  EXPECT_EQ(NamesOf(list), (std::vector<std::string>{"Fc_r", "Fv_r"}));
  EXPECT_EQ(UnitsOf(list), (std::vector<std::string>{"N", "N s/m"}));
  EXPECT_EQ(NominalValues(list), (std::vector<double>{20.0, 5.0}));
  list = cv.Parameters("phi", "N m", "rad/s");
  EXPECT_EQ(UnitsOf(list), (std::vector<std::string>{"N m", "N m s/rad"}));

  FrictionSpec asym;
  asym.kind = FrictionKind::kAsymmetric;
  EXPECT_EQ(NamesOf(asym.Parameters("q", "N", "m/s")),
            (std::vector<std::string>{"Fcp_q", "Fvp_q", "Fcn_q", "Fvn_q"}));

  FrictionSpec st;
  st.kind = FrictionKind::kStribeck;
  st.harmonic = true;
  EXPECT_EQ(NamesOf(st.Parameters("x", "N", "m/s")),
            (std::vector<std::string>{"Fc_x", "Fs_x", "vs_x", "Fv_x", "Fh_x"}));
  EXPECT_EQ(UnitsOf(st.Parameters("x", "N", "m/s"))[2], "m/s");

  FrictionSpec lg;
  lg.kind = FrictionKind::kLuGre;
  list = lg.Parameters("q3", "N", "m/s");
  EXPECT_EQ(NamesOf(list), (std::vector<std::string>{"sigma0_q3", "sigma1_q3", "Fv_q3", "Fc_q3",
                                                     "Fs_q3", "vs_q3"}));
  EXPECT_EQ(UnitsOf(list), (std::vector<std::string>{"N/m", "N s/m", "N s/m", "N", "N", "m/s"}));
  EXPECT_TRUE(lg.HasState());
  EXPECT_FALSE(st.HasState());

  // Names override the generated ones.
  cv.names = {"P4", "P5"};
  EXPECT_EQ(NamesOf(cv.Parameters("r", "N", "m/s")), (std::vector<std::string>{"P4", "P5"}));
  cv.names = {"P4"};
  EXPECT_TRUE(ThrowsInvalid([&] { cv.Parameters("r", "N", "m/s"); },
                            {"friction on r", "1 parameter names given", "expected 2"}));
}

TEST(FrictionValidateTest, MessagesNameFieldAndValue) {
  FrictionSpec st;
  st.kind = FrictionKind::kStribeck;
  st.vs = 0.0;
  EXPECT_TRUE(ThrowsInvalid([&] { st.Validate("plant.friction.x"); },
                            {"plant.friction.x.vs = 0", "expected > 0"}));
  FrictionSpec lg;
  lg.kind = FrictionKind::kLuGre;
  lg.Fc = 1.0;
  lg.sigma0 = -1.0;
  EXPECT_TRUE(ThrowsInvalid([&] { lg.Validate("plant.friction.q1"); },
                            {"plant.friction.q1.sigma0 = -1", "> 0"}));
  lg.sigma0 = 10.0;
  lg.Fc = 0.0;
  lg.Fs = 0.0;
  EXPECT_TRUE(ThrowsInvalid([&] { lg.Validate("plant.friction.q1"); },
                            {"plant.friction.q1.Fc = 0", "Fc + Fs > 0"}));
  lg.Fs = 1.0;
  EXPECT_NO_THROW(lg.Validate("plant.friction.q1"));
  FrictionSpec c;
  c.kind = FrictionKind::kCoulomb;
  c.smooth_sign_width = -0.5;
  EXPECT_TRUE(ThrowsInvalid([&] { c.Validate("plant.friction.r"); },
                            {"plant.friction.r.smooth_sign_width = -0.5", ">= 0"}));
  c.smooth_sign_width = 0.0;
  c.harmonic = true;
  c.harmonic_period = 0.0;
  EXPECT_TRUE(ThrowsInvalid([&] { c.Validate("plant.friction.r"); },
                            {"plant.friction.r.harmonic_period = 0", "> 0"}));
  // vs is only checked where it is used.
  FrictionSpec cv;
  cv.kind = FrictionKind::kCoulombViscous;
  cv.vs = -1.0;
  EXPECT_NO_THROW(cv.Validate("plant.friction.r"));
}

TEST(FrictionKindTest, ParseRoundTripAndUnknownName) {
  for (FrictionKind k :
       {FrictionKind::kNone, FrictionKind::kCoulomb, FrictionKind::kCoulombViscous,
        FrictionKind::kAsymmetric, FrictionKind::kStribeck, FrictionKind::kLuGre}) {
    EXPECT_EQ(ParseFrictionKind(FrictionKindName(k), "f"), k);
  }
  EXPECT_TRUE(ThrowsInvalid([] { ParseFrictionKind("bogus", "plant.friction.r.kind"); },
                            {"plant.friction.r.kind = 'bogus'", "coulomb_viscous", "lugre"}));
}

TEST(ActuatorSensorValidateTest, MessagesNameFieldAndValue) {
  ActuatorSpec a;
  a.lag = true;
  a.zeta = 0.0;
  EXPECT_TRUE(ThrowsInvalid([&] { a.Validate("plant.actuators.M"); },
                            {"plant.actuators.M.zeta = 0", "> 0"}));
  a.lag = false;  // lag values only matter with a lag
  EXPECT_NO_THROW(a.Validate("plant.actuators.M"));
  SensorSpec s;
  s.resolution = -1e-3;
  EXPECT_TRUE(
      ThrowsInvalid([&] { s.Validate("sensors[0]"); }, {"sensors[0].resolution = -0.001", ">= 0"}));
  s.resolution = 0.0;
  s.velocity_noise_std = -2.0;
  EXPECT_TRUE(
      ThrowsInvalid([&] { s.Validate("sensors[1]"); }, {"sensors[1].velocity_noise_std = -2"}));
}

}  // namespace
}  // namespace adaptune
