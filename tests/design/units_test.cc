// `units: {length: mm, force: mN}` in a simulation config: conversion to SI at the boundary
// (data/sim_config.cc). A mm config and its m twin give the same values, poles and runs; the
// thesis's mm-unit adaptation values (App. F / (F.2)) map to SI as mass x 1e6, friction x 1.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "data/yaml_reader.h"
#include "design/linearise.h"
#include "design/observer.h"
#include "design/poles.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

constexpr double kRelTol = 1e-12;  // mm vs m twins [-]

std::string Example(const std::string& name) {
  return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/" + name;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("adaptune_units_" + name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  ::adaptune::test_cleanup::RemoveWhenTestEnds(path);
  return path.string();
}

void ExpectVectorsNear(const std::vector<double>& a, const std::vector<double>& b,
                       const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_NEAR(a[i], b[i], kRelTol * std::max(1.0, std::abs(b[i]))) << what << "[" << i << "]";
}

TEST(UnitsTest, AppFInMmGivesTheSamePolesAsSi) {
  const SimulationConfig si = LoadSimulationConfig(Example("poles_app_f_x.yaml"));
  const SimulationConfig mm = LoadSimulationConfig(Example("poles_app_f_x_mm.yaml"));
  EXPECT_EQ(mm.length_unit, "mm");
  EXPECT_EQ(mm.force_unit, "mN");
  // Gamma^-1 (1e-3, 0, 1e3, 0) [mm units] -> (1e3, 0, 1e3, 0) [SI].
  ExpectVectorsNear(mm.controller_options.gamma_inv, {1e3, 0, 1e3, 0}, "gamma_inv");
  ExpectVectorsNear(mm.controller_model_parameters, si.controller_model_parameters, "a");
  ExpectVectorsNear(mm.plant_parameters, si.plant_parameters, "p");
  LinearisationOptions lo;
  lo.t_s = 0.01;
  const Linearisation a = Linearise(si, lo), b = Linearise(mm, lo);
  ASSERT_EQ(a.A.rows(), b.A.rows());
  EXPECT_LE((a.A - b.A).norm(), kRelTol * a.A.norm());
  const PoleAnalysis pa = AnalysePoles(a), pb = AnalysePoles(b);
  ASSERT_EQ(pa.poles.size(), pb.poles.size());
  for (std::size_t i = 0; i < pa.poles.size(); ++i) {
    EXPECT_NEAR(pa.poles[i].re, pb.poles[i].re, 1e-9);
    EXPECT_NEAR(pa.poles[i].im, pb.poles[i].im, 1e-9);
  }
  // The App. F row "X Gamma11 = 1e-3, Gamma33 = 1e3": -17.95, -33.11, -2.07, 0.
  EXPECT_NEAR(pb.poles[1].re, -33.11, 0.005);
  EXPECT_NEAR(pb.poles[4].re, -2.07, 0.005);
}

TEST(UnitsTest, MmWithNewtonForcesScalesFrictionAdaptationBy1e3) {
  // Forces in N with lengths in mm: gamma_f is in N/mm = 1e3 N/m, gamma_m in kg s/mm... x 1e3.
  const SimulationConfig c = LoadSimulationConfig(
      Example("poles_app_f_x_mm.yaml"),
      {"units.force=N", "plant.friction.x.Fc=50", "plant.friction.y.Fc=15",
       "controller.model_parameters.P3=50", "controller.model_parameters.P4=15"});
  ExpectVectorsNear(c.controller_options.gamma_inv, {1.0, 0, 1e6, 0}, "gamma_inv");
  ExpectVectorsNear(c.controller_model_parameters, {46.5, 4.3, 50, 15}, "a");
}

// The same xy_table loop in m/N and in mm/mN, touching every converted field kind: friction
// (Coulomb, viscous), saturation, sensors, PD gains, model parameters, a sine trajectory,
// initial state, divergence bound and an observer (Q, R, initial estimate).
const char kSiLoop[] = R"(
plant:
  model: xy_table
  parameters: {P1: 46.5, P2: 4.3}
  friction:
    x: {kind: coulomb_viscous, Fc: 50, Fv: 20}
    y: {kind: coulomb, Fc: 15}
  actuators: {Fx: {saturation: 180}, Fy: {saturation: 180}}
  sensors: {x: {resolution: 5.0e-6, noise_std: 1.0e-6}, y: {resolution: 5.0e-6}}
  initial_state: [0.01, 0.02, 0.003, 0]
