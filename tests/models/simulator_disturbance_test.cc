// External disturbances in the simulator (SimulationOptions::disturbances): the shapes in closed
// form, where d enters the plant (after the actuator lag), the steady-state error d / Kp of a PD
// loop on a mass, the d_<input> log channel, bad input, and no-op equivalence.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "models/slotine_li.h"
#include "models/mechanical_plant.h"
#include "models/plant.h"
#include "models/plant_models.h"
#include "models/simulator.h"
#include "models/trajectory.h"
#include "tests/models/test_util.h"

namespace adaptune {
namespace {

using Shape = DisturbanceSpec::Shape;
using test::ThrowsInvalid;

std::vector<double> Column(const SimulationLog& log, const std::string& name) {
  for (std::size_t c = 0; c < log.names.size(); ++c)
    if (log.names[c] == name) return log.columns[c];
  ADD_FAILURE() << "no log channel " << name;
  return {};
}

TEST(DisturbanceSpecTest, ShapesInClosedForm) {
  DisturbanceSpec c;
  c.shape = Shape::kConstant;
  c.value = 7.0;
  c.start_s = 1.0;
  EXPECT_EQ(c.Evaluate(0.999), 0.0);
  EXPECT_EQ(c.Evaluate(1.0), 7.0);
  EXPECT_EQ(c.Evaluate(100.0), 7.0);

  DisturbanceSpec s = c;
  s.shape = Shape::kStep;
  s.end_s = 1.5;
  EXPECT_EQ(s.Evaluate(0.5), 0.0);
  EXPECT_EQ(s.Evaluate(1.2), 7.0);
  EXPECT_EQ(s.Evaluate(1.5), 0.0);  // [start_s, end_s)

  DisturbanceSpec w;
  w.shape = Shape::kSine;
  w.amplitude = 2.0;
  w.frequency_hz = 0.5;
  w.phase_rad = 0.3;
  w.offset = -1.0;
  w.start_s = 2.0;
  EXPECT_EQ(w.Evaluate(1.9), 0.0);
  for (double t : {2.0, 2.25, 3.7})
    EXPECT_NEAR(w.Evaluate(t), -1.0 + 2.0 * std::sin(2 * M_PI * 0.5 * (t - 2.0) + 0.3), 1e-15);

  DisturbanceSpec p;
  p.shape = Shape::kPulseTrain;
  p.value = -3.0;
  p.period_s = 0.4;
  p.duty = 0.25;
  p.start_s = 1.0;
  EXPECT_EQ(p.Evaluate(0.95), 0.0);
  EXPECT_EQ(p.Evaluate(1.05), -3.0);  // 0.05 into the period, on for 0.1 s
  EXPECT_EQ(p.Evaluate(1.15), 0.0);
  EXPECT_EQ(p.Evaluate(1.45), -3.0);  // second period
  EXPECT_EQ(p.Evaluate(1.55), 0.0);
}

TEST(DisturbanceSpecTest, BadValuesNameTheFieldAndRule) {
  DisturbanceSpec s;
  s.shape = Shape::kStep;
  s.start_s = 2.0;
  s.end_s = 1.0;
  EXPECT_TRUE(ThrowsInvalid([&] { s.Validate("disturbances[0]"); },
                            {"disturbances[0].end_s = 1", "expected > start_s (2"}));
  DisturbanceSpec p;
  p.shape = Shape::kPulseTrain;
  p.duty = 1.5;
  EXPECT_TRUE(ThrowsInvalid([&] { p.Validate("disturbances[1]"); },
                            {"disturbances[1].duty = 1.5", "(0, 1]"}));
  p.duty = 0.5;
  p.period_s = 0.0;
  EXPECT_TRUE(ThrowsInvalid([&] { p.Validate("d"); }, {"d.period_s = 0", "> 0"}));
  DisturbanceSpec n;
  n.start_s = -1.0;
  EXPECT_TRUE(ThrowsInvalid([&] { n.Validate("d"); }, {"d.start_s = -1", ">= 0"}));
}

// The disturbance is a force on the mechanism: with no lag it acts as u + d; with a lag it adds
// to the lag output (the force the mechanism sees), not to the lag's input.
TEST(DisturbanceEntryTest, AddsToTheForceTheMechanismSees) {
  const auto xy = MakePlant("xy_table", DefaultPlantOptions("xy_table"));
  const auto& xyc = dynamic_cast<const MechanicalPlant<XyTableModel>&>(*xy);
  const std::vector<double> p = xy->NominalParameters();
  const std::vector<double> x = {0.1, -0.2, 0.3, 0.05};
  const std::vector<double> u = {12.0, -4.0}, d = {20.0, -7.5}, ud = {32.0, -11.5};
  std::vector<double> a(4), b(4);
  xyc.DerivativesT<double>(0.0, x.data(), u.data(), p.data(), a.data(), d.data());
  xyc.DerivativesT<double>(0.0, x.data(), ud.data(), p.data(), b.data());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a[i], b[i]) << i;

