// Exact design gradients (design/design_gradient.h): the differentiated loop's values against
// the simulator's, its derivatives against central differences of the simulator on the W1
// RT-robot problem and the XY table, a closed-form case (PD on a frictionless mass over two
// control periods), the fall-back for what the exact path does not cover, and optimiser runs
// with exact derivatives against finite differences.
#include "design/design_gradient.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "data/yaml_reader.h"
#include "design/design_evaluator.h"
#include "design/design_run.h"
#include "design/optimizer.h"

namespace adaptune {
namespace {

std::string Examples() { return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/"; }

DesignProblem FromText(const std::string& text) {
  return ParseDesignProblem(LoadYamlText(text, "problem.yaml", {}));
}

DesignProblem Load(const std::string& file, const std::vector<std::string>& set = {}) {
  return LoadDesignProblem(Examples() + file, set);
}

// One-sided differences of every scenario's value (the double simulator) with respect to the
// variable values, step rel x the value: [scenario][variable] = {backward, forward}.
std::vector<std::vector<std::pair<double, double>>> Differences(const DesignEvaluator& ev,
                                                                const std::vector<double>& values,
                                                                double rel) {
  const DesignProblem& pb = ev.Problem();
  const std::size_t nv = values.size(), ns = pb.scenarios.size();
  std::vector<std::vector<std::pair<double, double>>> d(ns,
                                                        std::vector<std::pair<double, double>>(nv));
  for (std::size_t j = 0; j < nv; ++j) {
    const double h = rel * std::abs(values[j]);
    std::vector<double> lo = values, hi = values;
    lo[j] -= h;
    hi[j] += h;
    const auto r = ev.EvaluateValues(std::vector<std::vector<double>>{lo, values, hi});
    for (std::size_t s = 0; s < ns; ++s)
      d[s][j] = {(r[1].scenarios[s].value - r[0].scenarios[s].value) / h,
                 (r[2].scenarios[s].value - r[1].scenarios[s].value) / h};
  }
  return d;
}

// Every scenario of `problem` at `values`: the differentiated run scores what the simulator
// scores (the same operations on the value parts; 1e-12 relative allows a different summation
// order in a fixed-size Eigen product), and its derivatives match the central differences within
// `tol` of the gradient's largest entry wherever the point lies inside one smooth piece of the
// discretised loop (the forward and backward differences agree within `tol`); at a kink (a tie
// of max |e| between two instants, a stage's sign(r') flipping inside the step) the differences
// straddle two pieces and are not compared. At least `min_share` of the entries are compared.
void ExpectExactMatchesDifferences(const DesignProblem& problem, const std::vector<double>& values,
                                   double rel_step, double tol, double min_share) {
  DesignEvaluator ev(problem);
  const ExactGradientPlan plan = PlanExactGradients(problem);
  ASSERT_TRUE(plan.Supported()) << plan.unsupported;
  const DesignPointResult direct = ev.EvaluateValues(values);
  const auto fd = Differences(ev, values, rel_step);
  int compared = 0, total = 0;
  for (std::size_t s = 0; s < problem.scenarios.size(); ++s) {
    const SimulationConfig c = BuildConfig(problem, values, &problem.scenarios[s]);
    SimulationOptions o = c.options;
    if (!problem.objective.window_s.empty()) {
      o.window_start_s = problem.objective.window_s[0];
      o.window_end_s = problem.objective.window_s[1];
    }
    const ScenarioDerivatives d =
        DifferentiateScenario(problem.objective, c, o, ControllerSensitivity(plan, c, values));
    ASSERT_TRUE(d.ok) << problem.scenarios[s].name;
    ASSERT_TRUE(direct.scenarios[s].Ok()) << problem.scenarios[s].name;
    EXPECT_NEAR(d.value, direct.scenarios[s].value, 1e-12 * std::abs(direct.scenarios[s].value))
        << problem.scenarios[s].name;
    double scale = 0.0;
    for (const auto& [bwd, fwd] : fd[s]) scale = std::max(scale, std::abs(bwd + fwd) / 2);
    ASSERT_GT(scale, 0.0);
    for (std::size_t j = 0; j < values.size(); ++j) {
      const auto [bwd, fwd] = fd[s][j];
      ++total;
      if (std::abs(fwd - bwd) > tol * scale) continue;  // a kink between x - h and x + h
      ++compared;
      EXPECT_NEAR(d.d_value[j], (bwd + fwd) / 2, tol * scale)
          << problem.scenarios[s].name << ", d/d " << problem.variables[j].name;
    }
  }
  EXPECT_GE(compared, min_share * total) << compared << " of " << total << " compared";
}

// W1 (RT-robot, Coulomb + viscous friction, motor lag, 1 kHz, worst case of max|r~| + max|phi~|
// over six scenarios) at x0 and at a second point. max |e| is differentiated at the sample of
// the maximum and sign(r') with derivative zero; both are exact for the branch the run takes.
// The discretised loop is only piecewise smooth (at x0 central differences with steps of 1e-4
// and 1e-3 of the value are off by up to 4 %), so the differences take a step of 1e-6 of the
// value, where inside one piece they agree with the exact derivative to about 1e-7 of the
// gradient (truncation O(h^2), rounding 1e-16 / 1e-6 of the figure); the tolerance is 1e-4 of
// the gradient's largest entry. At x0 every entry lies inside a piece; at the second point some
// sit on a kink and are skipped (at least 75 % are compared).
TEST(ExactGradient, W1MatchesCentralDifferences) {
  const DesignProblem problem = Load("design_rt_robot_w1.yaml", {"optimizer.gradient=exact"});
  ExpectExactMatchesDifferences(problem, problem.BaselineValues(), 1e-6, 1e-4, 1.0);
  ExpectExactMatchesDifferences(problem, {12.0, 1.2, 5.0, 1000.0}, 1e-6, 1e-4, 0.75);
}

// A second plant and controller model: the XY table (two decoupled axes with Coulomb friction,
// mass_coulomb_2, 125 Hz), omega0 and beta per axis and four Gamma^-1 entries (eight variables:
// the Jet of dimension 8), over a shortened run.
TEST(ExactGradient, XyTableMatchesCentralDifferences) {
  const DesignProblem problem =
      Load("design_xy_table_5_18.yaml", {"optimizer.gradient=exact", "constraints.poles=[]"});
  ExpectExactMatchesDifferences(problem, problem.BaselineValues(), 1e-6, 1e-4, 1.0);
}

// PD (tau = -Kd (e' + Lambda e)) on a frictionless mass M held at 0 from e(0) = e0 at rest, two
// control periods T with the command held (RK4 is exact for the double integrator): with
// c = T^2 / (2 M), d = T / M
//   tau0 = -Kd Lambda e0,  x1 = e0 + c tau0,  v1 = d tau0,
//   tau1 = -Kd (v1 + Lambda x1),  x2 = x1 + T v1 + c tau1,
// and rms = sqrt((e0^2 + x1^2 + x2^2) / 3). Its derivatives with respect to Kd and Lambda by the
// chain rule are the exact answer up to rounding.
TEST(ExactGradient, PdOnAMassMatchesTheClosedForm) {
  const double M = 2.0, T = 0.01, e0 = 0.01, Kd = 40.0, L = 5.0;
  const std::string text = R"(
base:
  plant:
    model: emps
    parameters: {M: 2, offset: 0}
    friction: {q: {kind: none}}
    initial_state: [0.01, 0]
  controller:
    type: pd
    model: emps
    model_parameters: {M: 2, Fv: 0, Fc: 0, offset: 0}
    gains: {Kd: [40], Lambda: [5]}
  trajectory: {type: constant, q: [0], duration_s: 0.02}
  sampling: {mode: sampled, period_s: 0.01}
  integrator: {method: rk4, substeps: 1}
  duration_s: 0.02
variables:
  - {name: Kd, path: controller.gains.Kd, lower: 1, upper: 100, x0: 40}
  - {name: Lambda, path: controller.gains.Lambda, lower: 1, upper: 20, x0: 5}
objective:
  terms: [{output: q, metric: rms}]
constraints: {all_stable: false}
optimizer: {algorithm: slsqp, gradient: exact, max_evaluations: 10, threads: 1}
)";
  const DesignProblem problem = FromText(text);
  const double c = T * T / (2 * M), d = T / M;
  const double tau0 = -Kd * L * e0, x1 = e0 + c * tau0, v1 = d * tau0;
  const double tau1 = -Kd * (v1 + L * x1), x2 = x1 + T * v1 + c * tau1;
  const double rms = std::sqrt((e0 * e0 + x1 * x1 + x2 * x2) / 3);
  // [d/dKd, d/dLambda]
  const double dtau0[2] = {-L * e0, -Kd * e0};
  double grad[2];
  for (int k = 0; k < 2; ++k) {
    const double dx1 = c * dtau0[k], dv1 = d * dtau0[k];
    const double dtau1 =
        k == 0 ? -(v1 + L * x1) - Kd * (dv1 + L * dx1) : -Kd * (dv1 + x1 + L * dx1);
    const double dx2 = dx1 + T * dv1 + c * dtau1;
    grad[k] = (x1 * dx1 + x2 * dx2) / (3 * rms);
  }
  const SimulationConfig cfg = BuildConfig(problem, problem.BaselineValues(), nullptr);
  const ScenarioDerivatives sd = DifferentiateScenario(
      problem.objective, cfg, cfg.options,
      ControllerSensitivity(PlanExactGradients(problem), cfg, problem.BaselineValues()));
  ASSERT_TRUE(sd.ok);
  EXPECT_NEAR(sd.value, rms, 1e-15);
  EXPECT_NEAR(sd.d_value[0], grad[0], 1e-12 * std::abs(grad[0]));
  EXPECT_NEAR(sd.d_value[1], grad[1], 1e-12 * std::abs(grad[1]));
}

// What the exact path does not cover falls back to finite differences, and says so.
TEST(ExactGradient, UncoveredProblemsFallBackWithTheReason) {
  const DesignProblem rfpt =
      Load("design_agv_rfpt.yaml", {"optimizer.gradient=exact", "optimizer.algorithm=slsqp"});
  DesignEvaluator ev(rfpt);
  EXPECT_FALSE(ev.UsesExactGradients());
  EXPECT_FALSE(static_cast<bool>(ev.MakeOptimizationProblem().evaluate_derivatives));
  EXPECT_NE(ev.GradientNote().find("finite differences (exact gradients not available: "),
            std::string::npos)
      << ev.GradientNote();
  const DesignProblem observer =
      Load("design_xy_table_5_18_observer.yaml", {"optimizer.gradient=exact"});
  EXPECT_EQ(PlanExactGradients(observer).unsupported,
            "plant.sensors (noise or quantisation in the loop)");
  // Not asked: no note, no derivatives; asked on a derivative-free algorithm: a note.
  const DesignProblem w1 = Load("design_rt_robot_w1.yaml");
  EXPECT_EQ(DesignEvaluator(w1).GradientNote(), "");
  EXPECT_FALSE(
      static_cast<bool>(DesignEvaluator(w1).MakeOptimizationProblem().evaluate_derivatives));
  const DesignProblem w1_cobyla = Load("design_rt_robot_w1.yaml", {"optimizer.gradient=exact"});
  EXPECT_EQ(DesignEvaluator(w1_cobyla).GradientNote(),
            "gradient: exact has no effect: cobyla does not use gradients");
}

TEST(ExactGradient, BadGradientOptionNamesFieldAndChoices) {
  try {
    Load("design_rt_robot_w1.yaml", {"optimizer.gradient=adjoint"});
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("optimizer.gradient"), std::string::npos) << what;
    EXPECT_NE(what.find("adjoint"), std::string::npos) << what;
    EXPECT_NE(what.find("expected one of finite_difference, exact"), std::string::npos) << what;
  }
}

// The optimiser's derivatives (epigraph rows, pole rows by eigenvalue sensitivities, chain rule of
// the log-scaled variables) against central differences of the optimiser's own evaluations.
TEST(ExactGradient, OptimizerDerivativesMatchDifferencesOfTheEvaluations) {
  const DesignProblem problem = Load("design_rt_robot_w1.yaml", {"optimizer.gradient=exact"});
  DesignEvaluator ev(problem);
  const OptimizationProblem op = ev.MakeOptimizationProblem();
  ASSERT_TRUE(static_cast<bool>(op.evaluate_derivatives));
  std::vector<double> x = op.x0;
  std::vector<Derivatives> d;
  op.evaluate_derivatives({x}, &d);
  ASSERT_EQ(d.size(), 1u);
  ASSERT_TRUE(d[0].ok);
  const int n = op.num_variables, m = op.num_constraints;
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * (op.upper[j] - op.lower[j]);
    std::vector<double> lo = x, hi = x;
    lo[j] -= h;
    hi[j] += h;
    std::vector<Evaluation> e;
    op.evaluate_batch({lo, hi}, &e);
    EXPECT_NEAR(d[0].objective[j], (e[1].objective - e[0].objective) / (2 * h), 1e-6);
    for (int i = 0; i < m; ++i) {
      const double fd = (e[1].constraints[i] - e[0].constraints[i]) / (2 * h);
      EXPECT_NEAR(d[0].constraints[i * n + j], fd, 1e-4 * std::max(1.0, std::abs(fd)))
          << op.constraint_names[i] << ", d/d " << op.variable_names[j];
    }
  }
}

