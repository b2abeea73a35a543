# PD for the actual XY-table (5.1) on the (5.18) motion at 125 Hz (xy_table_5_18_pd.yaml), the
# design step of data/examples/pipeline_xy_table.yaml. The PD law scales its gains with the
# controller model's masses (Kp = omega0^2 P_m, Kd = 2 beta omega0 P_m, (5.6)) and compensates
# the fraction `friction_compensation` of its Coulomb estimates, so the pipeline replaces
# controller.model_parameters with the fitted P1..P4 before the search. Choose one omega0 for
# both axes, per-axis beta and the friction compensation for the smallest mean |e| of x and y
# over the third cycle; the plant may carry 20 % more moving mass than identified. Bandwidth
# within the thesis's chattering limit, 5 Hz at 125 Hz sampling (the bound on omega0 and the
# pole constraint), damping >= 0.5 on the design model. A small budget (60 evaluations, under a
# second).
#   adaptune design data/examples/design_pipeline_xy_table.yaml -o controller.yaml
description: "XY-table PD on the fitted model: omega0, beta per axis, friction compensation"
base:
  config: xy_table_5_18_pd.yaml
  set:
    controller.gains: {omega0_rad_s: 25.132741228718345, beta: [0.7, 0.7]}
scenarios:
  - {name: identified}
  - {name: payload_20pct, scale: {plant.parameters.P1: 1.2, plant.parameters.P2: 1.2}}
variables:
  - {name: omega0_rad_s, path: controller.gains.omega0_rad_s, lower: 6.283185307179586,
     upper: 31.41592653589793}
  - {name: beta_x, path: controller.gains.beta.0, lower: 0.5, upper: 2.0}
  - {name: beta_y, path: controller.gains.beta.1, lower: 0.5, upper: 2.0}
  - {name: friction_compensation, path: controller.friction_compensation, lower: 0.0,
     upper: 1.0}
objective:
  window_s: [8, 12]                    # the third cycle
  terms:
    - {output: x, metric: mean_abs, over: window, scale: 1.0e-3}   # [m]: in mm
    - {output: y, metric: mean_abs, over: window, scale: 1.0e-3}
  aggregate: worst_case
constraints:
  all_stable: true
  poles:
    - {at_s: [0.01], mode: pd, design_model_plant: true, max_abs_rad_s: 31.41592653589793,
       min_damping: 0.5}
optimizer:
  algorithm: sbplx
  max_evaluations: 60
  seed: 1
