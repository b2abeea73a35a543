// The numerical sampled-loop map (design/sampled_map.h) and the control cycle it is built on
// (models/control_cycle.h): the cycle reproduces Simulate bit for bit; on a sampled Slotine-Li
// loop the map's eigenvalues are the continuous poles' exp(lambda T_s) for small T_s; the
// contraction factor of SISO RFPT on the ZOH double integrator equals its closed form; the
// example RFPT and MRAC loops contract at instants where they converge; bad input is refused.
#include "design/sampled_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "design/design_figures.h"
#include "design/linearise.h"
#include "design/poles.h"
#include "models/control_cycle.h"
#include "models/simulator.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

std::string Example(const std::string& name) {
  return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/" + name;
}

LoopState RunTo(const SimulationConfig& c, long k) {
  SimulationOptions o = c.options;
  o.duration_s = static_cast<double>(k) * o.sample_period_s;
  const SimulationSummary s = Simulate(c.Problem(), o);
  EXPECT_TRUE(s.IsUsable()) << s.message;
  return {k, s.final_state, s.final_estimates, s.final_discrete_state};
}

void ExpectSameState(const LoopState& a, const LoopState& b, const std::string& what) {
  EXPECT_EQ(a.k, b.k) << what;
  EXPECT_EQ(a.plant, b.plant) << what;
  EXPECT_EQ(a.continuous, b.continuous) << what;
  EXPECT_EQ(a.discrete, b.discrete) << what;
}

// One cycle from the run's state at t_k is the run's state at t_k+1, to the bit: the map is
// the simulator's own loop (W1: Slotine-Li with a motor lag; the AGV RFPT; the MIMO law).
TEST(ControlCycle, ReproducesSimulateBitForBit) {
  for (const char* name : {"w1_rt_sim.yaml", "agv_rfpt_adaptive.yaml",
                           "cart_two_pendulums_rfpt_mimo_disturbed.yaml"}) {
    const SimulationConfig c = LoadSimulationConfig(Example(name));
    const ControlCycle cycle(c.Problem(), c.options);
    ExpectSameState(cycle.Step(cycle.Initial()), RunTo(c, 1), std::string(name) + " k = 0");
    const long k = 250;
    ExpectSameState(cycle.Step(RunTo(c, k)), RunTo(c, k + 1), std::string(name) + " k = 250");
  }
}

// (a) The machinery on a loop whose map is known: Slotine-Li on the App. F XY-table, sampled
// with a small T_s, around the frozen point of Linearise (the plant state z* and a* at t_k).
// Then J = e^{A T} + O(T^2), so each map eigenvalue is exp(lambda T) of a continuous pole to
// O((|lambda| T)^2); and it agrees with AnalyseSampledPoles's analytic ZOH map Phi to O(T^2)
// (the map integrates along the moving state, Phi at the frozen one).
TEST(SampledMap, SlotineLiMatchesTheContinuousPolesForSmallPeriods) {
  SimulationConfig c = LoadSimulationConfig(Example("poles_app_f_x.yaml"));
  const double t = 0.01;
  LinearisationOptions lo;
  lo.t_s = t;
  lo.mode = LinearisationOptions::kAdaptive;
  const Linearisation lin = Linearise(c, lo);
  const PoleAnalysis pa = AnalysePoles(lin);
  double lambda_max = 0;
  for (const auto& p : pa.poles) lambda_max = std::max(lambda_max, p.natural_frequency_rad_s);
  for (double T : {1e-4, 2.5e-5}) {
    c.options.mode = ControlMode::kSampled;
    c.options.sample_period_s = T;
    const long k = std::lround(t / T);
    LoopState z;
    z.k = k;
    z.plant.assign(lin.z_star.data(), lin.z_star.data() + lin.num_plant_states);
    z.continuous.assign(lin.z_star.data() + lin.num_plant_states,
                        lin.z_star.data() + lin.z_star.size());
    SampledMapOptions mo;
    mo.t_s = t;
    const SampledMapAnalysis m = AnalyseSampledMapAt(c.Problem(), c.options, z, mo, "slotine_li");
    // Each continuous pole has a distinct map eigenvalue near exp(lambda T); the estimates with
    // Gamma = 0 (the y axis) are held (z = 1, left out), the continuous loop's zero poles.
    std::vector<std::complex<double>> zs;
    for (const auto& p : m.poles) zs.push_back({p.z_re, p.z_im});
    int held = 0;
    for (const auto& s : m.states)
      if (s.role != MapStateRole::kAnalysed) {
        EXPECT_EQ(s.role, MapStateRole::kHeld) << s.name;
        EXPECT_EQ(s.name.rfind("P2", 0) == 0 || s.name.rfind("P4", 0) == 0, true) << s.name;
        zs.push_back(1.0);
        ++held;
      }
    EXPECT_EQ(held, 2);
    ASSERT_EQ(zs.size(), pa.poles.size()) << "T = " << T;
    const double tol = 2.0 * (lambda_max * T) * (lambda_max * T);
    for (const auto& p : pa.poles) {
      const std::complex<double> expected = std::exp(std::complex<double>(p.re, p.im) * T);
      auto best = std::min_element(zs.begin(), zs.end(), [&](const auto& a, const auto& b) {
        return std::abs(a - expected) < std::abs(b - expected);
      });
      EXPECT_LE(std::abs(*best - expected), tol) << "T = " << T << ", pole " << p.re;
      zs.erase(best);
    }
    // The numerical map against the analytic ZOH map of the same loop.
    const SampledPoleAnalysis sp = AnalyseSampledPoles(lin, T);
    std::vector<Eigen::Index> kept;
    for (std::size_t j = 0; j < m.states.size(); ++j)
      if (m.states[j].role == MapStateRole::kAnalysed) kept.push_back(static_cast<Eigen::Index>(j));
    ASSERT_EQ(static_cast<Eigen::Index>(kept.size()), m.J.rows());
    Eigen::MatrixXd phi(m.J.rows(), m.J.cols());
    for (std::size_t a = 0; a < kept.size(); ++a)
      for (std::size_t b = 0; b < kept.size(); ++b) phi(a, b) = sp.Phi(kept[a], kept[b]);
    const double diff = (m.J - phi).cwiseAbs().maxCoeff();
    RecordProperty("max_abs_J_minus_Phi_T" + std::to_string(T), std::to_string(diff));
    EXPECT_LE(diff, 50.0 * T * T * phi.cwiseAbs().maxCoeff()) << "T = " << T;
  }
}