// Rosenbrock with its exact gradient: SLSQP, MMA and LBFGS reach the minimum (1, 1) with exact
// derivatives, counting one derivative evaluation per gradient, and with finite differences.
TEST(ExactGradient, GradientAlgorithmsUseTheProblemsDerivatives) {
  OptimizationProblem p;
  p.num_variables = 2;
  p.lower = {-2, -2};
  p.upper = {2, 2};
  p.x0 = {-1.2, 1};
  p.evaluate_batch = [](const std::vector<std::vector<double>>& pts, std::vector<Evaluation>* out) {
    out->clear();
    for (const auto& x : pts) {
      Evaluation e;
      e.objective = 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2);
      out->push_back(e);
    }
  };
  const OptimizationProblem fd = p;
  p.evaluate_derivatives = [](const std::vector<std::vector<double>>& pts,
                              std::vector<Derivatives>* out) {
    out->clear();
    for (const auto& x : pts) {
      Derivatives d;
      d.objective = {-400 * x[0] * (x[1] - x[0] * x[0]) - 2 * (1 - x[0]),
                     200 * (x[1] - x[0] * x[0])};
      out->push_back(d);
    }
  };
  // MMA's conservative approximations creep along Rosenbrock's valley: a looser tolerance.
  for (const auto& [algorithm, tol] : std::vector<std::pair<std::string, double>>{
           {"slsqp", 1e-3}, {"mma", 5e-2}, {"lbfgs", 1e-3}}) {
    OptimizerOptions o;
    o.algorithm = algorithm;
    o.max_evaluations = 3000;
    o.x_tol_rel = 1e-10;
    o.f_tol_rel = 1e-14;
    const OptimizerSummary exact = Minimize(p, o);
    EXPECT_TRUE(exact.IsSolutionUsable()) << algorithm << ": " << exact.message;
    EXPECT_GT(exact.num_derivative_evaluations, 0) << algorithm;
    EXPECT_NEAR(exact.x_best[0], 1.0, tol) << algorithm;
    EXPECT_NEAR(exact.x_best[1], 1.0, 2 * tol) << algorithm;
    o.fd_central = true;
    const OptimizerSummary differences = Minimize(fd, o);
    EXPECT_EQ(differences.num_derivative_evaluations, 0) << algorithm;
    EXPECT_LE(exact.best.objective, differences.best.objective + 1e-8) << algorithm;
  }
}

