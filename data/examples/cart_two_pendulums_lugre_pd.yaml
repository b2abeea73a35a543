# Cart + two pendulums (rfpt.md §5.3(b)) with per-axis LuGre friction (§5.5) unknown to the
# controller; PD on the rigid model, fast test motion (balls in the same direction). The LuGre
# bristles are stiff: the adaptive Dormand-Prince integrator picks its own steps.
description: "cart + two pendulums, LuGre friction, PD, fast motion (omega = 3.6 rad/s)"
plant:
  model: cart_two_pendulums
  parameters: {m1: 8, m2: 8, Mc: 20, L1: 2, L2: 2, g: 9.81}   # kg, m, m/s^2
  # friction: per-axis LuGre defaults from rfpt.md §5.5 (sigma0, sigma1, mu, F_C, F_S, v_s)
  initial_state: [1.5707963267948966, 1.5707963267948966, 0, 0, 0, 0, 0, 0, 0]  # q, q', z
controller:
  type: pd
  model: cart_two_pendulums
  model_parameters: {m1L1sq: 32, m1L1: 16, m1gL1: 156.96, m2L2sq: 32, m2L2: 16, m2gL2: 156.96,
                     Mtot: 36}
  gains: {omega0_rad_s: 15, beta: 1}
trajectory:
  type: sine                            # q1 = q2 = pi/2 + 0.8 sin 3.6 t, q3 = 0.6 sin 2.4 t
  axes:
    - {offset: 1.5707963267948966, amplitude: 0.8, frequency_hz: 0.5729577951308232}
    - {offset: 1.5707963267948966, amplitude: 0.8, frequency_hz: 0.5729577951308232}
    - {offset: 0, amplitude: 0.6, frequency_hz: 0.3819718634205488}
  duration_s: 5.0
duration_s: 5.0
sampling: {mode: sampled, period_s: 0.001}
integrator: {method: dopri5, rel_tol: 1.0e-8, abs_tol: 1.0e-10}
