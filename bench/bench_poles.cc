// Google Benchmark suite of the pole analysis (`adaptune poles`): one frozen-time linearisation
// (autodiff) + pole analysis of the flexible XY-table of thesis App. D (10 states: 6 plant, 4
// estimates), its two halves, the sampled-loop analysis (--sampled), the config load, and the
// 1000-point time sweep of `adaptune poles --sweep-time 0:T:1000`. Real time, microseconds. See
// docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "data/sim_config.h"
#include "design/linearise.h"
#include "design/poles.h"

namespace adaptune::bench {
namespace {

std::string AppDConfig() {
  return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/poles_app_d.yaml";
}

const SimulationConfig& AppD() {
  static const SimulationConfig c = LoadSimulationConfig(AppDConfig());
  return c;
}

LinearisationOptions AppDOptions(double t_s) {
  LinearisationOptions o;
  o.t_s = t_s;
  o.mode = LinearisationOptions::kAdaptive;
  return o;
}

// Skips the benchmark if the analysis does not have the expected 10 states.
bool CheckStates(benchmark::State& state) {
  const Linearisation lin = Linearise(AppD(), AppDOptions(0.125));
  if (lin.A.rows() != 10) {
    state.SkipWithError(("expected 10 states, got " + std::to_string(lin.A.rows())).c_str());
    return false;
  }
  return true;
}

void BM_PolesAppDOnePoint(benchmark::State& state) {
  if (!CheckStates(state)) return;
  for (auto _ : state) {
    PoleAnalysis a = AnalysePoles(Linearise(AppD(), AppDOptions(0.125)));
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_PolesAppDOnePoint)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_LineariseAppD(benchmark::State& state) {
  if (!CheckStates(state)) return;
  for (auto _ : state) {
    Linearisation lin = Linearise(AppD(), AppDOptions(0.125));
    benchmark::DoNotOptimize(lin);
  }
}
BENCHMARK(BM_LineariseAppD)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_AnalysePolesAppD(benchmark::State& state) {
  if (!CheckStates(state)) return;
  const Linearisation lin = Linearise(AppD(), AppDOptions(0.125));
  for (auto _ : state) {
    PoleAnalysis a = AnalysePoles(lin);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_AnalysePolesAppD)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_SampledPolesAppD(benchmark::State& state) {
  if (!CheckStates(state)) return;
  const Linearisation lin = Linearise(AppD(), AppDOptions(0.125));
  for (auto _ : state) {
    SampledPoleAnalysis a = AnalyseSampledPoles(lin, 0.01);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_SampledPolesAppD)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_LoadConfigAppD(benchmark::State& state) {
  for (auto _ : state) {
    SimulationConfig c = LoadSimulationConfig(AppDConfig());
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_LoadConfigAppD)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The library part of `adaptune poles poles_app_d.yaml --sweep-time 0:T:1000` (T = the
// trajectory's duration), points t_i = T i / 999.
void BM_TimeSweep1000AppD(benchmark::State& state) {
  if (!CheckStates(state)) return;
  const double T = AppD().trajectory->Duration();
  constexpr int kPoints = 1000;
  for (auto _ : state) {
    std::vector<PoleAnalysis> results;
    results.reserve(kPoints);
    for (int i = 0; i < kPoints; ++i)
      results.push_back(AnalysePoles(Linearise(AppD(), AppDOptions(T * i / (kPoints - 1)))));
    benchmark::DoNotOptimize(results);
  }
  state.counters["points"] = kPoints;
}
BENCHMARK(BM_TimeSweep1000AppD)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace adaptune::bench

BENCHMARK_MAIN();
