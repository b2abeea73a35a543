# A smooth design problem for comparing optimisers: the RT-robot (3.1) under PD without friction,
# with the 25 rad/s motor lag (3.12) the controller does not know about, trajectory (3.10).
# Raising the bandwidth tracks better until the lag erodes the damping of the phi loop, so the
# RMS phi error has an interior minimum in (omega0, beta). No sign functions anywhere: the
# objective is smooth, which is what gradient-based Ipopt (finite differences) needs.
description: "RT-robot PD with motor lag, no friction: (omega0, beta) for the smallest RMS phi error"
base:
  config: rt_robot_ch3_case1_pd.yaml
  set:
    plant.friction: {r: {kind: none}}
    controller.friction_compensation: 0
    duration_s: 2.0
    divergence: {error_bound: 10}
variables:
  - {name: omega0_rad_s, path: controller.gains.omega0_rad_s, lower: 2, upper: 40, x0: 10}
  - {name: beta, path: controller.gains.beta, lower: 0.2, upper: 3, x0: 1}
objective:
  terms:
    - {output: phi, metric: rms, scale: 0.01}   # [rad]
constraints:
  all_stable: true
optimizer:
  algorithm: bobyqa
  max_evaluations: 200
  x_tol_rel: 1.0e-8
  f_tol_rel: 1.0e-12
  seed: 1