// A small design: W1 over one scenario (nominal plant, 70 % estimates), omega0 and beta, the
// run shortened to 0.8 s. SLSQP with exact gradients reaches the same or a better optimum than
// SLSQP with central differences, with fewer simulations.
TEST(ExactGradient, SlsqpWithExactGradientsMatchesFiniteDifferencesOnASmallDesign) {
  const std::string text = "base:\n  config: " + Examples() +
                           "w1_rt_sim.yaml\n"
                           "  set:\n"
                           "    controller.gains: {omega0_rad_s: 10, beta: 1, working_point: "
                           "[0.3333333333333333]}\n"
                           "    controller.initial_estimates: {fraction: 0.7, P4: 10}\n"
                           "    duration_s: 0.8\n"
                           "variables:\n"
                           "  - {name: w0, path: controller.gains.omega0_rad_s, lower: 4, upper: "
                           "25, x0: 10}\n"
                           "  - {name: beta, path: controller.gains.beta, lower: 0.3, upper: 3, "
                           "x0: 1}\n"
                           "objective:\n"
                           "  terms: [{output: r, metric: rms}, {output: phi, metric: rms}]\n"
                           "optimizer: {algorithm: slsqp, max_evaluations: 200, fd_central: true, "
                           "x_tol_rel: 1e-8, f_tol_rel: 1e-10, threads: 2}\n";
  DesignProblem exact = FromText(text);
  exact.gradient = GradientMode::kExact;
  const DesignProblem differences = FromText(text);
  const DesignRunSummary a = RunDesign(exact);
  const DesignRunSummary b = RunDesign(differences);
  ASSERT_TRUE(a.IsSolutionUsable()) << a.BriefReport();
  ASSERT_TRUE(b.IsSolutionUsable()) << b.BriefReport();
  EXPECT_GT(a.optimizer.num_derivative_evaluations, 0);
  EXPECT_LE(a.optimum.objective, b.optimum.objective * (1 + 1e-6)) << a.BriefReport() << "\n"
                                                                   << b.BriefReport();
  EXPECT_LT(a.optimum.objective, a.baseline.objective);
  EXPECT_LT(a.optimizer.num_evaluations + a.optimizer.num_derivative_evaluations,
            b.optimizer.num_evaluations);
}

}  // namespace
}  // namespace adaptune
