// Serial chains (models/serial_chain.h, models/base_parameters.h) on the 7-joint Panda kinematics
// (modified DH table of ../shared/data/franka-panda-gaz2019/README.md) and on closed-form
// one-joint cases: RNEA against an independent Lagrangian (CRBA mass matrix, Christoffel symbols
// and the potential-energy gradient by automatic differentiation), M' - 2C skew-symmetric, the
// regressor against RNEA, Jets against finite differences, base parameters by QR and SVD.
#include "models/serial_chain.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "models/base_parameters.h"
#include "tests/models/test_util.h"
#include "tests/serial_chain_test_util.h"

namespace adaptune {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kPi = std::numbers::pi;

// "1.23e-14", for RecordProperty (std::to_string prints fixed-point).
std::string Sci(double v) {
  std::ostringstream os;
  os << std::scientific << std::setprecision(2) << v;
  return os.str();
}

// The Panda's modified DH table (a_{i-1} [m], d_i [m], alpha_{i-1} [rad]) and datasheet limits
// (serial-robots.md), with the flange as a fixed frame.
SerialChainDescription PandaDh() {
  const double dh[8][3] = {{0, 0.333, 0},
                           {0, 0, -kPi / 2},
                           {0, 0.316, kPi / 2},
                           {0.0825, 0, kPi / 2},
                           {-0.0825, 0.384, -kPi / 2},
                           {0, 0, kPi / 2},
                           {0.088, 0, kPi / 2},
                           {0, 0.107, 0}};
  const double lim[7][5] = {{-2.8973, 2.8973, 2.1750, 15, 87}, {-1.7628, 1.7628, 2.1750, 7.5, 87},
                            {-2.8973, 2.8973, 2.1750, 10, 87}, {-3.0718, -0.0698, 2.1750, 12.5, 87},
                            {-2.8973, 2.8973, 2.6100, 15, 12}, {-0.0175, 3.7525, 2.6100, 20, 12},
                            {-2.8973, 2.8973, 2.6100, 20, 12}};
  SerialChainBuilder b("panda", "test panda", "panda_link0");
  for (int i = 0; i < 7; ++i) {
    SerialJoint j;
    j.name = "panda_joint" + std::to_string(i + 1);
    j.link_name = "panda_link" + std::to_string(i + 1);
    SetModifiedDh(dh[i][0], dh[i][2], dh[i][1], 0.0, &j);
    j.limits = {lim[i][0], lim[i][1], lim[i][2], lim[i][3], lim[i][4]};
    b.AddJoint(j);
  }
  SerialJoint flange;
  SetModifiedDh(dh[7][0], dh[7][2], dh[7][1], 0.0, &flange);
  b.AddFixed(flange.rotation, flange.translation, InertialParameters::Zero());
  return b.Finish();
}

struct State {
  VectorXd q, qd, qdd;
};

State RandomState(const SerialChain& chain, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = chain.NumJoints();
  State s{VectorXd(n), VectorXd(n), VectorXd(n)};
  for (int j = 0; j < n; ++j) {
    const JointLimits& l = chain.Description().joints[j].limits;
    s.q[j] = 0.5 * (l.lower + l.upper) + 0.5 * (l.upper - l.lower) * u(*rng);
    s.qd[j] = 2.0 * u(*rng);
    s.qdd[j] = 5.0 * u(*rng);
  }
  return s;
}

template <typename J>
std::vector<J> Constants(const VectorXd& v) {
  std::vector<J> out(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) out[i] = J(v[i]);
  return out;
}

// The Lagrangian terms, computed without RNEA: M by CRBA, C by the Christoffel symbols of M
// (dM/dq by Jets), g as the gradient of the potential energy (forward kinematics with Jets).
struct Lagrangian {
  MatrixXd M, C;
  VectorXd g;
};

Lagrangian LagrangianTerms(const SerialChain& chain, const VectorXd& q, const VectorXd& qd,
                           const VectorXd& pi) {
  constexpr int N = 7;
  using J = ceres::Jet<double, N>;
  const int n = chain.NumJoints();
  EXPECT_LE(n, N);
  std::vector<J> qj(n);
  for (int i = 0; i < n; ++i) qj[i] = J(q[i], i);
  const std::vector<J> pj = Constants<J>(pi);
  Eigen::Matrix<J, Eigen::Dynamic, Eigen::Dynamic> Mj;
  chain.MassMatrix(qj.data(), pj.data(), &Mj);
  Lagrangian L;
  L.M.resize(n, n);
  std::vector<MatrixXd> dM(n, MatrixXd(n, n));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      L.M(i, j) = Mj(i, j).a;
      for (int k = 0; k < n; ++k) dM[k](i, j) = Mj(i, j).v[k];
    }
  }
  L.C = MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        L.C(i, j) += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * qd[k];
  std::vector<Eigen::Matrix<J, 3, 3>> R;
  std::vector<Eigen::Matrix<J, 3, 1>> p;
  chain.LinkPoses(qj.data(), &R, &p);
  J V(0.0);
  const Eigen::Vector3d grav = chain.Description().gravity;
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix<J, 3, 1> h{J(pi[10 * i + 1]), J(pi[10 * i + 2]), J(pi[10 * i + 3])};
    const Eigen::Matrix<J, 3, 1> mc = J(pi[10 * i]) * p[i] + R[i] * h;
    V -= grav.cast<J>().dot(mc);
  }
  L.g.resize(n);
  for (int k = 0; k < n; ++k) L.g[k] = V.v[k];
  return L;
}

