# Franka Emika Panda (data/robots/panda.urdf) under adaptive Slotine-Li, the same gains and
# excitation as panda_pd.yaml: a_hat adapts the chain's 43 base parameters + 21 friction
# parameters (the identification's parameterisation), starting from 50 % of the plant's values.
# With the identified arm: --set plant.parameters_file=$PWD/panda_fit.yaml (see panda_pd.yaml).
description: "Panda, Slotine-Li from 50 % estimates (Kd = 10, Lambda = 5, Gamma = 1), per-joint excitation"
plant:
  model: serial_chain
  chain: ../robots/panda.urdf
controller:
  type: slotine_li
  model: serial_chain
  gains: {Kd: 10, Lambda: 5}
  gamma_inv: 1                       # Gamma = diag(1) for every base parameter (SI units)
  initial_estimates: {fraction: 0.5}
trajectory:
  # A per-joint excitation about the working point q_wp = (0, 0, 0, -1.6, 0, 1.6, 0.8) rad, within
  # the datasheet limits (|qd| <= 0.75 rad/s against 2.175 / 2.61): q_j = c_j + A_j cos(2 pi f_j t),
  # starting at rest at q_wp + A.
  type: sine
  axes:
    - {offset: 0.0, amplitude: 0.4, frequency_hz: 0.30, waveform: cos}
    - {offset: 0.0, amplitude: 0.3, frequency_hz: 0.25, waveform: cos}
    - {offset: 0.0, amplitude: 0.4, frequency_hz: 0.35, waveform: cos}
    - {offset: -1.6, amplitude: 0.4, frequency_hz: 0.30, waveform: cos}
    - {offset: 0.0, amplitude: 0.5, frequency_hz: 0.40, waveform: cos}
    - {offset: 1.6, amplitude: 0.4, frequency_hz: 0.30, waveform: cos}
    - {offset: 0.8, amplitude: 0.5, frequency_hz: 0.45, waveform: cos}
  duration_s: 10
sampling: {mode: sampled, period_s: 0.001}   # 1 kHz, the Panda's control rate
integrator: {method: rk4, substeps: 1}
duration_s: 10
metrics: {window_s: [8, 10]}
