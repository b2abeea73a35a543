// The RFPT sources' figure claims (rfpt.md §6) as reproduced by the example configs (AGV, cart +
// two pendulums, cart-beam-hamper), and what the other commands do with a discrete-time RFPT loop
// (poles: its sampled-loop map; emit and continuous mode: exit 2, saying why).
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "data/logged_run.h"
#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

// The claims' factors (rfpt.md §6): adaptive max |e| at least this many times smaller.
constexpr double kAgvMinImprovement = 5.0;   // x, y, q3 after the transient [-]
constexpr double kMimoMinImprovement = 3.0;  // q1, q2, q3, A.8 fast motion [-]
// Cart-beam-hamper (A.6.3), friction + disturbance, q1, q2, q3 after 2 s; measured 30.6 (q1) [-].
constexpr double kHamperMinImprovement = 10.0;
// Max error at A x/2, x2 or K x/2, x2 around the robust centre, relative to the centre's;
// measured 2.02 (halving A or K doubles the error) [-].
constexpr double kHamperRobustFactor = 2.5;

nlohmann::json RunOk(const std::vector<std::string>& args) {
  CliResult r;
  nlohmann::json j = SimulateJson(args, &r);
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_TRUE(j.is_object()) << r.out;
  if (j.is_object()) {
    EXPECT_EQ(j.value("status", ""), "ok");
  }
  return j;
}

double WindowMaxError(const nlohmann::json& j, const std::string& output) {
  return j.at("metrics").at(output).at("window").at("max_abs_error").get<double>();
}

// A.6.2 (Figs A.6.2.3-7): adaptive position and orientation errors an order of magnitude below
// the non-adaptive ones, after the start-up transient (window 5-20 s).
TEST(RfptAgv, AdaptiveIsAtLeastFiveTimesMorePreciseOnXYAndQ3) {
  const nlohmann::json adaptive = RunOk({Example("agv_rfpt_adaptive.yaml")});
  const nlohmann::json baseline = RunOk({Example("agv_rfpt_nonadaptive.yaml")});
  for (const char* out : {"x", "y", "q3"}) {
    const double a = WindowMaxError(adaptive, out), b = WindowMaxError(baseline, out);
    EXPECT_GE(b / a, kAgvMinImprovement) << out << ": adaptive " << a << ", non-adaptive " << b;
    // Errors of the source's scale: non-adaptive 1e-2..1e-1 m, not a diverging loop.
    EXPECT_LT(b, 0.5) << out;
  }
  // The deformation state and the contraction estimate are in the JSON.
  EXPECT_TRUE(adaptive["final_discrete_state"].contains("r_x"));
  EXPECT_TRUE(adaptive["final_discrete_state"].contains("A_q3"));
}

// A.8 (Figs A.8.1-8), fast motion, with friction and with friction + disturbance: the adaptive
// MIMO FPT/SVD controller's max error at least 3x smaller than its non-adaptive baseline on every
// axis after the start-up shock (window 1-10 s; the shock's peak is the kinematic block's own
// transient); the balls in the same and in opposite directions.
TEST(RfptMimo, AdaptiveIsAtLeastThreeTimesMorePreciseOnEveryAxis) {
  for (const char* series : {"friction", "disturbed"}) {
    for (const char* motion :
         {"trajectory.axes.1.amplitude=0.8", "trajectory.axes.1.amplitude=-0.8"}) {
      const std::string base = std::string("cart_two_pendulums_rfpt_mimo_") + series;
      const nlohmann::json adaptive = RunOk({Example(base + ".yaml"), "--set", motion});
      const nlohmann::json baseline = RunOk({Example(base + "_baseline.yaml"), "--set", motion});
      for (const char* out : {"q1", "q2", "q3"}) {
        const double a = WindowMaxError(adaptive, out), b = WindowMaxError(baseline, out);
        EXPECT_GE(b / a, kMimoMinImprovement)
            << series << ", " << motion << ", " << out << ": adaptive " << a << ", baseline " << b;
      }
    }
  }
}

