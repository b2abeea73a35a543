// The serial chain as a plant and as the Slotine–Li controller's model
// (models/serial_chain_plant.h, models/serial_chain_controller.h): the plant's dynamics against
// the closed-form two-link arm and against SerialChain::ForwardDynamics on the Panda, base
// parameters mapped back to standard ones (synthesise, map, recover the torques), and the
// controller law's Y_b(q, q', q_r', q_r'') beta = M q_r'' + C q_r' + g + tau_f with M' - 2C skew.
#include "models/serial_chain_plant.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "data/serial_chain_io.h"
#include "models/base_parameters.h"
#include "models/plant_registry.h"
#include "models/serial_chain_controller.h"
#include "tests/serial_chain_test_util.h"

namespace adaptune {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

const std::string kRobots = std::string(ADAPTUNE_SOURCE_DIR) + "/data/robots/";

std::shared_ptr<const SerialChain> Load(const std::string& file) {
  return std::make_shared<const SerialChain>(LoadDhChain(kRobots + file));
}

VectorXd RandomVector(int n, double scale, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-scale, scale);
  VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(*rng);
  return v;
}

// The plant's q'' at (q, q', tau) with plant parameters p.
template <class P>
VectorXd PlantAcceleration(const P& plant, const VectorXd& q, const VectorXd& qd,
                           const VectorXd& tau, const std::vector<double>& p) {
  const int n = plant.NumDof();
  std::vector<double> x(plant.NumStates(), 0.0), xdot(plant.NumStates());
  for (int j = 0; j < n; ++j) {
    x[j] = q[j];
    x[n + j] = qd[j];
  }
  plant.Derivatives(0.0, x.data(), tau.data(), p.data(), xdot.data());
  return Eigen::Map<const VectorXd>(xdot.data() + n, n);
}

TEST(SerialChainPlantTest, TwoLinkMatchesTheClosedFormArm) {
  const auto chain = Load("two_link_dh.yaml");
  const auto plant = MakeSerialChainPlant(chain, {});
  ASSERT_EQ(plant->NumDof(), 2);
  EXPECT_EQ(plant->Name(), "serial_chain");
  EXPECT_EQ(plant->Coordinates()[1].name, "q2");
  EXPECT_EQ(plant->Inputs()[0].name, "tau1");
  EXPECT_EQ(plant->Actuators()[0].saturation, 60.0);  // the effort limit
  // Planar arm in the x-y plane, gravity -y: m1 = 2, l1 = 1, lc1 = 0.5, m2 = 1, lc2 = 0.4,
  // I_zz about the centres of mass from the file.
  const double m1 = 2, l1 = 1, lc1 = 0.5, m2 = 1, lc2 = 0.4, I1 = 0.166667, I2 = 0.053333, g = 9.81;
  const std::vector<double> p = plant->NominalParameters();
  std::mt19937 rng(3);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = RandomVector(2, 3.0, &rng), qd = RandomVector(2, 2.0, &rng);
    const VectorXd tau = RandomVector(2, 20.0, &rng);
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    Eigen::Matrix2d M;
    M(0, 0) = m1 * lc1 * lc1 + I1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + I2;
    M(0, 1) = M(1, 0) = m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2;
    M(1, 1) = m2 * lc2 * lc2 + I2;
    const double hc = -m2 * l1 * lc2 * s2;
    Eigen::Vector2d h(hc * (2 * qd[0] * qd[1] + qd[1] * qd[1]), -hc * qd[0] * qd[0]);
    h[0] += (m1 * lc1 + m2 * l1) * g * std::cos(q[0]) + m2 * lc2 * g * std::cos(q[0] + q[1]);
    h[1] += m2 * lc2 * g * std::cos(q[0] + q[1]);
    // Friction from the file: fv 0.5, 0.2 N m s/rad; fc 0.3, 0.1 N m; no offset.
    const Eigen::Vector2d f(0.5 * qd[0] + 0.3 * std::copysign(1.0, qd[0]),
                            0.2 * qd[1] + 0.1 * std::copysign(1.0, qd[1]));
    const Eigen::Vector2d expected = M.ldlt().solve(tau - h - f);
    worst = std::max(worst, (PlantAcceleration(*plant, q, qd, tau, p) - expected).norm());
  }
  EXPECT_LT(worst, 1e-5) << "the file's inertias are given to 6 digits";
}

