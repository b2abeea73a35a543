// The schema of a `simulate` config file (data/config_schema.h): every section and field that
// ParseSimulationConfig reads, with type, unit, default, range and doc. Design problems embed it
// (their `base:`), so the sections are exposed one by one too.
#pragma once

#include "data/config_schema.h"

namespace adaptune {

struct SimulateSchema {
  schema::Section root, plant, plant_chain, base_parameters, friction, actuator, sensor;
  schema::Section controller, slotine_li, pd, gains, initial_estimates;
  schema::Section rfpt_common, rfpt, rfpt_underactuated, rfpt_mimo, rfpt_mrac, mrac_lyapunov;
  schema::Section kinematic, kinematic_third_order, kinematic_pid, tuning, safe_region, grid,
      reduction;
  schema::Section trajectory, traj_duration, traj_fixed, traj_circle, traj_sine, sine_axis,
      traj_quintic, traj_constant, traj_piecewise, traj_table, traj_fourier;
  schema::Section sampling, integrator, divergence, metrics, log, units;
  schema::Section observer, observer_axis, disturbance, disturbance_constant, disturbance_step,
      disturbance_sine, disturbance_pulse;
  SimulateSchema();
};

const SimulateSchema& SimulateConfigSchema();

}  // namespace adaptune
