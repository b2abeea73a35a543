# Actual XY-table, thesis ch. 5 (slotine-li.md §3), as on the rig: Slotine-Li from 0 %, (5.18)
# over three 4-s cycles at 125 Hz, 5 um encoders, and the one-step-ahead Kalman observer of
# §5.3 / App. E in the loop (its x(k|k-1) estimates replace the encoder position and velocity;
# base xy_table_5_18_adaptive_observer.yaml). Every evaluation designs the observer as `simulate`
# does (once: the observer section does not depend on the variables).
# Choose per-axis (omega0, beta) and the four Gamma^-1 entries to minimise the mean absolute x and
# y errors over the third cycle (8-12 s), within the thesis's chattering limit: PD bandwidth
# omega0 <= 5 Hz = 31.4159 rad/s (the bounds). x0 is the thesis's design: 4 Hz, beta = 0.7,
# Gamma^-1 (F.2) in SI, so the baseline is that design with the same observer and encoders.
description: "XY-table (5.18) x 3 with encoders and the App. E observer: gains and Gamma^-1"
base:
  config: xy_table_5_18_adaptive_observer.yaml
  set:
    controller.gains: {omega0_rad_s: [25.132741228718345, 25.132741228718345], beta: [0.7, 0.7]}
variables:
  - {name: omega0_x_rad_s, path: controller.gains.omega0_rad_s.0, lower: 6.283185307179586,
     upper: 31.41592653589793, x0: 25.132741228718345}
  - {name: omega0_y_rad_s, path: controller.gains.omega0_rad_s.1, lower: 6.283185307179586,
     upper: 31.41592653589793, x0: 25.132741228718345}
  - {name: beta_x, path: controller.gains.beta.0, lower: 0.3, upper: 2.0, x0: 0.7}
  - {name: beta_y, path: controller.gains.beta.1, lower: 0.3, upper: 2.0, x0: 0.7}
  - {name: gamma_P1, path: controller.gamma_inv.0, lower: 1, upper: 1.0e6, x0: 1.0e3, scale: log}
  - {name: gamma_P2, path: controller.gamma_inv.1, lower: 0.1, upper: 1.0e5, x0: 1.0e2, scale: log}
  - {name: gamma_P3, path: controller.gamma_inv.2, lower: 1, upper: 1.0e6, x0: 1.0e3, scale: log}
  - {name: gamma_P4, path: controller.gamma_inv.3, lower: 0.1, upper: 1.0e5, x0: 1.0e2, scale: log}
objective:
  window_s: [8, 12]                    # the third cycle
  terms:
    - {output: x, metric: mean_abs, over: window, scale: 1.0e-3}   # [m]: in mm
    - {output: y, metric: mean_abs, over: window, scale: 1.0e-3}
constraints:
  all_stable: true
  poles:                               # PD on the design model (5.6) at the start of the motion:
    - at_s: [0.01]                     # the bandwidth limit again, and a damping floor
      mode: pd
      design_model_plant: true
      max_abs_rad_s: 31.41592653589793 # 5 Hz
      min_damping: 0.5
optimizer:
  algorithm: sbplx
  max_evaluations: 400
  seed: 1
