// Google Benchmark of the stages of `adaptune identify` on the EMPS benchmark data (read the
// .mat, SHA-256 of the file, preprocessing into the decimated regression, its decimation alone,
// the Ceres IDIM solve).
// Run: ./build/bench/bench_identify [DATA_EMPS.mat]; figures in docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "data/logged_run.h"
#include "data/sha256.h"
#include "identify/filters.h"
#include "identify/idim.h"
#include "identify/regression.h"

namespace adaptune {
namespace {

std::string g_path = std::string(ADAPTUNE_SHARED_DATA_DIR) + "/emps/DATA_EMPS.mat";

ChannelMap EmpsChannels() {
  ChannelMap m;
  AxisChannels a;
  a.position = "qm";
  a.force = "vir";
  a.force_scale_scalar = "gtau";
  m.axes.push_back(a);
  return m;
}

PreprocessOptions EmpsPreprocess() {
  PreprocessOptions p;
  p.sample_period_s = 1e-3;
  p.lowpass_cutoff_hz = 100.0;
  p.trim_start = 49;
  p.decimation = 10;
  return p;
}

void BM_ReadMat(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(ReadLoggedRun(g_path));
}
BENCHMARK(BM_ReadMat)->Unit(benchmark::kMillisecond);

void BM_Sha256File(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(Sha256FileHex(g_path));
}
BENCHMARK(BM_Sha256File)->Unit(benchmark::kMillisecond);

void BM_BuildRegression(benchmark::State& state) {
  const LoggedRun run = ReadLoggedRun(g_path);
  const IdentifyModel model = FindIdentifyModel("emps", "model");
  for (auto _ : state)
    benchmark::DoNotOptimize(
        BuildRegression(run, model, EmpsChannels(), EmpsPreprocess(), RunSelection{}));
}
BENCHMARK(BM_BuildRegression)->Unit(benchmark::kMillisecond);

// The decimation inside BuildRegression alone: MATLAB decimate(x, 10) of state.range(0) random
// columns of the trimmed EMPS length, all at once (DecimateColumns) or one by one (Decimate).
Eigen::MatrixXd RandomColumns(int cols) { return Eigen::MatrixXd::Random(24792, cols); }

void BM_DecimateColumns(benchmark::State& state) {
  const Eigen::MatrixXd x = RandomColumns(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(DecimateColumns(x, 10));
}
BENCHMARK(BM_DecimateColumns)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond);

void BM_DecimateEachColumn(benchmark::State& state) {
  const Eigen::MatrixXd x = RandomColumns(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (Eigen::Index c = 0; c < x.cols(); ++c)
      benchmark::DoNotOptimize(
          Decimate(std::vector<double>(x.col(c).data(), x.col(c).data() + x.rows()), 10));
  }
}
BENCHMARK(BM_DecimateEachColumn)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond);

void BM_SolveIdim(benchmark::State& state) {
  const LoggedRun run = ReadLoggedRun(g_path);
  const IdentifyModel model = FindIdentifyModel("emps", "model");
  const Regression reg =
      BuildRegression(run, model, EmpsChannels(), EmpsPreprocess(), RunSelection{});
  IdimOptions o;
  o.dense_block = state.range(0) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(SolveIdim(reg, model.parameters, {}, o));
}
BENCHMARK(BM_SolveIdim)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace adaptune

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (argc > 1) adaptune::g_path = argv[1];
  if (!std::filesystem::exists(adaptune::g_path)) {
    std::fprintf(stderr, "bench_identify: %s not found\n", adaptune::g_path.c_str());
    return 2;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