VectorXd Rnea(const SerialChain& chain, const State& s, const VectorXd& pi) {
  VectorXd tau(chain.NumJoints());
  chain.InverseDynamics(s.q.data(), s.qd.data(), s.qdd.data(), pi.data(), tau.data());
  return tau;
}

class SerialChainPandaTest : public ::testing::Test {
 protected:
  SerialChain chain_{PandaDh()};
  std::mt19937 rng_{42};
};

TEST_F(SerialChainPandaTest, RneaMatchesLagrangian) {
  double max_err = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd pi = RandomInertials(7, &rng_);
    const State s = RandomState(chain_, &rng_);
    const VectorXd tau = Rnea(chain_, s, pi);
    const Lagrangian L = LagrangianTerms(chain_, s.q, s.qd, pi);
    const VectorXd tau_l = L.M * s.qdd + L.C * s.qd + L.g;
    max_err = std::max(max_err, (tau - tau_l).cwiseAbs().maxCoeff());
    // M from CRBA equals the columns of RNEA: M e_k = tau(q, 0, e_k) without gravity.
    const VectorXd zero = VectorXd::Zero(7);
    for (int k = 0; k < 7; ++k) {
      VectorXd e = zero, col(7);
      e[k] = 1.0;
      chain_.ReferenceDynamics(s.q.data(), zero.data(), zero.data(), e.data(), pi.data(), false,
                               col.data());
      EXPECT_LT((col - L.M.col(k)).cwiseAbs().maxCoeff(), 1e-13);
    }
    EXPECT_EQ(L.M.llt().info(), Eigen::Success);
  }
  EXPECT_LT(max_err, 1e-12) << "max |tau_rnea - (M qdd + C qd + g)| [N m]";
  RecordProperty("max_abs_error_N_m", Sci(max_err));
}