// A single-axis-pair RFPT loop on the ZOH double integrator (xy_table, Coulomb friction at a
// constant sign within the cycle), written to a temporary config.
std::string WriteRfptXyConfig(const std::string& kinematic) {
  const auto dir = std::filesystem::temp_directory_path() / "adaptune_sampled_map_test";
  std::filesystem::create_directories(dir);
  test_cleanup::RemoveWhenTestEnds(dir);
  const auto path = dir / "xy_rfpt.yaml";
  std::ofstream f(path);
  f << "plant:\n"
       "  model: xy_table\n"
       "  parameters: {P1: 46.5, P2: 4.3}\n"
       "  friction:\n"
       "    x: {kind: coulomb, Fc: 50}\n"
       "    y: {kind: coulomb, Fc: 15}\n"
       "controller:\n"
       "  type: rfpt\n"
       "  model: mass_coulomb_2\n"
       "  model_parameters: {P1: 37, P2: 3.0, P3: 40, P4: 10}\n"
       "  kinematic: "
    << kinematic
    << "\n"
       "  deformation: siso\n"
       "  K: -4000\n"
       "  B: 1\n"
       "  A: 1.0e-4\n"
       "trajectory: {type: xy_table_5_18, cycles: 1}\n"
       "duration_s: 1.0\n"
       "sampling: {mode: sampled, period_s: 0.001}\n"
       "integrator: {method: rk4, substeps: 2}\n";
  return path.string();
}

