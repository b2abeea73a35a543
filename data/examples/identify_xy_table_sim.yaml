# Synthesised identification data: the actual XY-table (5.1) under PD control on the (5.18)
# motion, sampled at 1 kHz, no force limit, encoder quantisation and position noise. Known
# parameters P1..P4 = 46.5 kg, 4.3 kg, 50 N, 15 N.
#   adaptune simulate data/examples/identify_xy_table_sim.yaml -o xy_table_log.csv
description: "Actual XY-table (5.1), PD 4 Hz, (5.18) x 3 cycles at 1 kHz, encoder quantisation and noise"
plant:
  model: xy_table
  parameters: {P1: 46.5, P2: 4.3}
  friction:
    x: {kind: coulomb, Fc: 50}
    y: {kind: coulomb, Fc: 15}
  sensors:
    x: {resolution: 1.0e-6, noise_std: 2.0e-6}
    y: {resolution: 1.0e-6, noise_std: 2.0e-6}
controller:
  type: pd
  model: mass_coulomb_2
  model_parameters: {P1: 46.5, P2: 4.3, P3: 50, P4: 15}
  gains: {omega0_rad_s: 25.132741228718345, beta: 0.7}
  friction_compensation: 0.0
trajectory: {type: xy_table_5_18, cycles: 3}
sampling: {mode: sampled, rate_hz: 1000}
integrator: {method: rk4, substeps: 10}
seed: 11
