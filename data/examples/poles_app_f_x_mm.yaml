# poles_app_f_x.yaml stated in the thesis's App. F units: lengths in mm, masses in kg, time in s,
# hence forces in mN (kg mm/s^2). The (F.2)/App. F adaptation values are entered as printed:
# Gamma11 = 1e-3 and Gamma33 = 1e3 (mm units); the reader converts to SI at the boundary
# (Gamma11 x 1e6, Gamma33 x 1), so the poles equal those of poles_app_f_x.yaml:
#   adaptune poles data/examples/poles_app_f_x_mm.yaml --at 0.01 --mode adaptive
#   -> -17.95, -33.11, -2.07, 0 (x) and -17.95, -35.19, 0, 0 (y), thesis App. F
# Reports and logs stay in SI.
description: "App. F x axis in mm/mN units: Gamma11 = 1e-3, Gamma33 = 1e3 as printed"
units: {length: mm, force: mN}
plant:
  model: xy_table
  parameters: {P1: 46.5, P2: 4.3}     # kg
  friction:
    x: {kind: coulomb, Fc: 5.0e4}     # P3 = 50 N = 5e4 mN
    y: {kind: coulomb, Fc: 1.5e4}     # P4 = 15 N
controller:
  type: slotine_li
  model: mass_coulomb_2
  model_parameters: {P1: 46.5, P2: 4.3, P3: 5.0e4, P4: 1.5e4}   # kg, kg, mN, mN
  gains: {omega0_rad_s: 25.132741228718345, beta: 0.7}
  gamma_inv: [1.0e-3, 0, 1.0e3, 0]   # thesis mm units
  initial_estimates: {fraction: 1.0}
trajectory: {type: xy_table_5_18, cycles: 1}   # fixed units (m), the thesis trajectory
sampling: {mode: continuous}
