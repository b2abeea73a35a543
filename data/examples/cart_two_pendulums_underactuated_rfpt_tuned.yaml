# The underactuated cart + two pendulums (rfpt.md §5.3(a), A.6.4): Q3 = 0, the cart q3 is moved
# only through the reactions of the two counterweights. SISO RFPT on qdd3 (third-order PID,
# Lambda = 12/s; K = -1e4, B = 1, A = 2e-5, the spec's reference values) with the safe-region
# choice of the ancillary accelerations (C = 10/s). The model: m1 = 4, m2 = 6, M = 18 kg,
# lengths and g exact (A.6.4). The q3 motion is a sine of 0.1 m (the source's third-order spline
# is not given; its amplitudes are of order 0.1 m). Euler at T_s / 10 (the SCILAB program).
# Variants: _tuned (the tuning of A, alpha = 6/s), _baseline (deformation none).
description: "underactuated cart + two pendulums, SISO RFPT on q3, A tuned (alpha = 6/s)"
plant:
  model: cart_two_pendulums_underactuated
  parameters: {m1: 8, m2: 8, Mc: 20, L1: 2, L2: 2, g: 9.81}   # kg, m, m/s^2
controller:
  type: rfpt_underactuated
  model: cart_two_pendulums
  # m1 L1^2 [kg m^2], m1 L1 [kg m], m1 g L1 [N m], ..., Mc + m1 + m2 [kg] of the A.6.4 model
  model_parameters: {m1L1sq: 16, m1L1: 8, m1gL1: 78.48, m2L2sq: 24, m2L2: 12, m2gL2: 117.72,
                     Mtot: 28}
  kinematic: {type: third_order_pid, Lambda: 12}              # 1/s (only q3's is used)
  deformation: siso
  K: -1.0e4                                                   # m/s^2
  B: 1
  A: 2.0e-5                                                   # s^2/m
  safe_region: {C_per_s: 10}
  # estimator: sensitivity: eps_est = G'(r) - 1 from the slope of the deformation and a
  # least-squares estimate of the plant's sensitivity over 2 s. The ratio of input differences
  # (estimator: input_ratio, the reconstruction) follows the fixed point's drift on this smooth
  # motion and A grows until the loop oscillates (docs/rfpt.md).
  tuning: {alpha_per_s: 6, wait_cycles: 3, eps_goal: -0.5, estimator: sensitivity,
           sensitivity_window_s: 2.0}
trajectory:
  type: sine                  # q1 = q2 = pi/2 (set points of the safe-region logic), q3 = 0.1 sin t
  axes:
    - {offset: 1.5707963267948966, amplitude: 0, frequency_hz: 0}
    - {offset: 1.5707963267948966, amplitude: 0, frequency_hz: 0}
    - {offset: 0, amplitude: 0.1, frequency_hz: 0.15915494309189535}
  duration_s: 20.0
duration_s: 20.0
sampling: {mode: sampled, period_s: 0.001}
integrator: {method: euler, substeps: 10}
metrics: {window_s: [2.0, 20.0]}
