// Benchmark problems built in code (shared spec benchmarks.md): W1 'rt-sim' and the flexible
// XY-table circle. Shared by adaptune-bench and the Google Benchmark suite.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "models/slotine_li.h"
#include "models/plant.h"
#include "models/simulator.h"
#include "models/trajectory.h"

namespace adaptune::bench {

// W1: RT-robot (3.1) with Coulomb + viscous friction on r (P4 = 20 N, P5 = 5 N s/m) and the
// 25 rad/s, zeta = sqrt(2)/2 motor lag on M (the rt_robot defaults), Slotine-Li on the rt_robot
// regressor, Kd = diag(300, 400/3), Lambda = diag(5, 5), Gamma^-1 = diag(3, 3, 3, 500, 500),
// a_hat0 = (0, 0, 0, 10, 0); trajectory (3.10) over 1.4 s; sampled at 1 kHz, 10 RK4 substeps.
struct W1Problem {
  std::unique_ptr<Plant> plant;
  std::unique_ptr<Controller> adaptive;
  std::unique_ptr<Controller> pd;  // same gains and a_hat0, adaptation off
  std::unique_ptr<Trajectory> trajectory;
  SimulationOptions options;

  W1Problem() {
    plant = MakePlant("rt_robot", {});
    SlotineLiOptions c;
    c.model = "rt_robot";
    c.gains = Gains::FromKdLambda({300.0, 400.0 / 3.0}, {5.0, 5.0});
    c.gamma_inv = {3.0, 3.0, 3.0, 500.0, 500.0};
    c.a_hat0 = {0.0, 0.0, 0.0, 10.0, 0.0};
    c.adapt = true;
    adaptive = MakeSlotineLi(c);
    c.adapt = false;
    pd = MakeSlotineLi(c);
    trajectory = RtRobotTrajectory(1.4);
    options.mode = ControlMode::kSampled;
    options.sample_period_s = 1e-3;
    options.substeps = 10;
    options.integrator = IntegratorKind::kRk4;
    options.duration_s = 1.4;
    options.error_bound = 1e3;
    options.initial_state = {0.25, 0.0, 0.0, 0.0, 0.0, 0.0};
  }
  SimulationProblem Problem(bool adapt) const {
    return {plant.get(), {}, adapt ? adaptive.get() : pd.get(), trajectory.get()};
  }
  SimulationSummary RunAdaptive() const { return Simulate(Problem(true), options); }
  SimulationSummary RunPd() const { return Simulate(Problem(false), options); }
};

// Flexible XY-table (C.1) with its default Coulomb friction, Slotine-Li on mass_coulomb_2 from
// a_hat0 = (2.34e-3, 2.80e-4, 0.40, 0.02), gains from omega0 = 10 rad/s, beta = 1 on the design
// inertias (2.34e-3, 2.80e-4), Gamma^-1 = diag(2.5e-7, 2.5e-8, 0.1, 0.01); circle (4.12);
// continuous mode, RK4 with h = 1e-4 s over 1 s; feedback 0.4 motor + 0.6 end effector.
struct FlexibleXyCircleProblem {
  std::unique_ptr<Plant> plant;
  std::unique_ptr<Controller> controller;
  std::unique_ptr<Trajectory> trajectory;
  SimulationOptions options;

  FlexibleXyCircleProblem() {
    plant = MakePlant("xy_table_flexible", {});
    SlotineLiOptions c;
    c.model = "mass_coulomb_2";
    c.gains = Gains::FromBandwidth({10.0, 10.0}, {1.0, 1.0}, {2.34e-3, 2.80e-4});
    c.gamma_inv = {2.5e-7, 2.5e-8, 0.1, 0.01};
    c.a_hat0 = {2.34e-3, 2.80e-4, 0.40, 0.02};
    controller = MakeSlotineLi(c);
    trajectory = XyTable412Trajectory();
    options.mode = ControlMode::kContinuous;
    options.integrator = IntegratorKind::kRk4;
    options.step_s = 1e-4;
    options.duration_s = 1.0;
    options.feedback.motor_weight = 0.4;
    options.feedback.end_effector_weight = 0.6;
  }
  SimulationSummary Run() const {
    return Simulate({plant.get(), {}, controller.get(), trajectory.get()}, options);
  }
};

}  // namespace adaptune::bench
