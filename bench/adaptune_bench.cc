// adaptune-bench: the shared benchmark workloads (../shared/spec/benchmarks.md), one RESULT line
// per run on stdout.
//
//   adaptune-bench w1 [--repeat N]   W1 'rt-sim': adaptive + PD RT-robot simulations
//   adaptune-bench w2 [--nlopt] [--repeat N]
//                                    W2 'rt-design': 200 W1 evaluations of a Nelder-Mead design
//   adaptune-bench w3 [DATA_DIR]     W3 'emps-idim' (folder holding DATA_EMPS.mat)
//   adaptune-bench agv [--repeat N]  one 20 s AGV run under SISO RFPT at 1 ms control
//                                    (data/examples/agv_rfpt_adaptive.yaml)
//
// Times are std::chrono::steady_clock seconds of the work only (the problem is built once before
// timing): t_adapt_s is the median of N adaptive runs, in_script_s the median of N (adaptive + PD)
// pairs. W2's in_script_s is the median over N (default 1) whole 200-evaluation searches, which
// must give bit-identical results (the problem is built before timing).
// Exit codes: 0 ok, 1 the closed loop blew up, 2 bad usage.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "bench/w1_problem.h"
#include "bench/w2_problem.h"
#include "data/logged_run.h"
#include "data/sim_config.h"
#include "design/nelder_mead.h"
#include "design/optimizer.h"
#include "identify/emps_ols.h"

