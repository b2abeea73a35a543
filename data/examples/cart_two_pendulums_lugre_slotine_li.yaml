# Cart + two pendulums (rfpt.md §5.3(b)) with per-axis LuGre friction unknown to the controller:
# Slotine-Li adaptive control on the rigid model, starting from the A.8 approximate model's
# values (M 0.7, L1 0.9, L2 0.8, m1 0.6, m2 0.5 of the true ones) that the RFPT examples use.
# The same plant, motion and integration as cart_two_pendulums_rfpt_mimo_friction.yaml, so the
# two families compare in one `simulate` run (README walk-through).
description: "cart + two pendulums, LuGre friction, Slotine-Li from the A.8 model, fast motion"
plant:
  model: cart_two_pendulums
  parameters: {m1: 8, m2: 8, Mc: 20, L1: 2, L2: 2, g: 9.81}   # kg, m, m/s^2
controller:
  type: slotine_li
  model: cart_two_pendulums
  model_parameters: {m1L1sq: 15.552, m1L1: 8.64, m1gL1: 84.7584, m2L2sq: 10.24, m2L2: 6.4,
                     m2gL2: 62.784, Mtot: 22.8}
  gains: {omega0_rad_s: 30, beta: 1}                 # on the model's design inertias
  gamma_inv: [200, 200, 2000, 200, 200, 2000, 200]   # diagonal of Gamma^-1, per parameter
trajectory:
  type: sine                  # q1 = q2 = pi/2 + 0.8 sin 3.6 t, q3 = 0.6 sin 2.4 t
  axes:
    - {offset: 1.5707963267948966, amplitude: 0.8, frequency_hz: 0.5729577951308232}
    - {offset: 1.5707963267948966, amplitude: 0.8, frequency_hz: 0.5729577951308232}
    - {offset: 0, amplitude: 0.6, frequency_hz: 0.3819718634205488}
  duration_s: 10.0
duration_s: 10.0
sampling: {mode: sampled, period_s: 0.001}
integrator: {method: euler, substeps: 10}
metrics: {window_s: [1.0, 10.0]}