// A.6.4: the underactuated cart + pendulums (Q3 = 0): adaptive beats non-adaptive on q3 after
// the start (window 2-20 s); the Euler program (1 ms, T_s / 10) and Dormand-Prince agree within
// 10 %.
TEST(RfptUnderactuated, AdaptiveBeatsNonAdaptiveOnQ3AndEulerAgreesWithDormandPrince) {
  constexpr double kIntegratorRelTol = 0.10;  // [-]
  const std::string adaptive = Example("cart_two_pendulums_underactuated_rfpt.yaml");
  const nlohmann::json a = RunOk({adaptive});
  const nlohmann::json b = RunOk({Example("cart_two_pendulums_underactuated_rfpt_baseline.yaml")});
  EXPECT_LT(WindowMaxError(a, "q3"), 0.1 * WindowMaxError(b, "q3"));
  const nlohmann::json dp = RunOk({adaptive, "--set", "integrator.method=dopri5"});
  for (const char* out : {"q1", "q2", "q3"})
    EXPECT_NEAR(WindowMaxError(dp, out), WindowMaxError(a, out),
                kIntegratorRelTol * WindowMaxError(a, out))
        << out;
  // Q3 is never commanded.
  EXPECT_EQ(a["peak_command"]["Q3"].get<double>(), 0.0);
}

// A.6.4 with the tuning of A (rfpt.md §2.3, Fig. A.6.3.7): with the sensitivity estimator
// sigma(eps_est) stays in [-0.5, 0] and settles near sigma(eps_goal) = -1/3 after the start
// (2-20 s), q3 tracks far better than the baseline, and the Euler program and Dormand-Prince
// agree within 10 %. The reconstruction's ratio of input differences does not settle there on
// this smooth motion (docs/rfpt.md).
TEST(RfptUnderactuated, TuningOfASettlesSigmaNearMinusOneThird) {
  constexpr double kIntegratorRelTol = 0.10;  // [-]
  const std::string tuned = Example("cart_two_pendulums_underactuated_rfpt_tuned.yaml");
  const auto dir = TestDir();
  auto sigma = [&](const std::vector<std::string>& extra, nlohmann::json* j) {
    const std::string log = (dir / "run.csv").string();
    std::vector<std::string> args = {tuned, "-o", log};
    args.insert(args.end(), extra.begin(), extra.end());
    *j = RunOk(args);
    const LoggedRun run = ReadLoggedRun(log);
    const std::vector<double>& t = run.Find("t")->values;
    const std::vector<double>& s = run.Find("sigma_eps_q3")->values;
    std::vector<double> after;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= 2.0) after.push_back(s[k]);
    return after;
  };
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  auto inside = [](const std::vector<double>& v) {
    double n = 0;
    for (double x : v) n += (x >= -0.5 && x <= 0.0);
    return n / static_cast<double>(v.size());
  };
  nlohmann::json t, ratio, dp;
  const std::vector<double> s = sigma({}, &t);
  EXPECT_NEAR(median(s), -1.0 / 3.0, 0.03);
  EXPECT_GE(inside(s), 0.95);
  const nlohmann::json b = RunOk({Example("cart_two_pendulums_underactuated_rfpt_baseline.yaml")});
  EXPECT_LT(WindowMaxError(t, "q3"), 0.01 * WindowMaxError(b, "q3"));
  const std::vector<double> s_dp = sigma({"--set", "integrator.method=dopri5"}, &dp);
  EXPECT_NEAR(WindowMaxError(dp, "q3"), WindowMaxError(t, "q3"),
              kIntegratorRelTol * WindowMaxError(t, "q3"));
  EXPECT_NEAR(median(s_dp), -1.0 / 3.0, 0.03);
  // The ratio of input differences on the same run: A grows until the loop oscillates.
  const std::vector<double> s_ratio =
      sigma({"--set", "controller.tuning.estimator=input_ratio"}, &ratio);
  EXPECT_LT(inside(s_ratio), 0.5);
  EXPECT_GT(WindowMaxError(ratio, "q3"), 100 * WindowMaxError(t, "q3"));
}

// A.6.3 (cart-beam-hamper, the placeholder model of rfpt.md §5.2), with LuGre friction and an
// external disturbance: the SISO RFPT (K = -32000, B = 1, A = 2e-6) tracks clearly better than
// its non-adaptive baseline on every axis (window 2-10 s).
TEST(RfptHamper, AdaptiveIsClearlyMorePreciseUnderFrictionAndDisturbance) {
  const nlohmann::json adaptive = RunOk({Example("cart_beam_hamper_rfpt.yaml")});
  const nlohmann::json baseline = RunOk({Example("cart_beam_hamper_rfpt_baseline.yaml")});
  for (const char* out : {"q1", "q2", "q3"}) {
    const double a = WindowMaxError(adaptive, out), b = WindowMaxError(baseline, out);
    EXPECT_GE(b / a, kHamperMinImprovement) << out << ": adaptive " << a << ", baseline " << b;
    EXPECT_LT(b, 0.5) << out;  // the baseline tracks too, only worse (not a diverging loop)
  }
}