namespace adaptune::bench {
namespace {

constexpr int kExitOk = 0, kExitBlownUp = 1, kExitUsage = 2;

void PrintUsage() {
  std::fprintf(stderr,
               "usage: adaptune-bench <workload> [options]\n"
               "  w1 [--repeat N]   W1 'rt-sim' (RT-robot, Slotine-Li vs PD); the pair is run N\n"
               "                    times (default 20) and the median times are reported\n"
               "  w2 [--nlopt] [--repeat N]\n"
               "                    W2 'rt-design' (200 W1 evaluations): the reference\n"
               "                    Nelder-Mead variant, or with --nlopt NLopt's LN_NELDERMEAD;\n"
               "                    the search is run N times (default 1), median time reported\n"
               "  w3 [DATA_DIR]     W3 'emps-idim' (DATA_DIR holds DATA_EMPS.mat)\n"
               "  agv [--repeat N]  the AGV example under SISO RFPT, 20 s at 1 ms control; run N\n"
               "                    times (default 20), median time reported\n"
               "Prints one line: RESULT tool=cpp workload=<name> key=value ... in_script_s=<s>\n");
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// W1 is blown up when the simulator stopped on a tracking error non-finite or above 1e3, or the
// final state is non-finite (SimulationStatus::kDiverged).
bool BlownUp(const SimulationSummary& s, const char* which) {
  if (s.IsUsable()) return false;
  std::fprintf(stderr, "adaptune-bench w1: the %s run blew up: %s\n", which, s.message.c_str());
  return true;
}

int RunW1(int repeat) {
  const W1Problem w1;
  using Clock = std::chrono::steady_clock;
  std::vector<double> t_adapt, t_pair;
  SimulationSummary adaptive, pd;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = Clock::now();
    adaptive = w1.RunAdaptive();
    const auto t1 = Clock::now();
    pd = w1.RunPd();
    const auto t2 = Clock::now();
    t_adapt.push_back(std::chrono::duration<double>(t1 - t0).count());
    t_pair.push_back(std::chrono::duration<double>(t2 - t0).count());
  }
  if (BlownUp(adaptive, "adaptive") || BlownUp(pd, "PD")) return kExitBlownUp;
  const auto& a = adaptive.final_estimates;
  std::printf("RESULT tool=cpp workload=w1 err_r=%.16g err_phi=%.16g a_hat=[",
              adaptive.metrics[0].whole.max_abs, adaptive.metrics[1].whole.max_abs);
  for (std::size_t j = 0; j < a.size(); ++j) std::printf("%s%.16g", j ? " " : "", a[j]);
  std::printf("] pd_err_r=%.16g pd_err_phi=%.16g t_adapt_s=%.16g in_script_s=%.16g\n",
              pd.metrics[0].whole.max_abs, pd.metrics[1].whole.max_abs, Median(t_adapt),
              Median(t_pair));
  return kExitOk;
}

// W2 'rt-design' (benchmarks.md): the reference Nelder-Mead variant (design/nelder_mead.h:
// coefficients 1, 2, 0.5, 0.5, initial simplex x0 + 0.05 x0_i e_i, tolerances off, exactly 200
// evaluations), or NLopt's LN_NELDERMEAD through Minimize with the same budget and initial
// steps, tolerances off, inside wide bounds (NLopt needs them; none is active at the optimum).
int RunW2(bool nlopt, int repeat) {
  const W2Problem w2;
  constexpr int kEvaluations = 200;
  struct Result {
    std::vector<double> x_best;
    double j_best = 0.0, j_x0 = 0.0;
    int nfev = 0;
    bool usable = true;
    std::string message;
  };
  auto search = [&w2, nlopt]() {
    Result r;
    if (!nlopt) {
      NelderMeadOptions o;
      o.max_evaluations = kEvaluations;
      const NelderMeadSummary s =
          NelderMead([&w2](const std::vector<double>& x) { return w2.Objective(x); }, w2.x0, o);
      r.x_best = s.x_best;
      r.j_best = s.f_best;
      r.j_x0 = s.f_x0;
      r.nfev = s.num_evaluations;
      return r;
    }
    OptimizationProblem p;
    p.num_variables = 4;
    p.lower = {0.5, 0.05, -4.0, -2.0};
    p.upper = {40.0, 10.0, 4.0, 8.0};
    p.x0 = w2.x0;
    p.variable_names = {"omega0_rad_s", "beta", "log10_g_m", "log10_g_f"};
    p.evaluate_batch = [&w2](const std::vector<std::vector<double>>& points,
                             std::vector<Evaluation>* out) {
      out->clear();
      for (const auto& x : points) {
        Evaluation e;
        e.objective = w2.Objective(x);
        out->push_back(e);
      }
    };
    OptimizerOptions o;
    o.algorithm = "neldermead";
    o.max_evaluations = kEvaluations;
    o.x_tol_rel = 0.0;
    o.f_tol_rel = 0.0;
    for (double v : w2.x0) o.initial_step.push_back(0.05 * std::abs(v));
    const OptimizerSummary s = Minimize(p, o);
    r.usable = s.IsSolutionUsable();
    r.message = s.message;
    r.x_best = s.x_best;
    r.j_best = s.best.objective;
    r.j_x0 = s.initial_objective;
    r.nfev = s.num_evaluations;
    return r;
  };
  using Clock = std::chrono::steady_clock;
  std::vector<double> times;
  Result first;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = Clock::now();
    Result r = search();
    times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    if (!r.usable) {
      std::fprintf(stderr, "adaptune-bench w2: %s\n", r.message.c_str());
      return kExitBlownUp;
    }
    if (i == 0) {
      first = std::move(r);
    } else if (r.x_best != first.x_best || r.j_best != first.j_best) {
      std::fprintf(stderr, "adaptune-bench w2: repetition %d gave a different result\n", i + 1);
      return kExitBlownUp;
    }
  }
  const double in_script_s = Median(times);
  if (w2.rejected > 0)
    std::fprintf(stderr, "adaptune-bench w2: %d evaluations had Kd <= 0 and scored as blown up\n",
                 w2.rejected);
  std::printf("RESULT tool=cpp workload=w2%s J_best=%.12g x_best=[",
              nlopt ? " algorithm=nlopt-ln-neldermead" : "", first.j_best);
  for (std::size_t i = 0; i < first.x_best.size(); ++i)
    std::printf("%s%.10g", i ? " " : "", first.x_best[i]);
  std::printf("] J_x0=%.12g nfev=%d s_per_eval=%.6g in_script_s=%.6g\n", first.j_x0, first.nfev,
              in_script_s / first.nfev, in_script_s);
  return kExitOk;
}

// W3 'emps-idim' (benchmarks.md): load DATA_EMPS.mat (load_s), then the inverse-model least
// squares without decimation (in_script_s), median of 20 repetitions of the work.
int RunW3(const std::string& path) {
  const auto t0 = std::chrono::steady_clock::now();
  const LoggedRun run = ReadLoggedRun(path);
  const double load_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EmpsIdimOptions options;  // no decimation: the W3 convention
  std::vector<double> times;
  EmpsIdimSummary s;
  for (int i = 0; i < 20; ++i) {
    const auto a = std::chrono::steady_clock::now();
    s = RunEmpsIdim(run, options);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(times.begin(), times.end());
  std::printf(
      "RESULT tool=cpp workload=w3 M=%.16g Fv=%.16g Fc=%.16g offset=%.16g relerr_pct=%.16g "
      "rows=%zu load_s=%.9g in_script_s=%.9g\n",
      s.theta[0], s.theta[1], s.theta[2], s.theta[3], s.relative_error_pct, s.rows, load_s,
      times[times.size() / 2]);
  return 0;
}

// One 20 s AGV run (the example config, loaded before timing; the log is filled as in
// `simulate`): the median over N runs, which must agree bit for bit.
int RunAgv(int repeat) {
  const SimulationConfig c =
      LoadSimulationConfig(ADAPTUNE_SOURCE_DIR "/data/examples/agv_rfpt_adaptive.yaml");
  using Clock = std::chrono::steady_clock;
  std::vector<double> t;
  SimulationSummary s;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = Clock::now();
    SimulationSummary run = Simulate(c.Problem(), c.options);
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    if (i > 0 && run.metrics[0].whole.max_abs != s.metrics[0].whole.max_abs) {
      std::fprintf(stderr, "adaptune-bench agv: run %d differs from run 0\n", i);
      return kExitBlownUp;
    }
    s = std::move(run);
  }
  if (!s.IsUsable()) {
    std::fprintf(stderr, "adaptune-bench agv: the run blew up: %s\n", s.message.c_str());
    return kExitBlownUp;
  }
  std::printf(
      "RESULT tool=cpp workload=agv err_x=%.16g err_y=%.16g err_q3=%.16g samples=%zu "
      "derivative_evaluations=%ld in_script_s=%.16g\n",
      s.metrics[0].whole.max_abs, s.metrics[1].whole.max_abs, s.metrics[2].whole.max_abs,
      s.log.columns.empty() ? std::size_t{0} : s.log.columns[0].size(), s.derivative_evaluations,
      Median(t));
  return kExitOk;
}

int Main(int argc, char** argv) {
  if (argc < 2) {
    PrintUsage();
    return kExitUsage;
  }
  const std::string workload = argv[1];
  if (workload == "w1" || workload == "w2" || workload == "agv") {
    int repeat = workload == "w2" ? 1 : 20;
    bool nlopt = false;
    for (int i = 2; i < argc; ++i) {
      const std::string arg = argv[i];
      std::string value;
      if (workload == "w2" && arg == "--nlopt") {
        nlopt = true;
        continue;
      }
      if (arg == "--repeat" && i + 1 < argc) {
        value = argv[++i];
      } else if (arg.rfind("--repeat=", 0) == 0) {
        value = arg.substr(9);
      } else {
        std::fprintf(stderr, "adaptune-bench %s: unknown argument '%s'\n", workload.c_str(),
                     arg.c_str());
        PrintUsage();
        return kExitUsage;
      }
      char* end = nullptr;
      const long n = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || n < 1 || n > 1000000) {
        std::fprintf(stderr, "adaptune-bench %s: --repeat = '%s'; expected an integer >= 1\n",
                     workload.c_str(), value.c_str());
        return kExitUsage;
      }
      repeat = static_cast<int>(n);
    }
    if (workload == "agv") return RunAgv(repeat);
    return workload == "w1" ? RunW1(repeat) : RunW2(nlopt, repeat);
  }
  if (workload == "w3") {
    std::string dir = ADAPTUNE_SHARED_DATA_DIR "/emps";
    if (argc > 2) dir = argv[2];
    return RunW3(dir + "/DATA_EMPS.mat");
  }
  std::fprintf(stderr, "adaptune-bench: unknown workload '%s'\n", workload.c_str());
  PrintUsage();
  return kExitUsage;
}

}  // namespace
}  // namespace adaptune::bench

int main(int argc, char** argv) {
  try {
    return adaptune::bench::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adaptune-bench: %s\n", e.what());
    return 2;
  }
}
