// The blind check of identify's uncertainty: synthesise RT-robot logs (PD control along a
// multi-sine, quantised noisy encoders, coloured force/torque measurement noise) for many seeds,
// identify each with the shipped IDIM spec and count how often the truth lies within 3 sigma of
// the estimate, for the classical sigma and the HAC one (docs/identify.md, "Blind check").
//
// The default run uses 24 seeds; ADAPTUNE_COVERAGE_SEEDS=N runs N (the figures in the docs are
// from N = 100) and ADAPTUNE_COVERAGE_FORCE_LOWPASS=1 adds the force/torque low-pass. Everything
// is seeded, so the counts are deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "identify/identify_spec.h"
#include "identify/idim.h"
#include "identify/regression.h"
#include "models/simulator.h"
#include "models/trajectory.h"

namespace adaptune {
namespace {

const std::string kExamples = std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/";

// q_j(t) = offset_j + sum_i a_ji sin(2 pi f_ji t + phase_ji), exact derivatives.
class MultiSine : public Trajectory {
 public:
  struct Axis {
    double offset = 0.0;
    std::vector<double> amplitude, frequency_hz, phase_rad;
  };
  MultiSine(std::vector<Axis> axes, double duration_s)
      : axes_(std::move(axes)), duration_s_(duration_s) {}
  int NumAxes() const override { return static_cast<int>(axes_.size()); }
  double Duration() const override { return duration_s_; }
  void Evaluate(double t, double* q, double* qd, double* qdd) const override {
    for (std::size_t j = 0; j < axes_.size(); ++j) {
      const Axis& a = axes_[j];
      q[j] = a.offset;
      qd[j] = qdd[j] = 0.0;
      for (std::size_t i = 0; i < a.amplitude.size(); ++i) {
        const double w = 2.0 * M_PI * a.frequency_hz[i], x = w * t + a.phase_rad[i];
        q[j] += a.amplitude[i] * std::sin(x);
        qd[j] += a.amplitude[i] * w * std::cos(x);
        qdd[j] -= a.amplitude[i] * w * w * std::sin(x);
      }
    }
  }
  std::string Describe() const override { return "multi-sine"; }

 private:
  std::vector<Axis> axes_;
  double duration_s_;
};

// Coloured measurement noise: first-order low-pass of white noise, x_k = rho x_{k-1} + w_k,
// scaled to standard deviation `sd` (stationary from the first sample).
std::vector<double> ColouredNoise(std::size_t n, double rho, double sd, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double innov = sd * std::sqrt(1.0 - rho * rho);
  std::vector<double> x(n);
  x[0] = sd * n01(rng);
  for (std::size_t k = 1; k < n; ++k) x[k] = rho * x[k - 1] + innov * n01(rng);
  return x;
}

struct StudyOptions {
  int seeds = 24;
  double duration_s = 8.0;
  bool force_lowpass = false;
};

struct Coverage {
  int estimates = 0;                              // parameter estimates (seeds x parameters)
  int within_classical = 0;                       // |estimate - truth| <= 3 sigma_classical
  int within_hac = 0;                             // |estimate - truth| <= 3 sigma_hac
  int white = 0;                                  // fits whose every axis passed the whiteness test
  double worst_classical = 0.0, worst_hac = 0.0;  // largest |estimate - truth| / sigma
};

// One synthesised log of seed `seed`: the multi-sine's phases, the encoder noise and the force
// noise all follow from it.
LoggedRun Synthesise(int seed, const StudyOptions& o) {
  SimulationConfig c = LoadSimulationConfig(kExamples + "identify_rt_robot_sim.yaml",
                                            {"duration_s=" + std::to_string(o.duration_s)});
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed) * 7919 + 17);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  MultiSine::Axis r{0.55, {0.12, 0.07, 0.04}, {0.35, 0.95, 2.1}, {}};
  MultiSine::Axis phi{0.0, {0.7, 0.35, 0.15}, {0.27, 0.8, 1.7}, {}};
  for (int i = 0; i < 3; ++i) {
    r.phase_rad.push_back(phase(rng));
    phi.phase_rad.push_back(phase(rng));
  }
  c.trajectory = std::make_unique<MultiSine>(std::vector<MultiSine::Axis>{r, phi}, o.duration_s);
  c.options.seed = static_cast<std::uint64_t>(seed);
  const SimulationSummary sim = Simulate(c.Problem(), c.options);
  EXPECT_TRUE(sim.IsUsable()) << sim.message;
  LoggedRun run;
  for (std::size_t i = 0; i < sim.log.names.size(); ++i)
    run.Add(sim.log.names[i], sim.log.units[i], sim.log.columns[i]);
  // Force sensor noise 2 N and torque noise 0.5 N m, low-passed at about 0.8 Hz (rho = 0.995
  // at 1 kHz): slow drifts, like a strain gauge's, that the decimation to 100 Hz leaves
  // strongly autocorrelated and that the friction regressors sign(r') and r' pick up.
  for (const auto& [name, sd] : {std::pair<const char*, double>{"F_cmd", 2.0}, {"M_cmd", 0.5}}) {
    auto& v = run.Find(name)->values;
    const std::vector<double> noise = ColouredNoise(v.size(), 0.995, sd, rng);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] += noise[k];
  }
  return run;
}

