# Actual XY-table, thesis App. F (slotine-li.md §3): pole analysis of the y axis at t = 0.01 s on
# (5.18). Run:  adaptune poles data/examples/poles_app_f_y.yaml --at 0.01 --mode adaptive
# SI units (thesis: mm): Gamma22 = 1e-4 [mm] -> 1e2 [SI] (mass entries x 1e6), Gamma44 = 1e2
# (friction x 1); expected y poles -17.95, -32.93, -2.25, 0 (row "Y Gamma22 = 1e-4, Gamma44 =
# 1e2"), plus the x axis with Gamma = 0: -17.95, -35.19, 0, 0.
description: "App. F y axis: PD 4 Hz / beta 0.7 design, Gamma22 = 1e-4 mm-units, Gamma44 = 1e2"
plant:
  model: xy_table
  parameters: {P1: 46.5, P2: 4.3}     # kg
  friction:
    x: {kind: coulomb, Fc: 50}        # P3 [N]
    y: {kind: coulomb, Fc: 15}        # P4 [N]
controller:
  type: slotine_li
  model: mass_coulomb_2
  model_parameters: {P1: 46.5, P2: 4.3, P3: 50, P4: 15}   # kg, kg, N, N
  gains: {omega0_rad_s: 25.132741228718345, beta: 0.7}
  gamma_inv: [0, 1.0e2, 0, 1.0e2]     # SI: (0, 1e-4 mm-units x 1e6, 0, 1e2)
  initial_estimates: {fraction: 1.0}
trajectory: {type: xy_table_5_18, cycles: 1}
sampling: {mode: continuous}