// (b) The contraction factor against its closed form. With tau = m^ r + (Coulomb term) on
// m q'' = tau - Fc sign(q'), the response over the held cycle is f(r) = (m^/m) r + const, the
// next state moves by dq = T^2/2 f', dq' = T f', and the kinematic block's desired acceleration
// by -(P T^2/2 + D T + I T^3/2) f'. So
//   dr(k+1)/dr(k) = 1 + B S(u) + (r(k) + K) B S'(u) A f' (1 + P T^2/2 + D T + I T^3/2),
// u = A (qdd(k) - qdd_Des(k+1)) the argument of cycle k+1, f' = m^/m per axis, and the axes are
// decoupled (zero off-diagonal).
TEST(SampledMap, RfptContractionFactorMatchesTheClosedForm) {
  const SimulationConfig c =
      LoadSimulationConfig(WriteRfptXyConfig("{type: pid, P: 50, D: 10, I: 5}"));
  const double T = c.options.sample_period_s, K = -4000, B = 1, A = 1e-4;
  const double P = 50, D = 10, I = 5;
  const double f_prime[2] = {37.0 / 46.5, 3.0 / 4.3};
  for (double t : {0.3, 0.5}) {
    SampledMapOptions mo;
    mo.t_s = t;
    const SampledMapAnalysis m = AnalyseSampledMap(c, mo);
    ASSERT_TRUE(m.contraction.available) << m.contraction.reason;
    ASSERT_EQ(m.contraction.inputs.size(), 2u);
    // The states the closed form needs: r(k) after cycle k, the arguments of cycle k+1.
    const ControlCycle cycle(c.Problem(), c.options);
    const LoopState z1 = cycle.Step(RunTo(c, m.k));
    std::vector<double> diagnostics;
    cycle.Step(z1, nullptr, &diagnostics);
    const auto& info = c.controller->Diagnostics();
    const auto& states = c.controller->DiscreteStates();
    auto find = [](const ControllerSignalList& l, const std::string& name) {
      for (std::size_t i = 0; i < l.size(); ++i)
        if (l[i].name == name) return i;
      ADD_FAILURE() << name;
      return std::size_t{0};
    };
    std::vector<std::string> axes;  // from the deformed inputs r_<axis>, in order
    for (const auto& name : m.contraction.inputs) axes.push_back(name.substr(2));
    for (int a = 0; a < 2; ++a) {
      const std::string& ax = axes[static_cast<std::size_t>(a)];
      const double r = z1.discrete[find(states, "r_" + ax)];
      const double u =
          A * (diagnostics[find(info, "qdd_" + ax)] - diagnostics[find(info, "qdd_des_" + ax)]);
      const double sech2 = 1.0 / (std::cosh(u) * std::cosh(u));
      const double expected =
          1.0 + B * std::tanh(u) +
          (r + K) * B * sech2 * A * f_prime[a] * (1.0 + P * T * T / 2 + D * T + I * T * T * T / 2);
      EXPECT_NEAR(m.contraction.G(a, a), expected, 1e-6) << "t = " << t << ", axis " << ax;
      EXPECT_NEAR(m.contraction.G(a, 1 - a), 0.0, 1e-9) << "t = " << t;
      // Contracting, and the controller's own estimate of the same cycle is of that size.
      EXPECT_LT(std::abs(m.contraction.G(a, a)), 1.0);
    }
  }
}

// (c) The examples that converge. The fixed-point iteration contracts at every instant of the
// AGV, the MIMO FPT/SVD law and the novel MRAC; the whole map contracts where nothing else
// limits it; every plant state is analysed and the cycle counter is left out.
TEST(SampledMap, ConvergingExamplesContract) {
  struct Case {
    const char* name;
    double t_contracting;  // an instant at which the whole map contracts
  };
  for (const Case& cs : {Case{"agv_rfpt_adaptive.yaml", 3.0},
                         Case{"cart_two_pendulums_rfpt_mimo_friction.yaml", 3.0},
                         Case{"pendulum_sliding_mass_mrac_rfpt.yaml", 5.0}}) {
    const SimulationConfig c = LoadSimulationConfig(Example(cs.name));
    for (double t : {1.0, cs.t_contracting, 7.0}) {
      SampledMapOptions mo;
      mo.t_s = t;
      const SampledMapAnalysis m = AnalyseSampledMap(c, mo);
      ASSERT_TRUE(m.contraction.available) << cs.name << ": " << m.contraction.reason;
      EXPECT_LT(m.contraction.spectral_radius, 1.0) << cs.name << " t = " << t;
      if (t == cs.t_contracting) {
        EXPECT_LT(m.spectral_radius, 1.0) << cs.name << " t = " << t;
        EXPECT_TRUE(m.stable) << cs.name;
      }
      for (const auto& s : m.states) {
        if (!s.controller) {
          EXPECT_EQ(s.role, MapStateRole::kAnalysed) << cs.name << " " << s.name;
        }
        if (s.name == "rfpt_cycle" || s.name == "mrac_cycle") {
          EXPECT_EQ(s.role, MapStateRole::kNotFedBack) << cs.name;
        }
      }
    }
  }
}

// The AGV's frozen-time map does not contract at 7 s, and says why: the burden's spring is
// compressed there, a point mass on a compressed spring is unstable sideways, and the largest
// |z| is that unmodelled mode (at 1 s the spring is stretched and the mode is stable).
TEST(SampledMap, AgvBurdenModeGrowsWhereItsSpringIsCompressed) {
  const SimulationConfig c = LoadSimulationConfig(Example("agv_rfpt_adaptive.yaml"));
  const std::vector<double> p = c.plant_parameters;
  const double R = p[2], L0 = p[7];
  for (double t : {1.0, 7.0}) {
    SampledMapOptions mo;
    mo.t_s = t;
    const SampledMapAnalysis m = AnalyseSampledMap(c, mo);
    auto value = [&](const std::string& name) {
      for (const auto& s : m.states)
        if (s.name == name) return s.value;
      ADD_FAILURE() << name;
      return 0.0;
    };
    const double th = value("q3") + 4.0 * M_PI / 3.0;  // wheel C
    const double stretch = std::hypot(value("xb") - value("x") - R * std::cos(th),
                                      value("yb") - value("y") - R * std::sin(th)) -
                           L0;
    const SampledMapPole& top = m.poles.front();
    if (stretch < 0) {
      EXPECT_GT(top.z_abs, 1.0) << "t = " << t;
      EXPECT_EQ(top.kind, StateKind::kUnmodelled) << "t = " << t;
    } else {
      EXPECT_LT(m.spectral_radius, 1.0) << "t = " << t;
    }
    EXPECT_EQ(stretch < 0, t == 7.0) << "t = " << t << ": stretch " << stretch;
  }
}