TEST(SerialChainPlantTest, PandaPlantIsTheChainsForwardDynamicsPlusFriction) {
  const auto chain = Load("panda_dh.yaml");
  const auto plant = MakeSerialChainPlant(chain, {});
  ASSERT_EQ(plant->NumDof(), 7);
  ASSERT_EQ(plant->NumParams(), 91);  // 70 standard + (fc, fv, fo) x 7
  EXPECT_EQ(plant->Parameters()[70].name, "fc_1");
  EXPECT_EQ(plant->Parameters()[72].name, "fo_1");
  std::mt19937 rng(5);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd pi = RandomInertials(7, &rng);
    const VectorXd fr = RandomVector(21, 1.0, &rng);  // fc, fv, fo per joint
    std::vector<double> p(pi.data(), pi.data() + 70);
    for (int k = 0; k < 21; ++k) p.push_back(fr[k]);
    const VectorXd q = RandomVector(7, 2.0, &rng), qd = RandomVector(7, 2.0, &rng);
    const VectorXd tau = RandomVector(7, 10.0, &rng);
    VectorXd net(7), qdd(7);
    for (int j = 0; j < 7; ++j)
      net[j] =
          tau[j] - (fr[3 * j] * std::copysign(1.0, qd[j]) + fr[3 * j + 1] * qd[j] + fr[3 * j + 2]);
    chain->ForwardDynamics(q.data(), qd.data(), net.data(), pi.data(), qdd.data());
    worst = std::max(worst, (PlantAcceleration(*plant, q, qd, tau, p) - qdd).norm());
  }
  EXPECT_LT(worst, 1e-10);
  // VisitPlant reaches the concrete 7-joint type, and the chain is recoverable.
  EXPECT_TRUE(VisitPlant(
      *plant, [](const auto& concrete) { return std::decay_t<decltype(concrete)>::kDof == 7; }));
  EXPECT_EQ(PlantSerialChain(*plant), chain);
  EXPECT_EQ(PlantSerialChain(*MakePlant("rt_robot", {})), nullptr);
}

TEST(SerialChainPlantTest, OtherJointCountsAreRejectedWithTheSizes) {
  SerialChainBuilder b("three", "three.yaml", "base");
  for (int i = 0; i < 3; ++i) {
    SerialJoint j;
    j.name = "j" + std::to_string(i);
    j.link_name = "l" + std::to_string(i);
    SetModifiedDh(0.5 * i, 0, 0, 0, &j);
    b.AddJoint(j);
  }
  const auto chain = std::make_shared<const SerialChain>(b.Finish());
  try {
    MakeSerialChainPlant(chain, {});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("plant.chain = three.yaml: 3 movable joints; the "
                                         "serial_chain plant is built for 2, 7 joints"),
              std::string::npos)
        << e.what();
  }
}

