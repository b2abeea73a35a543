// The MRAC claims (rfpt.md §6, §8) on the sliding-mass pendulum (rfpt.md §5.4) and the
// cart-beam-hamper (§5.2) as reproduced by the example configs, bad config values, and the
// commands that refuse the discrete-time laws.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

// The claim's factor: the novel MRAC's max |e| at least this many times smaller [-].
constexpr double kMracMinImprovement = 5.0;
// The cart-beam-hamper, friction + disturbance, spline path: measured 101 (q2) [-].
constexpr double kHamperMracMinImprovement = 20.0;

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

double WindowMaxError(const nlohmann::json& j, const std::string& axis = "q1") {
  return j.at("metrics").at(axis).at("window").at("max_abs_error").get<double>();
}
// max |Q_Recalc - Q_Des| from report_after_s on [N m or N].
double MaxForceMismatch(const nlohmann::json& j, const std::string& axis = "q1") {
  return j.at("final_discrete_state").at("dQ_max_" + axis).get<double>();
}

// A.7.2: the novel MRAC tracks q1 far better than the non-adaptive baseline (Q = Q_Des), and its
// realised response matches the reference model's (Q_Recalc ~ Q_Des).
TEST(RfptMracPendulum, NovelMracIsAtLeastFiveTimesMorePreciseThanTheBaseline) {
  const nlohmann::json adaptive = RunOk({Example("pendulum_sliding_mass_mrac_rfpt.yaml")});
  const nlohmann::json baseline = RunOk({Example("pendulum_sliding_mass_mrac_rfpt_baseline.yaml")});
  const double a = WindowMaxError(adaptive), b = WindowMaxError(baseline);
  EXPECT_GE(b / a, kMracMinImprovement) << "adaptive " << a << ", non-adaptive " << b;
  EXPECT_LT(b, 0.1);  // the baseline is imprecise, not diverging
  const double dq_a = MaxForceMismatch(adaptive), dq_b = MaxForceMismatch(baseline);
  EXPECT_LT(dq_a, dq_b) << "max |Q_Recalc - Q_Des|: adaptive " << dq_a << ", baseline " << dq_b;
  EXPECT_GT(dq_b, 0.0);
  // The approximate-model variant works as well.
  const nlohmann::json variant = RunOk({Example("pendulum_sliding_mass_mrac_rfpt.yaml"), "--set",
                                        "controller.output=approximate_model", "--set",
                                        "controller.approximate_parameters={J: 12, mgl: 110}"});
  EXPECT_GE(b / WindowMaxError(variant), kMracMinImprovement);
}

// A.7.1: the novel MRAC on the cart-beam-hamper (placeholder model, LuGre friction and an
// external disturbance, third-order spline path) against its non-adaptive baseline: every axis
// tracks far better and the force mismatch |Q_Recalc - Q_Des| shrinks (window from 2 s).
TEST(RfptMracHamper, NovelMracIsClearlyMorePreciseOnEveryAxisUnderFrictionAndDisturbance) {
  const nlohmann::json adaptive = RunOk({Example("cart_beam_hamper_mrac_rfpt.yaml")});
  const nlohmann::json baseline = RunOk({Example("cart_beam_hamper_mrac_rfpt_baseline.yaml")});
  for (const char* axis : {"q1", "q2", "q3"}) {
    const double a = WindowMaxError(adaptive, axis), b = WindowMaxError(baseline, axis);
    EXPECT_GE(b / a, kHamperMracMinImprovement) << axis << ": adaptive " << a << ", baseline " << b;
    EXPECT_LT(b, 0.5) << axis;  // imprecise, not diverging
    const double dq_a = MaxForceMismatch(adaptive, axis), dq_b = MaxForceMismatch(baseline, axis);
    EXPECT_LT(10.0 * dq_a, dq_b) << axis << ": adaptive " << dq_a << ", baseline " << dq_b;
  }
}

// A.7.1: the traditional MRAC improves on the baseline too, the novel one more (every axis).
TEST(MracLyapunovHamper, ImprovesOnTheBaselineLessThanTheNovelMrac) {
  const nlohmann::json lyapunov = RunOk({Example("cart_beam_hamper_mrac_lyapunov.yaml")});
  const nlohmann::json novel = RunOk({Example("cart_beam_hamper_mrac_rfpt.yaml")});
  const nlohmann::json baseline = RunOk({Example("cart_beam_hamper_mrac_rfpt_baseline.yaml")});
  for (const char* axis : {"q1", "q2", "q3"}) {
    const double l = WindowMaxError(lyapunov, axis);
    EXPECT_LT(l, WindowMaxError(baseline, axis)) << axis;
    EXPECT_LT(WindowMaxError(novel, axis), l) << axis;
  }
}

