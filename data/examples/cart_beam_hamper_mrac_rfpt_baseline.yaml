# The non-adaptive baseline of cart_beam_hamper_mrac_rfpt.yaml: the same plant, friction,
# disturbance, reference model, kinematic block and spline trajectory, with the deformation off
# (Q = Q_Des = M_ref qdd_Des + h_ref).
description: "cart-beam-hamper, friction + disturbance, non-adaptive baseline of the novel MRAC (Q = Q_Des), spline path"
plant:
  model: cart_beam_hamper
  parameters: {m_c: 30, m_b: 10, L_b: 2, m_h: 20, L_h: 1, g: 9.81}   # kg, kg, m, kg, m, m/s^2
  # friction: per-axis LuGre defaults of rfpt.md §5.5 (sigma0, sigma1, mu, F_C, F_S, v_s)
controller:
  type: rfpt_mrac
  model: cart_beam_hamper                # the reference model: every mass x0.8
  # I1, mhLbLh, mhLh2 [kg m^2], aLb, mhLh [kg m], gaLb, gmhLh [N m], Mtot [kg]
  model_parameters: {I1: 90.66666666666667, mhLbLh: 32, mhLh2: 16, aLb: 40, mhLh: 16,
                     gaLb: 392.4, gmhLh: 156.96, Mtot: 48}
  kinematic: {type: third_order_pid, Lambda: 10}       # 1/s
  deformation: none                      # the non-adaptive baseline: Q = Q_Des
  output: direct                         # Q = Q_Def
  K: -2.0e4                              # N m (N on Q3)
  B: 1
  A: 1.0e-5                              # 1/(N m) (1/N on Q3)
  report_after_s: 2.0                    # dQ_max over t >= 2 s, as the metrics window
trajectory:
  type: csv                              # natural cubic spline through the knots
  file: cart_beam_hamper_spline_knots.csv
  axes: [q1, q2, q3]                     # rad, rad, m
duration_s: 10.0
sampling: {mode: sampled, period_s: 0.001}
integrator: {method: rk4, substeps: 2}
metrics: {window_s: [2.0, 10.0]}         # after the start-up transient
disturbances:                            # [N m on Q1, Q2; N on Q3]
  - {input: Q1, shape: sine, amplitude_N_m: 30, frequency_hz: 0.3183098861837907}
  - {input: Q1, shape: sine, amplitude_N_m: 20, frequency_hz: 0.7957747154594768, phase_rad: 1.5707963267948966}
  - {input: Q2, shape: sine, amplitude_N_m: 30, frequency_hz: 0.3183098861837907}
  - {input: Q2, shape: sine, amplitude_N_m: 20, frequency_hz: 0.7957747154594768, phase_rad: 1.5707963267948966}
  - {input: Q3, shape: sine, amplitude_N: 30, frequency_hz: 0.3183098861837907}
  - {input: Q3, shape: sine, amplitude_N: 20, frequency_hz: 0.7957747154594768, phase_rad: 1.5707963267948966}
