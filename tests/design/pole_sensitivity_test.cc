// Eigenvalue sensitivities of the pole constraints (design/pole_sensitivity.h) and the
// linearisation's derivatives along the gains (design/linearise.h, LineariseWithGainDerivatives):
// closed forms (a 2x2 companion matrix; PD on a frictionless mass, whose loop is that matrix),
// the nested automatic derivatives of A against central differences of the linearisation (W1 with
// the motor lag, whose states move with the gains), the optimiser's pole rows on the W1 problem
// against central differences of the pole analysis, and the fall-back to differences at a
// repeated eigenvalue; the optimiser's evaluations without the pole kinds.
#include "design/pole_sensitivity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "data/yaml_reader.h"
#include "design/design_evaluator.h"
#include "design/design_gradient.h"

namespace adaptune {
namespace {

std::string Examples() { return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/"; }

// A = [[0, 1], [-k, -c]]: lambda^2 + c lambda + k = 0, so for c^2 < 4k
// lambda = -c/2 +- i w with w = sqrt(k - c^2/4), and by implicit differentiation
// d lambda = -(lambda dc + dk) / (2 lambda + c); directions d/dk and d/dc.
TEST(PoleSensitivity, CompanionMatrixMatchesTheClosedForm) {
  for (const auto& [k, c] : std::vector<std::pair<double, double>>{{50.0, 10.0}, {40.0, 20.0}}) {
    Eigen::MatrixXd A(2, 2);
    A << 0, 1, -k, -c;
    Eigen::MatrixXd dk = Eigen::MatrixXd::Zero(2, 2), dc = dk;
    dk(1, 0) = -1;
    dc(1, 1) = -1;
    const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
    for (Eigen::Index i = 0; i < 2; ++i) {
      const EigenvalueSensitivity s = EigenvalueDerivative(A, lambda, i, {dk, dc}, 1e-9);
      ASSERT_TRUE(s.ok) << s.why;
      const std::complex<double> l = lambda[i];
      const std::complex<double> expect_k = -1.0 / (2.0 * l + c), expect_c = -l / (2.0 * l + c);
      EXPECT_LT(std::abs(s.d[0] - expect_k), 1e-14 * std::abs(expect_k)) << k << " " << c;
      EXPECT_LT(std::abs(s.d[1] - expect_c), 1e-14 * std::abs(expect_c)) << k << " " << c;
    }
  }
}

// A problem with every pole figure constrained: PD (tau = -Kd (e' + Lambda e)) on a frictionless
// mass M, in pd mode: A = [[0, 1], [-Kd Lambda / M, -Kd / M]].
DesignProblem PdOnAMass(double Kd, double Lambda) {
  const std::string text = R"(
base:
  plant:
    model: emps
    parameters: {M: 2, offset: 0}
    friction: {q: {kind: none}}
  controller:
    type: pd
    model: emps
    model_parameters: {M: 2, Fv: 0, Fc: 0, offset: 0}
    gains: {Kd: [)" + std::to_string(Kd) +
                           R"(], Lambda: [)" + std::to_string(Lambda) + R"(]}
  trajectory: {type: constant, q: [0], duration_s: 0.02}
  sampling: {mode: sampled, period_s: 0.01}
  integrator: {method: rk4, substeps: 1}
  duration_s: 0.02
variables:
  - {name: Kd, path: controller.gains.Kd, lower: 1, upper: 100, x0: )" +
                           std::to_string(Kd) + R"(}
  - {name: Lambda, path: controller.gains.Lambda, lower: 0.5, upper: 20, x0: )" +
                           std::to_string(Lambda) + R"(, scale: log}
objective:
  terms: [{output: q, metric: rms}]
constraints:
  all_stable: false
  poles:
    - {at_s: [0.01], mode: pd, max_abs_rad_s: 20, min_damping: 0.5, stable: true}
optimizer: {algorithm: slsqp, gradient: exact, max_evaluations: 10, threads: 1}
)";
  return ParseDesignProblem(LoadYamlText(text, "problem.yaml", {}));
}

// The optimiser's pole rows at x0 of `problem` (constraints after all_stable, before the rest):
// rows[i][j] = d c_i / d coordinate j.
std::vector<std::vector<double>> PoleRows(const DesignEvaluator& ev, int first, int count) {
  const OptimizationProblem op = ev.MakeOptimizationProblem();
  std::vector<Derivatives> d;
  op.evaluate_derivatives({op.x0}, &d);
  EXPECT_TRUE(d.at(0).ok);
  std::vector<std::vector<double>> rows(count);
  for (int i = 0; i < count; ++i)
    for (int j = 0; j < op.num_variables; ++j)
      rows[i].push_back(d[0].constraints[(first + i) * op.num_variables + j]);
  return rows;
}

// Complex pair lambda = -Kd / (2M) +- i w: |lambda| = sqrt(Kd Lambda / M), zeta = Kd / (2 M
// |lambda|), Re lambda = -Kd / (2M). With M = 2, Kd = 20, Lambda = 5: lambda = -5 +- 5i. The
// rows are d c / d coordinate (Lambda on a log scale: d/d log10 Lambda = Lambda ln 10 d/d Lambda)
// of c = |lambda| / 20 - 1, 0.5 - zeta, Re lambda.
TEST(PoleSensitivity, PdOnAMassRowsMatchTheClosedForm) {
  const double M = 2, Kd = 20, L = 5;
  DesignEvaluator ev(PdOnAMass(Kd, L));
  ASSERT_TRUE(ev.UsesExactGradients());
  const auto rows = PoleRows(ev, 0, 3);
  const double r = std::sqrt(Kd * L / M), chain = L * std::log(10.0);
  const double dr[2] = {L / (2 * M * r), Kd / (2 * M * r) * chain};
  const double dzeta[2] = {1 / (2 * M * r) - Kd / (2 * M * r * r) * dr[0],
                           -Kd / (2 * M * r * r) * dr[1]};
  const double dre[2] = {-1 / (2 * M), 0.0};
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(rows[0][j], dr[j] / 20, 1e-13) << j;
    EXPECT_NEAR(rows[1][j], -dzeta[j], 1e-13) << j;
    EXPECT_NEAR(rows[2][j], dre[j], 1e-13) << j;
  }
  EXPECT_EQ(ev.NumPoleRowChecks(), 1);
  EXPECT_EQ(ev.NumPoleDifferenceFallbacks(), 0);
}

// Kd = 40, Lambda = 5 puts a double (defective) pole at -10: no derivative there, so the rows
// are the central differences of the pole check, step fd_step_rel x the coordinate range, as the
// evaluations give them.
TEST(PoleSensitivity, RepeatedEigenvalueFallsBackToCentralDifferences) {
  const DesignProblem problem = PdOnAMass(40, 5);
  {
    Linearisation lin;
    lin.A.resize(2, 2);
    lin.A << 0, 1, -100, -20;
    lin.A_gain_derivatives = {Eigen::MatrixXd::Identity(2, 2)};
    const PoleFigureDerivatives f = DifferentiatePoleFigures(lin, nullptr);
    EXPECT_FALSE(f.ok);
    EXPECT_NE(f.why.find("of another"), std::string::npos) << f.why;
  }
  DesignEvaluator ev(problem);
  const OptimizationProblem op = ev.MakeOptimizationProblem();
  const auto rows = PoleRows(ev, 0, 3);
  EXPECT_EQ(ev.NumPoleDifferenceFallbacks(), 1);
  for (int j = 0; j < op.num_variables; ++j) {
    const double h = problem.optimizer.fd_step_rel * (op.upper[j] - op.lower[j]);
    std::vector<double> lo = op.x0, hi = op.x0;
    lo[j] -= h;
    hi[j] += h;
    std::vector<Evaluation> e;
    op.evaluate_batch({lo, hi}, &e);
    for (int i = 0; i < 3; ++i)
      EXPECT_EQ(rows[i][j], (e[1].constraints[i] - e[0].constraints[i]) / (hi[j] - lo[j]))
          << i << ", " << j;
  }
}

// W1's base with the motor lag kept (its states sit at tau*, which moves with the gains): the
// nested derivatives of A against central differences of Linearise along each variable (step
// 1e-6 of the value; truncation and rounding about 1e-9 of the entries' scale), and A itself
// unchanged.
TEST(PoleSensitivity, GainDerivativesOfAMatchCentralDifferences) {
  const DesignProblem problem = LoadDesignProblem(Examples() + "design_rt_robot_w1.yaml");
  const ExactGradientPlan plan = PlanExactGradients(problem);
  ASSERT_TRUE(plan.Supported()) << plan.unsupported;
  const std::vector<double> x = {12.0, 1.2, 5.0, 1000.0};
  const SimulationConfig c = BuildConfig(problem, x, nullptr);
  for (bool lag : {true, false}) {
    LinearisationOptions o;
    o.t_s = 0.27;
    o.mode = LinearisationOptions::kAdaptive;
    o.include_actuator_states = lag;
    const GainSensitivity g = ControllerSensitivity(plan, c, x);
    const Linearisation lin = LineariseWithGainDerivatives(c, o, g.d, static_cast<int>(x.size()));
    const Linearisation plain = Linearise(c, o);
    EXPECT_EQ(lin.A, plain.A);
    ASSERT_EQ(lin.A_gain_derivatives.size(), x.size());
    for (std::size_t j = 0; j < x.size(); ++j) {
      const double h = 1e-6 * x[j];
      std::vector<double> lo = x, hi = x;
      lo[j] -= h;
      hi[j] += h;
      const Eigen::MatrixXd fd = (Linearise(BuildConfig(problem, hi, nullptr), o).A -
                                  Linearise(BuildConfig(problem, lo, nullptr), o).A) /
                                 (2 * h);
      const double scale = std::max(1.0, fd.cwiseAbs().maxCoeff());
      EXPECT_LT((lin.A_gain_derivatives[j] - fd).cwiseAbs().maxCoeff(), 1e-7 * scale)
          << "lag " << lag << ", d/d " << problem.variables[j].name << "\n"
          << lin.A_gain_derivatives[j] << "\n--\n"
          << fd;
    }
  }
}

// The W1 problem (|lambda| <= 25 rad/s at four frozen instants on the controller's own model,
// adaptive) at x0 and at a second point: every pole row against central differences of the
// evaluated constraints (step 1e-7 of the coordinate range: O(h^2) truncation and 1e-16 / 1e-7
// rounding both far below the tolerance, 1e-6 of the row's largest entry).
TEST(PoleSensitivity, W1PoleRowsMatchCentralDifferencesOfThePoleAnalysis) {
  const DesignProblem problem = LoadDesignProblem(
      Examples() + "design_rt_robot_w1.yaml",
      {"optimizer.gradient=exact", "optimizer.algorithm=slsqp", "objective.epigraph=false"});
  DesignEvaluator ev(problem);
  const OptimizationProblem op = ev.MakeOptimizationProblem();
  const int n = op.num_variables, first = 1, count = 4;  // after all_stable
  for (const std::vector<double>& values :
       {problem.BaselineValues(), std::vector<double>{12.0, 1.2, 5.0, 1000.0}}) {
    const std::vector<double> x = ev.ToCoordinates(values);
    std::vector<Derivatives> d;
    op.evaluate_derivatives({x}, &d);
    ASSERT_TRUE(d.at(0).ok);
    for (int i = first; i < first + count; ++i) {
      std::vector<double> fd(n);
      double scale = 0.0;
      for (int j = 0; j < n; ++j) {
        const double h = 1e-7 * (op.upper[j] - op.lower[j]);
        std::vector<double> lo = x, hi = x;
        lo[j] -= h;
        hi[j] += h;
        std::vector<Evaluation> e;
        op.evaluate_batch({lo, hi}, &e);
        fd[j] = (e[1].constraints[i] - e[0].constraints[i]) / (2 * h);
        scale = std::max(scale, std::abs(fd[j]));
      }
      ASSERT_GT(scale, 0.0) << op.constraint_names[i];
      for (int j = 0; j < n; ++j)
        EXPECT_NEAR(d[0].constraints[i * n + j], fd[j], 1e-6 * scale)
            << op.constraint_names[i] << ", d/d " << op.variable_names[j];
    }
  }
  EXPECT_EQ(ev.NumPoleRowChecks(), 8);
  EXPECT_EQ(ev.NumPoleDifferenceFallbacks(), 0);
}

// The optimiser's evaluations skip the continuation that classifies an adaptive loop's poles by
// branch (no W1 constraint reads the kinds): the eigenvalues, their order and the constraint
// values are bit for bit those of the full analysis.
TEST(PoleSensitivity, OptimiserEvaluationsWithoutBranchKindsGiveTheSameConstraints) {
  const DesignProblem problem = LoadDesignProblem(Examples() + "design_rt_robot_w1.yaml");
  DesignEvaluator ev(problem);
  const std::vector<double> values = {12.0, 1.2, 5.0, 1000.0};
  const SimulationConfig c = BuildConfig(problem, values, nullptr);
  LinearisationOptions o;
  o.t_s = 0.5;
  o.include_actuator_states = false;
  const Linearisation lin = Linearise(c, o);
  PoleAnalysisOptions quick;
  quick.kinds_by_branch = false;
  const PoleAnalysis full = AnalysePoles(lin), fast = AnalysePoles(lin, quick);
  ASSERT_EQ(full.poles.size(), fast.poles.size());
  for (std::size_t k = 0; k < full.poles.size(); ++k) {
    EXPECT_EQ(full.poles[k].re, fast.poles[k].re) << k;
    EXPECT_EQ(full.poles[k].im, fast.poles[k].im) << k;
    EXPECT_EQ(full.poles[k].damping_ratio, fast.poles[k].damping_ratio) << k;
  }
  const OptimizationProblem op = ev.MakeOptimizationProblem();
  const std::vector<double> x = ev.ToCoordinates(values);
  std::vector<Evaluation> e;
  op.evaluate_batch({x}, &e);
  const DesignPointResult r = ev.EvaluateValues(ev.FromCoordinates(x));  // the same point
  ASSERT_EQ(r.constraints.size(), 5u);
  for (std::size_t i = 0; i < r.constraints.size(); ++i)
    EXPECT_EQ(e.at(0).constraints[i], r.constraints[i]) << ev.ConstraintNames()[i];
}

}  // namespace
}  // namespace adaptune
