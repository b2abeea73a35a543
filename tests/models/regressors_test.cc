// Controller regressors (models/regressors.h) against the plants they model: with q_r' = q' and
// q_r'' = q'', Y a = H q'' + C q' + g + friction, so the plant driven by tau = Y a accelerates by
// exactly q''. Also: the regressor's H equals the plant's mass matrix, H' - 2C is skew (the
// Slotine-Li stability property), and the parameter metadata.
#include "models/regressors.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "models/plant.h"
#include "models/plant_models.h"
#include "models/slotine_li.h"

namespace adaptune {
namespace {

constexpr double kAccelRelTol = 1e-10;  // plant acceleration vs requested, relative [-]
constexpr double kMassRelTol = 1e-12;   // regressor H vs plant M, relative [-]
constexpr double kSkewRelTol = 1e-7;    // (H' - 2C) + (H' - 2C)^T vs |H'| (H' by differences) [-]
constexpr int kSamples = 25;            // random states per check

// One regressor/plant pair.
struct PairSpec {
  std::string plant;
  PlantOptions options;
  // Regressor parameters a from the plant parameters p.
  std::function<std::vector<double>(const std::vector<double>&)> to_a;
  std::vector<double> q_lo, q_hi;  // position sampling box [m or rad]
};

template <class Regressor>
std::vector<double> Ya(const std::vector<double>& q, const std::vector<double>& qd,
                       const std::vector<double>& qr_d, const std::vector<double>& qr_dd,
                       const std::vector<double>& a) {
  constexpr int n = Regressor::kAxes, m = Regressor::kParams;
  double Y[n * m];
  Regressor::Compute(q.data(), qd.data(), qr_d.data(), qr_dd.data(), Y);
  std::vector<double> tau(n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) tau[i] += Y[i * m + j] * a[j];
  return tau;
}

// Random plant parameters around nominal (+-30 %), so that equal nominal values (m1 = m2,
// L1 = L2, ...) cannot hide swapped columns.
std::vector<double> PerturbedParameters(const Plant& plant, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<double> p = plant.NominalParameters();
  for (double& v : p) v *= 1.0 + u(rng);
  return p;
}

template <class Regressor, class Model>
void CheckAgainstPlant(const PairSpec& spec) {
  constexpr int n = Regressor::kAxes;
  static_assert(Model::kDof == n);
  const auto plant = MakePlant(spec.plant, spec.options);
  ASSERT_EQ(plant->NumStates(), 2 * n) << "no lag or LuGre states expected";
  ASSERT_EQ(plant->NumInputs(), n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0), acc(-5.0, 5.0), speed(0.1, 2.0);
  double max_rel_err = 0.0;
  for (int s = 0; s < kSamples; ++s) {
    const std::vector<double> p = PerturbedParameters(*plant, rng);
    const std::vector<double> a = spec.to_a(p);
    ASSERT_EQ(static_cast<int>(a.size()), Regressor::kParams);
    std::vector<double> q(n), qd(n), qdd(n);
    for (int j = 0; j < n; ++j) {
      q[j] = spec.q_lo[j] + (spec.q_hi[j] - spec.q_lo[j]) * unit(rng);
      qd[j] = (unit(rng) < 0.5 ? -1.0 : 1.0) * speed(rng);
      qdd[j] = acc(rng);
    }
    // tau = Y(q, q', q_r' = q', q_r'' = q'') a, applied through the input map.
    const std::vector<double> tau_axes = Ya<Regressor>(q, qd, qd, qdd, a);
    std::vector<double> u(n);
    for (int i = 0; i < n; ++i) u[i] = tau_axes[plant->Inputs()[i].dof];
    std::vector<double> x(2 * n), xdot(2 * n);
    for (int j = 0; j < n; ++j) {
      x[j] = q[j];
      x[n + j] = qd[j];
    }
    plant->Derivatives(0.0, x.data(), u.data(), p.data(), xdot.data());
    for (int j = 0; j < n; ++j) {
      EXPECT_EQ(xdot[j], qd[j]);
      const double err = std::abs(xdot[n + j] - qdd[j]) / std::max(1.0, std::abs(qdd[j]));
      max_rel_err = std::max(max_rel_err, err);
      EXPECT_LE(err, kAccelRelTol) << spec.plant << " sample " << s << " axis " << j
                                   << ": plant q'' = " << xdot[n + j] << ", requested " << qdd[j];
    }

    // The regressor's inertia part: Y(q, q', 0, e_k) a - Y(q, q', 0, 0) a = H e_k = M(q) e_k.
    Eigen::Matrix<double, n, n> M;
    Eigen::Matrix<double, n, 1> h;
    Model::Dynamics(q.data(), qd.data(), p.data(), &M, &h);
    const std::vector<double> zero(n, 0.0);
    const std::vector<double> base = Ya<Regressor>(q, qd, zero, zero, a);
    for (int k = 0; k < n; ++k) {
      std::vector<double> ek(n, 0.0);
      ek[k] = 1.0;
      const std::vector<double> col = Ya<Regressor>(q, qd, zero, ek, a);
      for (int i = 0; i < n; ++i)
        EXPECT_NEAR(col[i] - base[i], M(i, k), kMassRelTol * M.cwiseAbs().maxCoeff())
            << spec.plant << " H(" << i << "," << k << ")";
    }
  }
  EXPECT_LE(max_rel_err, kAccelRelTol);
}

TEST(RegressorPlantTest, RtRobotFiveParametersMatchPlantWithFrictionNoLag) {
  PlantOptions o = DefaultPlantOptions("rt_robot");
  o.actuators = {ActuatorSpec{}, ActuatorSpec{}};  // no motor lag
  PairSpec spec{"rt_robot",
                o,
                [](const std::vector<double>& p) {  // p = [P1, P2, P3, P4, P5]
                  return std::vector<double>{p[0], p[1], p[2], p[3], p[4]};
                },
                {0.1, -3.0},
                {1.2, 3.0}};
  CheckAgainstPlant<RtRobotRegressor, RtRobotModel>(spec);
}

TEST(RegressorPlantTest, RtRobotRigidMatchesFrictionlessPlant) {
  PlantOptions o;
  o.friction = {FrictionSpec{}, FrictionSpec{}};
  o.actuators = {ActuatorSpec{}, ActuatorSpec{}};
  PairSpec spec{"rt_robot",
                o,
                [](const std::vector<double>& p) {
                  return std::vector<double>{p[0], p[1], p[2]};
                },
                {0.1, -3.0},
                {1.2, 3.0}};
  CheckAgainstPlant<RtRobotRigidRegressor, RtRobotModel>(spec);
}

TEST(RegressorPlantTest, MassCoulomb2MatchesXyTable) {
  PairSpec spec{"xy_table",
                {},
                [](const std::vector<double>& p) {  // p = [P1, P2, P3 (Fc x), P4 (Fc y)]
                  return std::vector<double>{p[0], p[1], p[2], p[3]};
                },
                {0.0, 0.0},
                {1.0, 1.0}};
  CheckAgainstPlant<MassCoulombRegressor<2>, XyTableModel>(spec);
}

TEST(RegressorPlantTest, MassCoulomb1MatchesEmpsWithCoulombOnlyAndNoOffset) {
  PlantOptions o = DefaultPlantOptions("emps");
  o.friction[0].kind = FrictionKind::kCoulomb;
  o.friction[0].names = {"Fc"};
  const auto plant = MakePlant("emps", o);
  ASSERT_EQ(plant->Parameters()[1].name, "offset");
  ASSERT_EQ(plant->Parameters()[2].name, "Fc");
  std::mt19937 rng(3);
  for (int s = 0; s < kSamples; ++s) {
    std::vector<double> p = PerturbedParameters(*plant, rng);
    p[1] = 0.0;  // mass_coulomb_1 has no offset column
    const std::vector<double> a = {p[0], p[2]};
    const std::vector<double> q = {0.05}, qd = {s % 2 ? -0.3 : 0.4}, qdd = {0.1 * s - 1.0};
    const std::vector<double> tau = Ya<MassCoulombRegressor<1>>(q, qd, qd, qdd, a);
    const std::vector<double> x = {q[0], qd[0]};
    std::vector<double> xdot(2);
    plant->Derivatives(0.0, x.data(), tau.data(), p.data(), xdot.data());
    EXPECT_NEAR(xdot[1], qdd[0], kAccelRelTol * std::max(1.0, std::abs(qdd[0]))) << s;
  }
}

TEST(RegressorPlantTest, EmpsMatchesEmpsPlantIncludingOffsetSign) {
  PairSpec spec{
      "emps",
      {},
      [](const std::vector<double>& p) {  // p = [M, offset, Fc, Fv]; a = (M, Fv, Fc, offset)
        return std::vector<double>{p[0], p[3], p[2], p[1]};
      },
      {-0.1},
      {0.2}};
  const auto plant = MakePlant("emps", {});
  ASSERT_EQ(plant->Parameters()[1].name, "offset");
  ASSERT_EQ(plant->Parameters()[2].name, "Fc");
  ASSERT_EQ(plant->Parameters()[3].name, "Fv");
  CheckAgainstPlant<EmpsRegressor, EmpsModel>(spec);
  // The offset acts like a constant load: at rest with tau = offset the axis does not move.
  const std::vector<double> p = plant->NominalParameters();
  const std::vector<double> x = {0.0, 0.0};
  const double tau = p[1];
  std::vector<double> xdot(2);
  plant->Derivatives(0.0, x.data(), &tau, p.data(), xdot.data());
  EXPECT_EQ(xdot[1], 0.0);
  const double no_tau = 0.0;
  plant->Derivatives(0.0, x.data(), &no_tau, p.data(), xdot.data());
  EXPECT_NEAR(xdot[1], -p[1] / p[0], 1e-15);  // offset -3.17 N pushes forward
  EXPECT_GT(xdot[1], 0.0);
}

TEST(RegressorPlantTest, CartTwoPendulumsMatchesFrictionlessCart) {
  PlantOptions o;
  o.friction = {FrictionSpec{}, FrictionSpec{}, FrictionSpec{}};
  PairSpec spec{"cart_two_pendulums",
                o,
                [](const std::vector<double>& p) {  // p = [m1, m2, Mc, L1, L2, g]
                  const double m1 = p[0], m2 = p[1], Mc = p[2], L1 = p[3], L2 = p[4], g = p[5];
                  return std::vector<double>{m1 * L1 * L1, m1 * L1,     m1 * g * L1, m2 * L2 * L2,
                                             m2 * L2,      m2 * g * L2, Mc + m1 + m2};
                },
                {0.0, 0.0, -1.0},
                {M_PI, M_PI, 1.0}};
  CheckAgainstPlant<CartTwoPendulumsRegressor, CartTwoPendulumsModel>(spec);
}

// p = [m_c, m_b, L_b, m_h, L_h, g] -> the cart-beam-hamper regressor's a.
std::vector<double> CartBeamHamperA(const std::vector<double>& p) {
  const double mc = p[0], mb = p[1], Lb = p[2], mh = p[3], Lh = p[4], g = p[5];
  const double aLb = (0.5 * mb + mh) * Lb;
  return {mb * Lb * Lb / 3.0 + mh * (Lb * Lb + Lh * Lh),
          mh * Lb * Lh,
          mh * Lh * Lh,
          aLb,
          mh * Lh,
          g * aLb,
          g * mh * Lh,
          mc + mb + mh};
}

TEST(RegressorPlantTest, CartBeamHamperMatchesFrictionlessPlant) {
  PlantOptions o;
  o.friction = {FrictionSpec{}, FrictionSpec{}, FrictionSpec{}};
  PairSpec spec{"cart_beam_hamper", o, CartBeamHamperA, {-M_PI, -M_PI, -1.0}, {M_PI, M_PI, 1.0}};
  CheckAgainstPlant<CartBeamHamperRegressor, CartBeamHamperModel>(spec);
  // The regressor's defaults are the plant's placeholder parameters.
  const auto plant = MakePlant("cart_beam_hamper", {});
  const std::vector<double> a = CartBeamHamperA(plant->NominalParameters());
  const ParameterList defaults = CartBeamHamperRegressor::Parameters();
  for (size_t j = 0; j < a.size(); ++j)
    EXPECT_NEAR(defaults[j].nominal, a[j], 1e-12 * std::abs(a[j])) << defaults[j].name;
}

// C(q, q') from the regressor (columns: Y(q, q', e_k, 0) a - Y(q, q', 0, 0) a) and H' from the
// plant's mass matrix by central differences along q'; (H' - 2C) must be skew.
template <class Regressor, class Model>
void CheckSkew(const std::vector<double>& p, const std::vector<double>& a,
               const std::vector<double>& q, const std::vector<double>& qd) {
  constexpr int n = Regressor::kAxes;
  const std::vector<double> zero(n, 0.0);
  const std::vector<double> base = Ya<Regressor>(q, qd, zero, zero, a);
  Eigen::Matrix<double, n, n> C, Hdot, M1, M2;
  for (int k = 0; k < n; ++k) {
    std::vector<double> ek(n, 0.0);
    ek[k] = 1.0;
    const std::vector<double> col = Ya<Regressor>(q, qd, ek, zero, a);
    for (int i = 0; i < n; ++i) C(i, k) = col[i] - base[i];
  }
  const double dt = 1e-6;
  std::vector<double> qp(n), qm(n);
  for (int j = 0; j < n; ++j) {
    qp[j] = q[j] + dt * qd[j];
    qm[j] = q[j] - dt * qd[j];
  }
  Eigen::Matrix<double, n, 1> h;
  Model::Dynamics(qp.data(), qd.data(), p.data(), &M1, &h);
  Model::Dynamics(qm.data(), qd.data(), p.data(), &M2, &h);
  Hdot = (M1 - M2) / (2.0 * dt);
  const Eigen::Matrix<double, n, n> N = Hdot - 2.0 * C;
  const double scale = std::max(Hdot.cwiseAbs().maxCoeff(), C.cwiseAbs().maxCoeff());
  ASSERT_GT(scale, 1e-3);
  EXPECT_LE((N + N.transpose()).cwiseAbs().maxCoeff(), kSkewRelTol * scale) << "H' =\n"
                                                                            << Hdot << "\nC =\n"
                                                                            << C;
  // The Coriolis part is not zero (the check is not vacuous).
  EXPECT_GT(C.cwiseAbs().maxCoeff(), 1e-3);
}

TEST(RegressorSkewTest, RtRobotHdotMinus2CIsSkew) {
  const auto plant = MakePlant("rt_robot", {});
  const std::vector<double> p = plant->NominalParameters();
  const std::vector<double> a = {p[0], p[1], p[2], 0.0, 0.0};  // friction columns off
  for (const auto& [q, qd] : std::vector<std::pair<std::vector<double>, std::vector<double>>>{
           {{0.5, 0.3}, {0.4, -0.7}}, {{1.1, -2.0}, {-1.5, 2.5}}, {{0.2, 0.0}, {0.3, 1.0}}}) {
    CheckSkew<RtRobotRegressor, RtRobotModel>(p, a, q, qd);
  }
}

TEST(RegressorSkewTest, CartTwoPendulumsHdotMinus2CIsSkew) {
  const auto plant = MakePlant("cart_two_pendulums", {});
  const std::vector<double> p = plant->NominalParameters();
  const std::vector<double> a = {32.0, 16.0, 156.96, 32.0, 16.0, 156.96, 36.0};
  ASSERT_NEAR(p[0] * p[3] * p[5], a[2], 1e-12);
  for (const auto& [q, qd] : std::vector<std::pair<std::vector<double>, std::vector<double>>>{
           {{0.8, 2.1, 0.5}, {0.6, -0.9, 0.7}}, {{1.5, 0.3, -0.2}, {-2.0, 1.0, 0.0}}}) {
    CheckSkew<CartTwoPendulumsRegressor, CartTwoPendulumsModel>(p, a, q, qd);
  }
}

TEST(RegressorSkewTest, CartBeamHamperHdotMinus2CIsSkew) {
  const auto plant = MakePlant("cart_beam_hamper", {});
  const std::vector<double> p = plant->NominalParameters();
  const std::vector<double> a = CartBeamHamperA(p);
  for (const auto& [q, qd] : std::vector<std::pair<std::vector<double>, std::vector<double>>>{
           {{0.4, -1.2, 0.3}, {0.7, -1.1, 0.5}}, {{-0.9, 2.0, -0.4}, {-1.5, 0.8, 0.0}}}) {
    CheckSkew<CartBeamHamperRegressor, CartBeamHamperModel>(p, a, q, qd);
  }
}

TEST(RegressorStructureTest, MassCoulomb3IsDecoupledMassPlusCoulomb) {
  using R = MassCoulombRegressor<3>;
  EXPECT_STREQ(R::Name(), "mass_coulomb_3");
  const std::vector<double> a = {2.0, 3.0, 4.0, 0.5, 0.6, 0.7};
  const std::vector<double> q = {1.0, 2.0, 3.0}, qd = {0.3, -0.2, 0.0};
  const std::vector<double> qr_d = {9.0, 9.0, 9.0}, qr_dd = {1.5, -2.5, 3.5};
  const std::vector<double> tau = Ya<R>(q, qd, qr_d, qr_dd, a);
  EXPECT_NEAR(tau[0], 2.0 * 1.5 + 0.5, 1e-15);
  EXPECT_NEAR(tau[1], 3.0 * -2.5 - 0.6, 1e-15);
  EXPECT_NEAR(tau[2], 4.0 * 3.5, 1e-15);  // sign(0) = 0
}

TEST(RegressorMetadataTest, NamesMasksAxesAndDesignInertia) {
  EXPECT_EQ(RegressorNames(),
            (std::vector<std::string>{
                "rt_robot", "rt_robot_rigid", "mass_coulomb_1", "mass_coulomb_2", "mass_coulomb_3",
                "emps", "cart_two_pendulums", "agv_omni", "pendulum_rigid", "cart_beam_hamper"}));
  EXPECT_EQ(RegressorFrictionMask("rt_robot", "f"),
            (std::vector<bool>{false, false, false, true, true}));
  EXPECT_EQ(RegressorFrictionMask("mass_coulomb_2", "f"),
            (std::vector<bool>{false, false, true, true}));
  EXPECT_EQ(RegressorFrictionMask("emps", "f"), (std::vector<bool>{false, true, true, true}));
  EXPECT_EQ(RegressorFrictionMask("cart_two_pendulums", "f"), std::vector<bool>(7, false));
  EXPECT_EQ(RegressorAxes("cart_two_pendulums", "f"), 3);
  EXPECT_EQ(RegressorAxes("mass_coulomb_1", "f"), 1);
  const auto rt = RegressorParameters("rt_robot", "f");
  ASSERT_EQ(rt.size(), 5u);
  EXPECT_EQ(rt[3].name, "P4");
  EXPECT_EQ(rt[4].unit, "N s/m");
  // (3.3)-(3.7): at r0 = P2 / P1 = 1/3 m, I1 = P3 - 2 P2 r0 + P1 r0^2 = 20/3 kg m^2 (minimal).
  const std::vector<double> inertia =
      DesignInertia("rt_robot", NominalValues(rt), {1.0 / 3.0, 0.0});
  ASSERT_EQ(inertia.size(), 2u);
  EXPECT_NEAR(inertia[0], 15.0, 1e-12);
  EXPECT_NEAR(inertia[1], 20.0 / 3.0, 1e-12);
  EXPECT_LT(inertia[1], DesignInertia("rt_robot", NominalValues(rt), {0.3, 0.0})[1]);
  EXPECT_LT(inertia[1], DesignInertia("rt_robot", NominalValues(rt), {0.37, 0.0})[1]);
}

}  // namespace
}  // namespace adaptune