controller:
  type: pd
  model: mass_coulomb_2
  model_parameters: {P1: 46.5, P2: 4.3, P3: 50, P4: 15}
  gains: {Kp: [29000, 2700], Kd: [1600, 150]}
  friction_compensation: 1.0
trajectory:
  type: sine
  duration_s: 1.0
  axes:
    - {offset: 0.05, amplitude: 0.02, frequency_hz: 1}
    - {offset: 0.04, amplitude: 0.01, frequency_hz: 2}
sampling: {mode: sampled, rate_hz: 125}
divergence: {error_bound: 0.5}
observer:
  type: kalman_one_step
  axes:
    x: {Q: 300, R: 3.5e-12, coulomb_N: 50, initial_estimate: [0.01, 0.003]}
    y: {Q: 13, encoder_resolution: 5.0e-6}
)";
const char kMmLoop[] = R"(
units: {length: mm}
plant:
  model: xy_table
  parameters: {P1: 46.5, P2: 4.3}
  friction:
    x: {kind: coulomb_viscous, Fc: 5.0e4, Fv: 20}
    y: {kind: coulomb, Fc: 1.5e4}
  actuators: {Fx: {saturation: 1.8e5}, Fy: {saturation: 1.8e5}}
  sensors: {x: {resolution: 5.0e-3, noise_std: 1.0e-3}, y: {resolution: 5.0e-3}}
  initial_state: [10, 20, 3, 0]
controller:
  type: pd
  model: mass_coulomb_2
  model_parameters: {P1: 46.5, P2: 4.3, P3: 5.0e4, P4: 1.5e4}
  gains: {Kp: [29000, 2700], Kd: [1600, 150]}
  friction_compensation: 1.0
trajectory:
  type: sine
  duration_s: 1.0
  axes:
    - {offset: 50, amplitude: 20, frequency_hz: 1}
    - {offset: 40, amplitude: 10, frequency_hz: 2}
sampling: {mode: sampled, rate_hz: 125}
divergence: {error_bound: 500}
observer:
  type: kalman_one_step
  axes:
    x: {Q: 3.0e8, R: 3.5e-6, coulomb_N: 50, initial_estimate: [10, 3]}
    y: {Q: 1.3e7, encoder_resolution: 5.0e-3}
)";

TEST(UnitsTest, MmLoopEqualsItsSiTwinFieldByFieldAndInSimulation) {
  SimulationConfig si = LoadSimulationConfig(WriteTemp("si", kSiLoop));
  SimulationConfig mm = LoadSimulationConfig(WriteTemp("mm", kMmLoop));
  ExpectVectorsNear(mm.plant_parameters, si.plant_parameters, "plant parameters");
  ExpectVectorsNear(mm.options.initial_state, si.options.initial_state, "initial_state");
  ExpectVectorsNear(mm.controller_model_parameters, si.controller_model_parameters, "a");
  ExpectVectorsNear(mm.controller_options.a_hat0, si.controller_options.a_hat0, "a_hat0");
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(mm.options.sensors[j].resolution, si.options.sensors[j].resolution, 1e-18);
    EXPECT_NEAR(mm.options.sensors[j].noise_std, si.options.sensors[j].noise_std, 1e-18);
    EXPECT_NEAR(mm.observer.axes[j].Q, si.observer.axes[j].Q, kRelTol * si.observer.axes[j].Q);
    EXPECT_NEAR(mm.observer.axes[j].R, si.observer.axes[j].R, kRelTol * si.observer.axes[j].R);
  }
  ExpectVectorsNear(mm.observer.axes[0].initial_estimate, si.observer.axes[0].initial_estimate,
                    "observer initial estimate");
  EXPECT_DOUBLE_EQ(mm.options.error_bound, si.options.error_bound);
  for (double t : {0.0, 0.3, 0.7}) {
    double qa[2], qda[2], qdda[2], qb[2], qdb[2], qddb[2];
    si.trajectory->Evaluate(t, qa, qda, qdda);
    mm.trajectory->Evaluate(t, qb, qdb, qddb);
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(qa[i], qb[i], 1e-15) << "t = " << t;
  }
  for (SimulationConfig* c : {&si, &mm}) {
    const LoopObserverDesign d = DesignLoopObserver(c->observer, c->options.sample_period_s);
    ASSERT_TRUE(d.usable) << d.message;
    c->options.observer = d.spec;
  }
  const SimulationSummary a = Simulate(si.Problem(), si.options);
  const SimulationSummary b = Simulate(mm.Problem(), mm.options);
  ASSERT_TRUE(a.IsUsable()) << a.message;
  ASSERT_TRUE(b.IsUsable()) << b.message;
  for (std::size_t j = 0; j < a.metrics.size(); ++j)
    EXPECT_NEAR(b.metrics[j].whole.rms, a.metrics[j].whole.rms, 1e-9 * a.metrics[j].whole.rms);
  EXPECT_GT(a.metrics[0].whole.max_abs, 0.0);
}

