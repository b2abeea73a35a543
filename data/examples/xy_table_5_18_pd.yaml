# Actual XY-table, thesis ch. 5 (slotine-li.md §3): PD at 4 Hz, beta = 0.7, circle-like motion
# (5.18) repeated over three 4-s cycles, sampled at 125 Hz, force limited to 180 N in software.
# SI units: the thesis prints positions in mm.
description: "XY-table (5.1) PD 4 Hz / beta 0.7, (5.18) x 3 cycles, 125 Hz"
plant:
  model: xy_table                     # per axis P_m x'' = F - P_f sign(x')
  parameters: {P1: 46.5, P2: 4.3}     # kg
  friction:
    x: {kind: coulomb, Fc: 50}        # P3 [N]
    y: {kind: coulomb, Fc: 15}        # P4 [N]
  actuators:
    Fx: {saturation: 180}             # N
    Fy: {saturation: 180}
controller:
  type: pd
  model: mass_coulomb_2               # (F.1): a = (P1, P2, P3, P4)
  model_parameters: {P1: 46.5, P2: 4.3, P3: 50, P4: 15}   # kg, kg, N, N
  gains: {omega0_rad_s: 25.132741228718345, beta: 0.7}   # (5.6): omega0 = 4 * 2 pi
  friction_compensation: 0.0
trajectory: {type: xy_table_5_18, cycles: 3}   # x_d = y_d = 0.8 - 0.15 cos(pi t) m
sampling: {mode: sampled, rate_hz: 125}
integrator: {method: rk4, substeps: 10}
metrics: {window_s: [8, 12]}          # the third cycle
