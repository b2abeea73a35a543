# RT-robot, thesis App. B (slotine-li.md §1): pole analysis at t = 0.27 s on (3.10), 5 parameters,
# Gamma^-1 = diag(3, 3, 3, 500, 500), gains from omega0 = 10 rad/s, beta = 1 designed at
# r0 = r_d(0.27) = 0.33407503 m (the App. B PD list is "PD on the design model (3.3) at r0 = r_d(t)").
#   adaptune poles data/examples/poles_app_b.yaml --at 0.27 --mode pd --design-model   # -10 x4
#   adaptune poles data/examples/poles_app_b.yaml --at 0.27 --mode adaptation-off \
#       --no-actuator-states                                        # -20, -5, -20, -5
#   adaptune poles data/examples/poles_app_b.yaml --at 0.27 --no-actuator-states  # adaptive
# --no-actuator-states: the consistent model (plant = controller model, no motor lag (3.12)).
description: "App. B: RT-robot, 5 parameters, Gamma^-1 = diag(3,3,3,500,500), t = 0.27 s"
plant:
  model: rt_robot
  parameters: {P1: 15, P2: 5, P3: 8.333333333333334}   # kg, kg m, kg m^2
  friction:
    r: {kind: coulomb_viscous, Fc: 20, Fv: 5}          # P4 [N], P5 [N s/m]
  actuators:
    M: {lag: true, omega_rad_s: 25, zeta: 0.7071067811865476}   # (3.12)
controller:
  type: slotine_li
  model: rt_robot
  model_parameters: {P1: 15, P2: 5, P3: 8.333333333333334, P4: 20, P5: 5}
  gains: {omega0_rad_s: 10, beta: 1, working_point: [0.3340750308787462]}   # r0 = r_d(0.27) [m]
  gamma_inv: [3, 3, 3, 500, 500]
  initial_estimates: {fraction: 1.0}                   # a* = 100 %
trajectory: {type: rt_robot_3_10, duration_s: 1.4}
sampling: {mode: continuous}
