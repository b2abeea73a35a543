// The batch executor contract of design evaluations: results passed through their bytes
// (design_result_codec.h, as the MPI executor passes them between ranks) give the same design;
// a loaded result equals the computed one; the lowest task's exception wins.
#include "design/batch_executor.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "design/design_evaluator.h"
#include "design/design_problem.h"
#include "design/design_result_codec.h"
#include "design/design_run.h"

namespace adaptune {
namespace {

std::string Example(const std::string& name) {
  return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/" + name;
}

// Runs every task, then replaces every slot by what its bytes decode to: what the MPI executor
// does with the slots of the other ranks.
class ThroughBytesExecutor final : public BatchExecutor {
 public:
  void Run(const BatchTasks& tasks) override {
    ParallelFor(tasks.count, 2, tasks.run);
    BatchWriter w;
    for (int i = 0; i < tasks.count; ++i) tasks.save(i, &w);
    BatchReader in(w.bytes().data(), w.bytes().size());
    for (int i = 0; i < tasks.count; ++i) tasks.load(i, &in);
    EXPECT_EQ(in.position(), w.bytes().data() + w.bytes().size());
    ++runs;
  }
  std::string Describe() const override { return "through bytes"; }
  int runs = 0;
};

TEST(BatchExecutor, ResultsThroughTheirBytesGiveTheSameDesign) {
  // Two scenarios and a pole constraint.
  DesignProblem p = LoadDesignProblem(Example("design_pipeline_xy_table.yaml"));
  p.optimizer.max_evaluations = 12;
  const DesignRunSummary plain = RunDesign(p);
  DesignRunOptions o;
  auto executor = std::make_shared<ThroughBytesExecutor>();
  o.executor = executor;
  const DesignRunSummary through = RunDesign(p, o);
  EXPECT_GT(executor->runs, 12);
  EXPECT_EQ(through.execution, "through bytes");
  EXPECT_EQ(plain.execution, "2 threads");
  EXPECT_EQ(through.optimum_values, plain.optimum_values);
  EXPECT_EQ(through.optimum.objective, plain.optimum.objective);
  EXPECT_EQ(through.optimum.constraints, plain.optimum.constraints);
  ASSERT_EQ(through.optimizer.history.size(), plain.optimizer.history.size());
  for (std::size_t k = 0; k < plain.optimizer.history.size(); ++k)
    EXPECT_EQ(through.optimizer.history[k].objective, plain.optimizer.history[k].objective) << k;
}

TEST(BatchExecutor, ALoadedResultEqualsTheComputedOne) {
  const DesignProblem p = LoadDesignProblem(Example("design_pipeline_xy_table.yaml"));
  const DesignPointResult r = DesignEvaluator(p).EvaluateValues(p.BaselineValues());
  ASSERT_FALSE(r.scenarios.empty());
  ASSERT_FALSE(r.poles.empty());
  BatchWriter w;
  SaveResult(r.scenarios[1], &w);
  SaveResult(r.poles[0], &w);
  BatchReader in(w.bytes().data(), w.bytes().size());
  ScenarioResult s;
  PoleCheck pc;
  LoadResult(&in, &s);
  LoadResult(&in, &pc);
  const ScenarioResult& e = r.scenarios[1];
  EXPECT_EQ(s.name, e.name);
  EXPECT_EQ(s.status, e.status);
  EXPECT_EQ(s.value, e.value);
  EXPECT_EQ(s.effort_value, e.effort_value);
  EXPECT_EQ(s.term_values, e.term_values);
  EXPECT_EQ(s.peak_command, e.peak_command);
  EXPECT_EQ(s.final_estimates, e.final_estimates);
  ASSERT_EQ(s.metrics.size(), e.metrics.size());
  for (std::size_t k = 0; k < e.metrics.size(); ++k) {
    EXPECT_EQ(s.metrics[k].name, e.metrics[k].name);
    EXPECT_EQ(s.metrics[k].unit, e.metrics[k].unit);
    EXPECT_EQ(s.metrics[k].whole.rms, e.metrics[k].whole.rms);
    EXPECT_EQ(s.metrics[k].window.samples, e.metrics[k].window.samples);
  }
  const PoleCheck& ep = r.poles[0];
  EXPECT_EQ(pc.ok, ep.ok);
  EXPECT_EQ(pc.t_s, ep.t_s);
  EXPECT_EQ(pc.max_abs_rad_s, ep.max_abs_rad_s);
  EXPECT_EQ(pc.min_damping, ep.min_damping);
  EXPECT_EQ(pc.analysis.stable, ep.analysis.stable);
  EXPECT_EQ(pc.analysis.uncovered_poles, ep.analysis.uncovered_poles);
  ASSERT_EQ(pc.analysis.poles.size(), ep.analysis.poles.size());
  for (std::size_t k = 0; k < ep.analysis.poles.size(); ++k) {
    EXPECT_EQ(pc.analysis.poles[k].re, ep.analysis.poles[k].re);
    EXPECT_EQ(pc.analysis.poles[k].im, ep.analysis.poles[k].im);
    EXPECT_EQ(pc.analysis.poles[k].kind, ep.analysis.poles[k].kind);
    EXPECT_EQ(pc.analysis.poles[k].dominant_coordinate, ep.analysis.poles[k].dominant_coordinate);
  }
  // A short message is refused, not read past its end.
  BatchReader short_in(w.bytes().data(), 5);
  ScenarioResult t;
  EXPECT_THROW(LoadResult(&short_in, &t), std::runtime_error);
}

TEST(BatchExecutor, TheLowestTaskExceptionIsRethrown) {
  for (int threads : {1, 3}) {
    std::vector<int> ran(20, 0);
    try {
      ParallelFor(20, threads, [&](int i) {
        ran[static_cast<std::size_t>(i)] = 1;
        if (i == 7 || i == 13) throw std::invalid_argument("task " + std::to_string(i));
      });
      ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), "task 7") << threads;
    }
    EXPECT_EQ(ran, std::vector<int>(20, 1)) << "every task runs before the rethrow";
  }
}

}  // namespace
}  // namespace adaptune