Coverage RunStudy(const StudyOptions& o) {
  std::vector<std::string> sets = {"runs.0.file=" + kExamples + "identify_rt_robot_sim.yaml"};
  if (o.force_lowpass) sets.push_back("preprocessing.force_lowpass={}");
  const IdentifySpec spec = LoadIdentifySpec(kExamples + "identify_rt_robot_idim.yaml", sets);
  const double truth[] = {15.0, 5.0, 25.0 / 3.0, 20.0, 5.0};
  Coverage cov;
  for (int seed = 1; seed <= o.seeds; ++seed) {
    const LoggedRun run = Synthesise(seed, o);
    const Regression reg =
        BuildRegression(run, spec.model, spec.channels, spec.preprocess, spec.runs[0].selection);
    const IdimSummary s = SolveIdim(reg, spec.model.parameters, spec.parameters, spec.idim,
                                    {"seed"}, spec.model.axis_units);
    EXPECT_TRUE(s.IsSolutionUsable()) << s.message;
    bool white = true;
    for (const auto& q : s.fit.quality) white = white && q.residuals.whiteness.passes;
    cov.white += white ? 1 : 0;
    for (std::size_t i = 0; i < s.fit.parameters.size(); ++i) {
      const FittedParameter& p = s.fit.parameters[i];
      const double err = std::abs(p.value - truth[i]);
      ++cov.estimates;
      cov.within_classical += err <= 3.0 * p.sigma_classical ? 1 : 0;
      cov.within_hac += err <= 3.0 * p.sigma_hac ? 1 : 0;
      cov.worst_classical = std::max(cov.worst_classical, err / p.sigma_classical);
      cov.worst_hac = std::max(cov.worst_hac, err / p.sigma_hac);
    }
  }
  return cov;
}

TEST(CoverageStudyTest, HacSigmaCoversTheTruthOnColouredNoiseLogs) {
  StudyOptions o;
  if (const char* n = std::getenv("ADAPTUNE_COVERAGE_SEEDS")) o.seeds = std::atoi(n);
  if (const char* f = std::getenv("ADAPTUNE_COVERAGE_FORCE_LOWPASS")) o.force_lowpass = f[0] == '1';
  ASSERT_GE(o.seeds, 1);
  const Coverage c = RunStudy(o);
  const double n = c.estimates;
  std::printf(
      "coverage over %d seeds x 5 parameters%s: within 3 sigma classical %.1f %% (worst %.1f "
      "sigma), HAC %.1f %% (worst %.1f sigma); residuals white in %d of %d fits\n",
      o.seeds, o.force_lowpass ? " (force low-pass)" : "", 100.0 * c.within_classical / n,
      c.worst_classical, 100.0 * c.within_hac / n, c.worst_hac, c.white, o.seeds);
  // The acceptance: the truth within 3 sigma for >= 90 % of the estimates with the HAC sigma.
  EXPECT_GE(c.within_hac, 0.9 * n);
  // And the classical sigma is the dishonest one on these logs (it assumes white residuals).
  EXPECT_LT(c.within_classical, c.within_hac);
  EXPECT_LT(c.white, o.seeds);
}

}  // namespace
}  // namespace adaptune
