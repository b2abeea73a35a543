// The closed-loop simulator (models/simulator.h): benchmark W1 reference numbers
// (shared/spec/benchmarks.md), divergence reporting, seeded noise, quantisation, window metrics,
// sampled vs continuous control, Dormand-Prince vs RK4, saturation and option validation.
#include "models/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/friction.h"
#include "models/plant.h"
#include "models/slotine_li.h"
#include "models/trajectory.h"
#include "tests/models/test_util.h"

namespace adaptune {
namespace {

using test::ThrowsInvalid;

std::vector<double> Column(const SimulationLog& log, const std::string& name) {
  for (std::size_t c = 0; c < log.names.size(); ++c)
    if (log.names[c] == name) return log.columns[c];
  ADD_FAILURE() << "no log channel " << name;
  return {};
}

// ---------------------------------------------------------------------------------------------
// Benchmark W1.

constexpr double kW1RelTol = 1e-9;  // benchmarks.md: implementations agree to 1e-9 relative [-]

// The W1 closed loop: plant defaults (P4 = 20 N Coulomb, P5 = 5 N s/m viscous on r, motor lag on
// M with omega_m = omega_lag), Kd = (300, 400/3), Lambda = (5, 5), Gamma^-1 = (3, 3, 3, 500, 500),
// a_hat0 = (0, 0, 0, 10, 0), trajectory (3.10) over 1.4 s, 1 kHz, 10 RK4 substeps.
struct W1Loop {
  std::unique_ptr<Plant> plant;
  std::unique_ptr<Controller> controller;
  std::unique_ptr<Trajectory> trajectory;
  SimulationOptions options;
  SimulationSummary Run() const {
    return Simulate({plant.get(), {}, controller.get(), trajectory.get()}, options);
  }
};

W1Loop MakeW1(bool adapt, double omega_lag_rad_s = 25.0) {
  W1Loop w;
  PlantOptions po = DefaultPlantOptions("rt_robot");
  po.actuators[1].omega_rad_s = omega_lag_rad_s;
  w.plant = MakePlant("rt_robot", po);
  SlotineLiOptions c;
  c.model = "rt_robot";
  c.gains = Gains::FromKdLambda({300.0, 400.0 / 3.0}, {5.0, 5.0});
  c.gamma_inv = {3, 3, 3, 500, 500};
  c.a_hat0 = {0, 0, 0, 10, 0};
  c.adapt = adapt;
  w.controller = MakeSlotineLi(c);
  w.trajectory = RtRobotTrajectory(1.4);
  w.options.duration_s = 1.4;
  w.options.mode = ControlMode::kSampled;
  w.options.sample_period_s = 1e-3;
  w.options.substeps = 10;
  w.options.initial_state = {0.25, 0, 0, 0, 0, 0};
  return w;
}

void ExpectRelNear(double actual, double expected, double rel, const std::string& what) {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << what;
}

TEST(SimulatorW1Test, AdaptiveMatchesReferenceTo1em9Relative) {
  const SimulationSummary sum = MakeW1(true).Run();
  ASSERT_EQ(sum.status, SimulationStatus::kOk) << sum.message;
  EXPECT_EQ(sum.message, "ok");
  ASSERT_EQ(sum.metrics.size(), 2u);
  EXPECT_EQ(sum.metrics[0].name, "r");
  EXPECT_EQ(sum.metrics[1].name, "phi");
  EXPECT_EQ(sum.metrics[0].whole.samples, 1401);  // t_k = k / 1000, k = 0..1400
  ExpectRelNear(sum.metrics[0].whole.max_abs, 3.286715025553566e-02, kW1RelTol, "err_r [m]");
  ExpectRelNear(sum.metrics[1].whole.max_abs, 7.918723644599979e-02, kW1RelTol, "err_phi [rad]");
  const std::vector<double> a_ref = {4.426641751504055, -5.796961914067591, 4.702221332585639,
                                     13.77615405427836, -24.99243974399058};
  ASSERT_EQ(sum.final_estimates.size(), a_ref.size());
  for (std::size_t j = 0; j < a_ref.size(); ++j)
    ExpectRelNear(sum.final_estimates[j], a_ref[j], kW1RelTol, "a_hat[" + std::to_string(j) + "]");
  EXPECT_NEAR(sum.simulated_s, 1.4, 1e-12);
  // The log holds every control instant, the last at t = 1.4 s.
  const auto t = Column(sum.log, "t");
  ASSERT_EQ(t.size(), 1401u);
  EXPECT_EQ(t.back(), 1.4);
  EXPECT_EQ(t[273], 0.273);
  EXPECT_EQ(sum.final_state.size(), 6u);
  EXPECT_EQ(sum.log.names.size(), sum.log.columns.size());
  EXPECT_EQ(Column(sum.log, "P4_hat").back(), sum.final_estimates[3]);
}

TEST(SimulatorW1Test, PdMatchesReferenceTo1em9Relative) {
  const SimulationSummary sum = MakeW1(false).Run();
  ASSERT_EQ(sum.status, SimulationStatus::kOk) << sum.message;
  ExpectRelNear(sum.metrics[0].whole.max_abs, 5.125793646517873e-02, kW1RelTol, "pd_err_r [m]");
  ExpectRelNear(sum.metrics[1].whole.max_abs, 1.442752065610393e-01, kW1RelTol, "pd_err_phi [rad]");
  EXPECT_EQ(sum.final_estimates, (std::vector<double>{0, 0, 0, 10, 0}));
  // Thesis claim (ch. 3): the adaptive loop beats PD on both axes.
  const SimulationSummary adaptive = MakeW1(true).Run();
  EXPECT_LT(adaptive.metrics[0].whole.max_abs, sum.metrics[0].whole.max_abs);
  EXPECT_LT(adaptive.metrics[1].whole.max_abs, sum.metrics[1].whole.max_abs);
}

TEST(SimulatorInterSampleTest, LeavesTheControlInstantFiguresBitExactAndCountsEverySubstep) {
  const W1Loop off = MakeW1(true);
  W1Loop on = MakeW1(true);
  on.options.inter_sample_metrics = true;
  const SimulationSummary a = off.Run(), b = on.Run();
  ASSERT_EQ(a.metrics.size(), b.metrics.size());
  for (std::size_t j = 0; j < a.metrics.size(); ++j) {
    EXPECT_EQ(a.metrics[j].whole.max_abs, b.metrics[j].whole.max_abs);
    EXPECT_EQ(a.metrics[j].whole.rms, b.metrics[j].whole.rms);
    EXPECT_EQ(a.metrics[j].inter_sample.samples, 0) << "off: not computed";
    // 1401 control instants and 9 points inside each of the 1400 periods.
    EXPECT_EQ(b.metrics[j].inter_sample.samples, 1401 + 1400 * 9);
    EXPECT_GE(b.metrics[j].inter_sample.max_abs, b.metrics[j].whole.max_abs);
  }
  EXPECT_EQ(a.final_estimates, b.final_estimates);
  EXPECT_EQ(a.final_state, b.final_state);
  // One substep: no point between the instants, the figures are the control-instant ones.
  on.options.substeps = 1;
  const SimulationSummary c = on.Run();
  for (const auto& m : c.metrics) {
    EXPECT_EQ(m.inter_sample.samples, m.whole.samples);
    EXPECT_EQ(m.inter_sample.max_abs, m.whole.max_abs);
  }
}

TEST(SimulatorInterSampleTest, MatchesAnOpenLoopReplayOfTheHeldCommands) {
  // A slow PD loop (50 Hz control, 20 substeps) where the motion between samples matters: replay
  // the logged commands on the plant with a hand-written RK4 over the same substep grid and take
  // max |e| over every grid point; the simulator's inter-sample figure must be the same number.
  W1Loop w = MakeW1(false);
  w.options.sample_period_s = 0.02;
  w.options.substeps = 20;
  w.options.inter_sample_metrics = true;
  const SimulationSummary s = w.Run();
  ASSERT_TRUE(s.IsUsable()) << s.message;
  const auto& log = s.log;
  auto column = [&](const std::string& name) -> const std::vector<double>& {
    for (std::size_t c = 0; c < log.names.size(); ++c)
      if (log.names[c] == name) return log.columns[c];
    throw std::runtime_error("no column " + name);
  };
  const Plant& plant = *w.plant;
  const std::vector<double> p = plant.NominalParameters();
  const int nx = plant.NumStates(), ny = plant.NumOutputs();
  std::vector<double> x = w.options.initial_state, y(ny), q(2), qd(2), qdd(2);
  std::vector<double> max_e(ny, 0.0);
  auto measure = [&](double t) {
    w.trajectory->Evaluate(t, q.data(), qd.data(), qdd.data());
    plant.EvalOutputs(x.data(), p.data(), y.data());
    for (int j = 0; j < ny; ++j)
      max_e[j] = std::max(max_e[j], std::abs(y[j] - q[plant.Outputs()[j].axis]));
  };
  const std::vector<double>& F = column("F_cmd");
  const std::vector<double>& M = column("M_cmd");
  const double h = 0.02 / 20;
  std::vector<double> k1(nx), k2(nx), k3(nx), k4(nx), tmp(nx);
  for (std::size_t k = 0; k + 1 < F.size(); ++k) {
    const double u[2] = {F[k], M[k]};
    const double tk = static_cast<double>(k) / 50.0;
    measure(tk);
    for (int step = 0; step < 20; ++step) {
      const double ts = tk + step * h;
      plant.Derivatives(ts, x.data(), u, p.data(), k1.data());
      for (int i = 0; i < nx; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
      plant.Derivatives(ts + 0.5 * h, tmp.data(), u, p.data(), k2.data());
      for (int i = 0; i < nx; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
      plant.Derivatives(ts + 0.5 * h, tmp.data(), u, p.data(), k3.data());
      for (int i = 0; i < nx; ++i) tmp[i] = x[i] + h * k3[i];
      plant.Derivatives(ts + h, tmp.data(), u, p.data(), k4.data());
      for (int i = 0; i < nx; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      if (step + 1 < 20) measure(ts + h);
    }
  }
  measure(1.4);
  for (int j = 0; j < ny; ++j) {
    EXPECT_NEAR(s.metrics[j].inter_sample.max_abs, max_e[j], 1e-12) << plant.Outputs()[j].name;
    EXPECT_GE(s.metrics[j].inter_sample.max_abs, s.metrics[j].whole.max_abs);
    EXPECT_NE(s.metrics[j].inter_sample.rms, s.metrics[j].whole.rms)
        << "at 50 Hz the motion between the samples changes the figures";
  }
}

TEST(SimulatorW1Test, MotorLag10RadPerSecondDivergesWithFiniteLog) {
  W1Loop w = MakeW1(true, 10.0);
  w.options.duration_s = 1.4;
  const SimulationSummary sum = w.Run();
  ASSERT_EQ(sum.status, SimulationStatus::kDiverged) << sum.message;
  EXPECT_FALSE(sum.IsUsable());
  EXPECT_TRUE(std::isfinite(sum.diverged_at_s));
  EXPECT_GT(sum.diverged_at_s, 0.0);
  EXPECT_LE(sum.diverged_at_s, 1.4);
  EXPECT_NE(sum.message.find("diverged"), std::string::npos) << sum.message;
  EXPECT_NE(sum.BriefReport().find("DIVERGED"), std::string::npos);
  // The log stops at the divergence sample (or the last finite one before it) and holds no NaN.
  const auto t = Column(sum.log, "t");
  ASSERT_FALSE(t.empty());
  EXPECT_LE(t.back(), sum.diverged_at_s);
  EXPECT_GE(t.back(), sum.diverged_at_s - 1e-3 - 1e-12);
  EXPECT_LT(sum.simulated_s, 1.4);
  for (std::size_t c = 0; c < sum.log.columns.size(); ++c)
    for (double v : sum.log.columns[c])
      ASSERT_FALSE(std::isnan(v)) << "NaN in log channel " << sum.log.names[c];
}

TEST(SimulatorLogTest, EveryColumnHoldsOneValuePerRecordedRow) {
  // The columns grow in blocks while the run records; a full run, a thinned one and one that
  // stops early at a divergence all end with every column as long as t, t on the control grid.
  auto check = [](const SimulationSummary& sum, std::size_t rows, double dt) {
    const auto t = Column(sum.log, "t");
    ASSERT_EQ(t.size(), rows);
    for (std::size_t c = 0; c < sum.log.columns.size(); ++c)
      EXPECT_EQ(sum.log.columns[c].size(), rows) << sum.log.names[c];
    for (std::size_t k = 0; k < rows; ++k) ASSERT_NEAR(t[k], k * dt, 1e-12) << "row " << k;
  };
  check(MakeW1(true).Run(), 1401, 1e-3);
  W1Loop thinned = MakeW1(true);
  thinned.options.log_every = 7;
  check(thinned.Run(), 201, 7e-3);
  const SimulationSummary diverged = MakeW1(true, 10.0).Run();
  ASSERT_EQ(diverged.status, SimulationStatus::kDiverged);
  const std::size_t rows = Column(diverged.log, "t").size();
  EXPECT_LT(rows, 1401u);
  EXPECT_GT(rows, 64u);
  check(diverged, rows, 1e-3);
}

TEST(SimulatorW1Test, PdWithMotorLag10RadPerSecondOscillationGrowsDuringHold) {
  // Thesis §3.6: with omega_m = 10 rad/s PD is unstable too, but its oscillation grows slowly
  // (no |e| > 1e3 within the run). After the motion ends at 1 s a stable loop settles; here the
  // phi error in [4, 6] s is far larger than during the motion. With 25 rad/s it has decayed.
  auto hold_error = [](double omega) {
    W1Loop w = MakeW1(false, omega);
    w.trajectory = RtRobotTrajectory(6.0);
    w.options.duration_s = 6.0;
    w.options.window_start_s = 4.0;
    w.options.window_end_s = 6.0;
    const SimulationSummary sum = w.Run();
    EXPECT_EQ(sum.status, SimulationStatus::kOk) << sum.message;
    return sum.metrics[1].window.max_abs;  // phi [rad]
  };
  EXPECT_GT(hold_error(10.0), 1.0);
  EXPECT_LT(hold_error(25.0), 1e-6);
}

TEST(SimulatorW1Test, NonFiniteStateIsDivergenceWithoutNaNInLogOrMetrics) {
  W1Loop w = MakeW1(true);
  w.options.initial_state = {0.25, NAN, 0, 0, 0, 0};
  const SimulationSummary sum = w.Run();
  ASSERT_EQ(sum.status, SimulationStatus::kDiverged);
  EXPECT_EQ(sum.diverged_at_s, 0.0);
  EXPECT_NE(sum.message.find("diverged"), std::string::npos) << sum.message;
  for (std::size_t c = 0; c < sum.log.columns.size(); ++c)
    for (double v : sum.log.columns[c])
      EXPECT_FALSE(std::isnan(v)) << "NaN in log channel " << sum.log.names[c];
  for (const auto& m : sum.metrics) {
    EXPECT_FALSE(std::isnan(m.whole.max_abs)) << m.name;
    EXPECT_FALSE(std::isnan(m.whole.rms)) << m.name;
  }
}

// ---------------------------------------------------------------------------------------------
// Sensors: seeded noise, quantisation.

TEST(SimulatorSensorTest, SameSeedSameLogDifferentSeedDifferentLog) {
  W1Loop w = MakeW1(true);
  w.options.duration_s = 0.3;
  SensorSpec s;
  s.noise_std = 1e-4;
  s.velocity_noise_std = 1e-3;
  w.options.sensors = {s, s};
  w.options.seed = 42;
  const SimulationSummary a = w.Run();
  const SimulationSummary b = w.Run();
  w.options.seed = 43;
  const SimulationSummary c = w.Run();
  ASSERT_EQ(a.status, SimulationStatus::kOk);
  ASSERT_EQ(a.log.names, b.log.names);
  EXPECT_EQ(a.log.columns, b.log.columns);
  EXPECT_EQ(a.final_estimates, b.final_estimates);
  ASSERT_EQ(a.log.columns.size(), c.log.columns.size());
  EXPECT_NE(Column(a.log, "r_measured"), Column(c.log, "r_measured"));
  EXPECT_NE(a.final_estimates, c.final_estimates);
  // The measured channel differs from the true output by noise of about noise_std.
  const auto r = Column(a.log, "r"), rm = Column(a.log, "r_measured");
  double sq = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k) sq += (rm[k] - r[k]) * (rm[k] - r[k]);
  const double std_est = std::sqrt(sq / r.size());
  EXPECT_GT(std_est, 0.8e-4);
  EXPECT_LT(std_est, 1.2e-4);
}

TEST(SimulatorSensorTest, QuantisedMeasurementsAreMultiplesOfResolution) {
  W1Loop w = MakeW1(true);
  w.options.duration_s = 0.5;
  SensorSpec s;
  s.resolution = 1e-3;
  w.options.sensors = {s, s};
  const SimulationSummary sum = w.Run();
  ASSERT_EQ(sum.status, SimulationStatus::kOk);
  int off_grid_true_values = 0;
  for (const std::string ch : {"r", "phi"}) {
    const auto m = Column(sum.log, ch + "_measured");
    const auto y = Column(sum.log, ch);
    ASSERT_EQ(m.size(), 501u);
    for (std::size_t k = 0; k < m.size(); ++k) {
      const double steps = m[k] / 1e-3;
      EXPECT_NEAR(steps, std::round(steps), 1e-9) << ch << " at k = " << k << ": " << m[k];
      EXPECT_LE(std::abs(m[k] - y[k]), 0.5e-3 + 1e-12) << ch << " k = " << k;
      off_grid_true_values += std::abs(y[k] / 1e-3 - std::round(y[k] / 1e-3)) > 1e-6;
    }
  }
  EXPECT_GT(off_grid_true_values, 500);  // the true outputs are not on the grid
}

// ---------------------------------------------------------------------------------------------
// Metrics.

constexpr double kMetricRelTol = 1e-12;  // metrics recomputed from the log [-]

ErrorMetrics FromLog(const std::vector<double>& t, const std::vector<double>& e, double t0,
                     double t1) {
  ErrorMetrics m;
  double sum_abs = 0.0, sum_sq = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t0 - 1e-12 || t[k] > t1 + 1e-12) continue;
    m.max_abs = std::max(m.max_abs, std::abs(e[k]));
    sum_abs += std::abs(e[k]);
    sum_sq += e[k] * e[k];
    ++m.samples;
  }
  m.mean_abs = sum_abs / m.samples;
  m.rms = std::sqrt(sum_sq / m.samples);
  return m;
}

void ExpectMetricsNear(const ErrorMetrics& a, const ErrorMetrics& b, const std::string& what) {
  EXPECT_EQ(a.samples, b.samples) << what;
  EXPECT_NEAR(a.max_abs, b.max_abs, kMetricRelTol * b.max_abs) << what;
  EXPECT_NEAR(a.mean_abs, b.mean_abs, kMetricRelTol * b.mean_abs) << what;
  EXPECT_NEAR(a.rms, b.rms, kMetricRelTol * b.rms) << what;
}

TEST(SimulatorMetricsTest, WholeAndWindowMetricsEqualHandComputationFromLog) {
  W1Loop w = MakeW1(true);
  w.options.window_start_s = 0.2;
  w.options.window_end_s = 0.8;
  const SimulationSummary sum = w.Run();
  ASSERT_EQ(sum.status, SimulationStatus::kOk);
  const auto t = Column(sum.log, "t");
  for (const auto& m : sum.metrics) {
    const auto e = Column(sum.log, "e_" + m.name);
    ExpectMetricsNear(m.whole, FromLog(t, e, -1.0, 10.0), m.name + " whole");
    ExpectMetricsNear(m.window, FromLog(t, e, 0.2, 0.8), m.name + " window");
    EXPECT_EQ(m.window.samples, 601);
    EXPECT_NE(m.window.mean_abs, m.whole.mean_abs);  // the window is a real restriction
    // The error channel is output minus desired.
    const auto y = Column(sum.log, m.name);
    const int axis = m.name == "r" ? 0 : 1;
    const auto d = Column(sum.log, "axis" + std::to_string(axis) + "_desired");
    for (std::size_t k = 0; k < t.size(); k += 97) EXPECT_EQ(e[k], y[k] - d[k]);
  }
  // Without a window the window metrics are empty.
  EXPECT_EQ(MakeW1(true).Run().metrics[0].window.samples, 0);
}

TEST(SimulatorMetricsTest, LogEveryThinsTheLogButNotTheMetrics) {
  W1Loop w = MakeW1(true);
  w.options.log_every = 10;
  const SimulationSummary sum = w.Run();
  EXPECT_EQ(Column(sum.log, "t").size(), 141u);
  EXPECT_EQ(sum.metrics[0].whole.samples, 1401);
  ExpectRelNear(sum.metrics[0].whole.max_abs, 3.286715025553566e-02, kW1RelTol, "err_r [m]");
}

// ---------------------------------------------------------------------------------------------
// Sampled vs continuous; Dormand-Prince vs RK4.

// max |e_sampled - e_continuous| over the run at Ts = 1e-4 s.
constexpr double kSampledVsContinuousTolM = 3e-5;      // r [m]
constexpr double kSampledVsContinuousTolRad = 1.5e-4;  // phi [rad]

TEST(SimulatorModeTest, SampledAtSmallPeriodAgreesWithContinuous) {
  // A slow loop (the W1 design, PD, no adaptation, 25 rad/s lag) sampled at 10 kHz against the
  // continuous law with the same RK4 step: the zero-order hold costs O(Ts).
  auto run = [](ControlMode mode, double Ts) {
    W1Loop w = MakeW1(false);
    w.options.mode = mode;
    w.options.sample_period_s = Ts;
    w.options.substeps = 1;
    w.options.step_s = 1e-4;
    w.options.log_every =
        mode == ControlMode::kSampled ? static_cast<int>(std::lround(1e-3 / Ts)) : 10;
    return w.Run();
  };
  const SimulationSummary cont = run(ControlMode::kContinuous, 1e-3);
  const SimulationSummary s1 = run(ControlMode::kSampled, 1e-4);
  const SimulationSummary s2 = run(ControlMode::kSampled, 2e-4);
  ASSERT_EQ(cont.status, SimulationStatus::kOk);
  ASSERT_EQ(s1.status, SimulationStatus::kOk);
  const auto tc = Column(cont.log, "t"), t1 = Column(s1.log, "t"), t2 = Column(s2.log, "t");
  ASSERT_EQ(tc.size(), 1401u);
  ASSERT_EQ(t1.size(), 1401u);
  ASSERT_EQ(t2.size(), 1401u);
  const double tol[2] = {kSampledVsContinuousTolM, kSampledVsContinuousTolRad};
  const char* channels[2] = {"e_r", "e_phi"};
  for (int j = 0; j < 2; ++j) {
    const auto ec = Column(cont.log, channels[j]), e1 = Column(s1.log, channels[j]),
               e2 = Column(s2.log, channels[j]);
    double d1 = 0.0, d2 = 0.0;
    for (std::size_t k = 0; k < tc.size(); ++k) {
      ASSERT_NEAR(t1[k], tc[k], 1e-12);
      ASSERT_NEAR(t2[k], tc[k], 1e-12);
      d1 = std::max(d1, std::abs(e1[k] - ec[k]));
      d2 = std::max(d2, std::abs(e2[k] - ec[k]));
    }
    EXPECT_LE(d1, tol[j]) << channels[j];
    // First order in Ts: doubling the period about doubles the difference.
    EXPECT_GT(d2 / d1, 1.7) << channels[j];
    EXPECT_LT(d2 / d1, 2.3) << channels[j];
  }
}

// Dopri5 (rel 1e-11, abs 1e-12, max step 1e-3 s) vs RK4 (1e-4 s), max over the run.
constexpr double kDopriVsRk4TolRad = 1e-9;  // pendulum angle errors [rad]
constexpr double kDopriVsRk4TolM = 1e-9;    // cart position error [m]

TEST(SimulatorIntegratorTest, Dopri5AgreesWithRk4OnCartWithLuGreUnderPd) {
  const auto plant = MakePlant("cart_two_pendulums", {});  // LuGre on all three axes
  SlotineLiOptions c;
  c.model = "cart_two_pendulums";
  const std::vector<double> a = {32.0, 16.0, 156.96, 32.0, 16.0, 156.96, 36.0};
  c.gains = Gains::FromBandwidth({5.0, 5.0, 5.0}, {1.0, 1.0, 1.0},
                                 DesignInertia("cart_two_pendulums", a, {}));
  c.gamma_inv.assign(7, 0.0);
  c.a_hat0.assign(7, 0.0);  // PD
  c.adapt = false;
  const auto ctrl = MakeSlotineLi(c);
  SineOptions s;
  s.axes = {SineAxis{1.0, 0.3, 0.5, 0.0, Waveform::kSine},
            SineAxis{2.0, -0.2, 0.4, 0.0, Waveform::kSine},
            SineAxis{0.0, 0.5, 0.25, 0.0, Waveform::kSine}};
  const auto traj = SineTrajectory(s);
  auto run = [&](IntegratorKind kind, double step) {
    SimulationOptions o;
    o.mode = ControlMode::kContinuous;
    o.integrator = kind;
    o.step_s = step;
    o.rel_tol = 1e-11;
    o.abs_tol = 1e-12;
    o.duration_s = 2.0;
    o.log_every = static_cast<int>(std::lround(1e-2 / step));
    return Simulate({plant.get(), {}, ctrl.get(), traj.get()}, o);
  };
  const SimulationSummary rk4 = run(IntegratorKind::kRk4, 1e-4);
  const SimulationSummary dp = run(IntegratorKind::kDopri5, 1e-3);
  ASSERT_EQ(rk4.status, SimulationStatus::kOk) << rk4.message;
  ASSERT_EQ(dp.status, SimulationStatus::kOk) << dp.message;
  const auto t_rk = Column(rk4.log, "t"), t_dp = Column(dp.log, "t");
  ASSERT_EQ(t_rk.size(), 201u);
  ASSERT_EQ(t_dp.size(), 201u);
  const double tol[3] = {kDopriVsRk4TolRad, kDopriVsRk4TolRad, kDopriVsRk4TolM};
  const char* names[3] = {"e_q1", "e_q2", "e_q3"};
  for (int j = 0; j < 3; ++j) {
    const auto er = Column(rk4.log, names[j]), ed = Column(dp.log, names[j]);
    double dev = 0.0, size = 0.0;
    for (std::size_t k = 0; k < t_rk.size(); ++k) {
      ASSERT_NEAR(t_rk[k], t_dp[k], 1e-12);
      dev = std::max(dev, std::abs(er[k] - ed[k]));
      size = std::max(size, std::abs(er[k]));
    }
    EXPECT_LE(dev, tol[j]) << names[j];
    EXPECT_GT(size, 1e3 * tol[j]) << names[j] << ": PD leaves a visible error";
  }
  // The adaptive integrator takes fewer derivative evaluations than RK4 at 1e-4 s.
  EXPECT_LT(dp.derivative_evaluations, rk4.derivative_evaluations);
}

// ---------------------------------------------------------------------------------------------
// Saturation.

TEST(SimulatorSaturationTest, CommandIsClampedAndPeakReported) {
  W1Loop w = MakeW1(true);
  PlantOptions po = DefaultPlantOptions("rt_robot");
  po.actuators[0].saturation = 40.0;  // N on F
  w.plant = MakePlant("rt_robot", po);
  const SimulationSummary sum = w.Run();
  ASSERT_EQ(sum.peak_command.size(), 2u);
  EXPECT_EQ(sum.peak_command[0], 40.0);
  const auto F = Column(sum.log, "F_cmd");
  EXPECT_LE(*std::max_element(F.begin(), F.end()), 40.0);
  EXPECT_GE(*std::min_element(F.begin(), F.end()), -40.0);
  // Without saturation the peak is larger (the clamp was active).
  EXPECT_GT(MakeW1(true).Run().peak_command[0], 40.0);
}

// ---------------------------------------------------------------------------------------------
// Bad input.

TEST(SimulationOptionsTest, ValidateNamesFieldAndValue) {
  auto bad = [](const std::function<void(SimulationOptions&)>& change,
                const std::vector<std::string>& expected) {
    SimulationOptions o;
    EXPECT_NO_THROW(o.Validate());
    change(o);
    return ThrowsInvalid([&] { o.Validate(); }, expected);
  };
  EXPECT_TRUE(bad([](auto& o) { o.sample_period_s = -1; }, {"sampling.period_s = -1", "> 0"}));
  EXPECT_TRUE(bad([](auto& o) { o.duration_s = 0; }, {"duration_s = 0"}));
  EXPECT_TRUE(bad([](auto& o) { o.substeps = 0; }, {"integrator.substeps = 0", ">= 1"}));
  EXPECT_TRUE(bad([](auto& o) { o.step_s = -2e-4; }, {"integrator.step_s = -0.0002"}));
  EXPECT_TRUE(bad([](auto& o) { o.rel_tol = 0; }, {"integrator.rel_tol = 0"}));
  EXPECT_TRUE(bad([](auto& o) { o.abs_tol = -1; }, {"integrator.abs_tol = -1"}));
  EXPECT_TRUE(bad([](auto& o) { o.log_every = 0; }, {"log.every = 0"}));
  EXPECT_TRUE(bad([](auto& o) { o.error_bound = 0; }, {"divergence.error_bound = 0"}));
  EXPECT_TRUE(bad([](auto& o) { o.state_bound = -5; }, {"divergence.state_bound = -5"}));
  EXPECT_TRUE(bad([](auto& o) { o.feedback.motor_weight = -0.5; },
                  {"controller.motor_weight = -0.5", ">= 0"}));
  EXPECT_TRUE(bad([](auto& o) { o.feedback.end_effector_weight = -1; },
                  {"controller.end_effector_weight = -1"}));
  EXPECT_TRUE(bad(
      [](auto& o) {
        o.feedback.motor_weight = 0;
        o.feedback.end_effector_weight = 0;
      },
      {"controller.motor_weight = 0", "motor_weight + end_effector_weight > 0"}));
  EXPECT_TRUE(bad(
      [](auto& o) {
        SensorSpec s;
        s.noise_std = -1e-3;
        o.sensors = {SensorSpec{}, s};
      },
      {"sensors[1].noise_std = -0.001"}));
}

TEST(SimulateTest, InconsistentProblemThrows) {
  W1Loop w = MakeW1(true);
  EXPECT_TRUE(ThrowsInvalid(
      [&] {
        Simulate({nullptr, {}, w.controller.get(), w.trajectory.get()}, w.options);
      },
      {"plant, controller and trajectory are required"}));
  SimulationOptions o = w.options;
  o.initial_state = {0.25, 0.0};
  EXPECT_TRUE(ThrowsInvalid(
      [&] {
        Simulate({w.plant.get(), {}, w.controller.get(), w.trajectory.get()}, o);
      },
      {"initial_state: 2 values", "expected 6"}));
  EXPECT_TRUE(ThrowsInvalid(
      [&] {
        Simulate({w.plant.get(), {1.0, 2.0}, w.controller.get(), w.trajectory.get()}, w.options);
      },
      {"plant parameters: 2 values", "expected 7", "P1, P2, P3, P4, P5, omega_M, zeta_M"}));
  o = w.options;
  o.sensors = {SensorSpec{}};
  EXPECT_TRUE(ThrowsInvalid(
      [&] {
        Simulate({w.plant.get(), {}, w.controller.get(), w.trajectory.get()}, o);
      },
      {"sensors: 1 entries", "one per plant DOF (2)"}));
  SlotineLiOptions c;
  c.model = "mass_coulomb_1";
  c.gains = Gains::FromKdLambda({1.0}, {1.0});
  c.gamma_inv = {0, 0};
  c.a_hat0 = {0, 0};
  const auto one_axis = MakeSlotineLi(c);
  EXPECT_TRUE(ThrowsInvalid(
      [&] {
        Simulate({w.plant.get(), {}, one_axis.get(), w.trajectory.get()}, w.options);
      },
      {"controller.model has 1 axes", "rt_robot has 2 inputs"}));
  const auto traj3 = ConstantTrajectory({0.0, 0.0, 0.0}, 1.0);
  EXPECT_TRUE(ThrowsInvalid(
      [&] {
        Simulate({w.plant.get(), {}, w.controller.get(), traj3.get()}, w.options);
      },
      {"trajectory has 3 axes"}));
  o = w.options;
  o.sample_period_s = -1;
  EXPECT_TRUE(ThrowsInvalid(
      [&] {
        Simulate({w.plant.get(), {}, w.controller.get(), w.trajectory.get()}, o);
      },
      {"sampling.period_s = -1"}));
}

}  // namespace
}  // namespace adaptune

