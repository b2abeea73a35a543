# Actual XY-table, thesis ch. 5 (slotine-li.md §3): Slotine-Li at 4 Hz, beta = 0.7 with the
# App. F adaptation values, from 0 % estimates; estimates carry over between the three cycles.
# Gamma^-1 (F.2) is printed for mm / mN units; in SI the mass entries scale by 1e6 and the friction
# entries are unchanged: (1e-3, 1e-4, 1e3, 1e2) [mm] -> (1e3, 1e2, 1e3, 1e2) [SI]. (F.2) prints
# Gamma44 = 1e4, a misprint for the analysed 1e2.
description: "XY-table (5.1) Slotine-Li 4 Hz / beta 0.7 / (F.2), from 0 %, (5.18) x 3, 125 Hz"
plant:
  model: xy_table
  parameters: {P1: 46.5, P2: 4.3}     # kg
  friction:
    x: {kind: coulomb, Fc: 50}        # N
    y: {kind: coulomb, Fc: 15}        # N
  actuators:
    Fx: {saturation: 180}             # N
    Fy: {saturation: 180}
controller:
  type: slotine_li
  model: mass_coulomb_2
  model_parameters: {P1: 46.5, P2: 4.3, P3: 50, P4: 15}
  gains: {omega0_rad_s: 25.132741228718345, beta: 0.7}
  gamma_inv: [1.0e3, 1.0e2, 1.0e3, 1.0e2]   # SI: kg^2/m^2... see header comment
  initial_estimates: {fraction: 0.0}
trajectory: {type: xy_table_5_18, cycles: 3}
sampling: {mode: sampled, rate_hz: 125}
integrator: {method: rk4, substeps: 10}
metrics: {window_s: [8, 12]}
