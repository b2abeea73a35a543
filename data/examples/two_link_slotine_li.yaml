# The planar two-link arm (data/robots/two_link_dh.yaml) under adaptive Slotine-Li from 50 %
# estimates of its 6 base + 6 friction parameters; the design example design_two_link_pd.yaml
# tunes its gains.
description: "two-link arm, Slotine-Li from 50 % estimates"
plant:
  model: serial_chain
  chain: ../robots/two_link_dh.yaml   # gravity -9.81 m/s^2 along base y (vertical plane)
controller:
  type: slotine_li
  model: serial_chain
  gains: {Kd: [20, 10], Lambda: [5, 5]}
  gamma_inv: 2
  initial_estimates: {fraction: 0.5}
trajectory:
  type: sine
  axes:
    - {offset: 0.2, amplitude: 0.5, frequency_hz: 0.5, waveform: cos}
    - {offset: 0.3, amplitude: 0.4, frequency_hz: 0.7, waveform: cos}
  duration_s: 8
sampling: {mode: sampled, period_s: 0.001}
integrator: {method: rk4, substeps: 1}
metrics: {window_s: [6, 8]}