// The non-adaptive baseline has no fixed-point iteration to contract; the map still exists.
TEST(SampledMap, BaselineHasNoContractionFactor) {
  const SimulationConfig c = LoadSimulationConfig(Example("agv_rfpt_nonadaptive.yaml"));
  SampledMapOptions mo;
  mo.t_s = 2.0;
  const SampledMapAnalysis m = AnalyseSampledMap(c, mo);
  EXPECT_FALSE(m.contraction.available);
  EXPECT_NE(m.contraction.reason.find("does not act"), std::string::npos) << m.contraction.reason;
  // r(n) = qdd_Des(n) does not depend on r(n-1): the stored inputs are not fed back.
  int inputs = 0;
  for (const auto& s : m.states)
    if (s.name.rfind("r_", 0) == 0) {
      EXPECT_EQ(s.role, MapStateRole::kNotFedBack) << s.name;
      ++inputs;
    }
  EXPECT_EQ(inputs, 6);  // r_ and r_prev_ of x, y, q3
  EXPECT_FALSE(m.poles.empty());
}

// The z-plane figure: the unit circle, every eigenvalue once in the full panel, and the zoom
// holds those near z = 1.
TEST(SampledMap, ZPlaneFigureHoldsTheEigenvalues) {
  const SimulationConfig c = LoadSimulationConfig(Example("pendulum_sliding_mass_mrac_rfpt.yaml"));
  SampledMapOptions mo;
  mo.t_s = 2.0;
  const SampledMapAnalysis m = AnalyseSampledMap(c, mo);
  const plot::Figure f = SampledMapFigure({m}, "z", "z");
  ASSERT_EQ(f.panels.size(), 2u);
  std::size_t points = 0, near_one = 0;
  for (const auto& s : f.panels[0].series) {
    if (s.style == plot::Series::Style::kPoints) points += s.x.size();
    if (s.style == plot::Series::Style::kLine) {
      for (std::size_t i = 0; i < s.x.size(); ++i)
        EXPECT_NEAR(std::hypot(s.x[i], s.y[i]), 1.0, 1e-12);
    }
  }
  for (const auto& s : f.panels[1].series)
    if (s.style == plot::Series::Style::kPoints) near_one += s.x.size();
  EXPECT_EQ(points, m.poles.size());
  std::size_t expected_near = 0;
  for (const auto& p : m.poles) expected_near += std::hypot(p.z_re - 1.0, p.z_im) <= 0.2;
  EXPECT_EQ(near_one, expected_near);
  EXPECT_GT(near_one, 0u);
}

// (d) Bad input: a time outside the run (invalid_argument: exit 2), a run that diverges
// before the instant (runtime_error: exit 1), a continuous-mode config.
TEST(SampledMap, BadInputIsRefusedWithTheReason) {
  const SimulationConfig c = LoadSimulationConfig(Example("agv_rfpt_adaptive.yaml"));
  SampledMapOptions mo;
  mo.t_s = 25.0;
  try {
    AnalyseSampledMap(c, mo);
    ADD_FAILURE() << "no error for t = 25 s";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--at = 25 s; expected a time in [0, 19.998] s"),
              std::string::npos)
        << e.what();
  }
  // K with the wrong sign: the iteration is repelling and the run diverges.
  const SimulationConfig bad =
      LoadSimulationConfig(Example("agv_rfpt_adaptive.yaml"), {"controller.A=5e-3"});
  mo.t_s = 19.0;
  try {
    AnalyseSampledMap(bad, mo);
    ADD_FAILURE() << "no error for a diverging run";
  } catch (const std::invalid_argument& e) {
    ADD_FAILURE() << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the simulated run diverged at t = "), std::string::npos)
        << e.what();
  }
  SimulationConfig cont = LoadSimulationConfig(Example("poles_app_f_x.yaml"));
  mo.t_s = 0.01;
  EXPECT_THROW(AnalyseSampledMap(cont, mo), std::invalid_argument);
  mo.relative_step = 0.5;
  EXPECT_THROW(AnalyseSampledMap(c, mo), std::invalid_argument);
}

}  // namespace
}  // namespace adaptune
