// URDF and modified-DH loaders (data/serial_chain_io.h) on the project's Panda files
// (data/robots/) and on bad input.
#include "data/serial_chain_io.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <iomanip>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "models/base_parameters.h"
#include "models/serial_chain.h"
#include "tests/data/data_test_util.h"

namespace adaptune {
namespace {

using data_testing::Contains;
using data_testing::MessageOf;

const std::string kRobots = std::string(ADAPTUNE_SOURCE_DIR) + "/data/robots/";

TEST(SerialChainIoTest, PandaUrdfAndDhGiveIdenticalModels) {
  const SerialChainDescription u = LoadUrdfChain(kRobots + "panda.urdf");
  const SerialChainDescription d = LoadDhChain(kRobots + "panda_dh.yaml");
  EXPECT_EQ(u.name, "panda");
  EXPECT_EQ(d.name, "panda");
  EXPECT_EQ(u.base_link, "panda_link0");
  EXPECT_EQ(d.base_link, "panda_link0");
  ASSERT_EQ(u.joints.size(), 7u);
  ASSERT_EQ(d.joints.size(), 7u);
  for (int i = 0; i < 7; ++i) {
    const SerialJoint &a = u.joints[i], &b = d.joints[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.link_name, b.link_name);
    EXPECT_EQ(a.type, b.type);
    EXPECT_LT((a.rotation - b.rotation).cwiseAbs().maxCoeff(), 1e-15) << a.name;
    EXPECT_LT((a.translation - b.translation).cwiseAbs().maxCoeff(), 1e-15) << a.name;
    EXPECT_EQ(a.axis, b.axis);
    EXPECT_EQ(a.limits.lower, b.limits.lower);
    EXPECT_EQ(a.limits.upper, b.limits.upper);
    EXPECT_EQ(a.limits.velocity, b.limits.velocity);
    EXPECT_EQ(a.limits.effort, b.limits.effort);
    EXPECT_EQ(a.inertial, b.inertial) << a.name;
    EXPECT_TRUE(std::isinf(a.limits.acceleration)) << "URDF has no acceleration limits";
  }
  EXPECT_EQ(d.joints[1].limits.acceleration, 7.5);
  EXPECT_EQ(d.joints[3].limits.upper, -0.0698);
  EXPECT_LT((u.tip_translation - Eigen::Vector3d(0, 0, 0.107)).norm(), 1e-15);
  EXPECT_LT((d.tip_translation - Eigen::Vector3d(0, 0, 0.107)).norm(), 1e-15);
  // The placeholder inertials: 1 kg at the link origin, 0.01 kg m^2.
  EXPECT_EQ(u.joints[4].inertial[0], 1.0);
  EXPECT_EQ(u.joints[4].inertial[9], 0.01);

  const SerialChain cu(u), cd(d);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double max_diff = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(7), qd(7), qdd(7);
    for (int j = 0; j < 7; ++j) {
      const JointLimits& l = d.joints[j].limits;
      q[j] = 0.5 * (l.lower + l.upper) + 0.5 * (l.upper - l.lower) * unit(rng);
      qd[j] = l.velocity * unit(rng);
      qdd[j] = l.acceleration * unit(rng);
    }
    Eigen::MatrixXd Yu, Yd;
    cu.Regressor(q.data(), qd.data(), qdd.data(), &Yu);
    cd.Regressor(q.data(), qd.data(), qdd.data(), &Yd);
    max_diff = std::max(max_diff, (Yu - Yd).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(max_diff, 1e-12) << "max |Y_urdf - Y_dh|";
  std::ostringstream diff;
  diff << std::scientific << std::setprecision(2) << max_diff;
  RecordProperty("max_regressor_difference", diff.str());
  // And the same base parameters: equal rank, and the URDF model's base map reproduces the DH
  // model's torques. (The pivot order itself may differ where columns tie to round-off.)
  const BaseParameters bu = ComputeBaseParameters(cu), bd = ComputeBaseParameters(cd);
  EXPECT_EQ(bu.rank, bd.rank);
  Eigen::VectorXd p = Eigen::VectorXd::Random(cu.NumParameters());
  Eigen::VectorXd q = Eigen::VectorXd::Random(7), qd = Eigen::VectorXd::Random(7),
                  qdd = Eigen::VectorXd::Random(7);
  Eigen::MatrixXd Yd;
  cd.Regressor(q.data(), qd.data(), qdd.data(), &Yd);
  EXPECT_LT((bu.BaseRegressor(Yd) * (bu.K * p) - Yd * p).cwiseAbs().maxCoeff(), 1e-10);
}

constexpr const char* kTwoLinks = R"(<robot name="two">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="2" effort="10"/>
    <dynamics damping="0.3" friction="0.2"/>
  </joint>
  <link name="l1">
    <inertial><origin xyz="0.1 0 0" rpy="0 0 1.5707963267948966"/><mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial>
  </link>
  <joint name="sensor_mount" type="fixed">
    <parent link="l1"/><child link="sensor"/><origin xyz="0 0.2 0" rpy="0 0 0"/>
  </joint>
  <link name="sensor">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="j2" type="continuous">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="l2"/>
</robot>)";

TEST(SerialChainIoTest, UrdfInertialsFrictionAndFixedBranches) {
  const SerialChainDescription d = ParseUrdfChain(kTwoLinks, "two.urdf");
  ASSERT_EQ(d.joints.size(), 2u);
  const SerialJoint& j1 = d.joints[0];
  EXPECT_EQ(j1.viscous, 0.3);
  EXPECT_EQ(j1.coulomb, 0.2);
  // Link 1: 2 kg at (0.1, 0, 0) plus the 0.5 kg sensor point mass at (0, 0.2, 0).
  EXPECT_NEAR(j1.inertial[0], 2.5, 1e-15);
  EXPECT_NEAR(j1.inertial[1], 0.2, 1e-15);
  EXPECT_NEAR(j1.inertial[2], 0.1, 1e-15);
  // Izz about the origin: 0.3 + 2 * 0.1^2 + 0.5 * 0.2^2; Ixx: the inertial frame is turned by
  // 90 deg about z, so its iyy = 0.2 becomes the link's xx: 0.2 + 0.5 * 0.2^2.
  EXPECT_NEAR(j1.inertial[9], 0.3 + 0.02 + 0.02, 1e-15);
  EXPECT_NEAR(j1.inertial[4], 0.2 + 0.02, 1e-15);
  EXPECT_NEAR(j1.inertial[5], -0.0, 1e-15);
  // Continuous: no position limits, no <limit> -> no velocity or effort limit.
  EXPECT_TRUE(std::isinf(d.joints[1].limits.lower));
  EXPECT_TRUE(std::isinf(d.joints[1].limits.effort));
  EXPECT_EQ(d.joints[1].axis, Eigen::Vector3d::UnitY());
  EXPECT_EQ(d.joints[1].translation, Eigen::Vector3d(0.4, 0, 0));
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(SerialChainIoTest, UrdfLocksJointsBeyondTheTip) {
  // j2 (continuous) beyond the tip l1 is locked at q = 0: l2's 1 kg at its origin, 0.4 m along x
  // of l1, joins link 1 (2 kg + 0.5 kg sensor before).
  const std::string xml = Replace(kTwoLinks, "<link name=\"l2\"/>", R"(<link name="l2">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>)");
  UrdfChainOptions o;
  o.tip_link = "l1";
  o.lock_beyond_tip = true;
  const SerialChainDescription d = ParseUrdfChain(xml, "two.urdf", o);
  ASSERT_EQ(d.joints.size(), 1u);
  EXPECT_NEAR(d.joints[0].inertial[0], 3.5, 1e-15);
  EXPECT_NEAR(d.joints[0].inertial[1], 0.2 + 0.4, 1e-15);
  EXPECT_EQ(d.tip_translation, Eigen::Vector3d::Zero());
}

std::string UrdfMessage(const std::string& xml, const UrdfChainOptions& o = {}) {
  return MessageOf<std::invalid_argument>([&] { ParseUrdfChain(xml, "bad.urdf", o); });
}

TEST(SerialChainIoTest, BadUrdfNamesFileElementAndRule) {
  EXPECT_TRUE(Contains(UrdfMessage("<robot"), "bad.urdf: not a valid URDF robot (urdfdom:"));
  const std::string two = kTwoLinks;
  EXPECT_TRUE(
      Contains(UrdfMessage(Replace(two, R"(lower="-1" upper="1")", R"(lower="1" upper="-1")")),
               R"(bad.urdf: joint 'j1' <limit lower="1" upper="-1">; expected lower <= upper)"));
  EXPECT_TRUE(Contains(UrdfMessage(Replace(two, R"(velocity="2")", R"(velocity="0")")),
                       R"(joint 'j1' <limit velocity="0">; expected > 0)"));
  EXPECT_TRUE(
      Contains(UrdfMessage(Replace(two, R"(<axis xyz="0 0 1"/>)", R"(<axis xyz="0 0 0"/>)")),
               R"(joint 'j1' <axis xyz="0 0 0">; expected a nonzero vector)"));
  EXPECT_TRUE(Contains(
      UrdfMessage(Replace(two, R"(name="j2" type="continuous")", R"(name="j2" type="floating")")),
      R"(joint 'j2' type="floating"; expected revolute, continuous, prismatic or fixed)"));
  EXPECT_TRUE(Contains(UrdfMessage(Replace(two, R"(<mass value="2"/>)", R"(<mass value="-2"/>)")),
                       R"(link 'l1' <inertial> <mass value="-2">; expected a finite mass >= 0)"));
  // A second moving branch on l1.
  const std::string branch = Replace(two, "</robot>", R"(
  <joint name="j3" type="revolute"><parent link="l1"/><child link="l3"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" velocity="2" effort="10"/></joint>
  <link name="l3"/></robot>)");
  EXPECT_TRUE(Contains(UrdfMessage(branch), "link 'l1' branches into joints"));
  EXPECT_TRUE(Contains(UrdfMessage(branch), "expected a serial chain"));
  UrdfChainOptions o;
  o.tip_link = "nowhere";
  EXPECT_TRUE(
      Contains(UrdfMessage(two, o),
               "bad.urdf: tip_link = 'nowhere'; expected the name of a <link> of robot 'two'"));
  o.tip_link = "l1";
  EXPECT_TRUE(Contains(UrdfMessage(two, o), "joint 'j2' moves beyond it"));
  o.tip_link = "nowhere";
  o.lock_beyond_tip = true;
  EXPECT_TRUE(Contains(UrdfMessage(two, o), "tip_link = 'nowhere'"));
  EXPECT_TRUE(Contains(MessageOf<std::runtime_error>([] { LoadUrdfChain("/nonexistent/x.urdf"); }),
                       "/nonexistent/x.urdf: cannot read"));
}

constexpr const char* kDh = R"(name: arm
convention: modified_dh
joints:
  - name: j1
    type: revolute
    a_m: 0
    d_m: 0.3
    alpha_rad: 0
    limits: {lower: -1, upper: 1, velocity: 2, acceleration: 5, effort: 10}
  - name: j2
    type: prismatic
    a_m: 0.1
    d_m: 0
    alpha_rad: 1.5707963267948966
    friction: {viscous: 3, coulomb: 1}
)";

std::string DhMessage(const std::string& yaml) {
  return MessageOf<std::invalid_argument>([&] { ParseDhChain(yaml, "arm.yaml"); });
}

TEST(SerialChainIoTest, DhPrismaticRowAndFriction) {
  const SerialChainDescription d = ParseDhChain(kDh, "arm.yaml");
  ASSERT_EQ(d.joints.size(), 2u);
  EXPECT_EQ(d.joints[1].type, JointType::kPrismatic);
  EXPECT_EQ(d.joints[1].viscous, 3.0);
  EXPECT_EQ(d.joints[0].limits.acceleration, 5.0);
  EXPECT_EQ(d.joints[1].link_name, "j2_link");
  const SerialChain chain(d);
  EXPECT_EQ(chain.Parameters()[chain.FrictionIndex(1, 1)].unit, "N");
}

TEST(SerialChainIoTest, BadDhNamesFileFieldAndRule) {
  const std::string dh = kDh;
  EXPECT_TRUE(Contains(DhMessage(Replace(dh, "modified_dh", "standard_dh")),
                       "arm.yaml:2:13: convention = standard_dh; expected modified_dh"));
  EXPECT_TRUE(Contains(DhMessage(Replace(dh, "    a_m: 0.1\n", "")),
                       "arm.yaml:10:5: joints[1].a_m = (missing); expected a number (required)"));
  EXPECT_TRUE(Contains(DhMessage(Replace(dh, "type: prismatic", "type: spherical")),
                       "joints[1].type = spherical; expected revolute, prismatic or fixed"));
  EXPECT_TRUE(Contains(DhMessage(Replace(dh, "lower: -1, upper: 1", "lower: 1, upper: -1")),
                       "joints[0].limits.upper = -1; expected >= limits.lower = 1"));
  EXPECT_TRUE(Contains(DhMessage(Replace(dh, "velocity: 2", "velocity: 0")),
                       "joints[0].limits.velocity = 0; expected > 0"));
  EXPECT_TRUE(
      Contains(DhMessage(Replace(dh, "alpha_rad: 0\n", "alpha_rad: 0\n    alfa: 1\n")), "alfa"));
  EXPECT_TRUE(Contains(DhMessage(Replace(dh, "friction: {viscous: 3", "friction: {viscous: -3")),
                       "joints[1].friction.viscous = -3; expected >= 0"));
  EXPECT_TRUE(Contains(DhMessage("name: arm\nconvention: modified_dh\njoints: []\n"),
                       "joints = []; expected a list of DH rows"));
  EXPECT_TRUE(Contains(MessageOf<std::runtime_error>([] { LoadDhChain("/nonexistent/x.yaml"); }),
                       "/nonexistent/x.yaml: cannot read"));
}

}  // namespace
}  // namespace adaptune