namespace adaptune {
namespace {

// ---------------------------------------------------------------------------------------------
// Observer in the loop (SimulationOptions::observer).

constexpr double kObserverTs_s = 1.0 / 125.0;  // the thesis XY-table rate
constexpr double kObserverAbsTol_m = 1e-12;    // closed-form error recursion, position [m]
constexpr double kObserverAbsTol_m_s = 1e-10;  // velocity [m/s]

// The xy_table without friction (two ZOH-exact double integrators) under a frozen PD-type
// Slotine-Li law, starting at x' = 0.1 m/s, y' = -0.05 m/s.
struct ObserverLoop {
  std::unique_ptr<Plant> plant;
  std::unique_ptr<Controller> controller;
  std::unique_ptr<Trajectory> trajectory;
  SimulationOptions options;
  std::vector<double> mass_kg;
  SimulationSummary Run() const {
    return Simulate({plant.get(), {}, controller.get(), trajectory.get()}, options);
  }
};

ObserverLoop MakeObserverLoop() {
  ObserverLoop l;
  PlantOptions po = DefaultPlantOptions("xy_table");
  for (auto& f : po.friction) f = FrictionSpec{};  // no friction
  l.plant = MakePlant("xy_table", po);
  l.mass_kg = {l.plant->NominalParameters()[0], l.plant->NominalParameters()[1]};
  SlotineLiOptions c;
  c.model = "mass_coulomb_2";
  c.gains = Gains::FromKpKd({400.0, 40.0}, {800.0, 80.0});
  c.gamma_inv = {0, 0, 0, 0};
  c.a_hat0 = {0, 0, 0, 0};
  c.adapt = false;
  l.controller = MakeSlotineLi(c);
  l.trajectory = XyTable518Trajectory(1);
  l.options.duration_s = 2.0;
  l.options.sample_period_s = kObserverTs_s;
  l.options.substeps = 4;
  l.options.initial_state = {0.65, 0.65, 0.1, -0.05};
  return l;
}

// The ZOH model (5.1) of one axis with predictor gain K.
AxisObserverSpec ZohAxis(int dof, double mass_kg, double Ts, Eigen::Vector2d K) {
  AxisObserverSpec ax;
  ax.dof = dof;
  ax.input = dof;
  ax.A = (Eigen::Matrix2d() << 1.0, Ts, 0.0, 1.0).finished();
  ax.B = Eigen::Vector2d(Ts * Ts / 2.0 / mass_kg, Ts / mass_kg);
  ax.C = Eigen::RowVector2d(1.0, 0.0);
  ax.K = K;
  ax.L = ax.A.inverse() * K;
  return ax;
}

// True velocity at sample k of a ZOH double integrator from the logged positions and command:
// x(k+1) = x(k) + Ts v(k) + Ts^2 u(k) / (2 m).
double TrueVelocity(const std::vector<double>& x, const std::vector<double>& u, std::size_t k,
                    double mass_kg, double Ts) {
  return (x[k + 1] - x[k]) / Ts - Ts * u[k] / (2.0 * mass_kg);
}

TEST(SimulatorObserverTest, PredictorErrorFollowsClosedFormOnNoiselessDoubleIntegrator) {
  ObserverLoop l = MakeObserverLoop();
  const double Ts = kObserverTs_s;
  // x: a slow predictor; y: deadbeat (A - K C nilpotent: k1 = 2, k2 = 1/Ts).
  l.options.observer.axes = {ZohAxis(0, l.mass_kg[0], Ts, {0.5, 5.0}),
                             ZohAxis(1, l.mass_kg[1], Ts, {2.0, 1.0 / Ts})};
  const SimulationSummary s = l.Run();
  ASSERT_EQ(s.status, SimulationStatus::kOk) << s.message;
  const char* names[] = {"x", "y"};
  const char* inputs[] = {"Fx", "Fy"};
  for (int i = 0; i < 2; ++i) {
    const auto& ax = l.options.observer.axes[i];
    const Eigen::Matrix2d F = ax.A - ax.K * ax.C;
    const auto x = Column(s.log, names[i]);
    const auto u = Column(s.log, std::string(inputs[i]) + "_cmd");
    const auto xo = Column(s.log, std::string(names[i]) + "_obs");
    const auto vo = Column(s.log, std::string(names[i]) + "_dot_obs");
    ASSERT_EQ(xo.size(), 251u);
    // x̂(0|-1) = [y(0), 0]: the initial error is [0, v(0)].
    Eigen::Vector2d e(0.0, l.options.initial_state[2 + i]);
    for (std::size_t k = 0; k + 1 < x.size(); ++k) {
      const double v = TrueVelocity(x, u, k, l.mass_kg[i], Ts);
      EXPECT_NEAR(x[k] - xo[k], e(0), kObserverAbsTol_m) << names[i] << " k = " << k;
      EXPECT_NEAR(v - vo[k], e(1), kObserverAbsTol_m_s) << names[i] << " k = " << k;
      e = F * e;
    }
  }
  // The summary's fed-back velocity error starts at |v(0)| = 0.1 m/s (x) and 0.05 m/s (y).
  EXPECT_NEAR(s.feedback_errors[0].velocity.max_abs, 0.1, kObserverAbsTol_m_s);
  EXPECT_NEAR(s.feedback_errors[1].velocity.max_abs, 0.05, kObserverAbsTol_m_s);
}

TEST(SimulatorObserverTest, FilteredEstimateIsMeasurementUpdateOfPrediction) {
  ObserverLoop l = MakeObserverLoop();
  const double Ts = kObserverTs_s;
  l.options.observer.estimate = ObserverSpec::Estimate::kFiltered;
  l.options.observer.axes = {ZohAxis(0, l.mass_kg[0], Ts, {0.5, 5.0})};
  l.options.observer.axes[0].K.resize(0);  // the filtered form uses L only
  const SimulationSummary s = l.Run();
  ASSERT_EQ(s.status, SimulationStatus::kOk) << s.message;
  const auto& ax = l.options.observer.axes[0];
  const Eigen::Matrix2d F = ax.A - ax.A * ax.L * ax.C;  // prediction error, K = A L
  const Eigen::Matrix2d U = Eigen::Matrix2d::Identity() - ax.L * ax.C;
  const auto x = Column(s.log, "x"), u = Column(s.log, "Fx_cmd");
  const auto xo = Column(s.log, "x_obs"), vo = Column(s.log, "x_dot_obs");
  Eigen::Vector2d e(0.0, l.options.initial_state[2]);
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    const Eigen::Vector2d ef = U * e;
    EXPECT_NEAR(x[k] - xo[k], ef(0), kObserverAbsTol_m) << "k = " << k;
    EXPECT_NEAR(TrueVelocity(x, u, k, l.mass_kg[0], Ts) - vo[k], ef(1), kObserverAbsTol_m_s)
        << "k = " << k;
    e = F * e;
  }
  // y is not observed: it is fed back exactly (ideal sensors) and has no _obs channel.
  EXPECT_EQ(s.feedback_errors[1].position.max_abs, 0.0);
  EXPECT_EQ(s.feedback_errors[1].velocity.max_abs, 0.0);
  EXPECT_EQ(std::count(s.log.names.begin(), s.log.names.end(), "y_obs"), 0);
}

TEST(SimulatorObserverTest, FeedbackErrorsReportQuantisationAndDifferencingWithoutObserver) {
  ObserverLoop l = MakeObserverLoop();
  SensorSpec s;
  s.resolution = 1e-4;
  l.options.sensors = {s, s};
  const SimulationSummary a = l.Run();
  ASSERT_EQ(a.feedback_errors.size(), 2u);
  EXPECT_EQ(a.feedback_errors[0].name, "x");
  EXPECT_EQ(a.feedback_errors[0].velocity_unit, "m/s");
  EXPECT_EQ(a.feedback_errors[0].position.samples, 250);
  EXPECT_LE(a.feedback_errors[0].position.max_abs, 0.5e-4 + 1e-15);
  EXPECT_GT(a.feedback_errors[0].position.max_abs, 0.4e-4);
  EXPECT_EQ(a.feedback_errors[0].velocity.max_abs, 0.0);  // velocity: true state
  l.options.velocity_from_difference = true;
  const SimulationSummary b = l.Run();
  EXPECT_GT(b.feedback_errors[0].velocity.rms, 1e-3);
  l.options.mode = ControlMode::kContinuous;
  l.options.velocity_from_difference = false;
  l.options.sensors.clear();
  EXPECT_TRUE(l.Run().feedback_errors.empty());
}

TEST(SimulatorObserverTest, BadObserverSpecThrowsNamingTheField) {
  ObserverLoop l = MakeObserverLoop();
  const double Ts = kObserverTs_s;
  l.options.observer.axes = {ZohAxis(0, l.mass_kg[0], Ts, {0.5, 5.0})};
  {
    ObserverLoop m = MakeObserverLoop();
    m.options.observer = l.options.observer;
    m.options.mode = ControlMode::kContinuous;
    EXPECT_TRUE(ThrowsInvalid([&] { m.Run(); }, {"observer", "sampled"}));
  }
  auto with = [&](const std::function<void(AxisObserverSpec&)>& edit) {
    auto m = std::make_shared<ObserverLoop>(MakeObserverLoop());
    m->options.observer = l.options.observer;
    edit(m->options.observer.axes[0]);
    return [m] { m->Run(); };
  };
  EXPECT_TRUE(ThrowsInvalid(with([](auto& a) { a.dof = 2; }), {"observer.axes[0].dof", "2"}));
  EXPECT_TRUE(ThrowsInvalid(with([](auto& a) { a.input = -1; }), {"observer.axes[0].input"}));
  EXPECT_TRUE(ThrowsInvalid(with([](auto& a) { a.K.resize(3); }), {"axes[0].K", "size 3"}));
  EXPECT_TRUE(ThrowsInvalid(with([](auto& a) { a.B.resize(1); }), {"axes[0].B", "size 1"}));
  EXPECT_TRUE(ThrowsInvalid(with([](auto& a) { a.coulomb = -1; }), {"axes[0].coulomb", ">= 0"}));
  EXPECT_TRUE(ThrowsInvalid(with([](auto& a) { a.initial_estimate = {1.0}; }),
                            {"axes[0].initial_estimate", "2 values"}));
  EXPECT_TRUE(ThrowsInvalid(with([](auto& a) { a.A(0, 1) = NAN; }), {"finite"}));
  {
    ObserverLoop m = MakeObserverLoop();
    m.options.observer.axes = {l.options.observer.axes[0], l.options.observer.axes[0]};
    EXPECT_TRUE(ThrowsInvalid([&] { m.Run(); }, {"observer.axes[1].dof", "once"}));
  }
}

}  // namespace
}  // namespace adaptune
