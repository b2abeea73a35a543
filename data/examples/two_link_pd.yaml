# The planar two-link arm (data/robots/two_link_dh.yaml) under PD (the chain's Slotine-Li law
# with the estimates frozen at zero); design_two_link_pd.yaml tunes its gains.
description: "two-link arm, PD"
plant:
  model: serial_chain
  chain: ../robots/two_link_dh.yaml   # gravity -9.81 m/s^2 along base y (vertical plane)
controller:
  type: pd
  model: serial_chain
  gains: {Kd: [20, 10], Lambda: [5, 5]}
trajectory:
  type: sine
  axes:
    - {offset: 0.2, amplitude: 0.5, frequency_hz: 0.5, waveform: cos}
    - {offset: 0.3, amplitude: 0.4, frequency_hz: 0.7, waveform: cos}
  duration_s: 8
sampling: {mode: sampled, period_s: 0.001}
integrator: {method: rk4, substeps: 1}
metrics: {window_s: [6, 8]}
