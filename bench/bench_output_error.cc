// Google Benchmark of the output-error fit (identify/output_error.h) on the measured EMPS run:
// the closed loop with the cascade controller, 24841 samples, from the idim estimate. Needs
// ../shared/data/emps/DATA_EMPS.mat (ADAPTUNE_SHARED_DATA_DIR); reports an error when absent.
// Results: docs/benchmarks.md, section "Output error on EMPS".
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "data/logged_run.h"
#include "identify/oe_emps.h"
#include "identify/output_error.h"

namespace adaptune {
namespace {

const std::string kEmpsPath = std::string(ADAPTUNE_SHARED_DATA_DIR) + "/emps/DATA_EMPS.mat";

const LoggedRun* EmpsRun() {
  static const LoggedRun* run = [] {
    return std::filesystem::exists(kEmpsPath) ? new LoggedRun(ReadLoggedRun(kEmpsPath)) : nullptr;
  }();
  return run;
}

// The whole fit: Ceres solve, covariance, final simulation (OutputErrorSummary::time_s).
void BM_OutputErrorEmps(benchmark::State& state) {
  const LoggedRun* run = EmpsRun();
  if (!run) {
    state.SkipWithError(("EMPS data not found at " + kEmpsPath).c_str());
    return;
  }
  EmpsOutputErrorOptions eo;
  eo.asymmetric = state.range(1) != 0;
  const OutputErrorProblem problem = MakeEmpsOutputErrorProblem(*run, eo);
  OutputErrorOptions options;
  options.residual_stride = static_cast<int>(state.range(0));
  int iterations = 0;
  for (auto _ : state) {
    const OutputErrorSummary s = FitOutputError(problem, options);
    iterations = s.iterations;
    benchmark::DoNotOptimize(s.final_cost);
  }
  state.counters["lm_iterations"] = iterations;
}
BENCHMARK(BM_OutputErrorEmps)
    ->ArgNames({"stride", "asymmetric"})
    ->Args({1, 0})
    ->Args({10, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

// One closed-loop simulation of the run in double precision.
void BM_OutputErrorEmpsSimulate(benchmark::State& state) {
  const LoggedRun* run = EmpsRun();
  if (!run) {
    state.SkipWithError(("EMPS data not found at " + kEmpsPath).c_str());
    return;
  }
  const OutputErrorProblem problem = MakeEmpsOutputErrorProblem(*run);
  for (auto _ : state) {
    auto runs = SimulateOutputErrorRuns(problem, OutputErrorOptions{}, {});
    benchmark::DoNotOptimize(runs[0].simulated[0].back());
  }
}
BENCHMARK(BM_OutputErrorEmpsSimulate)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace adaptune

BENCHMARK_MAIN();
