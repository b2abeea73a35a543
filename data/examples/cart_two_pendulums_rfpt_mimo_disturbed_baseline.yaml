# Cart + two pendulums, fully actuated, with per-axis LuGre friction unknown to the controller
# and the disturbance 60 sin 2t + 40 cos 5t on every axis (rfpt.md §5.3(b), series 3): the MIMO
# FPT/SVD controller of §3 (K = 200, C_cut = 0.5, Lambda = 15/s, beta = 0.5, 5 x 5 grid,
# gamma = 0.2) on the A.8 approximate model (M 0.7, L1 0.9, L2 0.8, m1 0.6, m2 0.5 of the true
# values) and the very rough diagonal model. Fast test motion, balls in the same direction,
# starting from rest (the start-up "shock"). Euler at T_s / 10, the sources' own program.
# The non-adaptive baseline of cart_two_pendulums_rfpt_mimo_disturbed.
description: "cart + two pendulums, LuGre friction + disturbance, non-adaptive baseline of the MIMO FPT/SVD (A.8)"
plant:
  model: cart_two_pendulums
  parameters: {m1: 8, m2: 8, Mc: 20, L1: 2, L2: 2, g: 9.81}   # kg, m, m/s^2
  # friction: per-axis LuGre defaults of rfpt.md §5.5 (sigma0, sigma1, mu, F_C, F_S, v_s)
controller:
  type: rfpt_mimo
  model: cart_two_pendulums
  # m1 L1^2 [kg m^2], m1 L1 [kg m], m1 g L1 [N m], ..., Mc + m1 + m2 [kg] of the approximate model
  model_parameters: {m1L1sq: 15.552, m1L1: 8.64, m1gL1: 84.7584, m2L2sq: 10.24, m2L2: 6.4,
                     m2gL2: 62.784, Mtot: 22.8}
  kinematic: {type: third_order_pid, Lambda: 15}              # 1/s
  adaptive: false                  # r = qdd_Des: the non-adaptive baseline
  step: newton
  K: 200                                                      # rad/s^2 (m/s^2 on q3)
  C_cut: 0.5
  grid: {axes: [0, 1], nodes: 5, range: [-3.141592653589793, 3.141592653589793], gamma: 0.2}
  beta: 0.5
trajectory:
  type: sine                  # q1 = pi/2 + 0.8 sin 3.6 t, q2 = pi/2 + 0.8 sin 3.6 t, q3 = 0.6 sin 2.4 t
  axes:
    - {offset: 1.5707963267948966, amplitude: 0.8, frequency_hz: 0.5729577951308232}
    - {offset: 1.5707963267948966, amplitude: 0.8, frequency_hz: 0.5729577951308232}
    - {offset: 0, amplitude: 0.6, frequency_hz: 0.3819718634205488}
  duration_s: 10.0
duration_s: 10.0
sampling: {mode: sampled, period_s: 0.001}
integrator: {method: euler, substeps: 10}
# After the start-up shock: its peak (about 0.044 rad) is the kinematic block's own transient
# from rest against a 2.88 rad/s nominal velocity, the same for any law that realises qdd_Des.
metrics: {window_s: [1.0, 10.0]}
disturbances:                 # the same value on every axis [N m on Q1, Q2; N on Q3]
  - {input: Q1, shape: sine, amplitude_N_m: 60, frequency_hz: 0.3183098861837907}
  - {input: Q1, shape: sine, amplitude_N_m: 40, frequency_hz: 0.7957747154594768, phase_rad: 1.5707963267948966}
  - {input: Q2, shape: sine, amplitude_N_m: 60, frequency_hz: 0.3183098861837907}
  - {input: Q2, shape: sine, amplitude_N_m: 40, frequency_hz: 0.7957747154594768, phase_rad: 1.5707963267948966}
  - {input: Q3, shape: sine, amplitude_N: 60, frequency_hz: 0.3183098861837907}
  - {input: Q3, shape: sine, amplitude_N: 40, frequency_hz: 0.7957747154594768, phase_rad: 1.5707963267948966}
