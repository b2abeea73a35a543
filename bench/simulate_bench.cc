// Google Benchmark suite of the closed-loop simulator: W1 (shared benchmarks.md) adaptive, PD and
// the pair, and the flexible XY-table circle in continuous mode. Real time, microseconds. Counters:
// evals = plant derivative evaluations per iteration, t_per_eval = real time per evaluation.
// Each iteration's SimulationSummary is a temporary destroyed before the next run starts, as in an
// optimisation loop (adaptune-bench keeps the previous summary alive instead; see
// docs/benchmarks.md for why that matters on glibc). One extra untimed run per benchmark checks
// that the closed loop did not diverge and counts the derivative evaluations.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench/w1_problem.h"

namespace adaptune::bench {
namespace {

// Fails the benchmark on a diverged run, else sets the evaluation counters.
void Check(benchmark::State& state, const std::vector<SimulationSummary>& runs) {
  long evals_per_iteration = 0;
  for (const auto& s : runs) {
    if (!s.IsUsable()) {
      state.SkipWithError(("closed loop diverged: " + s.message).c_str());
      return;
    }
    evals_per_iteration += s.derivative_evaluations;
  }
  const double evals = static_cast<double>(evals_per_iteration);
  state.counters["evals"] = evals;
  state.counters["t_per_eval"] = benchmark::Counter(
      evals, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

const W1Problem& W1() {
  static const W1Problem problem;
  return problem;
}

const FlexibleXyCircleProblem& FlexibleXy() {
  static const FlexibleXyCircleProblem problem;
  return problem;
}

void BM_W1Adaptive(benchmark::State& state) {
  const W1Problem& w1 = W1();
  for (auto _ : state) {
    SimulationSummary s = w1.RunAdaptive();
    benchmark::DoNotOptimize(s);
  }
  Check(state, {w1.RunAdaptive()});
}
BENCHMARK(BM_W1Adaptive)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_W1Pd(benchmark::State& state) {
  const W1Problem& w1 = W1();
  for (auto _ : state) {
    SimulationSummary s = w1.RunPd();
    benchmark::DoNotOptimize(s);
  }
  Check(state, {w1.RunPd()});
}
BENCHMARK(BM_W1Pd)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_W1Pair(benchmark::State& state) {
  const W1Problem& w1 = W1();
  for (auto _ : state) {
    SimulationSummary a = w1.RunAdaptive();
    benchmark::DoNotOptimize(a);
    SimulationSummary p = w1.RunPd();
    benchmark::DoNotOptimize(p);
  }
  Check(state, {w1.RunAdaptive(), w1.RunPd()});
}
BENCHMARK(BM_W1Pair)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_FlexibleXyCircleContinuous(benchmark::State& state) {
  const FlexibleXyCircleProblem& xy = FlexibleXy();
  for (auto _ : state) {
    SimulationSummary s = xy.Run();
    benchmark::DoNotOptimize(s);
  }
  Check(state, {xy.Run()});
}
BENCHMARK(BM_FlexibleXyCircleContinuous)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
}  // namespace adaptune::bench

BENCHMARK_MAIN();
