// What the poles of a linearised loop belong to (design/poles.h): in adaptive loops the kind
// follows the branch a pole lies on as the adaptation gain grows from zero, checked against the
// App. F closed form; the labels do not change with units or the order of the states; the
// sampling advice names the pole that sets it and the faster poles it does not cover.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "design/linearise.h"
#include "design/poles.h"

namespace adaptune {
namespace {

using Complex = std::complex<double>;
constexpr double kTwoPi = 2.0 * M_PI;

std::string Example(const std::string& name) {
  return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/" + name;
}

// The pole of `a` nearest to `s`.
const Pole& Nearest(const PoleAnalysis& a, Complex s) {
  const Pole* best = &a.poles.front();
  for (const Pole& p : a.poles)
    if (std::abs(Complex(p.re, p.im) - s) < std::abs(Complex(best->re, best->im) - s)) best = &p;
  return *best;
}

int Count(const PoleAnalysis& a, StateKind kind) {
  return static_cast<int>(
      std::count_if(a.poles.begin(), a.poles.end(), [&](const Pole& p) { return p.kind == kind; }));
}

LinearisationOptions At(double t_s, LinearisationOptions::Mode mode) {
  LinearisationOptions o;
  o.t_s = t_s;
  o.mode = mode;
  return o;
}

// App. F closed form per axis: {-Lambda, 0, -beta w0 +/- sqrt(beta^2 w0^2 - k0)} with
// k0 = (g_m x_d''^2 + g_f) / P_m. The root that tends to 0 as k0 -> 0 is the adaptation pole,
// the one that tends to -2 beta w0 is the control pole (with -Lambda), and the origin is the
// estimate direction the regressor cannot see.
TEST(PoleKinds, AppFAdaptationBranchMatchesClosedForm) {
  const double w0 = 4 * kTwoPi, beta = 0.7;
  for (const auto& gamma : {std::vector<double>{1e3, 0, 0, 0}, std::vector<double>{0, 0, 1e3, 0},
                            std::vector<double>{1e3, 0, 1e3, 0}}) {
    std::ostringstream g;
    g << "controller.gamma_inv=[" << gamma[0] << ", " << gamma[1] << ", " << gamma[2] << ", "
      << gamma[3] << "]";
    const auto c = LoadSimulationConfig(Example("poles_app_f_x.yaml"), {g.str()});
    const auto a = AnalysePoles(Linearise(c, At(0.01, LinearisationOptions::kAdaptive)));
    double q[2], qd[2], qdd[2];
    c.trajectory->Evaluate(0.01, q, qd, qdd);
    const double k0 = (gamma[0] * qdd[0] * qdd[0] + gamma[2]) / c.controller_model_parameters[0];
    const double disc = std::sqrt(beta * beta * w0 * w0 - k0);
    const Pole& adaptation = Nearest(a, -beta * w0 + disc);
    EXPECT_NEAR(adaptation.re, -beta * w0 + disc, 1e-6) << g.str();
    EXPECT_EQ(adaptation.kind, StateKind::kAdaptation) << g.str();
    EXPECT_EQ(Nearest(a, -beta * w0 - disc).kind, StateKind::kControl) << g.str();
    EXPECT_EQ(Nearest(a, -w0 / (2 * beta)).kind, StateKind::kControl) << g.str();
    // x axis: 2 control + 2 adaptation (one at 0); y axis (Gamma = 0): 2 control + 2 zeros.
    EXPECT_EQ(Count(a, StateKind::kControl), 4) << g.str();
    EXPECT_EQ(Count(a, StateKind::kAdaptation), 4) << g.str();
  }
}

// Gamma11 = 1e-2 [mm]: the control and adaptation roots have met and form -17.59 +/- 12.70j.
TEST(PoleKinds, MergedPairHasOneKindAndSaysSo) {
  const auto c =
      LoadSimulationConfig(Example("poles_app_f_x.yaml"), {"controller.gamma_inv=[1e4, 0, 0, 0]"});
  const auto a = AnalysePoles(Linearise(c, At(0.01, LinearisationOptions::kAdaptive)));
  const Pole& up = Nearest(a, Complex(-17.59, 12.70));
  const Pole& down = Nearest(a, Complex(-17.59, -12.70));
  ASSERT_GT(up.im, 0);
  ASSERT_LT(down.im, 0);
  EXPECT_EQ(up.kind, down.kind);
  EXPECT_NE(up.note.find("merged pair of a control branch and an adaptation branch"),
            std::string::npos)
      << up.note;
  EXPECT_EQ(up.note, down.note);
}

// The same table in SI and in mm: same poles, same kinds.
TEST(PoleKinds, SameKindsInMetresAndMillimetres) {
  for (auto mode : {LinearisationOptions::kPd, LinearisationOptions::kAdaptationOff,
                    LinearisationOptions::kAdaptive}) {
    const auto si = AnalysePoles(
        Linearise(LoadSimulationConfig(Example("poles_app_f_x.yaml")), At(0.01, mode)));
    const auto mm = AnalysePoles(
        Linearise(LoadSimulationConfig(Example("poles_app_f_x_mm.yaml")), At(0.01, mode)));
    ASSERT_EQ(si.poles.size(), mm.poles.size());
    for (const Pole& p : si.poles) {
      const Pole& q = Nearest(mm, Complex(p.re, p.im));
      EXPECT_NEAR(q.re, p.re, 1e-6 * std::max(1.0, std::abs(p.re)));
      EXPECT_EQ(q.kind, p.kind) << ModeName(mode) << " pole " << p.re << " " << p.im;
    }
  }
}

// Reordering the states (a similarity transform by a permutation) changes no label.
TEST(PoleKinds, SameKindsForPermutedStates) {
  const auto c = LoadSimulationConfig(Example("poles_app_b.yaml"));
  auto o = At(0.27, LinearisationOptions::kAdaptive);
  o.include_actuator_states = false;
  const Linearisation lin = Linearise(c, o);
  const auto reference = AnalysePoles(lin);
  const Eigen::Index nz = lin.A.rows();
  std::vector<int> order(static_cast<std::size_t>(nz));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 3; ++trial) {
    std::shuffle(order.begin(), order.end(), rng);
    Linearisation p = lin;
    auto permute = [&](auto& v) {
      auto copy = v;
      for (Eigen::Index i = 0; i < nz; ++i) v[static_cast<std::size_t>(i)] = copy[order[i]];
    };
    for (Eigen::Index i = 0; i < nz; ++i)
      for (Eigen::Index j = 0; j < nz; ++j) p.A(i, j) = lin.A(order[i], order[j]);
    permute(p.state_kinds);
    permute(p.state_names);
    permute(p.state_units);
    p.basis.resize(0, 0);  // identity basis (App. B has no undriven DOF)
    p.basis_kinds.clear();
    p.basis_names.clear();
    const auto a = AnalysePoles(p);
    ASSERT_EQ(a.poles.size(), reference.poles.size());
    for (const Pole& q : reference.poles)
      EXPECT_EQ(Nearest(a, Complex(q.re, q.im)).kind, q.kind) << "pole " << q.re << " " << q.im;
  }
}

// App. B adaptive on the consistent model: 4 plant states and 5 estimates; the two non-zero
// adaptation poles are labelled so (participation alone called every non-zero pole "control").
TEST(PoleKinds, AppBAdaptiveLabelsAdaptationPoles) {
  const auto c = LoadSimulationConfig(Example("poles_app_b.yaml"));
  auto o = At(0.27, LinearisationOptions::kAdaptive);
  o.include_actuator_states = false;
  const auto a = AnalysePoles(Linearise(c, o));
  ASSERT_EQ(a.poles.size(), 9u);
  EXPECT_EQ(Count(a, StateKind::kControl), 4);
  EXPECT_EQ(Count(a, StateKind::kAdaptation), 5);
  int nonzero_adaptation = 0;
  for (const Pole& p : a.poles)
    if (p.kind == StateKind::kAdaptation && !p.structural_zero) ++nonzero_adaptation;
  EXPECT_EQ(nonzero_adaptation, 2);
}

// App. D PD: the advice is set by the fastest control pole, and the faster belt-spring pair
// (unmodelled) is reported as not covered instead of being dropped.
TEST(PoleKinds, SamplingAdviceNamesItsPoleAndTheSpringMode) {
  const auto c = LoadSimulationConfig(Example("poles_app_d.yaml"));
  auto o = At(0.125, LinearisationOptions::kPd);
  o.plant_without_coulomb = true;
  const auto a = AnalysePoles(Linearise(c, o));
  ASSERT_GE(a.response_pole, 0);
  const Pole& r = a.poles[static_cast<std::size_t>(a.response_pole)];
  EXPECT_EQ(r.kind, StateKind::kControl);
  EXPECT_EQ(r.natural_frequency_hz, a.max_response_frequency_hz);
  ASSERT_FALSE(a.uncovered_poles.empty());
  const Pole& spring = a.poles[static_cast<std::size_t>(a.uncovered_poles.front())];
  EXPECT_EQ(spring.kind, StateKind::kUnmodelled);
  EXPECT_GT(spring.im, 0.0);
  EXPECT_EQ(spring.natural_frequency_hz, a.max_pole_frequency_hz);
  EXPECT_GT(spring.natural_frequency_hz, a.max_response_frequency_hz);
  for (int i : a.uncovered_poles)
    EXPECT_GT(a.poles[static_cast<std::size_t>(i)].natural_frequency_hz,
              a.max_response_frequency_hz);
}

// The double integrator under PD: every pole is a control pole, nothing is left uncovered.
TEST(PoleKinds, NothingUncoveredWhenControlPolesAreFastest) {
  const auto c = LoadSimulationConfig(Example("poles_app_f_x.yaml"));
  const auto a = AnalysePoles(Linearise(c, At(0.01, LinearisationOptions::kPd)));
  EXPECT_GE(a.response_pole, 0);
  EXPECT_TRUE(a.uncovered_poles.empty());
}

}  // namespace
}  // namespace adaptune
