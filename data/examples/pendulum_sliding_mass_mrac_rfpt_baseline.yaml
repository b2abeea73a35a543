# The non-adaptive baseline of pendulum_sliding_mass_mrac_rfpt.yaml: the same plant, reference
# model, kinematic block and trajectory, with the deformation off (Q = Q_Des = J qdd_Des + mgl sin q1).
description: "Sliding-mass pendulum, non-adaptive baseline of the novel MRAC (Q = Q_Des), 1 ms control"
plant:
  model: pendulum_sliding_mass
  parameters: {I_p: 2, m_p: 10, L_p: 1, m_s: 5, k: 500, L0: 0.5, b: 5, g: 9.81}
controller:
  type: rfpt_mrac
  model: pendulum_rigid                  # the reference model Q1 = J q1'' + mgl sin q1 + Fv q1'
  model_parameters: {J: 10.6, mgl: 98.1, Fv: 0}        # kg m^2, N m, N m s/rad
  kinematic: {type: third_order_pid, Lambda: 10}       # 1/s
  deformation: none                      # the non-adaptive baseline: Q = Q_Des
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
