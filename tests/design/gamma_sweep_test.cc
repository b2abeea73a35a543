// The App. F Gamma-raising procedure (design/gamma_sweep.h, docs/poles.md "Gamma sweep"): the
// thesis's chosen values, growth of the adaptation pole, option checks and the CLI.
#include "design/gamma_sweep.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "design/linearise.h"
#include "tests/run_binary.h"

namespace adaptune {
namespace {

std::string ExampleConfig(const std::string& name) {
  return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/" + name;
}

GammaSweepOptions AppFOptions(int entry) {
  GammaSweepOptions o;
  o.entry = entry;
  o.t_s = 0.01;
  return o;  // defaults: start 1e-6, factor 10, 12 steps, fractions 0.5 / 0.1
}

void PrintSweep(const std::string& title, const GammaSweepSummary& s) {
  std::cout << "  " << title << " (bandwidth " << s.control_bandwidth_rad_s << " rad/s)\n";
  for (const auto& st : s.steps)
    std::cout << "    " << std::setw(8) << st.value << "  adapt " << std::setw(10)
              << -st.adaptation_pole_rad_s << "  shift " << std::setw(8)
              << 100 * st.control_shift_fraction << " %  " << (st.accepted ? "yes" : "no") << "\n";
  std::cout << "    chosen " << s.chosen_value << ": " << s.message << "\n";
}

struct AppFCase {
  const char* name;
  const char* config;
  int entry;
  double chosen_si;  // the thesis's value converted to SI (mass entries x 1e6)
};

// Thesis (F.2) / App. F analysis: Gamma11 = 1e-3 mm (1e3 SI), Gamma33 = 1e3 (x); Gamma22 = 1e-4
// mm (1e2 SI), Gamma44 = 1e2 (y; (F.2)'s 1e4 is a misprint).
const std::vector<AppFCase> kAppFCases = {
    {"Gamma11", "poles_app_f_x.yaml", 0, 1e3},
    {"Gamma33", "poles_app_f_x.yaml", 2, 1e3},
    {"Gamma22", "poles_app_f_y.yaml", 1, 1e2},
    {"Gamma44", "poles_app_f_y.yaml", 3, 1e2},
};

TEST(GammaSweep, AppFReproducesThesisChoicesOneEntryAtATime) {
  // The other entries zero: each entry raised on its own (the single-entry rows of App. F).
  for (const auto& k : kAppFCases) {
    const auto c =
        LoadSimulationConfig(ExampleConfig(k.config), {"controller.gamma_inv=[0,0,0,0]"});
    const auto s = SweepGamma(c, AppFOptions(k.entry), {});
    PrintSweep(std::string(k.name) + " alone", s);
    EXPECT_NEAR(s.control_bandwidth_rad_s, 17.952, 1e-3) << k.name;
    EXPECT_EQ(s.status, GammaSweepSummary::kStoppedAtRejection) << k.name;
    EXPECT_DOUBLE_EQ(s.chosen_value, k.chosen_si) << k.name;
    ASSERT_GE(s.steps.size(), 2u);
    EXPECT_FALSE(s.steps.back().accepted);
    EXPECT_NEAR(s.steps.back().value, 10 * k.chosen_si, 1e-9 * k.chosen_si);
  }
}

TEST(GammaSweep, AppFReproducesThesisChoicesWithOtherEntriesAsInConfig) {
  // The example configs hold the final values; raising one entry with the other kept.
  for (const auto& k : kAppFCases) {
    const auto c = LoadSimulationConfig(ExampleConfig(k.config));
    const auto s = SweepGamma(c, AppFOptions(k.entry), {});
    PrintSweep(std::string(k.name) + " with the config's other entries", s);
    EXPECT_DOUBLE_EQ(s.chosen_value, k.chosen_si) << k.name;
    EXPECT_EQ(s.status, GammaSweepSummary::kStoppedAtRejection) << k.name;
  }
}

TEST(GammaSweep, AppFStepFiguresMatchTheTable) {
  // X Gamma11 = 1e-3 mm: -17.95, -33.79, -1.39 vs adaptation off -17.95, -35.19.
  const auto c =
      LoadSimulationConfig(ExampleConfig("poles_app_f_x.yaml"), {"controller.gamma_inv=[0,0,0,0]"});
  const auto s = SweepGamma(c, AppFOptions(0), {});
  const GammaSweepStep* at1e3 = nullptr;
  for (const auto& st : s.steps)
    if (std::abs(st.value - 1e3) < 1e-6) at1e3 = &st;
  ASSERT_NE(at1e3, nullptr);
  EXPECT_NEAR(at1e3->adaptation_pole_rad_s, 1.3934, 1e-3);
  EXPECT_NEAR(at1e3->control_shift_fraction, (35.1858 - 33.7924) / 35.1858, 1e-4);
  EXPECT_TRUE(at1e3->accepted);
  // 1e-2 mm: complex pair -17.59 +- 12.70j; the -35.19 pole moves by |(-17.59+12.70j)+35.19|.
  const auto& rejected = s.steps.back();
  EXPECT_NEAR(rejected.value, 1e4, 1e-6);
  EXPECT_NEAR(rejected.control_shift_fraction,
              std::abs(std::complex<double>(-17.5929 + 35.1858, 12.7027)) / 35.1858, 1e-3);
  EXPECT_NE(rejected.reason.find("shift"), std::string::npos) << rejected.reason;
}

TEST(GammaSweep, AdaptationPoleGrowsWithGammaOverAcceptedSteps) {
  for (const auto& k : kAppFCases) {
    const auto c =
        LoadSimulationConfig(ExampleConfig(k.config), {"controller.gamma_inv=[0,0,0,0]"});
    const auto s = SweepGamma(c, AppFOptions(k.entry), {});
    double prev = 0.0, prev_shift = 0.0;
    int nonzero = 0;
    for (const auto& st : s.steps) {
      if (!st.accepted) continue;
      EXPECT_GE(st.adaptation_pole_rad_s, prev) << k.name << " at " << st.value;
      if (prev > 0) {
        EXPECT_GT(st.adaptation_pole_rad_s, prev) << k.name << " at " << st.value;
      }
      EXPECT_GE(st.control_shift_fraction, prev_shift - 1e-12) << k.name << " at " << st.value;
      if (st.adaptation_pole_rad_s > 0) ++nonzero;
      prev = st.adaptation_pole_rad_s;
      prev_shift = st.control_shift_fraction;
    }
    EXPECT_GE(nonzero, 3) << k.name;
  }
}

TEST(GammaSweep, StatusNoValueAcceptedAndAllAccepted) {
  const auto c = LoadSimulationConfig(ExampleConfig("poles_app_f_x.yaml"));
  GammaSweepOptions o = AppFOptions(0);
  o.start = 1e5;
  auto s = SweepGamma(c, o, {});
  EXPECT_EQ(s.status, GammaSweepSummary::kNoValueAccepted);
  EXPECT_EQ(s.chosen_value, 0.0);
  EXPECT_EQ(s.steps.size(), 1u);
  EXPECT_NE(s.message.find("no value accepted"), std::string::npos) << s.message;
  o.start = 1e-6;
  o.max_steps = 3;
  s = SweepGamma(c, o, {});
  EXPECT_EQ(s.status, GammaSweepSummary::kAllAccepted);
  EXPECT_EQ(s.steps.size(), 3u);
  EXPECT_NEAR(s.chosen_value, 1e-4, 1e-18);
  EXPECT_NE(s.message.find("all 3 steps accepted"), std::string::npos) << s.message;
  // A tighter adaptation limit decides instead of the shift: 1.39 / 17.95 = 0.078 > 0.05.
  o.max_steps = 12;
  o.max_adaptation_fraction = 0.05;
  const auto c0 =
      LoadSimulationConfig(ExampleConfig("poles_app_f_x.yaml"), {"controller.gamma_inv=[0,0,0,0]"});
  s = SweepGamma(c0, o, {});
  EXPECT_NEAR(s.chosen_value, 1e2, 1e-9);
  EXPECT_NE(s.steps.back().reason.find("adaptation pole"), std::string::npos);
}

TEST(GammaSweep, BadOptionsAreRejectedWithMessages) {
  auto expect_bad = [](GammaSweepOptions o, const std::string& field) {
    std::string why;
    EXPECT_FALSE(o.IsValid(&why)) << field;
    EXPECT_NE(why.find(field), std::string::npos) << why;
  };
  GammaSweepOptions o = AppFOptions(0);
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  EXPECT_TRUE(o.IsValid(nullptr));
  auto b = o;
  b.entry = -1;
  expect_bad(b, "entry");
  b = o;
  b.start = 0;
  expect_bad(b, "start");
  b = o;
  b.start = std::nan("");
  expect_bad(b, "start");
  b = o;
  b.factor = 1.0;
  expect_bad(b, "factor");
  b = o;
  b.max_steps = 0;
  expect_bad(b, "max_steps");
  b = o;
  b.max_adaptation_fraction = 0;
  expect_bad(b, "max_adaptation_fraction");
  b = o;
  b.max_control_shift_fraction = -0.1;
  expect_bad(b, "max_control_shift_fraction");
  b = o;
  b.t_s = std::nan("");
  expect_bad(b, "t_s");
  b = o;
  b.start = 1e300;
  b.factor = 1e10;
  expect_bad(b, "overflows");

  const auto c = LoadSimulationConfig(ExampleConfig("poles_app_f_x.yaml"));
  b = o;
  b.factor = 0.5;
  EXPECT_THROW(SweepGamma(c, b, {}), std::invalid_argument);
  b = o;
  b.entry = 4;  // mass_coulomb_2 has 4 parameters
  try {
    SweepGamma(c, b, {});
    ADD_FAILURE() << "entry 4 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("entry = 4"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// CLI: `adaptune poles CONFIG --sweep-gamma ENTRY --at T --json`.

test::ProcessResult RunCli(const std::string& args) { return test::RunBinary(args, true); }

TEST(GammaSweepCli, JsonKeysAndExitCodes) {
  const std::string cfg = ExampleConfig("poles_app_f_x.yaml");
  auto r = RunCli("poles " + cfg + " --at 0.01 --sweep-gamma 0 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key :
       {"\"gamma_sweep\"", "\"entry\"", "\"steps\"", "\"value\"", "\"adaptation_pole_rad_s\"",
        "\"control_shift_fraction\"", "\"accepted\"", "\"chosen_value\"", "\"status\""})
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  EXPECT_NE(r.out.find("\"chosen_value\": 1000.0"), std::string::npos) << r.out;
  r = RunCli("poles " + cfg + " --at 0.01 --sweep-gamma 2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("chosen gamma_inv[2] = 1e+03"), std::string::npos) << r.out;
  EXPECT_EQ(RunCli("poles " + cfg + " --at 0.01 --sweep-gamma 9").code, 2);
  EXPECT_EQ(RunCli("poles " + cfg + " --at 0.01 --sweep-gamma -1").code, 2);
  EXPECT_EQ(RunCli("poles " + cfg + " --at 0.01 --sweep-gamma 0 --gamma-factor 1").code, 2);
  EXPECT_EQ(RunCli("poles " + cfg + " --at 0.01 --sweep-gamma 0 --max-control-shift 0").code, 2);
  EXPECT_EQ(RunCli("poles " + cfg + " --at 0.01 --sweep-gamma 0 --mode pd").code, 2);
  EXPECT_EQ(RunCli("poles " + cfg + " --at 0.01 --sweep-gamma 0 --sweep-time 0:1:3").code, 2);
}

}  // namespace
}  // namespace adaptune
