// Sampled-loop poles (AnalyseSampledPoles, design/poles.h): the closed form of a PD on a ZOH
// double integrator, the continuous limit T -> 0, and the thesis §4.6 sampled flexible XY-table
// against simulation (10 Hz diverges, 20 and 100 Hz do not).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "design/linearise.h"
#include "design/poles.h"
#include "models/simulator.h"

namespace adaptune {
namespace {

std::string Example(const std::string& name) {
  return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/" + name;
}

std::vector<std::complex<double>> Zs(const SampledPoleAnalysis& a) {
  std::vector<std::complex<double>> z;
  for (const auto& p : a.poles) z.push_back({p.z_re, p.z_im});
  return z;
}

// Every `expected` value has a distinct match in `actual` within `tol`.
void ExpectSameSet(std::vector<std::complex<double>> actual,
                   const std::vector<std::complex<double>>& expected, double tol,
                   const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (const auto& e : expected) {
    auto best = std::min_element(actual.begin(), actual.end(), [&](const auto& a, const auto& b) {
      return std::abs(a - e) < std::abs(b - e);
    });
    EXPECT_LE(std::abs(*best - e), tol) << what << ": no pole near " << e;
    actual.erase(best);
  }
}

TEST(SampledPolesTest, PdOnZohDoubleIntegratorMatchesClosedForm) {
  // The App. F x/y design (4 Hz, beta 0.7) in PD mode on the decoupled design model
  // m q'' = tau, tau = -Kd (e' + Lambda e): per axis the map A_d - B_d [Kd Lambda, Kd] with
  // A_d = [[1, T], [0, 1]], B_d = [T^2/2; T]/m, whose eigenvalues solve
  // z^2 - tr z + det = 0.
  const SimulationConfig c = LoadSimulationConfig(Example("poles_app_f_x.yaml"));
  LinearisationOptions lo;
  lo.t_s = 0.01;
  lo.mode = LinearisationOptions::kPd;
  lo.design_model_plant = true;
  const Linearisation lin = Linearise(c, lo);
  for (double T : {1.0 / 125.0, 0.02, 0.05}) {
    const SampledPoleAnalysis a = AnalyseSampledPoles(lin, T);
    std::vector<std::complex<double>> expected;
    for (int i = 0; i < 2; ++i) {
      const double m = c.controller_model_parameters[i];  // P1, P2
      const double kp = c.controller_options.gains.Kd[i] * c.controller_options.gains.Lambda[i];
      const double kd = c.controller_options.gains.Kd[i];
      const double a11 = 1.0 - T * T / (2 * m) * kp, a12 = T - T * T / (2 * m) * kd;
      const double a21 = -T / m * kp, a22 = 1.0 - T / m * kd;
      const double tr = a11 + a22, det = a11 * a22 - a12 * a21;
      const std::complex<double> disc = std::sqrt(std::complex<double>(tr * tr - 4 * det));
      expected.push_back((tr + disc) / 2.0);
      expected.push_back((tr - disc) / 2.0);
    }
    ExpectSameSet(Zs(a), expected, 1e-12, "T = " + std::to_string(T));
    EXPECT_TRUE(a.stable);
  }
  // A far too slow rate destabilises the same PD: Kd T / m > 4 puts a real pole below -1.
  const double kd_over_m = c.controller_options.gains.Kd[0] / c.controller_model_parameters[0];
  const SampledPoleAnalysis slow = AnalyseSampledPoles(lin, 5.0 / kd_over_m);
  EXPECT_FALSE(slow.stable);
  EXPECT_GT(slow.max_abs, 1.0);
}

TEST(SampledPolesTest, TendsToTheContinuousPolesAsTGoesToZero) {
  // App. D: flexible XY-table, adaptive, 10 states (6 plant incl. the spring mode, 4 estimates).
  const SimulationConfig c = LoadSimulationConfig(Example("poles_app_d.yaml"));
  LinearisationOptions lo;
  lo.t_s = 0.125;
  const Linearisation lin = Linearise(c, lo);
  ASSERT_EQ(lin.A.rows(), 10);
  const PoleAnalysis cont = AnalysePoles(lin);
  std::vector<std::complex<double>> lambda;
  for (const auto& p : cont.poles) lambda.push_back({p.re, p.im});
  double previous_error = std::numeric_limits<double>::infinity();
  for (double T : {1e-3, 1e-4, 1e-5}) {
    const SampledPoleAnalysis a = AnalyseSampledPoles(lin, T);
    std::vector<std::complex<double>> s;
    for (const auto& p : a.poles) s.push_back({p.s_re, p.s_im});
    // ln(z)/T = lambda + O(T lambda^2); |lambda| <= 22 rad/s here.
    ExpectSameSet(s, lambda, 2.0 * T * 22.0 * 22.0, "T = " + std::to_string(T));
    double err = 0.0;
    for (const auto& l : lambda) {
      double best = INFINITY;
      for (const auto& v : s) best = std::min(best, std::abs(v - l));
      err = std::max(err, best);
    }
    EXPECT_LT(err, 0.2 * previous_error) << "first order in T";
    previous_error = err;
    EXPECT_EQ(a.stable, cont.stable);
    int zeros = 0;
    for (const auto& p : a.poles) zeros += p.structural_zero;
    EXPECT_EQ(zeros, cont.num_structural_zeros);
  }
}

TEST(SampledPolesTest, FlexibleXyTableSampledRatesAgreeWithSimulation) {
  // Thesis §4.6: the circle under Slotine-Li sampled at 10, 20 and 100 Hz. At t = 0.5 s the
  // sampled-loop poles say 10 Hz is unstable and 20 / 100 Hz are stable; the simulations
  // diverge at 10 Hz only.
  for (const auto& [file, stable] :
       std::vector<std::pair<std::string, bool>>{{"xy_flex_4_6_sampled_10hz.yaml", false},
                                                 {"xy_flex_4_6_sampled_20hz.yaml", true},
                                                 {"xy_flex_4_6_sampled_100hz.yaml", true}}) {
    const SimulationConfig c = LoadSimulationConfig(Example(file));
    LinearisationOptions lo;
    lo.t_s = 0.5;
    const SampledPoleAnalysis a = AnalyseSampledPoles(Linearise(c, lo), c.options.sample_period_s);
    EXPECT_EQ(a.stable, stable) << file << ": " << a.BriefReport();
    EXPECT_EQ(Simulate(c.Problem(), c.options).IsUsable(), stable) << file;
  }
}

TEST(SampledPolesTest, BadPeriodThrows) {
  const SimulationConfig c = LoadSimulationConfig(Example("poles_app_f_x.yaml"));
  const Linearisation lin = Linearise(c, {});
  for (double T : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    try {
      AnalyseSampledPoles(lin, T);
      ADD_FAILURE() << T;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("sample_period_s"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace adaptune
