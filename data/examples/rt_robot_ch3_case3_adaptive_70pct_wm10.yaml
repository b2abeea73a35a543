# RT-robot, thesis ch. 3 (slotine-li.md §1) case 3: Slotine-Li from 70 % estimates, Coulomb 50 %; motor lag omega_m = 10 rad/s.
description: "RT-robot ch. 3 case 3: Slotine-Li from 70 % estimates, Coulomb 50 %, omega_m = 10 rad/s"
plant:
  model: rt_robot
  parameters: {P1: 15, P2: 5, P3: 8.333333333333334}   # kg, kg m, kg m^2
  friction:
    r: {kind: coulomb_viscous, Fc: 20, Fv: 5}          # P4 [N], P5 [N s/m]
  actuators:
    M: {lag: true, omega_rad_s: 10, zeta: 0.7071067811865476}   # (3.12), beta_m = sqrt(2)/2
controller:
  type: slotine_li
  model: rt_robot
  model_parameters: {P1: 15, P2: 5, P3: 8.333333333333334, P4: 20, P5: 5}
  gains: {omega0_rad_s: 10, beta: 1, working_point: [0.3333333333333333]}
  gamma_inv: [3, 3, 3, 500, 500]
  initial_estimates: {fraction: 0.7, P4: 10}   # 70 % of the model, Coulomb at 50 %
trajectory: {type: rt_robot_3_10, duration_s: 3.0}     # (3.10): 1 s motion, then hold; starts at rest at (0.25 m, 0)
sampling: {mode: sampled, period_s: 0.001}             # 1 kHz, zero-order hold
integrator: {method: rk4, substeps: 10}
duration_s: 3.0        # 1 s motion + 2 s hold: an unstable loop shows itself in the hold
# Loss of tracking: a tracking error above 0.5 m (r) or 0.5 rad (phi) reports the loop unstable
# (exit 1). A stable loop stays below 0.2 here; with omega_m = 10 rad/s PD falls into a 1.3 rad
# limit cycle and the adaptive loops blow up.
divergence: {error_bound: 0.5}
