# Closed-loop output error through a simulated serial arm: four parameters of the two-link arm
# from the log of identify_two_link_sim.yaml (run that first, from data/examples:
#   adaptune simulate identify_two_link_sim.yaml -o two_link_log.csv ).
# An arm's open loop under the logged torques drifts off within a second (gravity), so the fit
# closes the loop as the log did: the same PD law per joint (excitation joint_pd, Kp = Kd Lambda)
# tracks the logged reference on the *simulated* joints, its rate taken by central differences.
# The joint angles and the PD torques are matched. Starts 20-30 % off the true values (the DH
# description's); every other parameter is held at the description's value.
description: "Two-link arm: mcx_2, Izz_2, fv_1, fc_2 by closed-loop output error (true 0.4, 0.21333, 0.5, 0.1)"
method: oe
runs:
  - {file: two_link_log.csv, label: two_link}
channels:
  time: t                              # s
oe:
  plant:
    model: serial_chain
    chain: ../robots/two_link_dh.yaml  # inertials and friction: the fixed values
  initial: given
  excitation: joint_pd
  pd: {Kp: [100, 50], Kd: [20, 10]}    # N m/rad, N m s/rad (the log's Kd Lambda, Kd)
  channels:
    outputs: {q1: q1, q2: q2}          # rad
    reference: {q1: axis0_desired, q2: axis1_desired}   # rad
    command: {tau1: tau1_cmd, tau2: tau2_cmd}          # N m
  initial_state: {q1: q1, q2: q2}      # rad; at rest (the velocities start at 0)
  estimate:
    mcx_2: {initial: 0.5}              # kg m      (true 0.4, +25 %)
    Izz_2: {initial: 0.16}             # kg m^2    (true 0.21333 about the joint axis, -25 %)
    fv_1: {initial: 0.65}              # N m s/rad (true 0.5, +30 %)
    fc_2: {initial: 0.08}              # N m       (true 0.1, -20 %)
  options:
    command_weight: 1.0e-4             # rad^2/(N m)^2: the PD torques weigh in with the angles
