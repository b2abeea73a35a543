# Franka Emika Panda (data/robots/panda.urdf) under PD, tracking a seven-joint excitation.
# The plant's inertials are the URDF's placeholders (1 kg per link); for the identified arm run
#   adaptune identify data/examples/identify_panda_idim.yaml -o panda_fit.yaml
#   adaptune simulate data/examples/panda_pd.yaml --set plant.parameters_file=$PWD/panda_fit.yaml
# (base parameters + friction of the identification, docs/serial_chain.md). PD = the chain's
# Slotine-Li law with the estimates frozen at zero: tau = -Kd (q~' + Lambda q~).
description: "Panda, PD (Kd = 10 N m s/rad, Lambda = 5 1/s), per-joint excitation"
plant:
  model: serial_chain
  chain: ../robots/panda.urdf        # gravity -9.81 m/s^2 along base z; inputs saturate at 87 / 12 N m
controller:
  type: pd
  model: serial_chain
  gains: {Kd: 10, Lambda: 5}         # per joint [N m s/rad], [1/s]: Kp = 50 N m/rad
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