  const auto rt = MakePlant("rt_robot", DefaultPlantOptions("rt_robot"));
  const auto& rtc = dynamic_cast<const MechanicalPlant<RtRobotModel>&>(*rt);
  const int so = rtc.LagStateOffset(1);  // M has the motor lag by default
  ASSERT_GE(so, 0);
  const std::vector<double> pr = rt->NominalParameters();
  std::vector<double> xr(rt->NumStates(), 0.0);
  xr[0] = 0.3;
  xr[2] = 0.1;
  xr[3] = -0.4;
  xr[so] = 1.5;
  const std::vector<double> ur = {3.0, 2.0}, dr = {0.0, 0.8};
  std::vector<double> xs = xr;
  xs[so] += 0.8;  // the mechanism sees M_applied + d
  std::vector<double> with_d(rt->NumStates()), shifted(rt->NumStates()), none(rt->NumStates());
  rtc.DerivativesT<double>(0.0, xr.data(), ur.data(), pr.data(), with_d.data(), dr.data());
  rtc.DerivativesT<double>(0.0, xs.data(), ur.data(), pr.data(), shifted.data());
  rtc.DerivativesT<double>(0.0, xr.data(), ur.data(), pr.data(), none.data());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(with_d[i], shifted[i], 1e-14) << i;  // q, q'
  EXPECT_NE(with_d[3], none[3]);
  // The lag's own dynamics are driven by the command only.
  EXPECT_EQ(with_d[so], none[so]);
  EXPECT_EQ(with_d[so + 1], none[so + 1]);
}

// A frictionless XY-table held at a point by a PD law (Slotine-Li with zero, frozen estimates:
// tau = -Kd e' - Kp e) under a constant force d: at rest Kp e = d, so e_ss = d / Kp per axis.
struct HoldLoop {
  std::unique_ptr<Plant> plant;
  std::unique_ptr<Controller> controller;
  std::unique_ptr<Trajectory> trajectory;
  SimulationOptions options;
  SimulationSummary Run() const {
    return Simulate({plant.get(), {}, controller.get(), trajectory.get()}, options);
  }
};

constexpr double kKp_N_m[2] = {1000.0, 400.0};  // N/m
constexpr double kKd_N_s_m[2] = {200.0, 40.0};  // N s/m

HoldLoop MakeHold(ControlMode mode) {
  HoldLoop h;
  PlantOptions po = DefaultPlantOptions("xy_table");
  for (auto& f : po.friction) f = FrictionSpec{};
  for (auto& a : po.actuators) a.saturation = 0.0;
  h.plant = MakePlant("xy_table", po);
  SlotineLiOptions c;
  c.model = "mass_coulomb_2";
  c.gains = Gains::FromKpKd({kKp_N_m[0], kKp_N_m[1]}, {kKd_N_s_m[0], kKd_N_s_m[1]});
  c.gamma_inv = {0, 0, 0, 0};
  c.a_hat0 = {0, 0, 0, 0};
  c.adapt = false;
  h.controller = MakeSlotineLi(c);
  h.trajectory = ConstantTrajectory({0.5, 0.4}, 12.0);
  h.options.duration_s = 12.0;
  h.options.mode = mode;
  h.options.sample_period_s = 1e-3;
  h.options.step_s = 1e-3;
  return h;
}

TEST(DisturbanceLoopTest, ConstantForceGivesSteadyStateErrorDOverKp) {
  constexpr double kD_N[2] = {20.0, -6.0};
  constexpr double kTolM = 1e-8;  // e decays as exp(-zeta omega t); at 12 s well below this [m]
  for (ControlMode mode : {ControlMode::kSampled, ControlMode::kContinuous}) {
    HoldLoop h = MakeHold(mode);
    for (int i = 0; i < 2; ++i) {
      DisturbanceSpec d;
      d.input = i;
      d.shape = Shape::kConstant;
      d.value = kD_N[i];
      d.start_s = 1.0;
      h.options.disturbances.push_back(d);
    }
    const SimulationSummary s = h.Run();
    ASSERT_TRUE(s.IsUsable()) << s.message;
    const auto ex = Column(s.log, "e_x"), ey = Column(s.log, "e_y");
    const auto dx = Column(s.log, "d_Fx"), dy = Column(s.log, "d_Fy");
    ASSERT_FALSE(ex.empty());
    EXPECT_NEAR(ex.back(), kD_N[0] / kKp_N_m[0], kTolM);  // 0.02 m
    EXPECT_NEAR(ey.back(), kD_N[1] / kKp_N_m[1], kTolM);  // -0.015 m
    EXPECT_EQ(std::abs(ex.front()), 0.0);                 // at rest on the point before the onset
    EXPECT_EQ(dx.front(), 0.0);
    EXPECT_EQ(dx.back(), kD_N[0]);
    EXPECT_EQ(dy.back(), kD_N[1]);
    // The controller holds the force: the command balances d at the end.
    EXPECT_NEAR(Column(s.log, "Fx_cmd").back(), -kD_N[0], 1e-5);
    // Only disturbed inputs get a channel, with the input's unit.
    for (std::size_t c = 0; c < s.log.names.size(); ++c) {
      if (s.log.names[c] == "d_Fx") {
        EXPECT_EQ(s.log.units[c], "N");
      }
    }
  }
}

TEST(DisturbanceLoopTest, StepRecoversAndPeakMatchesTheSecondOrderResponse) {
  // x axis: m e'' + Kd e' + Kp e = d for a step d; peak e = d/Kp (1 + exp(-zeta pi / sqrt(1 -
  // zeta^2))) when the step lasts past the first peak.
  HoldLoop h = MakeHold(ControlMode::kContinuous);
  DisturbanceSpec d;
  d.input = 0;
  d.shape = Shape::kStep;
  d.value = 30.0;
  d.start_s = 1.0;
  d.end_s = 5.0;
  h.options.disturbances = {d};
  h.options.window_start_s = 11.0;
  h.options.window_end_s = 12.0;
  const SimulationSummary s = h.Run();
  ASSERT_TRUE(s.IsUsable()) << s.message;
  const double m = 46.5;
  const double zeta = kKd_N_s_m[0] / (2.0 * std::sqrt(kKp_N_m[0] * m));
  const double peak =
      30.0 / kKp_N_m[0] * (1.0 + std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta)));
  EXPECT_NEAR(s.metrics[0].whole.max_abs, peak, 1e-5);  // grid 1 ms near a flat peak [m]
  EXPECT_LT(s.metrics[0].window.max_abs, 1e-6);         // recovered 6 s after the end [m]
  EXPECT_EQ(s.metrics[1].whole.max_abs, 0.0);           // y is untouched
}

