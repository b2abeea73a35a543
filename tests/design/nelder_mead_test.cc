// The reference Nelder-Mead variant (design/nelder_mead.h): the first steps worked by hand, the
// exact budget (also inside a shrink), convergence, input checks, and benchmark W2's reference
// numbers from the shared spec.
#include "design/nelder_mead.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/w2_problem.h"
#include "design/optimizer.h"

namespace adaptune {
namespace {

double Rosenbrock(const std::vector<double>& x) {
  return std::pow(1 - x[0], 2) + 100 * std::pow(x[1] - x[0] * x[0], 2);
}

// Piecewise: steps at x0 = 0.7 and x1 = 0.4 make contractions fail, so the search shrinks.
double Bumpy(const std::vector<double>& x) {
  const double a = x[0] * x[0] - 1, b = x[1] * x[1] - 0.5;
  return a * a + b * b + 0.3 * x[0] * x[1] + (x[0] > 0.7 ? 0.5 : 0.0) + (x[1] < 0.4 ? 0.25 : 0.0);
}

TEST(NelderMeadTest, FirstStepsMatchTheHandComputation) {
  // f = (x - 3)^2 from x0 = 1: simplex {1, 1.05}. Sorted {1.05, 1}; centroid 1.05; reflection
  // 2 * 1.05 - 1 = 1.1 beats the best, so expansion 3 * 1.05 - 2 * 1 = 1.15 is tried and kept.
  // Next: {1.15, 1.05}, reflection 1.25, expansion 1.35 (kept), and so on.
  std::vector<double> xs;
  auto f = [&xs](const std::vector<double>& x) {
    xs.push_back(x[0]);
    return (x[0] - 3) * (x[0] - 3);
  };
  NelderMeadOptions o;
  o.max_evaluations = 6;
  NelderMeadSummary s = NelderMead(f, {1.0}, o);
  const std::vector<double> expected{1.0, 1.05, 1.1, 1.15, 1.25, 1.35};
  ASSERT_EQ(xs.size(), expected.size());
  for (std::size_t k = 0; k < xs.size(); ++k) EXPECT_NEAR(xs[k], expected[k], 1e-15) << k;
  EXPECT_EQ(s.num_evaluations, 6);
  EXPECT_EQ(s.status, NelderMeadSummary::kBudgetExhausted);
  EXPECT_DOUBLE_EQ(s.f_x0, 4.0);
  EXPECT_NEAR(s.x_best[0], 1.35, 1e-15);
  EXPECT_NEAR(s.f_best, 1.65 * 1.65, 1e-14);
  EXPECT_EQ(s.num_shrinks, 0);
}

TEST(NelderMeadTest, ZeroEntriesGetTheZeroStep) {
  std::vector<std::vector<double>> pts;
  auto f = [&pts](const std::vector<double>& x) {
    pts.push_back(x);
    return x[0] * x[0] + x[1] * x[1];
  };
  NelderMeadOptions o;
  o.max_evaluations = 3;
  NelderMead(f, {0.0, 2.0}, o);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts[1], (std::vector<double>{0.00025, 2.0}));
  EXPECT_EQ(pts[2], (std::vector<double>{0.0, 2.1}));
}

TEST(NelderMeadTest, BudgetIsExactAlsoInsideAShrink) {
  // Every budget from 1 to 220 on a function that shrinks often: always exactly that many
  // evaluations, and the best value never gets worse with a larger budget.
  NelderMeadOptions o;
  o.max_evaluations = 220;
  NelderMeadSummary full = NelderMead(Bumpy, {1.0, 1.0}, o);
  ASSERT_GT(full.num_shrinks, 3);
  double previous_best = 1e300;
  for (int budget = 1; budget <= 220; ++budget) {
    int calls = 0;
    o.max_evaluations = budget;
    NelderMeadSummary s = NelderMead(
        [&calls](const std::vector<double>& x) {
          ++calls;
          return Bumpy(x);
        },
        {1.0, 1.0}, o);
    ASSERT_EQ(calls, budget);
    ASSERT_EQ(s.num_evaluations, budget);
    ASSERT_EQ(s.history.size(), static_cast<std::size_t>(budget));
    // A prefix of the longer run: the search does not depend on the budget.
    for (int k = 0; k < budget; ++k) ASSERT_EQ(s.history[k], full.history[k]) << budget;
    EXPECT_LE(s.f_best, previous_best);
    previous_best = s.f_best;
  }
}

TEST(NelderMeadTest, ReachesRosenbrockOptimumAndStopsOnTolerances) {
  NelderMeadOptions o;
  o.max_evaluations = 5000;
  o.stop_on_tolerances = true;
  o.x_tol = 1e-10;
  o.f_tol = 1e-14;
  NelderMeadSummary s = NelderMead(Rosenbrock, {-1.2, 1.0}, o);
  EXPECT_EQ(s.status, NelderMeadSummary::kConverged) << s.BriefReport();
  EXPECT_LT(s.num_evaluations, 5000);
  EXPECT_NEAR(s.x_best[0], 1.0, 1e-6);
  EXPECT_NEAR(s.x_best[1], 1.0, 2e-6);
  EXPECT_DOUBLE_EQ(s.f_x0, 24.2);
}

TEST(NelderMeadTest, AgreesWithNloptNelderMeadOnASmoothFunction) {
  // Two implementations of the simplex method reach the same minimum of a smooth bowl.
  auto bowl = [](const std::vector<double>& x) {
    return std::pow(x[0] - 0.5, 2) + 3 * std::pow(x[1] + 0.25, 2) + 0.5 * x[0] * x[1] + 1.0;
  };
  NelderMeadOptions o;
  o.max_evaluations = 2000;
  o.stop_on_tolerances = true;
  o.x_tol = 1e-10;
  o.f_tol = 1e-14;
  NelderMeadSummary ref = NelderMead(bowl, {2.0, 1.0}, o);
  OptimizationProblem p;
  p.num_variables = 2;
  p.lower = {-5, -5};
  p.upper = {5, 5};
  p.x0 = {2.0, 1.0};
  p.evaluate_batch = [&bowl](const std::vector<std::vector<double>>& pts,
                             std::vector<Evaluation>* out) {
    out->clear();
    for (const auto& x : pts) out->push_back({bowl(x), {}, true});
  };
  OptimizerOptions oo;
  oo.algorithm = "neldermead";
  oo.max_evaluations = 2000;
  oo.x_tol_rel = 1e-12;
  oo.f_tol_rel = 1e-15;
  OptimizerSummary nl = Minimize(p, oo);
  // Stationarity: 2 (x - 0.5) + 0.5 y = 0, 6 (y + 0.25) + 0.5 x = 0.
  const double det = 2 * 6 - 0.25;
  const double x_star = (2 * 0.5 * 6 - 0.5 * (-6 * 0.25)) / det;
  const double y_star = (2 * (-6 * 0.25) - 0.5 * (2 * 0.5)) / det;
  EXPECT_NEAR(ref.x_best[0], x_star, 1e-6);
  EXPECT_NEAR(ref.x_best[1], y_star, 1e-6);
  EXPECT_NEAR(nl.x_best[0], x_star, 1e-5);
  EXPECT_NEAR(nl.x_best[1], y_star, 1e-5);
  EXPECT_NEAR(ref.f_best, nl.best.objective, 1e-10);
}

TEST(NelderMeadTest, InvalidOptionsNameFieldValueAndRule) {
  auto message = [](const NelderMeadOptions& o, std::vector<double> x0 = {1.0}) -> std::string {
    try {
      NelderMead(Rosenbrock, x0, o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no exception)";
  };
  NelderMeadOptions o;
  o.max_evaluations = 0;
  EXPECT_EQ(message(o), "nelder-mead options: max_evaluations = 0; expected > 0");
  o = {};
  o.expansion = 0.9;
  EXPECT_EQ(message(o), "nelder-mead options: expansion = 0.9; expected > 1 and > reflection = 1");
  o = {};
  o.contraction = 1.0;
  EXPECT_EQ(message(o), "nelder-mead options: contraction = 1; expected in (0, 1)");
  o = {};
  o.shrink = -0.5;
  EXPECT_EQ(message(o), "nelder-mead options: shrink = -0.5; expected in (0, 1)");
  o = {};
  o.initial_step_rel = 0;
  EXPECT_EQ(message(o), "nelder-mead options: initial_step_rel = 0; expected finite and != 0");
  EXPECT_EQ(message({}, {}), "nelder-mead: x0 is empty; expected >= 1 entry");
}

// Benchmark W2 (benchmarks.md): 200 evaluations of the W1 design objective with the reference
// variant reproduce the spec's best J, best x and J(x0).
TEST(NelderMeadTest, W2ReproducesTheSpecReference) {
  const bench::W2Problem w2;
  NelderMeadOptions o;
  o.max_evaluations = 200;
  NelderMeadSummary s =
      NelderMead([&w2](const std::vector<double>& x) { return w2.Objective(x); }, w2.x0, o);
  std::cout << "  " << s.BriefReport() << "\n";
  EXPECT_EQ(s.num_evaluations, 200);
  EXPECT_NEAR(s.f_x0, 0.1120543867, 1e-10);
  EXPECT_NEAR(s.f_best, 0.049729609780, 1e-11);
  const std::vector<double> x_ref{11.99996, 1.27224, 0.10447, 4.78894};  // 5 decimals in the spec
  ASSERT_EQ(s.x_best.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.x_best[i], x_ref[i], 5e-6) << i;
  EXPECT_EQ(w2.rejected, 0);
}

}  // namespace
}  // namespace adaptune
