# Cart-beam-hamper (rfpt.md §5.2, A.6.3; the spec's placeholder model [A]: m_c = 30 kg, beam
# m_b = 10 kg, L_b = 2 m, hamper m_h = 20 kg on L_h = 1 m) with per-axis LuGre friction (rfpt.md
# §5.5) and the external disturbance 30 sin 2t + 20 cos 5t [N m on Q1, Q2; N on Q3], both unknown
# to the controller: component-wise SISO RFPT on (q1'', q2'', q3'') with the source's
# Kctrl = -32000, Bctrl = 1, Actrl = 2e-6 and the third-order PID kinematic block, Lambda = 10/s.
# The controller's model: every mass x0.8 (lengths and g exact). The beam swings about the
# horizontal, the hamper about its hanging pose (q1 + q2 = -pi/2), the cart back and forth.
# The non-adaptive baseline: cart_beam_hamper_rfpt_baseline.yaml (deformation off).
description: "cart-beam-hamper, LuGre friction + disturbance, SISO RFPT (K = -32000, B = 1, A = 2e-6)"
plant:
  model: cart_beam_hamper
  parameters: {m_c: 30, m_b: 10, L_b: 2, m_h: 20, L_h: 1, g: 9.81}   # kg, kg, m, kg, m, m/s^2
  # friction: per-axis LuGre defaults of rfpt.md §5.5 (sigma0, sigma1, mu, F_C, F_S, v_s)
controller:
  type: rfpt
  model: cart_beam_hamper                # the placeholder model with every mass x0.8:
  # I1, mhLbLh, mhLh2 [kg m^2], aLb, mhLh [kg m], gaLb, gmhLh [N m], Mtot [kg]
  model_parameters: {I1: 90.66666666666667, mhLbLh: 32, mhLh2: 16, aLb: 40, mhLh: 16,
                     gaLb: 392.4, gmhLh: 156.96, Mtot: 48}
  kinematic: {type: third_order_pid, Lambda: 10}       # 1/s
  deformation: siso
  K: -32000                              # rad/s^2 (m/s^2 on q3)
  B: 1
  A: 2.0e-6                              # s^2/rad (s^2/m on q3)
trajectory:
  type: sine          # q1 = 0.5 sin 1.2t, q2 = -pi/2 + 0.4 sin 1.8t rad, q3 = 0.5 sin 0.9t m
  axes:
    - {offset: 0, amplitude: 0.5, frequency_hz: 0.1909859317102744}
    - {offset: -1.5707963267948966, amplitude: 0.4, frequency_hz: 0.2864788975654116}
    - {offset: 0, amplitude: 0.5, frequency_hz: 0.1432394487827058}
  duration_s: 10.0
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
