# Cart-beam-hamper (rfpt.md §5.2, A.7.1; the spec's placeholder model [A]) under the novel
# RFPT-based MRAC (rfpt.md §4), per component Q_Def(n) = (Q_Def(n-1) + K)[1 + B tanh(A (Q_Recalc(n-1)
# - Q_Des(n)))] - K, exerted directly, with LuGre friction (rfpt.md §5.5) and the disturbance
# 30 sin 2t + 20 cos 5t [N m on Q1, Q2; N on Q3] unknown to the controller. The reference model:
# the placeholder model with every mass x0.8. K = -2e4 [N m or N], B = 1, A = 1e-5 [1/(N m) or
# 1/N] are chosen here [A] (the source gives none for this run; |K| >> |Q| ~ 600 N m). The nominal
# trajectory is a third-order (natural cubic) spline through the knots of
# cart_beam_hamper_spline_knots.csv (every 1 s: the beam about the horizontal, the hamper about
# its hanging pose q1 + q2 = -pi/2, the cart back and forth). The non-adaptive baseline:
# cart_beam_hamper_mrac_rfpt_baseline.yaml (Q = Q_Des).
description: "cart-beam-hamper, friction + disturbance, novel RFPT MRAC (K = -2e4, B = 1, A = 1e-5), spline path"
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
  deformation: rfpt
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
