# Actual XY-table, thesis App. F (slotine-li.md §3): pole analysis of the x axis at t = 0.01 s on
# (5.18). Run:  adaptune poles data/examples/poles_app_f_x.yaml --at 0.01 --mode adaptive
# (also --mode pd and --mode adaptation-off). SI units: the thesis prints mm, so the mass
# adaptation values are x 1e6 (Gamma11 = 1e-3 [mm] -> 1e3 [SI]) and the friction ones x 1; the
# poles are unit-invariant: -17.95, -33.11, -2.07, 0 (row "X Gamma11 = 1e-3, Gamma33 = 1e3"). The
# y axis has Gamma = 0 here and contributes its adaptation-off poles -17.95, -35.19, 0, 0.
description: "App. F x axis: PD 4 Hz / beta 0.7 design, Gamma11 = 1e-3 mm-units, Gamma33 = 1e3"
plant:
  model: xy_table                     # per axis P_m x'' = F - P_f sign(x')
  parameters: {P1: 46.5, P2: 4.3}     # kg
  friction:
    x: {kind: coulomb, Fc: 50}        # P3 [N]
    y: {kind: coulomb, Fc: 15}        # P4 [N]
controller:
  type: slotine_li
  model: mass_coulomb_2               # (F.1): a = (P1, P2, P3, P4)
  model_parameters: {P1: 46.5, P2: 4.3, P3: 50, P4: 15}   # kg, kg, N, N
  gains: {omega0_rad_s: 25.132741228718345, beta: 0.7}   # (5.6): omega0 = 4 * 2 pi
  gamma_inv: [1.0e3, 0, 1.0e3, 0]     # SI: (1e-3 mm-units x 1e6, 0, 1e3, 0)
  initial_estimates: {fraction: 1.0}  # 100 %
trajectory: {type: xy_table_5_18, cycles: 1}   # x_d = y_d = 0.8 - 0.15 cos(pi t) m
sampling: {mode: continuous}
