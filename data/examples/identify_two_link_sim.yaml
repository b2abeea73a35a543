# Synthesised data for closed-loop output error on a serial arm: the planar two-link arm
# (data/robots/two_link_dh.yaml, whose inertials and friction are the "true" values) under the
# chain's PD law (Kd = [20, 10] N m s/rad, Lambda = [5, 5] 1/s, so Kp = Kd Lambda = [100, 50]
# N m/rad) tracking two cosines, sampled at 1 kHz (zero-order hold), noise-free.
#   adaptune simulate data/examples/identify_two_link_sim.yaml -o two_link_log.csv
# then identify_two_link_oe.yaml fits four of the arm's parameters from the logged reference and
# joint angles.
description: "two-link arm, PD tracking two cosines, 1 kHz, noise-free (true: the DH description)"
plant:
  model: serial_chain
  chain: ../robots/two_link_dh.yaml   # gravity -9.81 m/s^2 along base y (vertical plane)
controller:
  type: pd
  model: serial_chain
  gains: {Kd: [20, 10], Lambda: [5, 5]}   # N m s/rad, 1/s
trajectory:
  type: sine
  axes:
    - {offset: 0.2, amplitude: 0.8, frequency_hz: 0.4, waveform: cos}   # rad, Hz
    - {offset: 0.3, amplitude: 0.9, frequency_hz: 0.9, waveform: cos}
  duration_s: 6
sampling: {mode: sampled, period_s: 0.001}
integrator: {method: rk4, substeps: 1}
