# Actual XY-table, thesis ch. 5 (slotine-li.md §3): the design of xy_table_5_18_adaptive.yaml
# (Slotine-Li 4 Hz, beta = 0.7, (F.2) adaptation, from 0 %, 125 Hz) with encoder quantisation and
# the one-step-ahead Kalman observer of §5.3 / App. E in the loop: its position/velocity
# estimates x(k|k-1) replace the encoder position and the differenced velocity.
# Observer inputs: the App. E values converted from the printed mm/mN to SI (Q: mN^2 -> N^2 is
# x 1e-6, R: mm^2 -> m^2 is x 1e-6); the gains K equal the App. E gains of
# `adaptune observer data/examples/observer_app_e.yaml` (K is unit-free / 1/s).
# The model input is the command minus P_f sign(v) (thesis observer), P_f = the controller's
# Coulomb levels P3, P4.
# The encoder resolution (5 um) is an assumption, not a thesis value.
# Compare with differencing:  adaptune simulate THIS.yaml --set observer=
description: "XY-table (5.1) adaptive, (5.18) x 3, 125 Hz, 5 um encoders, App. E observer in the loop"
plant:
  model: xy_table
  parameters: {P1: 46.5, P2: 4.3}     # kg
  friction:
    x: {kind: coulomb, Fc: 50}        # N
    y: {kind: coulomb, Fc: 15}        # N
  actuators:
    Fx: {saturation: 180}             # N
    Fy: {saturation: 180}
  sensors:
    x: {resolution: 5.0e-6}           # m per encoder count
    y: {resolution: 5.0e-6}
controller:
  type: slotine_li
  model: mass_coulomb_2
  model_parameters: {P1: 46.5, P2: 4.3, P3: 50, P4: 15}
  gains: {omega0_rad_s: 25.132741228718345, beta: 0.7}
  gamma_inv: [1.0e3, 1.0e2, 1.0e3, 1.0e2]   # SI, see xy_table_5_18_adaptive.yaml
  initial_estimates: {fraction: 0.0}
trajectory: {type: xy_table_5_18, cycles: 3}
sampling: {mode: sampled, rate_hz: 125, velocity: difference}   # difference: when observer is off
integrator: {method: rk4, substeps: 10}
metrics: {window_s: [8, 12]}
observer:
  type: kalman_one_step
  estimate: predicted                 # x(k|k-1), the thesis's one-step-ahead observer
  axes:
    # mass_kg defaults to the controller's design mass (P1, P2)
    x: {Q: 300, R: 3.5e-12, coulomb_N: 50}   # N^2, m^2, N
    y: {Q: 13, R: 8.4e-11, coulomb_N: 15}