// Synthesise standard parameters, take their base parameters, map them back: the mapped set
// reproduces the base parameters and every torque of the original, but not its unidentifiable
// directions.
TEST(SerialChainPlantTest, StandardFromBaseReproducesTheBaseParametersAndTheTorques) {
  const auto chain = Load("panda_dh.yaml");
  const BaseParameters base = ComputeBaseParameters(*chain, {});
  ASSERT_EQ(base.rank, 64);
  std::mt19937 rng(11);
  VectorXd truth(91);
  truth << RandomInertials(7, &rng), RandomVector(21, 0.5, &rng);
  const VectorXd beta = base.K * truth;
  const VectorXd mapped = StandardFromBase(base, beta, chain->NominalParameters());
  EXPECT_LT((base.K * mapped - beta).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_GT((mapped - truth).norm(), 1.0) << "the unidentifiable part is the prior's, not truth's";
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = RandomVector(7, 2.0, &rng), qd = RandomVector(7, 2.0, &rng);
    const VectorXd qdd = RandomVector(7, 5.0, &rng);
    MatrixXd Y;
    chain->Regressor(q.data(), qd.data(), qdd.data(), &Y);
    worst = std::max(worst, (Y * mapped - Y * truth).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-10);
}

// The controller law with a_hat = beta: tau + Kd s = Y(q, q', q_r', q_r'') K^+ beta must equal
// M q_r'' + C q_r' + g + tau_f of pi_hat = K^+ beta from MassMatrix, CoriolisMatrix and the
// gravity torque (M(pi_hat) = M(truth): same base parameters), M' - 2C skew, and
// a_hat' = -Gamma (Y K^+)^T s.
TEST(SerialChainPlantTest, LawRegressorIsMqrddPlusCqrdPlusGravityAndFriction) {
  const auto chain = Load("panda_dh.yaml");
  auto model =
      std::make_shared<const SerialChainControllerModel>(chain, ComputeBaseParameters(*chain, {}));
  const int n = 7, m = model->NumParams();
  std::mt19937 rng(17);
  VectorXd truth(91);
  truth << RandomInertials(7, &rng), RandomVector(21, 0.5, &rng);
  const std::vector<double> beta = model->BaseOf(truth);
  const std::vector<double> Kd(n, 3.0), Lambda(n, 7.0), gamma(m, 0.5);
  double worst_tau = 0.0, worst_skew = 0.0, worst_adot = 0.0, worst_mass = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = RandomVector(n, 2.0, &rng), qd = RandomVector(n, 2.0, &rng);
    const VectorXd q_d = RandomVector(n, 2.0, &rng), qd_d = RandomVector(n, 2.0, &rng);
    const VectorXd qdd_d = RandomVector(n, 5.0, &rng);
    VectorXd tau(n), adot(m);
    SerialChainSlotineLiLaw<double>(*model, q.data(), qd.data(), q_d.data(), qd_d.data(),
                                    qdd_d.data(), beta.data(), Kd.data(), Lambda.data(),
                                    gamma.data(), true, tau.data(), adot.data());
    const VectorXd e = q - q_d, ed = qd - qd_d;
    const VectorXd s = ed + 7.0 * e, qr_d = qd_d - 7.0 * e, qr_dd = qdd_d - 7.0 * ed;
    // pi_hat = K^+ beta: the truth's base parameters, hence its M and g (checked), with the
    // minimum-norm standard parameters.
    const VectorXd pi_hat = model->k_pinv * Eigen::Map<const VectorXd>(beta.data(), m);
    MatrixXd M, C, M_truth;
    chain->MassMatrix(q.data(), pi_hat.data(), &M);
    chain->MassMatrix(q.data(), truth.data(), &M_truth);
    worst_mass = std::max(worst_mass, (M - M_truth).cwiseAbs().maxCoeff());
    chain->CoriolisMatrix(q.data(), qd.data(), pi_hat.data(), &C);
    VectorXd g(n), zero = VectorXd::Zero(n);
    chain->Bias(q.data(), zero.data(), pi_hat.data(), g.data());
    VectorXd f(n);
    for (int j = 0; j < n; ++j)
      f[j] = pi_hat[70 + 3 * j] * qd[j] + pi_hat[71 + 3 * j] * std::copysign(1.0, qd[j]) +
             pi_hat[72 + 3 * j];
    const VectorXd expected = M * qr_dd + C * qr_d + g + f;
    const double scale = std::max(1.0, expected.cwiseAbs().maxCoeff());
    worst_tau = std::max(worst_tau, (tau + 3.0 * s - expected).cwiseAbs().maxCoeff() / scale);
    // a_hat' against the base regressor built from the full one.
    MatrixXd Y;
    chain->Regressor(q.data(), qd.data(), qr_d.data(), qr_dd.data(), &Y);
    const VectorXd adot_expected = -0.5 * ((Y * model->k_pinv).transpose() * s);
    worst_adot = std::max(worst_adot, (adot - adot_expected).cwiseAbs().maxCoeff() /
                                          std::max(1.0, adot_expected.cwiseAbs().maxCoeff()));
    // M' by a one-direction Jet along q' (dM/dt = sum_k dM/dq_k q'_k): M' - 2C skew.
    using Jet = ceres::Jet<double, 1>;
    std::vector<Jet> qj(n), pj(70);
    for (int j = 0; j < n; ++j) {
      qj[j] = Jet(q[j]);
      qj[j].v[0] = qd[j];
    }
    for (int k = 0; k < 70; ++k) pj[k] = Jet(pi_hat[k]);
    Eigen::Matrix<Jet, Eigen::Dynamic, Eigen::Dynamic> Mj;
    chain->MassMatrix(qj.data(), pj.data(), &Mj);
    MatrixXd Mdot(n, n);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) Mdot(r, c) = Mj(r, c).v[0];
    const MatrixXd N = Mdot - 2.0 * C;
    worst_skew = std::max(worst_skew, (N + N.transpose()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_tau, 1e-12) << "relative to max(1 N m, |tau|)";
  EXPECT_LT(worst_skew, 1e-12);
  EXPECT_LT(worst_adot, 1e-12);
  EXPECT_LT(worst_mass, 1e-12);
  RecordProperty("max_tau_error", std::to_string(worst_tau));
  RecordProperty("max_skew_error", std::to_string(worst_skew));
}

}  // namespace
}  // namespace adaptune
