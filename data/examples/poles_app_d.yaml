# Simulated flexible XY-table, thesis App. D (slotine-li.md §2): pole analysis at t = 0.125 s on
# the circle (4.12), 40/60 motor/end-effector weighting, Gamma^-1 (4.13). The table is reproduced
# with the plant Jacobian taken without Coulomb friction while the controller keeps its friction
# columns at 100 % (P3 = 0.4, P4 = 0.02):
#   adaptune poles data/examples/poles_app_d.yaml --at 0.125 --without-coulomb --mode pd
#   adaptune poles data/examples/poles_app_d.yaml --at 0.125 --without-coulomb --mode adaptation-off
#   adaptune poles data/examples/poles_app_d.yaml --at 0.125 --without-coulomb --mode adaptive
description: "App. D: flexible XY-table, circle (4.12), 40/60 weighting, Gamma^-1 (4.13), t = 0.125 s"
plant:
  model: xy_table_flexible          # (C.1): phi1 (x motor), phi2 (x slide behind spring k), phi3 (y)
  parameters: {m1: 3.8, m2: 3.8, me: 2.3, my: 8.5, J1: 5.0e-4, J3: 5.0e-5, k: 0.2}  # kg, kg m^2, N m/rad
  friction:                         # Coulomb W1, W2, W3 [N m]
    phi1: {kind: coulomb, Fc: 0.2}
    phi2: {kind: coulomb, Fc: 0.2}
    phi3: {kind: coulomb, Fc: 0.02}
controller:
  type: slotine_li
  model: mass_coulomb_2             # reduced model (4.1)/(D.1): a = (P1, P2, P3, P4)
  model_parameters: {P1: 2.34e-3, P2: 2.80e-4, P3: 0.40, P4: 0.02}   # kg m^2, kg m^2, N m, N m
  gains: {omega0_rad_s: 10, beta: 1}
  gamma_inv: [2.5e-7, 2.5e-8, 0.1, 0.01]  # (4.13)
  initial_estimates: {fraction: 1.0}      # 100 %
  motor_weight: 0.4
  end_effector_weight: 0.6
trajectory: {type: circle, center: [0.5, 0.5], radius: 0.25, period_s: 1.0}   # (4.12)
sampling: {mode: continuous}