// The traditional MRAC also improves on the baseline ("both MRACs are acceptable").
TEST(MracLyapunovPendulum, ImprovesOnTheBaseline) {
  const nlohmann::json lyapunov = RunOk({Example("pendulum_sliding_mass_mrac_lyapunov.yaml")});
  const nlohmann::json baseline = RunOk({Example("pendulum_sliding_mass_mrac_rfpt_baseline.yaml")});
  EXPECT_LT(WindowMaxError(lyapunov), WindowMaxError(baseline));
  EXPECT_TRUE(lyapunov["final_discrete_state"].contains("D_q1"));
  EXPECT_EQ(lyapunov["controller"]["type"], "mrac_lyapunov");
}

TEST(MracLyapunovPendulum, PolesTakesTheSampledMapEmitAndContinuousModeRefuseTheLaw) {
  const std::string cfg = Example("pendulum_sliding_mass_mrac_lyapunov.yaml");
  const CliResult p = RunCli({"poles", cfg, "--at", "1"});
  EXPECT_EQ(p.code, kExitOk) << p.err;
  EXPECT_TRUE(Has(p.out, "sampled-loop map (mrac_lyapunov)")) << p.out;
  EXPECT_TRUE(Has(p.out, "none (the law has no fixed-point iteration")) << p.out;
  const CliResult s = RunCli({"poles", cfg, "--at", "1", "--sampled"});
  EXPECT_EQ(s.code, kExitBadInput);
  EXPECT_TRUE(Has(s.err, "controller.type = mrac_lyapunov is a discrete-time law")) << s.err;
  const CliResult e = RunCli({"emit", cfg});
  EXPECT_EQ(e.code, kExitBadInput);
  EXPECT_TRUE(Has(e.err, "controller.type = mrac_lyapunov; emit takes slotine_li or pd only"))
      << e.err;
  const CliResult c = RunCli({"simulate", cfg, "--set", "sampling.mode=continuous"});
  EXPECT_EQ(c.code, kExitBadInput);
  EXPECT_TRUE(Has(c.err, "discrete-time law; expected sampling.mode = sampled")) << c.err;
}

TEST(RfptMracConfig, BadValuesNameTheFieldAndTheRule) {
  struct Case {
    std::string config, set, message;
  };
  const std::string rfpt = "pendulum_sliding_mass_mrac_rfpt.yaml";
  const std::string lyap = "pendulum_sliding_mass_mrac_lyapunov.yaml";
  for (const Case& c : std::vector<Case>{
           {rfpt, "controller.B=-1", "the sign rule sign(B K) = -1"},
           {rfpt, "controller.K=0", "controller.K = 0; expected finite and != 0"},
           {rfpt, "controller.A=-1e-5", "controller.A = -1e-5; expected > 0"},
           {rfpt, "controller.deformation=siso",
            "controller.deformation = siso; expected one of rfpt, none"},
           {rfpt, "controller.output=foo",
            "controller.output = foo; expected one of direct, approximate_model"},
           {rfpt, "controller.output=approximate_model", "missing `approximate_parameters`"},
           {rfpt, "controller.Gamma=1",
            "controller.Gamma: belongs to type mrac_lyapunov, not rfpt_mrac"},
           {rfpt, "controller.model=agv_omni", "a model with 1 axes for plant"},
           {lyap, "controller.Gamma=-1", "controller.Gamma = -1; expected >= 0"},
           {lyap, "controller.Lambda=[1, 2]", "controller.Lambda = [1, 2]; expected 1 value"},
           {lyap, "controller.alpha=0", "controller.alpha = 0; expected > 0"},
           {lyap, "controller.K=-1e4",
            "controller.K: belongs to type rfpt, rfpt_underactuated, rfpt_mimo or rfpt_mrac, not "
            "mrac_lyapunov"},
       }) {
    const CliResult r = RunCli({"simulate", Example(c.config), "--set", c.set});
    EXPECT_EQ(r.code, kExitBadInput) << c.set;
    EXPECT_TRUE(Has(r.err, c.message)) << c.set << ": " << r.err;
  }
}

}  // namespace
}  // namespace adaptune::cli::testing
