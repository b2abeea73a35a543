# Pendulum with a sliding mass (rfpt.md §5.4) under the traditional Lyapunov MRAC (rfpt.md §4 [A]):
# Q = Q_Des + D, s = e' + Lambda e (e = q1_N - q1), D(n+1) = D(n) + T_s alpha Gamma s(n), with the
# same plant, reference model (rigid pendulum, slider frozen at L0, scaled by 0.8), kinematic block
# and trajectory as pendulum_sliding_mass_mrac_rfpt.yaml. alpha is a constant factor (the source's
# law for its tuned alpha(t) is unknown). Lambda and Gamma are our choice [A].
description: "Sliding-mass pendulum, traditional Lyapunov MRAC (Lambda = 10/s, Gamma = 5000 N m/rad), 1 ms control"
plant:
  model: pendulum_sliding_mass
  parameters: {I_p: 2, m_p: 10, L_p: 1, m_s: 5, k: 500, L0: 0.5, b: 5, g: 9.81}
controller:
  type: mrac_lyapunov
  model: pendulum_rigid
  model_parameters: {J: 10.6, mgl: 98.1, Fv: 0}        # kg m^2, N m, N m s/rad
  kinematic: {type: third_order_pid, Lambda: 10}       # 1/s
  Lambda: 10                             # 1/s, s = e' + Lambda e
  Gamma: 5000                            # N m / rad, D' = alpha Gamma s
  alpha: 1
  report_after_s: 1.0
trajectory:
  type: sine
  axes:
    - {offset: 0.8, amplitude: -0.8, frequency_hz: 0.5, waveform: cos}
  duration_s: 10.0
duration_s: 10.0
sampling: {mode: sampled, period_s: 0.001}
integrator: {method: rk4, substeps: 2}
metrics: {window_s: [1.0, 10.0]}