TEST(UnitsTest, CircleCentreAndRadiusGivenInMm) {
  // The flexible XY-table's task coordinates are in m (the plant's coordinates are rad), so a
  // mm circle maps to the same trajectory; thesis trajectory types with a given centre too.
  for (const char* type : {"circle", "xy_table_4_12"}) {
    const SimulationConfig si =
        LoadSimulationConfig(Example("poles_app_d.yaml"), {std::string("trajectory.type=") + type});
    const SimulationConfig mm = LoadSimulationConfig(
        Example("poles_app_d.yaml"),
        {std::string("trajectory.type=") + type, "units.length=mm", "trajectory.center=[500, 500]",
         "trajectory.radius=250", "plant.friction.phi1.Fc=2e5", "plant.friction.phi2.Fc=2e5",
         "plant.friction.phi3.Fc=2e4", "plant.parameters.J1=500", "plant.parameters.J3=50",
         "plant.parameters.k=2e5"});
    for (double t : {0.1, 0.45}) {
      double qa[2], va[2], aa[2], qb[2], vb[2], ab[2];
      si.trajectory->Evaluate(t, qa, va, aa);
      mm.trajectory->Evaluate(t, qb, vb, ab);
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(qa[i], qb[i], 1e-15) << type;
        EXPECT_NEAR(aa[i], ab[i], 1e-12) << type;
      }
    }
    // Torques in mN mm (1e-6 N m): Fc 2e5 mN mm = 0.2 N m; inertias in kg mm^2 (J1 = 500 kg mm^2
    // = 5e-4 kg m^2); the spring k in mN mm/rad (2e5 = 0.2 N m/rad); masses stay kg.
    ExpectVectorsNear(mm.plant_parameters, si.plant_parameters, type);
  }
}

// The conversion rewrites the parsed YAML tree to SI; parsing the same tree again (as `design`
// does for every scenario of its base) must give the same SI values, not convert twice.
TEST(UnitsTest, ParsingTheSameTreeTwiceConvertsOnce) {
  const Field root = LoadYamlFile(Example("poles_app_f_x_mm.yaml"), {});
  const SimulationConfig first = ParseSimulationConfig(root);
  const SimulationConfig second = ParseSimulationConfig(root);
  const SimulationConfig fresh = LoadSimulationConfig(Example("poles_app_f_x_mm.yaml"), {});
  for (const SimulationConfig* c : {&second, &fresh}) {
    ExpectVectorsNear(c->plant_parameters, first.plant_parameters, "plant parameters");
    ExpectVectorsNear(c->controller_model_parameters, first.controller_model_parameters,
                      "controller model parameters");
    ExpectVectorsNear(c->controller_options.gamma_inv, first.controller_options.gamma_inv,
                      "gamma_inv");
    ExpectVectorsNear(c->controller_options.gains.Kp, first.controller_options.gains.Kp, "Kp");
    ExpectVectorsNear(c->controller_options.gains.Kd, first.controller_options.gains.Kd, "Kd");
  }
}

TEST(UnitsTest, BadUnitsNameTheField) {
  for (const auto& [set, part] :
       std::vector<std::pair<std::string, std::string>>{{"units.length=cm", "units.length"},
                                                        {"units.force=kN", "units.force"},
                                                        {"units.time=ms", "units"}}) {
    try {
      LoadSimulationConfig(Example("poles_app_f_x_mm.yaml"), {set});
      ADD_FAILURE() << set;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace adaptune
