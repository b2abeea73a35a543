# Synthesised output-error data: the flexible XY-table (slotine-li.md §2, (C.1)) on the §4.5 circle
# (4.12) under the PD controller with 40/60 feedback weighting, sampled at 1 kHz (zero-order hold),
# with quantised (2 pi/4096 rad) noisy (5e-4 rad) encoders. Known spring stiffness k = 0.2 N m/rad.
#   adaptune simulate data/examples/identify_xy_flex_sim.yaml -o xy_flex_log.csv
# then identify_xy_flex_oe.yaml recovers k from the logged commands and encoder angles.
description: "Flexible XY-table, §4.5 circle, PD 40/60, 1 kHz, encoder quantisation and noise (k = 0.2 N m/rad)"
plant:
  model: xy_table_flexible          # phi1 (x motor), phi2 (x slide behind spring k), phi3 (y) [rad]
  parameters: {m1: 3.8, m2: 3.8, me: 2.3, my: 8.5, J1: 5.0e-4, J3: 5.0e-5, k: 0.2}  # kg, kg m^2, N m/rad
  friction:                         # Coulomb W1, W2, W3 [N m]
    phi1: {kind: coulomb, Fc: 0.2}
    phi2: {kind: coulomb, Fc: 0.2}
    phi3: {kind: coulomb, Fc: 0.02}
  sensors:                          # 1024-line encoders x4 [rad], Gaussian noise [rad]
    phi1: {resolution: 0.0015339807878856412, noise_std: 5.0e-4}
    phi2: {resolution: 0.0015339807878856412, noise_std: 5.0e-4}
    phi3: {resolution: 0.0015339807878856412, noise_std: 5.0e-4}
controller:
  type: pd
  model: mass_coulomb_2             # reduced model (4.1)/(D.1)
  model_parameters: {P1: 2.34e-3, P2: 2.80e-4, P3: 0.40, P4: 0.02}   # kg m^2, kg m^2, N m, N m
  gains: {omega0_rad_s: 10, beta: 1}
  motor_weight: 0.4
  end_effector_weight: 0.6
trajectory: {type: circle, center: [0.5, 0.5], radius: 0.25, period_s: 1.0}   # (4.12)
duration_s: 3.0
sampling: {mode: sampled, period_s: 0.001}   # 1 kHz, zero-order hold
integrator: {method: rk4, substeps: 10}
seed: 3
