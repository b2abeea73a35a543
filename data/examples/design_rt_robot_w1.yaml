# RT-robot, the benchmark W1 plant (Coulomb + viscous friction on r, 25 rad/s motor lag on M,
# 1 kHz sampling), Slotine-Li with gains from (omega0, beta) at r0 = 1/3 m ((3.3)-(3.7)) and
# Gamma^-1 = diag(g_m, g_m, g_m, g_f, g_f). Minimise the worst case of max|r~| + max|phi~| over
# {0 %, 70 % initial estimates, Coulomb estimate at 50 %} x {nominal plant, P1..P3 +20 %, -20 %},
# subject to every scenario staying stable and the frozen-time poles of the loop on the
# controller's own model (motor lag excluded, adaptation on, 100 % estimates: the App. B method)
# within |lambda| <= 25 rad/s at t = 0.1, 0.27, 0.5 and 0.8 s. x0 is the thesis's hand-tuned
# design omega0 = 10 rad/s, beta = 1, Gamma^-1 = diag(3, 3, 3, 500, 500).
description: "W1 RT-robot: Slotine-Li (omega0, beta, g_m, g_f), worst case over 6 scenarios"
base:
  config: w1_rt_sim.yaml
  set:
    controller.gains: {omega0_rad_s: 10, beta: 1, working_point: [0.3333333333333333]}
scenarios:
  product:
    - - {name: est0, set: {controller.initial_estimates: {fraction: 0.0, P4: 10}}}
      - {name: est70, set: {controller.initial_estimates: {fraction: 0.7, P4: 10}}}
    - - {name: nominal}
      - {name: plus20, scale: {plant.parameters.P1: 1.2, plant.parameters.P2: 1.2,
                               plant.parameters.P3: 1.2}}
      - {name: minus20, scale: {plant.parameters.P1: 0.8, plant.parameters.P2: 0.8,
                                plant.parameters.P3: 0.8}}
variables:
  - {name: omega0_rad_s, path: controller.gains.omega0_rad_s, lower: 4, upper: 25, x0: 10}
  - {name: beta, path: controller.gains.beta, lower: 0.3, upper: 3, x0: 1}
  - name: g_m                          # Gamma^-1 mass entries [kg^2 / J units of a_j]
    path: [controller.gamma_inv.0, controller.gamma_inv.1, controller.gamma_inv.2]
    lower: 0.01
    upper: 1.0e3
    x0: 3
    scale: log
  - name: g_f                          # Gamma^-1 friction entries
    path: [controller.gamma_inv.3, controller.gamma_inv.4]
    lower: 1
    upper: 1.0e5
    x0: 500
    scale: log
objective:
  aggregate: worst_case
  epigraph: true                       # min t s.t. each scenario's J_s <= t (smooth for cobyla)
  terms:
    - {output: r, metric: max_abs, scale: 1}     # [m]
    - {output: phi, metric: max_abs, scale: 1}   # [rad]
constraints:
  all_stable: true
  poles:
    - at_s: [0.1, 0.27, 0.5, 0.8]
      mode: adaptive
      include_actuator_states: false   # the controller's own model: no motor lag
      a_star_fraction: 1.0             # 100 % estimates
      max_abs_rad_s: 25
optimizer:
  algorithm: cobyla
  max_evaluations: 1600                # over all starts
  num_starts: 8
  seed: 1
  threads: 2
