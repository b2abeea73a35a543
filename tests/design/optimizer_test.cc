// The NLopt/Ipopt minimiser (design/optimizer.h, docs/optimizer.md): known optima, a constrained
// quadratic with a closed-form KKT point, exact budgets, determinism, infeasibility, input checks.
#include "design/optimizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace adaptune {
namespace {

// Counts the points and batches the optimiser asks for.
struct CallLog {
  int points = 0;
  std::vector<int> batch_sizes;
  std::vector<std::vector<double>> first_batch;
};

// Rosenbrock f = (1 - x)^2 + 100 (y - x^2)^2 on [-2, 2]^2, minimum 0 at (1, 1).
OptimizationProblem Rosenbrock(CallLog* log = nullptr) {
  OptimizationProblem p;
  p.num_variables = 2;
  p.lower = {-2, -2};
  p.upper = {2, 2};
  p.x0 = {-1.2, 1.0};
  p.evaluate_batch = [log](const std::vector<std::vector<double>>& pts,
                           std::vector<Evaluation>* out) {
    if (log) {
      if (log->batch_sizes.empty()) log->first_batch = pts;
      log->points += static_cast<int>(pts.size());
      log->batch_sizes.push_back(static_cast<int>(pts.size()));
    }
    out->clear();
    for (const auto& x : pts) {
      Evaluation e;
      e.objective = std::pow(1 - x[0], 2) + 100 * std::pow(x[1] - x[0] * x[0], 2);
      out->push_back(e);
    }
  };
  return p;
}

// min (x - 2)^2 + (y - 1)^2 s.t. x + y - 2 <= 0 and x^2 - y - 3 <= 0 on [-5, 5]^2. KKT: the
// first constraint is active, x* = (1.5, 0.5), f* = 0.5, multiplier 1; the second is inactive
// (c_2 = -1.25).
OptimizationProblem ConstrainedQuadratic(CallLog* log = nullptr) {
  OptimizationProblem p;
  p.num_variables = 2;
  p.lower = {-5, -5};
  p.upper = {5, 5};
  p.x0 = {0.0, 0.0};
  p.num_constraints = 2;
  p.constraint_names = {"sum", "parabola"};
  p.evaluate_batch = [log](const std::vector<std::vector<double>>& pts,
                           std::vector<Evaluation>* out) {
    if (log) {
      log->points += static_cast<int>(pts.size());
      log->batch_sizes.push_back(static_cast<int>(pts.size()));
    }
    out->clear();
    for (const auto& x : pts) {
      Evaluation e;
      e.objective = std::pow(x[0] - 2, 2) + std::pow(x[1] - 1, 2);
      e.constraints = {x[0] + x[1] - 2, x[0] * x[0] - x[1] - 3};
      out->push_back(e);
    }
  };
  return p;
}

OptimizerOptions Options(const std::string& algorithm, int max_evaluations) {
  OptimizerOptions o;
  o.algorithm = algorithm;
  o.max_evaluations = max_evaluations;
  o.x_tol_rel = 1e-10;
  o.f_tol_rel = 1e-14;
  return o;
}

TEST(OptimizerTest, LocalAlgorithmsReachRosenbrockOptimum) {
  for (const char* algorithm : {"bobyqa", "sbplx", "neldermead"}) {
    SCOPED_TRACE(algorithm);
    CallLog log;
    OptimizerSummary s = Minimize(Rosenbrock(&log), Options(algorithm, 5000));
    ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
    EXPECT_EQ(s.status, OptimizerSummary::kConverged) << s.BriefReport();
    ASSERT_EQ(s.x_best.size(), 2u);
    EXPECT_NEAR(s.x_best[0], 1.0, 1e-4);
    EXPECT_NEAR(s.x_best[1], 1.0, 2e-4);
    EXPECT_LT(s.best.objective, 1e-8);
    EXPECT_DOUBLE_EQ(s.initial_objective, 24.2);  // f(-1.2, 1)
    // Every point that reached evaluate_batch is one counted evaluation and one history entry.
    EXPECT_EQ(s.num_evaluations, log.points);
    ASSERT_EQ(static_cast<int>(s.history.size()), s.num_evaluations);
    EXPECT_EQ(s.history.front().evaluation, 1);
    EXPECT_DOUBLE_EQ(s.history.front().objective, 24.2);
    EXPECT_DOUBLE_EQ(s.history.back().best_feasible, s.best.objective);
    for (size_t k = 1; k < s.history.size(); ++k)
      EXPECT_LE(s.history[k].best_feasible, s.history[k - 1].best_feasible);
  }
}

TEST(OptimizerTest, CobylaMeetsClosedFormKktPoint) {
  OptimizerSummary s = Minimize(ConstrainedQuadratic(), Options("cobyla", 2000));
  ASSERT_EQ(s.status, OptimizerSummary::kConverged) << s.message;
  EXPECT_NEAR(s.x_best[0], 1.5, 1e-5);
  EXPECT_NEAR(s.x_best[1], 0.5, 1e-5);
  EXPECT_NEAR(s.best.objective, 0.5, 1e-5);
  ASSERT_EQ(s.best.constraints.size(), 2u);
  EXPECT_LE(s.best.constraints[0], 1e-6);  // active
  EXPECT_NEAR(s.best.constraints[0], 0.0, 1e-5);
  EXPECT_NEAR(s.best.constraints[1], -1.25, 1e-4);  // inactive
}

TEST(OptimizerTest, PenaltyReportsBestFeasiblePointNotPenalisedOne) {
  // BOBYQA minimises f + w * max(0, c_1)^2, whose minimiser lies outside the feasible set:
  // stationarity along (1, 1) gives c_1 = 1 / (1 + 2 w) and x = (2, 1) - w c_1 (1, 1). The summary
  // reports the best feasible evaluated point instead, which is truly feasible and close to the
  // KKT point (within O(1/w) in objective).
  const double w = 100.0;
  std::vector<std::vector<double>> visited;
  OptimizationProblem p = ConstrainedQuadratic();
  OptimizationProblem base = ConstrainedQuadratic();
  p.evaluate_batch = [&visited, base](const std::vector<std::vector<double>>& pts,
                                      std::vector<Evaluation>* out) {
    visited.insert(visited.end(), pts.begin(), pts.end());
    base.evaluate_batch(pts, out);
  };
  OptimizerOptions o = Options("bobyqa", 3000);
  o.penalty_weight = w;
  OptimizerSummary s = Minimize(p, o);
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  EXPECT_LE(s.best.constraints[0], o.constraint_tol);
  EXPECT_LE(s.best.constraints[1], o.constraint_tol);
  EXPECT_GE(s.best.objective, 0.5 - 1e-9);  // no feasible point beats the KKT value
  EXPECT_LT(s.best.objective, 0.5 + 0.02);
  // The visited point with the smallest penalised value is the penalised minimiser.
  double best_penalised = 1e300;
  std::vector<double> x_penalised;
  for (const auto& x : visited) {
    double c1 = std::max(0.0, x[0] + x[1] - 2), c2 = std::max(0.0, x[0] * x[0] - x[1] - 3);
    double v = std::pow(x[0] - 2, 2) + std::pow(x[1] - 1, 2) + w * (c1 * c1 + c2 * c2);
    if (v < best_penalised) best_penalised = v, x_penalised = x;
  }
  const double c1 = 1 / (1 + 2 * w);
  EXPECT_NEAR(x_penalised[0], 2 - w * c1, 1e-5);
  EXPECT_NEAR(x_penalised[1], 1 - w * c1, 1e-5);
}

TEST(OptimizerTest, EvaluationBudgetIsExactForEveryNloptAlgorithm) {
  for (const char* algorithm :
       {"bobyqa", "cobyla", "sbplx", "neldermead", "direct-l", "crs2", "isres", "mlsl"}) {
    for (int starts : {1, 3}) {
      SCOPED_TRACE(std::string(algorithm) + " starts " + std::to_string(starts));
      CallLog log;
      OptimizerOptions o = Options(algorithm, 37);
      o.x_tol_rel = 0;
      o.f_tol_rel = 0;
      o.num_starts = starts;
      OptimizerSummary s = Minimize(Rosenbrock(&log), o);
      EXPECT_EQ(log.points, 37);
      EXPECT_EQ(s.num_evaluations, 37);
      EXPECT_EQ(s.history.size(), 37u);
      EXPECT_EQ(s.status, OptimizerSummary::kBudgetExhausted) << s.message;
      EXPECT_TRUE(s.IsSolutionUsable());
      // The start points come first, as one batch, x0 first.
      ASSERT_FALSE(log.batch_sizes.empty());
      EXPECT_EQ(log.batch_sizes[0], starts);
      EXPECT_EQ(log.first_batch[0], (std::vector<double>{-1.2, 1.0}));
    }
  }
}

TEST(OptimizerTest, ConstrainedBudgetCountsObjectiveAndConstraintsOnce) {
  for (const char* algorithm : {"cobyla", "isres"}) {
    SCOPED_TRACE(algorithm);
    CallLog log;
    OptimizerOptions o = Options(algorithm, 50);
    o.x_tol_rel = 0;
    o.f_tol_rel = 0;
    OptimizerSummary s = Minimize(ConstrainedQuadratic(&log), o);
    EXPECT_EQ(log.points, 50);
    EXPECT_EQ(s.num_evaluations, 50);
  }
}

TEST(OptimizerTest, SameSeedGivesIdenticalResultsBitForBit) {
  for (const char* algorithm : {"crs2", "isres", "mlsl", "direct-l", "bobyqa"}) {
    SCOPED_TRACE(algorithm);
    OptimizerOptions o = Options(algorithm, 300);
    o.num_starts = 3;
    o.seed = 42;
    OptimizerSummary a = Minimize(ConstrainedQuadratic(), o);
    OptimizerSummary b = Minimize(ConstrainedQuadratic(), o);
    ASSERT_EQ(a.x_best.size(), 2u);
    EXPECT_EQ(a.x_best, b.x_best);  // exact comparison of doubles
    EXPECT_EQ(a.best.objective, b.best.objective);
    ASSERT_EQ(a.history.size(), b.history.size());
    for (size_t k = 0; k < a.history.size(); ++k)
      ASSERT_EQ(a.history[k].objective, b.history[k].objective) << "evaluation " << k + 1;
  }
}

TEST(OptimizerTest, SeedChangesTheStochasticSearch) {
  OptimizerOptions o = Options("crs2", 200);
  o.seed = 1;
  OptimizerSummary a = Minimize(Rosenbrock(), o);
  o.seed = 2;
  OptimizerSummary b = Minimize(Rosenbrock(), o);
  EXPECT_NE(a.x_best, b.x_best);
}

TEST(OptimizerTest, MultistartDrawsSeededPointsInsideTheBounds) {
  CallLog log1, log2;
  OptimizerOptions o = Options("bobyqa", 100);
  o.num_starts = 5;
  o.seed = 7;
  Minimize(Rosenbrock(&log1), o);
  Minimize(Rosenbrock(&log2), o);
  ASSERT_EQ(log1.first_batch.size(), 5u);
  EXPECT_EQ(log1.first_batch, log2.first_batch);
  for (size_t k = 1; k < 5; ++k) {
    for (double v : log1.first_batch[k]) {
      EXPECT_GE(v, -2.0);
      EXPECT_LT(v, 2.0);
    }
    EXPECT_NE(log1.first_batch[k], log1.first_batch[k - 1]);
  }
}

TEST(OptimizerTest, GlobalAlgorithmsApproachTheKktPoint) {
  for (const char* algorithm : {"direct-l", "crs2", "isres", "mlsl"}) {
    SCOPED_TRACE(algorithm);
    OptimizerSummary s = Minimize(ConstrainedQuadratic(), Options(algorithm, 4000));
    ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
    EXPECT_LE(s.best.constraints[0], 1e-6);
    EXPECT_NEAR(s.best.objective, 0.5, 0.02);
  }
}

TEST(OptimizerTest, InfeasibleProblemIsAStatus) {
  OptimizationProblem p = Rosenbrock();
  p.num_constraints = 1;
  p.evaluate_batch = [](const std::vector<std::vector<double>>& pts, std::vector<Evaluation>* out) {
    out->clear();
    for (const auto& x : pts) {
      Evaluation e;
      e.objective = x[0] * x[0] + x[1] * x[1];
      e.constraints = {x[0] + 10};  // x[0] <= -10 is outside the bounds [-2, 2]
      out->push_back(e);
    }
  };
  for (const char* algorithm : {"cobyla", "bobyqa", "isres"}) {
    SCOPED_TRACE(algorithm);
    OptimizerSummary s = Minimize(p, Options(algorithm, 300));
    EXPECT_EQ(s.status, OptimizerSummary::kInfeasible);
    EXPECT_FALSE(s.IsSolutionUsable());
    EXPECT_NE(s.message.find("no evaluated point satisfies the constraints"), std::string::npos)
        << s.message;
    // The least infeasible point moves x[0] towards its lower bound.
    EXPECT_LT(s.x_best[0], -1.5);
    EXPECT_DOUBLE_EQ(s.best.constraints[0], s.x_best[0] + 10);
  }
}

TEST(OptimizerTest, FailedEvaluationsAreAvoided) {
  // The objective cannot be evaluated for x[0] > 1.5 (a simulation that blows up); the optimum
  // (1, 1) is still found.
  OptimizationProblem p = Rosenbrock();
  OptimizationProblem base = Rosenbrock();
  p.evaluate_batch = [base](const std::vector<std::vector<double>>& pts,
                            std::vector<Evaluation>* out) {
    base.evaluate_batch(pts, out);
    for (size_t k = 0; k < pts.size(); ++k)
      if (pts[k][0] > 1.5) {
        (*out)[k].ok = false;
        (*out)[k].objective = std::nan("");
      }
  };
  for (const char* algorithm : {"neldermead", "bobyqa", "ipopt"}) {
    SCOPED_TRACE(algorithm);
    OptimizerOptions o = Options(algorithm, 5000);
    o.fd_central = true;
    OptimizerSummary s = Minimize(p, o);
    ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
    EXPECT_TRUE(s.best.ok);
    EXPECT_NEAR(s.x_best[0], 1.0, 1e-3);
  }
}

TEST(OptimizerTest, TimeBudgetStopsAfterTheStartBatch) {
  OptimizerOptions o = Options("bobyqa", 1000);
  o.max_time_s = 1e-12;  // already used up once the start point is evaluated
  CallLog log;
  OptimizerSummary s = Minimize(Rosenbrock(&log), o);
  EXPECT_EQ(s.status, OptimizerSummary::kBudgetExhausted);
  EXPECT_NE(s.message.find("time budget"), std::string::npos) << s.message;
  EXPECT_EQ(log.points, 1);
  EXPECT_EQ(s.x_best, (std::vector<double>{-1.2, 1.0}));
}

TEST(OptimizerTest, InitialStepSetsTheFirstSimplex) {
  std::vector<std::vector<double>> visited;
  OptimizationProblem p = Rosenbrock();
  OptimizationProblem base = Rosenbrock();
  p.evaluate_batch = [&visited, base](const std::vector<std::vector<double>>& pts,
                                      std::vector<Evaluation>* out) {
    visited.insert(visited.end(), pts.begin(), pts.end());
    base.evaluate_batch(pts, out);
  };
  OptimizerOptions o = Options("neldermead", 3);
  o.initial_step = {0.125, 0.25};
  Minimize(p, o);
  ASSERT_EQ(visited.size(), 3u);
  EXPECT_EQ(visited[1], (std::vector<double>{-1.2 + 0.125, 1.0}));
  EXPECT_EQ(visited[2][1], 1.25);  // NLopt builds the second vertex from the better first one
}

TEST(OptimizerTest, ProgressIsReportedAfterEveryBatch) {
  std::vector<OptimizerProgress> seen;
  OptimizerOptions o = Options("sbplx", 40);
  o.progress = [&seen](const OptimizerProgress& p) { seen.push_back(p); };
  OptimizerSummary s = Minimize(Rosenbrock(), o);
  ASSERT_EQ(seen.size(), 40u);  // NLopt asks for one point at a time
  for (size_t k = 0; k < seen.size(); ++k) EXPECT_EQ(seen[k].num_evaluations, int(k) + 1);
  EXPECT_EQ(seen.back().best_objective, s.best.objective);
}

TEST(OptimizerTest, BriefReportNamesAlgorithmStatusAndFigures) {
  OptimizerSummary s = Minimize(Rosenbrock(), Options("bobyqa", 30));
  std::string r = s.BriefReport();
  EXPECT_NE(r.find("bobyqa: BUDGET_EXHAUSTED"), std::string::npos) << r;
  EXPECT_NE(r.find("f(x0) = 24.2"), std::string::npos) << r;
  EXPECT_NE(r.find("30 evaluations"), std::string::npos) << r;
}

TEST(OptimizerTest, EvaluatorExceptionsPropagate) {
  OptimizationProblem p = Rosenbrock();
  int calls = 0;
  p.evaluate_batch = [&calls](const std::vector<std::vector<double>>& pts,
                              std::vector<Evaluation>* out) {
    if (++calls == 5) throw std::runtime_error("simulation crashed");
    out->assign(pts.size(), Evaluation{});
  };
  EXPECT_THROW(Minimize(p, Options("cobyla", 100)), std::runtime_error);
  calls = 0;
  EXPECT_THROW(Minimize(p, Options("ipopt", 100)), std::runtime_error);
}

TEST(OptimizerTest, RepeatedPointsAreNotReevaluated) {
  // COBYLA asks for objective and constraints separately and Ipopt for value, constraints,
  // gradient and Jacobian at the same x: each distinct point reaches evaluate_batch once.
  for (const char* algorithm : {"cobyla", "isres", "ipopt"}) {
    SCOPED_TRACE(algorithm);
    std::vector<std::vector<double>> visited;
    OptimizationProblem p = ConstrainedQuadratic();
    OptimizationProblem base = ConstrainedQuadratic();
    p.evaluate_batch = [&visited, base](const std::vector<std::vector<double>>& pts,
                                        std::vector<Evaluation>* out) {
      visited.insert(visited.end(), pts.begin(), pts.end());
      base.evaluate_batch(pts, out);
    };
    OptimizerSummary s = Minimize(p, Options(algorithm, 300));
    std::vector<std::vector<double>> sorted = visited;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
    EXPECT_EQ(s.num_evaluations, static_cast<int>(visited.size()));
  }
}

TEST(OptimizerTest, IpoptMeetsClosedFormKktPoint) {
  for (bool central : {false, true}) {
    SCOPED_TRACE(central ? "central" : "forward");
    CallLog log;
    OptimizerOptions o = Options("ipopt", 500);
    o.f_tol_rel = 1e-8;
    o.fd_central = central;
    OptimizerSummary s = Minimize(ConstrainedQuadratic(&log), o);
    std::cout << "  " << s.BriefReport() << "\n";
    ASSERT_EQ(s.status, OptimizerSummary::kConverged) << s.message;
    EXPECT_NEAR(s.x_best[0], 1.5, 1e-5);
    EXPECT_NEAR(s.x_best[1], 0.5, 1e-5);
    EXPECT_NEAR(s.best.objective, 0.5, 1e-5);
    EXPECT_LE(s.best.constraints[0], o.constraint_tol);
    EXPECT_EQ(s.num_evaluations, log.points);
    // Gradients come as one batch per point: n (forward) or 2n (central) new points; the centre
    // is cached.
    int gradient_batches = 0;
    for (int b : log.batch_sizes) gradient_batches += b == (central ? 4 : 2);
    EXPECT_GT(gradient_batches, 2);
    for (int b : log.batch_sizes) EXPECT_TRUE(b == 1 || b == (central ? 4 : 2)) << b;
  }
}

TEST(OptimizerTest, IpoptReachesRosenbrockOptimum) {
  OptimizerOptions o = Options("ipopt", 2000);
  o.fd_central = true;
  o.f_tol_rel = 1e-8;
  OptimizerSummary s = Minimize(Rosenbrock(), o);
  std::cout << "  " << s.BriefReport() << "\n";
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  EXPECT_NEAR(s.x_best[0], 1.0, 1e-3);
  EXPECT_NEAR(s.x_best[1], 1.0, 2e-3);
  EXPECT_LT(s.best.objective, 1e-6);
}

// A smooth 4-D function with an interior minimum of clearly positive value:
// f = sum_i (x_i - c_i)^2 (1 + 0.1 x_{i+1}^2) + exp(0.2 sum x), c = (1, -0.5, 0.25, 2), [-3, 3]^4.
OptimizationProblem Smooth4() {
  OptimizationProblem p;
  p.num_variables = 4;
  p.lower.assign(4, -3.0);
  p.upper.assign(4, 3.0);
  p.x0 = {0.5, 0.5, 0.5, 0.5};
  p.evaluate_batch = [](const std::vector<std::vector<double>>& pts, std::vector<Evaluation>* out) {
    const double c[4] = {1, -0.5, 0.25, 2};
    out->clear();
    for (const auto& x : pts) {
      double f = 0, sum = 0;
      for (int i = 0; i < 4; ++i) {
        double next = i < 3 ? x[i + 1] : 0.0;
        f += (x[i] - c[i]) * (x[i] - c[i]) * (1 + 0.1 * next * next);
        sum += x[i];
      }
      Evaluation e;
      e.objective = f + std::exp(0.2 * sum);
      out->push_back(e);
    }
  };
  return p;
}

TEST(OptimizerTest, BobyqaAndIpoptReachTheSameOptimum) {
  OptimizerSummary b = Minimize(Smooth4(), Options("bobyqa", 3000));
  OptimizerOptions o = Options("ipopt", 3000);
  o.f_tol_rel = 1e-8;
  OptimizerSummary i = Minimize(Smooth4(), o);
  std::cout << "  " << b.BriefReport() << "\n  " << i.BriefReport() << "\n";
  ASSERT_TRUE(b.IsSolutionUsable()) << b.message;
  ASSERT_TRUE(i.IsSolutionUsable()) << i.message;
  EXPECT_GT(b.best.objective, 0.5);
  EXPECT_NEAR(i.best.objective, b.best.objective, 0.01 * b.best.objective);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(i.x_best[k], b.x_best[k], 1e-3) << k;
}

TEST(OptimizerTest, IpoptMultistartSharesTheBudget) {
  CallLog log;
  OptimizerOptions o = Options("ipopt", 400);
  o.num_starts = 4;
  o.seed = 3;
  o.f_tol_rel = 1e-8;
  OptimizerSummary s = Minimize(ConstrainedQuadratic(&log), o);
  ASSERT_EQ(s.status, OptimizerSummary::kConverged) << s.message;
  EXPECT_EQ(s.num_starts, 4);
  EXPECT_EQ(log.batch_sizes[0], 4);
  EXPECT_LE(s.num_evaluations, 400);
  EXPECT_NEAR(s.best.objective, 0.5, 1e-5);
  OptimizerSummary again = Minimize(ConstrainedQuadratic(), o);
  EXPECT_EQ(s.x_best, again.x_best);
}

TEST(OptimizerTest, IpoptRespectsTheBudgetAndIsDeterministic) {
  CallLog log;
  OptimizerOptions o = Options("ipopt", 25);
  OptimizerSummary a = Minimize(Smooth4(), o);
  OptimizerSummary b = Minimize(Smooth4(), o);
  OptimizerSummary c = Minimize(Rosenbrock(&log), o);
  EXPECT_EQ(a.status, OptimizerSummary::kBudgetExhausted) << a.message;
  EXPECT_LE(a.num_evaluations, 25);
  EXPECT_GT(a.num_evaluations, 25 - 5);  // stops when the next gradient batch does not fit
  EXPECT_EQ(a.x_best, b.x_best);
  EXPECT_EQ(a.history.size(), b.history.size());
  EXPECT_LE(log.points, 25);
  EXPECT_EQ(c.num_evaluations, log.points);
}

std::string InvalidArgumentMessage(const OptimizationProblem& p, const OptimizerOptions& o) {
  try {
    Minimize(p, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(OptimizerTest, InvalidProblemNamesFieldValueAndRule) {
  OptimizerOptions o = Options("bobyqa", 100);
  OptimizationProblem p = Rosenbrock();
  p.upper[1] = -3;
  EXPECT_EQ(InvalidArgumentMessage(p, o),
            "optimization problem: upper[1] = -3; expected > lower[1] = -2");
  p = Rosenbrock();
  p.x0[0] = 5;
  EXPECT_EQ(InvalidArgumentMessage(p, o),
            "optimization problem: x0[0] = 5; expected within [lower, upper] = [-2, 2]");
  p = Rosenbrock();
  p.lower = {-2};
  EXPECT_EQ(InvalidArgumentMessage(p, o),
            "optimization problem: lower has 1 entries; expected num_variables = 2");
  p = Rosenbrock();
  p.lower[0] = -INFINITY;
  EXPECT_EQ(InvalidArgumentMessage(p, o), "optimization problem: lower[0] = -inf; expected finite");
  p = Rosenbrock();
  p.constraint_names = {"a"};
  EXPECT_EQ(InvalidArgumentMessage(p, o),
            "optimization problem: constraint_names has 1 entries; expected empty or "
            "num_constraints = 0");
  p = Rosenbrock();
  p.evaluate_batch = nullptr;
  EXPECT_EQ(InvalidArgumentMessage(p, o),
            "optimization problem: evaluate_batch is empty; expected a function");
}

TEST(OptimizerTest, InvalidOptionsNameFieldValueAndRule) {
  OptimizationProblem p = Rosenbrock();
  OptimizerOptions o = Options("simplex", 100);
  EXPECT_EQ(InvalidArgumentMessage(p, o),
            "optimizer options: algorithm = 'simplex'; expected one of bobyqa, cobyla, sbplx, "
            "neldermead, slsqp, mma, lbfgs, direct-l, crs2, isres, mlsl, ipopt");
  o = Options("mlsl", 100);
  o.local_algorithm = "crs2";
  EXPECT_EQ(InvalidArgumentMessage(p, o),
            "optimizer options: local_algorithm = 'crs2'; expected one of bobyqa, cobyla, sbplx, "
            "neldermead, slsqp, mma, lbfgs");
  o = Options("bobyqa", 0);
  EXPECT_EQ(InvalidArgumentMessage(p, o), "optimizer options: max_evaluations = 0; expected > 0");
  o = Options("bobyqa", 4);
  o.num_starts = 5;
  EXPECT_EQ(InvalidArgumentMessage(p, o),
            "optimizer options: max_evaluations = 4; expected >= num_starts = 5 (every start "
            "point is evaluated)");
  o = Options("bobyqa", 100);
  o.penalty_weight = -1;
  EXPECT_EQ(InvalidArgumentMessage(p, o),
            "optimizer options: penalty_weight = -1; expected finite and >= 0");
  o = Options("bobyqa", 100);
  o.initial_step = {0.1};
  EXPECT_EQ(InvalidArgumentMessage(p, o),
            "optimizer options: initial_step has 1 entries; expected empty or num_variables = 2");
  o.initial_step = {0.1, 0.0};
  EXPECT_EQ(InvalidArgumentMessage(p, o),
            "optimizer options: initial_step[1] = 0; expected finite and > 0");
  o = Options("bobyqa", 100);
  o.max_time_s = NAN;
  EXPECT_EQ(InvalidArgumentMessage(p, o),
            "optimizer options: max_time_s = nan; expected >= 0 (0 = no limit)");
}

TEST(OptimizerTest, WrongEvaluationSizesAreReported) {
  OptimizationProblem p = ConstrainedQuadratic();
  p.evaluate_batch = [](const std::vector<std::vector<double>>& pts, std::vector<Evaluation>* out) {
    out->assign(pts.size(), Evaluation{});  // no constraint values
  };
  EXPECT_EQ(InvalidArgumentMessage(p, Options("cobyla", 10)),
            "evaluate_batch returned 0 constraint values; expected num_constraints = 2");
}

}  // namespace
}  // namespace adaptune
