// Tests of the excitation design (design/excitation.h): the condition number and -log det of a
// one-joint chain in closed form, the Gram-matrix figures against an SVD of the explicitly stacked
// base regressor of the Panda, limit usages in closed form, a design that beats a synthetic
// baseline within its margins (checked on a 10x finer grid), determinism, and bad options.
#include "design/excitation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/serial_chain_io.h"

namespace adaptune {
namespace {

// One revolute joint about the base z axis; gravity along -z does no work on it, so
// tau = Izz q'' + fv q' + fc sign(q') + fo: four base parameters.
constexpr const char* kOneJoint = R"(name: one
convention: modified_dh
gravity_m_s2: [0, 0, -9.81]
joints:
  - name: j1
    type: revolute
    a_m: 0
    d_m: 0
    alpha_rad: 0
    limits: {lower: -1, upper: 1, velocity: 2, acceleration: 5, effort: 10}
    inertial: {mass_kg: 1.0, com_m: [0, 0, 0], inertia_kg_m2: [0.1, 0, 0, 0.1, 0, 0.5]}
)";

SerialChain OneJoint() { return SerialChain(ParseDhChain(kOneJoint, "one.yaml")); }

SerialChain Panda() {
  return SerialChain(LoadDhChain(std::string(ADAPTUNE_SOURCE_DIR) + "/data/robots/panda_dh.yaml"));
}

// q = sin(t) (a = 1 rad/s, b = 0, omega = 1 rad/s, q0 = 0 the mean), one period.
FourierOptions UnitSine(double duration_s) {
  FourierOptions f;
  f.q0 = {0.0};
  f.a = {{1.0}};
  f.b = {{0.0}};
  f.omega_f_rad_s = 1.0;
  f.duration_s = duration_s;
  return f;
}

TEST(ExcitationTest, OneJointConditionNumberIsClosedForm) {
  const SerialChain chain = OneJoint();
  const BaseParameters base = ComputeBaseParameters(chain);
  ASSERT_EQ(base.rank, 4);
  // Over one period the columns q'', q', sign(q'), 1 are orthogonal except q' and sign(q'):
  // sum q' sign(q') = sum |cos t| -> N 2/pi, so with unit-norm columns their correlation is
  // rho = (2/pi) / sqrt(1/2) = 2 sqrt(2) / pi and the eigenvalues are 1, 1, 1 + rho, 1 - rho.
  const double rho = 2.0 * std::sqrt(2.0) / M_PI;
  const FourierTrajectory traj(UnitSine(2.0 * M_PI));
  const ExcitationMetrics m =
      EvaluateExcitation(chain, base, traj, SampleInstants(2.0 * M_PI, 2000.0), {},
                         ExcitationColumnScaling::kUnitNorm);
  EXPECT_NEAR(m.condition_number, std::sqrt((1 + rho) / (1 - rho)), 2e-3);
  EXPECT_NEAR(m.neg_log_det, -std::log(1 - rho * rho), 2e-3);
  EXPECT_DOUBLE_EQ(m.condition_number, m.condition_number_unit);
}

TEST(ExcitationTest, OneJointLimitUsageIsClosedForm) {
  const SerialChain chain = OneJoint();
  const BaseParameters base = ComputeBaseParameters(chain);
  const FourierTrajectory traj(UnitSine(2.0 * M_PI));
  const ExcitationMetrics m =
      EvaluateExcitation(chain, base, traj, SampleInstants(2.0 * M_PI, 1000.0), {},
                         ExcitationColumnScaling::kUnitNorm);
  ASSERT_EQ(m.usage.size(), 1u);
  // |q| <= 1 of the range [-1, 1]; |q'| <= 1 of 2; |q''| <= 1 of 5; |tau| = Izz |q''| <= 0.5 of
  // 10 (nominal friction 0).
  EXPECT_NEAR(m.usage[0].position, 1.0, 1e-5);
  EXPECT_NEAR(m.usage[0].velocity, 0.5, 1e-6);
  EXPECT_NEAR(m.usage[0].acceleration, 0.2, 1e-5);
  EXPECT_NEAR(m.usage[0].torque, 0.05, 1e-5);
  EXPECT_NEAR(m.MaxUsage(), 1.0, 1e-5);
}

// A small deterministic 7-joint Fourier trajectory about the range midpoints (q(0) = q0).
FourierOptions SmallPandaTrajectory(const SerialChain& chain, int harmonics, double amplitude,
                                    unsigned seed) {
  FourierOptions f;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (const auto& j : chain.Description().joints) {
    f.q0.push_back(0.5 * (j.limits.lower + j.limits.upper));
    f.a.emplace_back();
    f.b.emplace_back();
    for (int l = 0; l < harmonics; ++l) {
      f.a.back().push_back(u(rng));
      f.b.back().push_back(u(rng));
    }
  }
  f.omega_f_rad_s = 2.0 * M_PI / 10.0;
  f.duration_s = 10.0;
  f.offset = FourierOffset::kStart;
  return f;
}

TEST(ExcitationTest, GramFiguresMatchSvdOfTheStackedBaseRegressor) {
  const SerialChain chain = Panda();
  const BaseParameters base = ComputeBaseParameters(chain);
  const FourierTrajectory traj(SmallPandaTrajectory(chain, 3, 0.3, 7));
  const std::vector<double> t = SampleInstants(10.0, 5.0);
  const int n = chain.NumJoints();
  Eigen::MatrixXd W(static_cast<Eigen::Index>(t.size()) * n, base.rank), Y;
  std::vector<double> q(7), qd(7), qdd(7);
  for (size_t k = 0; k < t.size(); ++k) {
    traj.Evaluate(t[k], q.data(), qd.data(), qdd.data());
    chain.Regressor(q.data(), qd.data(), qdd.data(), &Y);
    W.middleRows(static_cast<Eigen::Index>(k) * n, n) = base.BaseRegressor(Y);
  }
  auto cond = [](const Eigen::MatrixXd& A) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
    const Eigen::VectorXd& s = svd.singularValues();
    return s(0) / s(s.size() - 1);
  };
  const Eigen::VectorXd d = W.colwise().norm().cwiseInverse().transpose();
  const ExcitationMetrics m =
      EvaluateExcitation(chain, base, traj, t, {}, ExcitationColumnScaling::kNone);
  EXPECT_NEAR(m.condition_number_raw / cond(W), 1.0, 1e-6);
  EXPECT_NEAR(m.condition_number_unit / cond(W * d.asDiagonal()), 1.0, 1e-6);
  EXPECT_DOUBLE_EQ(m.condition_number, m.condition_number_raw);
}