TEST_F(SerialChainPandaTest, CoriolisMatrixMakesMdotMinus2CSkew) {
  using J1 = ceres::Jet<double, 1>;
  double max_skew = 0.0, max_cqd = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd pi = RandomInertials(7, &rng_);
    const State s = RandomState(chain_, &rng_);
    // M' along the motion: q(t) = q + t qd, exactly by a one-direction Jet.
    std::vector<J1> qj(7);
    for (int i = 0; i < 7; ++i) {
      qj[i] = J1(s.q[i]);
      qj[i].v[0] = s.qd[i];
    }
    const std::vector<J1> pj = Constants<J1>(pi);
    Eigen::Matrix<J1, Eigen::Dynamic, Eigen::Dynamic> Mj;
    chain_.MassMatrix(qj.data(), pj.data(), &Mj);
    MatrixXd Mdot(7, 7);
    for (int i = 0; i < 49; ++i) Mdot.data()[i] = Mj.data()[i].v[0];
    MatrixXd C;
    chain_.CoriolisMatrix(s.q.data(), s.qd.data(), pi.data(), &C);
    const MatrixXd N = Mdot - 2.0 * C;
    max_skew = std::max(max_skew, (N + N.transpose()).cwiseAbs().maxCoeff());
    // C qd is unique: it equals the Christoffel one.
    const Lagrangian L = LagrangianTerms(chain_, s.q, s.qd, pi);
    max_cqd = std::max(max_cqd, (C * s.qd - L.C * s.qd).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(max_skew, 1e-12) << "max |N + N^T|, N = M' - 2C";
  EXPECT_LT(max_cqd, 1e-12);
  RecordProperty("max_skew_error", Sci(max_skew));
  RecordProperty("max_cqd_error_N_m", Sci(max_cqd));
}

TEST_F(SerialChainPandaTest, ReferenceDynamicsIsMqddrPlusCqdrPlusG) {
  for (int trial = 0; trial < 10; ++trial) {
    const VectorXd pi = RandomInertials(7, &rng_);
    const State s = RandomState(chain_, &rng_);
    const State r = RandomState(chain_, &rng_);
    VectorXd tau(7), g(7);
    chain_.ReferenceDynamics(s.q.data(), s.qd.data(), r.qd.data(), r.qdd.data(), pi.data(), true,
                             tau.data());
    MatrixXd M, C;
    chain_.MassMatrix(s.q.data(), pi.data(), &M);
    chain_.CoriolisMatrix(s.q.data(), s.qd.data(), pi.data(), &C);
    const VectorXd zero = VectorXd::Zero(7);
    chain_.Bias(s.q.data(), zero.data(), pi.data(), g.data());
    EXPECT_LT((tau - (M * r.qdd + C * r.qd + g)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST_F(SerialChainPandaTest, RegressorTimesParametersEqualsRneaPlusFriction) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double max_err = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    VectorXd p(chain_.NumParameters());
    p.head(70) = RandomInertials(7, &rng_);
    for (int k = 70; k < 91; ++k) p[k] = u(rng_);
    const State s = RandomState(chain_, &rng_);
    MatrixXd Y;
    chain_.Regressor(s.q.data(), s.qd.data(), s.qdd.data(), &Y);
    ASSERT_EQ(Y.rows(), 7);
    ASSERT_EQ(Y.cols(), 91);
    VectorXd tau = Rnea(chain_, s, p.head(70)), tau_f(7);
    chain_.FrictionTorque(s.qd.data(), p.data() + 70, tau_f.data());
    max_err = std::max(max_err, (Y * p - tau - tau_f).cwiseAbs().maxCoeff());
    // Slotine–Li form.
    const State r = RandomState(chain_, &rng_);
    chain_.Regressor(s.q.data(), s.qd.data(), r.qd.data(), r.qdd.data(), &Y);
    chain_.ReferenceDynamics(s.q.data(), s.qd.data(), r.qd.data(), r.qdd.data(), p.data(), true,
                             tau.data());
    max_err = std::max(max_err, (Y * p - tau - tau_f).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(max_err, 1e-12);
  RecordProperty("max_abs_error_N_m", Sci(max_err));
  // Friction column layout: joint 3 (index 2) at 70 + 6 .. 70 + 8 = [qd, sign(qd), 1].
  const State s = RandomState(chain_, &rng_);
  MatrixXd Y;
  chain_.Regressor(s.q.data(), s.qd.data(), s.qdd.data(), &Y);
  EXPECT_EQ(chain_.FrictionIndex(2, 0), 76);
  EXPECT_DOUBLE_EQ(Y(2, 76), s.qd[2]);
  EXPECT_DOUBLE_EQ(Y(2, 77), s.qd[2] > 0 ? 1.0 : -1.0);
  EXPECT_DOUBLE_EQ(Y(2, 78), 1.0);
  EXPECT_DOUBLE_EQ(Y(1, 78), 0.0);
  const ParameterList names = chain_.Parameters();
  EXPECT_EQ(names[0].name, "m_1");
  EXPECT_EQ(names[19].name, "Izz_2");
  EXPECT_EQ(names[76].name, "fv_3");
  EXPECT_EQ(names[76].unit, "N m s/rad");
  EXPECT_EQ(names[78].name, "fo_3");
}

TEST_F(SerialChainPandaTest, ForwardDynamicsInvertsInverseDynamics) {
  for (int trial = 0; trial < 10; ++trial) {
    const VectorXd pi = RandomInertials(7, &rng_);
    const State s = RandomState(chain_, &rng_);
    const VectorXd tau = Rnea(chain_, s, pi);
    VectorXd qdd(7);
    chain_.ForwardDynamics(s.q.data(), s.qd.data(), tau.data(), pi.data(), qdd.data());
    EXPECT_LT((qdd - s.qdd).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST_F(SerialChainPandaTest, JetsGiveFiniteDifferenceDerivatives) {
  using J = ceres::Jet<double, 14>;
  const VectorXd pi = RandomInertials(7, &rng_);
  const State s = RandomState(chain_, &rng_);
  std::vector<J> qj(7), qdj(7);
  for (int i = 0; i < 7; ++i) {
    qj[i] = J(s.q[i], i);
    qdj[i] = J(s.qd[i], 7 + i);
  }
  const std::vector<J> qddj = Constants<J>(s.qdd), pj = Constants<J>(pi);
  std::vector<J> tau(7);
  chain_.InverseDynamics(qj.data(), qdj.data(), qddj.data(), pj.data(), tau.data());
  const double h = 1e-6;
  double max_err = 0.0;
  for (int k = 0; k < 14; ++k) {
    State plus = s, minus = s;
    (k < 7 ? plus.q[k] : plus.qd[k - 7]) += h;
    (k < 7 ? minus.q[k] : minus.qd[k - 7]) -= h;
    const VectorXd fd = (Rnea(chain_, plus, pi) - Rnea(chain_, minus, pi)) / (2 * h);
    for (int i = 0; i < 7; ++i) max_err = std::max(max_err, std::abs(tau[i].v[k] - fd[i]));
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(tau[i].a, Rnea(chain_, s, pi)[i], 1e-13);
  }
  EXPECT_LT(max_err, 1e-6) << "d tau / d(q, qd): Jet vs central differences (h = 1e-6)";
  RecordProperty("max_jet_vs_fd_error", Sci(max_err));
  // Derivatives with respect to the parameters are the regressor columns (tau is linear in pi).
  using P = ceres::Jet<double, 70>;
  std::vector<P> pp(70);
  for (int k = 0; k < 70; ++k) pp[k] = P(pi[k], k);
  const std::vector<P> qp = Constants<P>(s.q), qdp = Constants<P>(s.qd), qddp = Constants<P>(s.qdd);
  std::vector<P> taup(7);
  chain_.InverseDynamics(qp.data(), qdp.data(), qddp.data(), pp.data(), taup.data());
  MatrixXd Y;
  chain_.Regressor(s.q.data(), s.qd.data(), s.qdd.data(), &Y);
  for (int i = 0; i < 7; ++i)
    for (int k = 0; k < 70; ++k) EXPECT_NEAR(taup[i].v[k], Y(i, k), 1e-12) << i << ", " << k;
  // The regressor and the mass matrix also pass Jets through.
  Eigen::Matrix<J, Eigen::Dynamic, Eigen::Dynamic> Yj;
  chain_.Regressor(qj.data(), qdj.data(), qddj.data(), &Yj);
  EXPECT_NEAR(Yj(3, 45).a, Y(3, 45), 1e-15);
  std::vector<J> qddf(7);
  std::vector<J> tauj(7);
  for (int i = 0; i < 7; ++i) tauj[i] = tau[i];
  chain_.ForwardDynamics(qj.data(), qdj.data(), tauj.data(), pj.data(), qddf.data());
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(qddf[i].a, s.qdd[i], 1e-9);
}

TEST_F(SerialChainPandaTest, FlangeAtZeroIsWhereTheDhTableSays) {
  // q = 0: x = a_3 + a_4 + a_6 = 0.088 m, z = d_1 + d_3 + d_5 - d_flange = 0.926 m (joint 7 and
  // the flange point down).
  const VectorXd q = VectorXd::Zero(7);
  std::vector<Eigen::Matrix3d> R;
  std::vector<Eigen::Vector3d> p;
  chain_.LinkPoses(q.data(), &R, &p);
  const Eigen::Vector3d tip = p[6] + R[6] * chain_.Description().tip_translation;
  EXPECT_NEAR(tip[0], 0.088, 1e-15);
  EXPECT_NEAR(tip[1], 0.0, 1e-15);
  EXPECT_NEAR(tip[2], 0.926, 1e-15);
  EXPECT_NEAR((R[6] * chain_.Description().tip_rotation)(2, 2), -1.0, 1e-15);
}

TEST_F(SerialChainPandaTest, BaseParametersByQrAndSvd) {
  for (const bool friction : {false, true}) {
    BaseParameterOptions o;
    o.include_friction = friction;
    const BaseParameters base = ComputeBaseParameters(chain_, o);
    // Cross-check the rank with the singular values of the same stacked regressor.
    const MatrixXd W = StackedRandomRegressor(chain_, o);
    const VectorXd sv = Eigen::JacobiSVD<MatrixXd>(W).singularValues();
    int svd_rank = 0;
    while (svd_rank < sv.size() && sv[svd_rank] > o.rank_tolerance * sv[0]) ++svd_rank;
    EXPECT_EQ(base.rank, svd_rank);
    // 70 standard: link 1 (axis along gravity) keeps only Izz_1, links 2..7 each lose 3 to
    // grouping (Khalil & Dombre): 70 - 9 - 6 * 3 = 43; friction adds 3 per joint.
    EXPECT_EQ(base.rank, friction ? 43 + 21 : 43);
    EXPECT_GT(base.gap, 1e6) << "rank margin";
    const std::string tag = friction ? "_with_friction" : "";
    RecordProperty("base_rank" + tag, base.rank);
    RecordProperty("rank_gap" + tag, Sci(base.gap));
    RecordProperty("stacked_condition" + tag, Sci(base.condition_number));
    // beta = K pi reproduces the standard model on states the QR has not seen.
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 10; ++trial) {
      VectorXd p = VectorXd::Zero(base.num_standard);
      p.head(70) = RandomInertials(7, &rng_);
      if (friction)
        for (int k = 70; k < 91; ++k) p[k] = u(rng_);
      const State s = RandomState(chain_, &rng_);
      MatrixXd Y;
      chain_.Regressor(s.q.data(), s.qd.data(), s.qdd.data(), &Y);
      const MatrixXd Ys = Y.leftCols(base.num_standard);
      const VectorXd beta = base.K * p;
      EXPECT_LT((base.BaseRegressor(Ys) * beta - Ys * p).cwiseAbs().maxCoeff(), 1e-9);
    }
    EXPECT_EQ(static_cast<int>(base.names.size()), base.rank);
    ASSERT_EQ(static_cast<int>(base.parameters.size()), base.rank);
    // Link 1 rotates about the vertical only: Izz_1 is identifiable only together with link
    // 2's inertia (Khalil: ZZ_1R = ZZ_1 + YY_2 + ...), named Izz_1R.
    const int izz1 = FindParameter(base.parameters, "Izz_1R");
    ASSERT_GE(izz1, 0);
    EXPECT_EQ(base.parameters[izz1].unit, "kg m^2");
    EXPECT_EQ(base.names[izz1].rfind("Izz_1 + Iyy_2", 0), 0u) << base.names[izz1];
    // Priors: K times the chain's nominal parameters.
    const VectorXd nominal = chain_.NominalParameters().head(base.num_standard);
    EXPECT_NEAR(base.parameters[izz1].nominal, (base.K * nominal)[izz1], 1e-15);
  }
}

// A chain mixing revolute and prismatic joints with general axes (not z) and random frames,
// so the Rodrigues and prismatic paths go through the same checks as the Panda.
SerialChainDescription MixedChain(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SerialChainDescription d;
  d.source = "mixed";
  d.gravity = Eigen::Vector3d(0.5, -1.0, -9.81);
  const JointType types[5] = {JointType::kRevolute, JointType::kPrismatic, JointType::kRevolute,
                              JointType::kPrismatic, JointType::kRevolute};
  for (int i = 0; i < 5; ++i) {
    SerialJoint j;
    j.name = "j" + std::to_string(i + 1);
    j.type = types[i];
    j.rotation =
        Eigen::AngleAxisd(kPi * u(*rng), Eigen::Vector3d(u(*rng), u(*rng), u(*rng)).normalized())
            .matrix();
    j.translation = Eigen::Vector3d(0.3 * u(*rng), 0.3 * u(*rng), 0.3 * u(*rng));
    j.axis = Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
    j.limits.lower = -1.0;
    j.limits.upper = 1.0;
    d.joints.push_back(j);
  }
  return d;
}

TEST(SerialChainMixedTest, RneaLagrangianSkewAndRegressor) {
  std::mt19937 rng(11);
  const SerialChain chain(MixedChain(&rng));
  ASSERT_EQ(chain.NumJoints(), 5);
  using J1 = ceres::Jet<double, 1>;
  double err_lagrange = 0.0, err_skew = 0.0, err_y = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    VectorXd p(chain.NumParameters());
    p.head(50) = RandomInertials(5, &rng);
    p.tail(15) = VectorXd::Random(15);
    const State s = RandomState(chain, &rng), r = RandomState(chain, &rng);
    const VectorXd pi = p.head(50);
    const VectorXd tau = Rnea(chain, s, pi);
    const Lagrangian L = LagrangianTerms(chain, s.q, s.qd, pi);
    err_lagrange =
        std::max(err_lagrange, (tau - (L.M * s.qdd + L.C * s.qd + L.g)).cwiseAbs().maxCoeff());
    std::vector<J1> qj(5);
    for (int i = 0; i < 5; ++i) {
      qj[i] = J1(s.q[i]);
      qj[i].v[0] = s.qd[i];
    }
    const std::vector<J1> pj = Constants<J1>(pi);
    Eigen::Matrix<J1, Eigen::Dynamic, Eigen::Dynamic> Mj;
    chain.MassMatrix(qj.data(), pj.data(), &Mj);
    MatrixXd Mdot(5, 5), C;
    for (int i = 0; i < 25; ++i) Mdot.data()[i] = Mj.data()[i].v[0];
    chain.CoriolisMatrix(s.q.data(), s.qd.data(), pi.data(), &C);
    const MatrixXd N = Mdot - 2.0 * C;
    err_skew = std::max(err_skew, (N + N.transpose()).cwiseAbs().maxCoeff());
    MatrixXd Y;
    VectorXd tau_f(5), tau_r(5);
    chain.FrictionTorque(s.qd.data(), p.data() + 50, tau_f.data());
    chain.Regressor(s.q.data(), s.qd.data(), s.qdd.data(), &Y);
    err_y = std::max(err_y, (Y * p - tau - tau_f).cwiseAbs().maxCoeff());
    chain.Regressor(s.q.data(), s.qd.data(), r.qd.data(), r.qdd.data(), &Y);
    chain.ReferenceDynamics(s.q.data(), s.qd.data(), r.qd.data(), r.qdd.data(), pi.data(), true,
                            tau_r.data());
    err_y = std::max(err_y, (Y * p - tau_r - tau_f).cwiseAbs().maxCoeff());
    EXPECT_LT((tau_r - (L.M * r.qdd + C * r.qd + L.g)).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_LT(err_lagrange, 1e-12);
  EXPECT_LT(err_skew, 1e-12);
  EXPECT_LT(err_y, 1e-12);
  RecordProperty("max_lagrange_error", Sci(err_lagrange));
  RecordProperty("max_skew_error", Sci(err_skew));
  RecordProperty("max_regressor_error", Sci(err_y));
}

TEST(SerialChainTest, PendulumClosedForm) {
  // One revolute joint with a horizontal axis (link z = base -y), point mass m at x = l:
  //   tau = m l^2 qdd + m g l cos(q).
  SerialJoint j;
  j.name = "j";
  SetModifiedDh(0.0, kPi / 2, 0.0, 0.0, &j);
  const double m = 2.0, l = 0.5;
  j.inertial = InertialFromCom(m, {l, 0, 0}, Eigen::Matrix3d::Zero());
  SerialChainDescription d;
  d.joints = {j};
  const SerialChain chain(d);
  const double q = 0.3, qd = -1.2, qdd = 0.7;
  double tau = 0.0;
  chain.InverseDynamics(&q, &qd, &qdd, j.inertial.data(), &tau);
  EXPECT_NEAR(tau, m * l * l * qdd + m * 9.81 * l * std::cos(q), 1e-13);
}

TEST(SerialChainTest, PrismaticOnRevoluteClosedForm) {
  // Joint 1 rotates about the vertical z, joint 2 slides radially along the rotated x: an
  // RT robot in a horizontal plane, point mass m at the slider's origin:
  //   F = m (r'' - r phi'^2),  M = m r^2 phi'' + 2 m r r' phi'.
  SerialJoint j1, j2;
  j1.name = "phi";
  j2.name = "r";
  j2.type = JointType::kPrismatic;
  j2.axis = Eigen::Vector3d::UnitX();
  const double m = 3.0;
  j2.inertial = InertialFromCom(m, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero());
  SerialChainDescription d;
  d.joints = {j1, j2};
  const SerialChain chain(d);
  VectorXd pi(20);
  pi << j1.inertial, j2.inertial;
  const double q[2] = {0.4, 0.8}, qd[2] = {1.5, -0.3}, qdd[2] = {-0.2, 0.9};
  double tau[2];
  chain.InverseDynamics(q, qd, qdd, pi.data(), tau);
  const double r = q[1];
  EXPECT_NEAR(tau[0], m * r * r * qdd[0] + 2 * m * r * qd[1] * qd[0], 1e-13);
  EXPECT_NEAR(tau[1], m * (qdd[1] - r * qd[0] * qd[0]), 1e-13);
  // Friction parameter units for a prismatic joint.
  EXPECT_EQ(chain.Parameters()[chain.FrictionIndex(1, 0)].unit, "N s/m");
}

TEST(SerialChainTest, FixedFramesFoldIntoTheParentLink) {
  // A mass on a fixed bracket behaves like the same mass put into the link directly.
  std::mt19937 rng(7);
  const VectorXd extra = RandomInertials(1, &rng);
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  const Eigen::Vector3d t(0.1, -0.2, 0.3);
  auto joint = [](double a, double alpha, double d) {
    SerialJoint j;
    j.name = "j";
    SetModifiedDh(a, alpha, d, 0.0, &j);
    return j;
  };
  SerialChainBuilder folded("f", "folded", "base");
  folded.AddJoint(joint(0, 0, 0.3));
  folded.AddFixed(R, t, extra);
  SerialJoint j2 = joint(0.2, kPi / 2, 0.1);
  folded.AddJoint(j2);
  // The same by hand: link 1 carries the transformed mass, joint 2 sits at the composed pose.
  SerialChainDescription direct;
  direct.joints = {joint(0, 0, 0.3), j2};
  direct.joints[0].inertial = TransformInertial(extra, R, t);
  direct.joints[1].rotation = R * j2.rotation;
  direct.joints[1].translation = t + R * j2.translation;
  const SerialChain a(folded.Finish()), b(direct);
  const VectorXd pi = RandomInertials(2, &rng);
  VectorXd pa = pi, pb = pi;
  pa.head(10) += a.Description().joints[0].inertial;
  pb.head(10) += b.Description().joints[0].inertial;
  const double q[2] = {0.3, -0.5}, qd[2] = {0.4, 1.1}, qdd[2] = {1.0, -2.0};
  double ta[2], tb[2];
  a.InverseDynamics(q, qd, qdd, pa.data(), ta);
  b.InverseDynamics(q, qd, qdd, pb.data(), tb);
  EXPECT_NEAR(ta[0], tb[0], 1e-13);
  EXPECT_NEAR(ta[1], tb[1], 1e-13);
}

TEST(SerialChainTest, BadDescriptionsNameTheField) {
  SerialChainDescription d;
  d.source = "arm.yaml";
  EXPECT_TRUE(test::ThrowsInvalid([&] { SerialChain c(d); }, {"arm.yaml", "joints = []"}));
  SerialJoint j;
  j.name = "elbow";
  j.axis = Eigen::Vector3d::Zero();
  d.joints = {j};
  EXPECT_TRUE(test::ThrowsInvalid([&] { SerialChain c(d); },
                                  {"arm.yaml", "joints[0] (elbow).axis = [0, 0, 0]", "nonzero"}));
  d.joints[0].axis = Eigen::Vector3d::UnitZ();
  d.joints[0].limits.lower = 1.0;
  d.joints[0].limits.upper = -1.0;
  EXPECT_TRUE(test::ThrowsInvalid([&] { SerialChain c(d); },
                                  {"joints[0] (elbow).limits.lower = 1", "lower <= upper"}));
  d.joints[0].limits = {};
  d.joints[0].limits.velocity = 0.0;
  EXPECT_TRUE(
      test::ThrowsInvalid([&] { SerialChain c(d); }, {"limits.velocity = 0", "expected > 0"}));
  d.joints[0].limits = {};
  d.joints[0].rotation(0, 0) = 2.0;
  EXPECT_TRUE(test::ThrowsInvalid([&] { SerialChain c(d); }, {".rotation is not a rotation"}));
  BaseParameterOptions o;
  o.num_samples = 0;
  d.joints[0].rotation.setIdentity();
  const SerialChain c(d);
  EXPECT_TRUE(test::ThrowsInvalid([&] { ComputeBaseParameters(c, o); },
                                  {"num_samples = 0", "expected >= 1"}));
}

}  // namespace
}  // namespace adaptune
