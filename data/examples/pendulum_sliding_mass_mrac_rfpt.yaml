# Pendulum with a sliding mass (rfpt.md §5.4, A.7.2) under the novel RFPT-based MRAC (rfpt.md §4):
# Q_Def(n) = (Q_Def(n-1) + K)[1 + B tanh(A (Q_Recalc(n-1) - Q_Des(n)))] - K with the spec's checked
# K = -1e4 N m, B = 1, A = 1e-5 1/(N m), exerted directly. The plant: I_p = 2 kg m^2, m_p = 10 kg,
# L_p = 1 m, a 5 kg slider on a 500 N/m spring (rest 0.5 m, 5 N s/m), hidden from the controller.
# The reference model [A]: the rigid pendulum with the slider frozen at L0, scaled by 0.8:
# J = 0.8 (2 + 10 + 5 * 0.5^2) = 10.6 kg m^2, mgl = 0.8 (10 + 5 * 0.5) 9.81 = 98.1 N m.
# The trajectory q1 = 0.8 (1 - cos 2 pi 0.5 t) rad starts at rest, swings 0..1.6 rad every 2 s:
# the slider's gravity load m_s g cos q1 and its centrifugal load m_s r q1'^2 change by tens of N
# each swing, so r moves by several cm (its natural frequency is 10 rad/s, 0.05 damping) and the
# rod's inertia and gravity moment move with it. Compare with the _baseline (Q = Q_Des) and the
# _lyapunov (traditional MRAC) configs.
description: "Sliding-mass pendulum, novel RFPT MRAC (K = -1e4, B = 1, A = 1e-5), 1 ms control"
plant:
  model: pendulum_sliding_mass
  parameters: {I_p: 2, m_p: 10, L_p: 1, m_s: 5, k: 500, L0: 0.5, b: 5, g: 9.81}
controller:
  type: rfpt_mrac
  model: pendulum_rigid                  # the reference model Q1 = J q1'' + mgl sin q1 + Fv q1'
  model_parameters: {J: 10.6, mgl: 98.1, Fv: 0}        # kg m^2, N m, N m s/rad
  kinematic: {type: third_order_pid, Lambda: 10}       # 1/s
  deformation: rfpt
  output: direct                         # Q = Q_Def (approximate_model: through M^, h^)
  K: -1.0e4                              # N m
  B: 1
  A: 1.0e-5                              # 1/(N m)
  report_after_s: 1.0                    # dQ_max_q1 over t >= 1 s, as the metrics window
trajectory:
  type: sine
  axes:
    - {offset: 0.8, amplitude: -0.8, frequency_hz: 0.5, waveform: cos}
  duration_s: 10.0
duration_s: 10.0
sampling: {mode: sampled, period_s: 0.001}
integrator: {method: rk4, substeps: 2}
metrics: {window_s: [1.0, 10.0]}         # after the start-up transient