ExcitationOptions QuickPandaOptions() {
  ExcitationOptions o;
  o.num_harmonics = 3;
  o.omega_f_rad_s = 2.0 * M_PI / 10.0;
  o.duration_s = 10.0;
  o.sample_rate_hz = 4.0;
  o.velocity_margin = 0.5;  // tighter than the default, so that the constraint is active
  o.optimizer.max_evaluations = 400;
  return o;
}

TEST(ExcitationTest, DesignBeatsASyntheticBaselineWithinEveryLimit) {
  const SerialChain chain = Panda();
  const BaseParameters base = ComputeBaseParameters(chain);
  const ExcitationOptions o = QuickPandaOptions();
  const FourierOptions baseline = SmallPandaTrajectory(chain, 3, 0.05, 3);
  const ExcitationSummary s = DesignExcitation(chain, base, o, &baseline);
  ASSERT_TRUE(s.optimizer.IsSolutionUsable()) << s.BriefReport();
  ASSERT_TRUE(s.has_baseline);
  EXPECT_LT(s.optimised.condition_number, s.baseline.condition_number) << s.BriefReport();
  // Within the margins at the design instants (COBYLA's constraint tolerance)...
  for (const auto& u : s.optimised.usage) {
    EXPECT_LE(u.position, o.position_margin * (1 + 1e-5));
    EXPECT_LE(u.velocity, o.velocity_margin * (1 + 1e-5));
    EXPECT_LE(u.acceleration, o.acceleration_margin * (1 + 1e-5));
    EXPECT_LE(u.torque, o.torque_margin * (1 + 1e-5));
  }
  // ...and within the limits between them (10x finer grid).
  const ExcitationMetrics fine =
      EvaluateExcitation(chain, base, FourierTrajectory(s.coefficients),
                         SampleInstants(o.duration_s, 10 * o.sample_rate_hz), {}, o.scaling);
  EXPECT_LE(fine.MaxUsage(), 1.0);
  // The velocity margin is active for at least one joint (the design uses what it may).
  double max_velocity = 0.0;
  for (const auto& u : s.optimised.usage) max_velocity = std::max(max_velocity, u.velocity);
  EXPECT_GT(max_velocity, 0.9 * o.velocity_margin);
  EXPECT_TRUE(s.IsSolutionUsable());
}

