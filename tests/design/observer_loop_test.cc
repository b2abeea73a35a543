// The observer in the simulated loop: DesignLoopObserver (design/observer.h) from the `observer:`
// config section (data/sim_config.h), its units, and the thesis's 125 Hz XY-table case with
// encoder quantisation, observer against differencing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "design/observer.h"
#include "models/simulator.h"

namespace adaptune {
namespace {

std::string Example(const std::string& name) {
  return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/" + name;
}

const char kObserverExample[] = "xy_table_5_18_adaptive_observer.yaml";

SimulationSummary RunWithObserver(SimulationConfig& c) {
  if (c.observer.type != ObserverConfig::Type::kNone) {
    const LoopObserverDesign d = DesignLoopObserver(c.observer, c.options.sample_period_s);
    EXPECT_TRUE(d.usable) << d.message;
    c.options.observer = d.spec;
  }
  return Simulate(c.Problem(), c.options);
}

// Expects LoadSimulationConfig(example, overrides) to throw a ConfigError containing `parts`.
void ExpectConfigError(const std::vector<std::string>& overrides,
                       const std::vector<std::string>& parts) {
  try {
    LoadSimulationConfig(Example(kObserverExample), overrides);
    ADD_FAILURE() << "no error for " << overrides[0];
  } catch (const ConfigError& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
  }
}

TEST(LoopObserverTest, SiConfigGivesTheAppEGainsOfTheMmDesign) {
  // App. E in mm/mN (observer_app_e.yaml) and the same inputs in SI (x 1e-6 for mN^2 and mm^2):
  // L_1 is unit-free and L_2 is in 1/s, so the gains must agree.
  const double Ts = 1.0 / 125.0;
  const AxisModel mm = AxisObserverModel(46.5, Ts);
  const KalmanDesign k_mm =
      DesignSteadyStateKalman(mm.A, mm.G, mm.C, Eigen::MatrixXd::Constant(1, 1, 3.0e8),
                              Eigen::MatrixXd::Constant(1, 1, 3.5e-6));
  const SimulationConfig c = LoadSimulationConfig(Example(kObserverExample));
  ASSERT_EQ(c.observer.type, ObserverConfig::Type::kKalmanOneStep);
  ASSERT_EQ(c.observer.axes.size(), 2u);
  EXPECT_EQ(c.observer.axes[0].mass, 46.5);  // default: the controller's design mass P1
  EXPECT_EQ(c.observer.axes[1].mass, 4.3);
  EXPECT_EQ(c.observer.axes[0].coulomb, 50.0);
  const LoopObserverDesign d = DesignLoopObserver(c.observer, c.options.sample_period_s);
  ASSERT_TRUE(d.usable) << d.message;
  const auto& ax = d.spec.axes[0];
  EXPECT_NEAR(ax.K(0), k_mm.K(0, 0), 1e-9 * std::abs(k_mm.K(0, 0)));
  EXPECT_NEAR(ax.K(1), k_mm.K(1, 0), 1e-9 * std::abs(k_mm.K(1, 0)));
  // The App. E numbers of docs/observer.md (dlqe convention).
  EXPECT_NEAR(ax.K(0), 2.529845181, 1e-8);
  EXPECT_NEAR(ax.K(1), 193.0671845, 1e-6);
  EXPECT_NEAR(d.spec.axes[1].K(0), 2.196713571, 1e-8);
  EXPECT_NEAR(d.spec.axes[1].K(1), 155.2106122, 1e-6);
  EXPECT_NEAR(ax.B(1), Ts / 46.5, 1e-18);  // input: command / design mass
}

TEST(LoopObserverTest, GainsTypeAndDefaultsFromTheConfig) {
  // R defaults to 2 q^2 / 12 from plant.sensors.<coordinate>.resolution.
  const SimulationConfig r = LoadSimulationConfig(
      Example(kObserverExample),
      {"observer.axes.x.R=", "observer.axes.y.R=", "observer.axes.y.encoder_resolution=1e-5"});
  EXPECT_DOUBLE_EQ(r.observer.axes[0].R, 2.0 * 5e-6 * 5e-6 / 12.0);
  EXPECT_DOUBLE_EQ(r.observer.axes[1].R, 2.0 * 1e-5 * 1e-5 / 12.0);
  // Given gains: L (filtered) gives K = A L.
  SimulationConfig g = LoadSimulationConfig(
      Example(kObserverExample),
      {"observer={type: gains, estimate: filtered, axes: {x: {L: [0.8, 50], mass_kg: 40}}}"});
  ASSERT_EQ(g.observer.type, ObserverConfig::Type::kGains);
  const LoopObserverDesign d = DesignLoopObserver(g.observer, g.options.sample_period_s);
  ASSERT_EQ(d.spec.axes.size(), 1u);
  EXPECT_DOUBLE_EQ(d.spec.axes[0].K(0), 0.8 + g.options.sample_period_s * 50);
  EXPECT_DOUBLE_EQ(d.spec.axes[0].K(1), 50.0);
  EXPECT_DOUBLE_EQ(d.spec.axes[0].B(1), g.options.sample_period_s / 40.0);
  EXPECT_TRUE(d.kalman.empty());
  // An unstable given gain is reported, not thrown.
  g = LoadSimulationConfig(Example(kObserverExample),
                           {"observer={type: gains, axes: {x: {K: [-1, 0]}}}"});
  const LoopObserverDesign bad = DesignLoopObserver(g.observer, g.options.sample_period_s);
  EXPECT_FALSE(bad.usable);
  EXPECT_NE(bad.message.find("not stable"), std::string::npos) << bad.message;
}

TEST(LoopObserverTest, BadObserverConfigNamesFieldAndRule) {
  ExpectConfigError({"observer.axes.x.Q="}, {"observer.axes.x", "missing Q", "N^2"});
  ExpectConfigError({"observer.axes.x.Q=-1"}, {"observer.axes.x.Q", ">= 0"});
  ExpectConfigError({"observer.axes.x.K=[1, 2]"}, {"observer.axes.x.K", "type gains"});
  ExpectConfigError({"observer.axes.z={Q: 1}"}, {"observer.axes.z", "unknown coordinate", "x, y"});
  ExpectConfigError({"observer.axes.x.inertia_kg_m2=3"}, {"inertia_kg_m2", "use mass_kg"});
  ExpectConfigError({"observer.axes.x.encoder_resolution=1e-6"}, {"R or encoder_resolution"});
  ExpectConfigError({"observer.type=luenberger"}, {"observer.type", "kalman_one_step"});
  ExpectConfigError({"observer.estimate=smoothed"}, {"observer.estimate", "predicted"});
  ExpectConfigError({"sampling.mode=continuous"}, {"observer", "sampled"});
  ExpectConfigError({"observer.axes.x.input=Fz"}, {"observer.axes.x.input", "Fx, Fy"});
  ExpectConfigError({"observer={type: gains, axes: {x: {L: [1, 2]}}}"},
                    {"observer.axes.x.L", "estimate filtered", "give K"});
  ExpectConfigError({"observer.axes.x.mass_kg=0"}, {"observer.axes.x.mass_kg", "> 0"});
  ExpectConfigError({"observer.axes.x.initial_estimate=[1]"}, {"initial_estimate", "2 values"});
}

// Thesis ch. 5 XY-table at 125 Hz with 5 um encoders (xy_table_5_18_adaptive_observer.yaml):
// the App. E observer against the backward difference of the quantised positions. Measured
// (docs/observer.md): velocity rms x 1.03e-3 vs 4.26e-3 m/s, y 2.51e-3 vs 4.59e-3 m/s; tracking
// max|e| over the third cycle x 3.7e-5 vs 3.8e-4 m, y 2.4e-4 vs 1.0e-3 m; the predicted position
// x(k|k-1) is worse than the encoder reading itself (6.6e-6 vs 1.4e-6 m rms).
TEST(LoopObserverTest, AtTheThesis125HzCaseTheObserverBeatsDifferencing) {
  SimulationConfig obs = LoadSimulationConfig(Example(kObserverExample));
  SimulationConfig diff = LoadSimulationConfig(Example(kObserverExample), {"observer="});
  ASSERT_EQ(diff.observer.type, ObserverConfig::Type::kNone);
  ASSERT_TRUE(diff.options.velocity_from_difference);
  const SimulationSummary so = RunWithObserver(obs);
  const SimulationSummary sd = RunWithObserver(diff);
  ASSERT_TRUE(so.IsUsable()) << so.message;
  ASSERT_TRUE(sd.IsUsable()) << sd.message;
  ASSERT_EQ(so.feedback_errors.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const std::string axis = so.feedback_errors[i].name;
    EXPECT_LT(so.feedback_errors[i].velocity.rms, 0.7 * sd.feedback_errors[i].velocity.rms) << axis;
    EXPECT_LT(so.metrics[i].window.max_abs, 0.5 * sd.metrics[i].window.max_abs) << axis;
    EXPECT_GT(so.feedback_errors[i].position.rms, sd.feedback_errors[i].position.rms) << axis;
  }
  // The filtered estimate x(k|k) uses y(k): its position error is below the prediction's.
  SimulationConfig filt =
      LoadSimulationConfig(Example(kObserverExample), {"observer.estimate=filtered"});
  const SimulationSummary sf = RunWithObserver(filt);
  ASSERT_TRUE(sf.IsUsable()) << sf.message;
  for (int i = 0; i < 2; ++i)
    EXPECT_LT(sf.feedback_errors[i].position.rms, so.feedback_errors[i].position.rms);
}

}  // namespace
}  // namespace adaptune
