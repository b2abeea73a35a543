# Simulated flexible XY-table, thesis ch. 4 (slotine-li.md §2): §4.3 PD, motor-only feedback, omega0 = 10 rad/s, trajectory (4.8)
description: "§4.3 PD, motor-only feedback, omega0 = 10 rad/s, trajectory (4.8)"
plant:
  model: xy_table_flexible          # (C.1): phi1 (x motor), phi2 (x slide behind spring k), phi3 (y)
  parameters: {m1: 3.8, m2: 3.8, me: 2.3, my: 8.5, J1: 5.0e-4, J3: 5.0e-5, k: 0.2}  # kg, kg m^2, N m/rad
  friction:                         # Coulomb W1, W2, W3 [N m]
    phi1: {kind: coulomb, Fc: 0.2}
    phi2: {kind: coulomb, Fc: 0.2}
    phi3: {kind: coulomb, Fc: 0.02}
controller:
  type: pd
  model: mass_coulomb_2             # reduced model (4.1)/(D.1): a = (P1, P2, P3, P4)
  model_parameters: {P1: 2.34e-3, P2: 2.80e-4, P3: 0.40, P4: 0.02}   # kg m^2, kg m^2, N m, N m
  gains: {omega0_rad_s: 10, beta: 1}      # (4.7): Kp = omega0^2 P, Kd = 2 beta omega0 P
  motor_weight: 1.0                       # (4.10): feedback from phi1 only
  end_effector_weight: 0.0
trajectory: {type: xy_table_4_8, duration_s: 1.5}
sampling: {mode: continuous}
integrator: {method: rk4, step_s: 1.0e-4}