// The largest usage / margin on `instants` (every joint and limit).
double MaxRatio(const SerialChain& chain, const BaseParameters& base, const ExcitationOptions& o,
                const FourierOptions& f, const std::vector<double>& instants) {
  const ExcitationMetrics m =
      EvaluateExcitation(chain, base, FourierTrajectory(f), instants, {}, o.scaling);
  double r = 0.0;
  for (const auto& u : m.usage)
    r = std::max({r, u.position / o.position_margin, u.velocity / o.velocity_margin,
                  u.acceleration / o.acceleration_margin, u.torque / o.torque_margin});
  return r;
}

// Constraint refinement: at 2 Hz design instants the design overshoots a margin between them
// (measured on the 100 Hz grid); with refinement the exceeding peaks become constraint instants
// and the re-solved design keeps every margin on that grid (within the constraint tolerance),
// still below the baseline's condition number; its first round starts from the unrefined design.
TEST(ExcitationTest, RefinementKeepsTheMarginsBetweenTheInstants) {
  const SerialChain chain = Panda();
  const BaseParameters base = ComputeBaseParameters(chain);
  ExcitationOptions o = QuickPandaOptions();
  o.sample_rate_hz = 2.0;  // about 7 instants per period of the top harmonic
  o.optimizer.max_evaluations = 1000;
  const FourierOptions baseline = SmallPandaTrajectory(chain, 3, 0.05, 3);
  const std::vector<double> fine = SampleInstants(o.duration_s, 100.0);
  const ExcitationSummary plain = DesignExcitation(chain, base, o, &baseline);
  ASSERT_TRUE(plain.IsSolutionUsable()) << plain.BriefReport();
  EXPECT_GT(MaxRatio(chain, base, o, plain.coefficients, fine), 1.0 + 1e-4);
  EXPECT_TRUE(plain.refinements.empty());
  EXPECT_EQ(plain.total_evaluations, plain.optimizer.num_evaluations);

  o.refine_rounds = 4;
  o.refine_rate_hz = 100.0;
  o.refine_evaluations = 300;
  const ExcitationSummary refined = DesignExcitation(chain, base, o, &baseline);
  ASSERT_TRUE(refined.IsSolutionUsable()) << refined.BriefReport();
  ASSERT_FALSE(refined.refinements.empty());
  EXPECT_FALSE(refined.constraint_instants.empty());
  const double ratio = MaxRatio(chain, base, o, refined.coefficients, fine);
  EXPECT_LE(ratio, 1.0 + o.optimizer.constraint_tol);
  EXPECT_NEAR(refined.refined_max_usage_ratio, ratio, 1e-12);
  EXPECT_LT(refined.optimised.condition_number, refined.baseline.condition_number);
  int evaluations = plain.optimizer.num_evaluations;
  for (const auto& r : refined.refinements) evaluations += r.num_evaluations;
  EXPECT_EQ(refined.total_evaluations, evaluations);
  // The first solve is the unrefined one: the same start, the same first round.
  EXPECT_NEAR(refined.refinements[0].max_usage_ratio,
              MaxRatio(chain, base, o, plain.coefficients, fine), 1e-12);
}

