// Design runs through the optimiser: two algorithms on a smooth problem, determinism.
#include "design/design_run.h"

#include <gtest/gtest.h>

#include <string>

#include "design/design_evaluator.h"
#include "design/design_problem.h"

namespace adaptune {
namespace {

std::string Example(const std::string& name) {
  return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/" + name;
}

TEST(DesignRun, BobyqaAndIpoptReachTheSameSmoothOptimum) {
  DesignProblem p = LoadDesignProblem(Example("design_rt_robot_pd_rms_smooth.yaml"));
  p.optimizer.algorithm = "bobyqa";
  const DesignRunSummary bobyqa = RunDesign(p);
  p.optimizer.algorithm = "ipopt";
  const DesignRunSummary ipopt = RunDesign(p);
  ASSERT_TRUE(bobyqa.IsSolutionUsable()) << bobyqa.BriefReport();
  ASSERT_TRUE(ipopt.IsSolutionUsable()) << ipopt.BriefReport();
  // Objective within 1 %, and the same point (an interior minimum).
  EXPECT_NEAR(ipopt.optimum.objective / bobyqa.optimum.objective, 1.0, 0.01);
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(ipopt.optimum_values[i] / bobyqa.optimum_values[i], 1.0, 0.01)
        << bobyqa.variable_names[i];
  EXPECT_LT(bobyqa.ratio, 0.5);
  // A cross-check by evaluation: 2 % steps in each variable from the optimum do not improve it.
  const DesignEvaluator ev(p);
  for (std::size_t i = 0; i < 2; ++i)
    for (double f : {0.98, 1.02}) {
      std::vector<double> x = bobyqa.optimum_values;
      x[i] *= f;
      EXPECT_GT(ev.EvaluateValues(x).objective, bobyqa.optimum.objective)
          << bobyqa.variable_names[i] << " x " << f;
    }
}

TEST(DesignRun, SameSeedSameResult) {
  DesignProblem p = LoadDesignProblem(Example("design_rt_robot_pd_rms_smooth.yaml"));
  p.optimizer.algorithm = "cobyla";
  p.optimizer.num_starts = 3;
  p.optimizer.max_evaluations = 60;
  const DesignRunSummary a = RunDesign(p);
  const DesignRunSummary b = RunDesign(p);
  EXPECT_EQ(a.optimum_values, b.optimum_values);
  EXPECT_EQ(a.optimizer.history.size(), b.optimizer.history.size());
  EXPECT_EQ(DesignedConfigYaml(p, a, {"p", "0", "t"}), DesignedConfigYaml(p, b, {"p", "0", "t"}));
}

}  // namespace
}  // namespace adaptune
