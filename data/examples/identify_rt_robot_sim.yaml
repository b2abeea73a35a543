# Synthesised identification data: the RT-robot (slotine-li.md §1) under PD control with a sine
# excitation, torque applied without motor lag (so the logged command is the applied torque),
# encoder quantisation and position noise. Known parameters P1..P5 = 15, 5, 8.333, 20, 5.
#   adaptune simulate data/examples/identify_rt_robot_sim.yaml -o rt_robot_log.csv
description: "RT-robot, PD, sine excitation, lag-free torque, encoder quantisation and noise"
plant:
  model: rt_robot
  parameters: {P1: 15, P2: 5, P3: 8.333333333333334}   # kg, kg m, kg m^2
  friction:
    r: {kind: coulomb_viscous, Fc: 20, Fv: 5}   # P4 [N], P5 [N s/m]
  actuators:
    M: {lag: false}
  sensors:
    r: {resolution: 1.0e-6, noise_std: 2.0e-6}    # m
    phi: {resolution: 1.0e-5, noise_std: 2.0e-5}  # rad
controller:
  type: pd
  model: rt_robot
  gains: {omega0_rad_s: 20, beta: 1, working_point: [0.5]}
trajectory:
  type: sine
  axes:
    - {offset: 0.55, amplitude: -0.3, frequency_hz: 0.6, waveform: cos}
    - {offset: 0, amplitude: 1.2, frequency_hz: 0.37}
sampling: {mode: sampled, period_s: 0.001}   # 1 kHz, zero-order hold
integrator: {method: rk4, substeps: 10}
duration_s: 12
seed: 7