TEST(ExcitationTest, DesignIsDeterministicAndLogDetObjectiveWorks) {
  const SerialChain chain = Panda();
  const BaseParameters base = ComputeBaseParameters(chain);
  ExcitationOptions o = QuickPandaOptions();
  o.optimizer.max_evaluations = 150;
  o.objective = ExcitationObjective::kLogDet;
  const ExcitationSummary s1 = DesignExcitation(chain, base, o);  // fixed-seed random start
  const ExcitationSummary s2 = DesignExcitation(chain, base, o);
  ASSERT_EQ(s1.coefficients.a.size(), 7u);
  EXPECT_EQ(s1.coefficients.a, s2.coefficients.a);
  EXPECT_EQ(s1.coefficients.b, s2.coefficients.b);
  EXPECT_EQ(s1.optimizer.num_evaluations, s2.optimizer.num_evaluations);
  EXPECT_LT(s1.optimizer.best.objective, s1.optimizer.initial_objective);
  EXPECT_NEAR(s1.optimizer.best.objective, s1.optimised.neg_log_det, 1e-9);
}

TEST(ExcitationTest, OptimisedQ0StaysWithinThePositionRange) {
  const SerialChain chain = OneJoint();
  const BaseParameters base = ComputeBaseParameters(chain);
  ExcitationOptions o;
  o.num_harmonics = 2;
  o.omega_f_rad_s = 1.0;
  o.duration_s = 2.0 * M_PI;
  o.sample_rate_hz = 20.0;
  o.optimise_q0 = true;
  o.offset = FourierOffset::kMean;
  o.optimizer.max_evaluations = 300;
  const ExcitationSummary s = DesignExcitation(chain, base, o);
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  EXPECT_LE(std::abs(s.coefficients.q0[0]), o.position_margin);
  EXPECT_LE(s.optimised.usage[0].position, o.position_margin * (1 + 1e-5));
}

std::string InvalidWhy(const ExcitationOptions& o, int joints) {
  std::string why;
  EXPECT_FALSE(o.IsValid(joints, &why));
  return why;
}

TEST(ExcitationTest, BadOptionsNameFieldValueAndRule) {
  ExcitationOptions o;
  o.velocity_margin = 1.5;
  EXPECT_EQ(InvalidWhy(o, 7), "excitation.velocity_margin = 1.5; expected in (0, 1]");
  o = {};
  o.num_harmonics = 0;
  EXPECT_EQ(InvalidWhy(o, 7), "excitation.num_harmonics = 0; expected >= 1");
  o = {};
  o.q0 = {0.0, 1.0};
  EXPECT_EQ(InvalidWhy(o, 7),
            "excitation.q0.size() = 2; expected 7 (one per joint) or 0 (default)");
  o = {};
  o.sample_rate_hz = 0.0;
  EXPECT_EQ(InvalidWhy(o, 7), "excitation.sample_rate_hz = 0; expected > 0 and finite");
  o = {};
  o.optimizer.max_evaluations = 0;
  EXPECT_NE(InvalidWhy(o, 7).find("excitation.optimizer: "), std::string::npos);
  o = {};
  o.refine_rounds = -1;
  EXPECT_EQ(InvalidWhy(o, 7), "excitation.refine_rounds = -1; expected >= 0");
  o = {};
  o.refine_evaluations = 0;
  EXPECT_EQ(InvalidWhy(o, 7), "excitation.refine_evaluations = 0; expected >= 1");
  o = {};
  o.refine_initial_step = 0.0;
  EXPECT_EQ(InvalidWhy(o, 7), "excitation.refine_initial_step = 0; expected > 0 and finite");

  const SerialChain chain = OneJoint();
  const BaseParameters base = ComputeBaseParameters(chain);
  o = {};
  o.torque_parameters = Eigen::VectorXd::Zero(3);
  try {
    DesignExcitation(chain, base, o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "excitation.torque_parameters.size() = 3; expected 4 (the base parameters)");
  }
  const FourierTrajectory two_axes([] {
    FourierOptions f = UnitSine(1.0);
    f.q0 = {0, 0};
    f.a = {{1}, {1}};
    f.b = {{0}, {0}};
    return f;
  }());
  EXPECT_THROW(EvaluateExcitation(chain, base, two_axes, {0.0}, {}, o.scaling),
               std::invalid_argument);
}

}  // namespace
}  // namespace adaptune