TEST(DisturbanceLoopTest, ZeroDisturbanceIsBitIdenticalToNone) {
  PlantOptions po = DefaultPlantOptions("rt_robot");
  const auto plant = MakePlant("rt_robot", po);
  SlotineLiOptions c;
  c.model = "rt_robot";
  c.gains = Gains::FromKdLambda({300.0, 400.0 / 3.0}, {5.0, 5.0});
  c.gamma_inv = {3, 3, 3, 500, 500};
  c.a_hat0 = {0, 0, 0, 10, 0};
  const auto ctrl = MakeSlotineLi(c);
  const auto traj = RtRobotTrajectory(1.4);
  SimulationOptions o;
  o.duration_s = 1.4;
  o.initial_state = {0.25, 0, 0, 0, 0, 0};
  const SimulationSummary a = Simulate({plant.get(), {}, ctrl.get(), traj.get()}, o);
  DisturbanceSpec z;
  z.input = 1;  // the lagged input
  z.shape = Shape::kSine;
  z.amplitude = 0.0;
  o.disturbances = {z};
  const SimulationSummary b = Simulate({plant.get(), {}, ctrl.get(), traj.get()}, o);
  ASSERT_TRUE(a.IsUsable());
  EXPECT_EQ(a.final_state, b.final_state);
  EXPECT_EQ(a.final_estimates, b.final_estimates);
  ASSERT_EQ(b.log.names.size(), a.log.names.size() + 1);
  for (std::size_t k = 0; k < a.log.names.size(); ++k) {
    std::size_t kb = 0;
    while (b.log.names[kb] != a.log.names[k]) ++kb;
    EXPECT_EQ(a.log.columns[k], b.log.columns[kb]) << a.log.names[k];
  }
}

TEST(DisturbanceLoopTest, UnknownInputIndexIsRejected) {
  HoldLoop h = MakeHold(ControlMode::kSampled);
  DisturbanceSpec d;
  d.input = 2;
  h.options.disturbances = {d};
  EXPECT_TRUE(
      ThrowsInvalid([&] { h.Run(); }, {"disturbances[0].input = 2", "an input index in [0, 2)"}));
}

}  // namespace
}  // namespace adaptune