// A.6.3: the robust region around A = 4e-6, K = -6e4: halving or doubling A or K changes the max
// error by at most kHamperRobustFactor, and every neighbour still beats the baseline clearly.
TEST(RfptHamper, PerformanceIsInsensitiveToAAndKNearTheRobustCentre) {
  const std::string config = Example("cart_beam_hamper_rfpt.yaml");
  auto run = [&](double A, double K) {
    std::ostringstream a, k;
    a << "controller.A=" << A;
    k << "controller.K=" << K;
    return RunOk({config, "--set", a.str(), "--set", k.str()});
  };
  const double kA = 4e-6, kK = -6e4;
  const nlohmann::json centre = run(kA, kK);
  const nlohmann::json baseline = RunOk({Example("cart_beam_hamper_rfpt_baseline.yaml")});
  for (const auto& [A, K] : std::vector<std::pair<double, double>>{
           {0.5 * kA, kK}, {2.0 * kA, kK}, {kA, 0.5 * kK}, {kA, 2.0 * kK}}) {
    const nlohmann::json j = run(A, K);
    for (const char* out : {"q1", "q2", "q3"}) {
      const double e = WindowMaxError(j, out), c = WindowMaxError(centre, out);
      EXPECT_LE(e, kHamperRobustFactor * c) << "A " << A << ", K " << K << ", " << out;
      EXPECT_GE(e, c / kHamperRobustFactor) << "A " << A << ", K " << K << ", " << out;
      EXPECT_GE(WindowMaxError(baseline, out) / e, kHamperMinImprovement) << out;
    }
  }
}

TEST(RfptAgv, ContinuousModeIsRefusedWithTheReason) {
  const CliResult r =
      RunCli({"simulate", Example("agv_rfpt_adaptive.yaml"), "--set", "sampling.mode=continuous"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(Has(r.err, "discrete-time law; expected sampling.mode = sampled")) << r.err;
}

// poles analyses the sampled-loop map (not a continuous Jacobian) and refuses the options of
// the continuous analysis; emit refuses the law.
TEST(RfptAgv, PolesTakesTheSampledMapAndEmitRefusesTheDiscreteTimeLaw) {
  const CliResult p = RunCli({"poles", Example("agv_rfpt_adaptive.yaml"), "--at", "1"});
  EXPECT_EQ(p.code, kExitOk) << p.err;
  EXPECT_TRUE(Has(p.out, "sampled-loop map (rfpt)")) << p.out;
  EXPECT_TRUE(Has(p.out, "cannot say: a frozen-time local map")) << p.out;
  const CliResult m =
      RunCli({"poles", Example("agv_rfpt_adaptive.yaml"), "--at", "1", "--mode", "pd"});
  EXPECT_EQ(m.code, kExitBadInput);
  EXPECT_TRUE(Has(m.err, "controller.type = rfpt is a discrete-time law")) << m.err;
  const CliResult e = RunCli({"emit", Example("agv_rfpt_adaptive.yaml")});
  EXPECT_EQ(e.code, kExitBadInput);
  EXPECT_TRUE(Has(e.err, "controller.type = rfpt; emit takes slotine_li or pd only")) << e.err;
}

TEST(RfptConfig, BadValuesNameTheFieldAndTheRule) {
  struct Case {
    std::string set, message;
  };
  for (const Case& c : std::vector<Case>{
           {"controller.B=-1", "the sign rule sign(B K) = -1"},
           {"controller.K=0", "controller.K = 0; expected finite and != 0"},
           {"controller.A=-1e-4", "controller.A = -1e-4; expected > 0"},
           {"controller.deformation=svd",
            "controller.deformation = svd; expected one of siso, none"},
           {"controller.kinematic.type=pd", "controller.kinematic.type = pd; expected"},
           {"controller.kinematic.P=[1, 2]", "controller.kinematic.P = [1, 2]; expected 3 values"},
           {"controller.tuning.wait_cycles=2", "controller.tuning.wait_cycles = 2; expected >= 3"},
           {"controller.gains={Kd: 1}",
            "controller.gains: belongs to type slotine_li or pd, not rfpt"},
       }) {
    const CliResult r = RunCli({"simulate", Example("agv_rfpt_adaptive.yaml"), "--set", c.set});
    EXPECT_EQ(r.code, kExitBadInput) << c.set;
    EXPECT_TRUE(Has(r.err, c.message)) << c.set;
  }
}

}  // namespace
}  // namespace adaptune::cli::testing
