# Omni-wheel AGV, component-wise SISO RFPT (rfpt.md §5.1, A.6.2; agv_rfpt_adaptive.yaml): choose
# Kctrl and Actrl to minimise the sum of the max x, y and q3 tracking errors after the start-up
# transient (5-20 s), with the estimated contraction factor |G'_est| <= 0.5 over the first
# second (the start-up, where the residual is large compared with the fixed point's drift; see
# docs/design.md, "RFPT and MRAC bases"). Without the margin the optimum sits next to the
# product A K where the iteration starts to oscillate and the tracking collapses. x0 is the
# source's design: K = -4000, B = 1, A = 1e-4 (|G'_est| = 0.77: it does not meet the margin).
# B stays +1 (the sign rule sign(B K) = -1 then needs K < 0 over the whole range). Only the
# product A K matters while |r| << |K| (G' = 1 + A B (r + K) f'), so the optimiser's K and A are
# one of many equivalent pairs; the product is the design.
description: "AGV RFPT: Kctrl and Actrl for the max x, y, q3 error over 5-20 s"
base: agv_rfpt_adaptive.yaml
variables:
  - {name: K, path: controller.K, lower: -20000, upper: -1000, x0: -4000}   # [m/s^2, rad/s^2]
  - {name: A, path: controller.A, lower: 1.0e-5, upper: 1.0e-3, x0: 1.0e-4, scale: log}  # [s^2/m]
objective:
  window_s: [5, 20]                    # after the transient
  terms:
    - {output: x, metric: max_abs, over: window, scale: 1.0e-3}    # [m]: in mm
    - {output: y, metric: max_abs, over: window, scale: 1.0e-3}    # [m]: in mm
    - {output: q3, metric: max_abs, over: window, scale: 1.0e-3}   # [rad]: in mrad
constraints:
  all_stable: true
  contraction: {max_abs: 0.5, window_s: [0, 1]}
optimizer:
  algorithm: cobyla
  max_evaluations: 60
  seed: 1
