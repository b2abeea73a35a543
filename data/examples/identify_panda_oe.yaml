# Closed-loop output error on the real Panda log (the first 5 s of gaz2019_trajectory_1): the
# friction of joints 1 and 4 through the simulated 7-joint arm, every other parameter from the
# chain's idim fit. Run from the project root, the idim fit first:
#   adaptune identify data/examples/identify_panda_idim.yaml -o data/examples/panda_idim_fit.yaml
#   adaptune identify data/examples/identify_panda_oe.yaml
# The robot's own joint controller is unknown, so excitation joint_pd closes the loop with a PD of
# the project's choosing on the *measured* joint angles and rates as the reference; the fit
# matches the angles and, through command_weight, the PD torque against the measured one. The
# gains are as stiff as 5 RK4 steps per 1 ms sample allow with the fitted wrist inertias (stiffer
# wrist gains diverge within 15 ms). Result (docs/output_error.md, "Serial chains"): Ceres
# converges in 20 iterations, but the friction estimates are not determined (sigma > 100 %):
# with a soft PD the simulated arm lags the log by up to 0.1 rad, and the PD torque, not the
# friction, carries the fit. The log's irregular timestamps are taken as a uniform 1 ms grid.
description: "Panda friction of joints 1 and 4 by closed-loop output error on the first 5 s of the log"
method: oe
runs:
  - label: gaz2019_trajectory_1
    role: estimation
    window_s: [0, 5]
    text_files:
      - {file: ../shared/data/franka-panda-gaz2019/exciting_traj_time.txt, channels: [t], unit: s}
      - file: ../shared/data/franka-panda-gaz2019/exciting_traj_positions.txt
        channels: [q1, q2, q3, q4, q5, q6, q7]
        unit: rad
      - file: ../shared/data/franka-panda-gaz2019/exciting_traj_velocity.txt
        channels: [dq1, dq2, dq3, dq4, dq5, dq6, dq7]
        unit: rad/s
      - file: ../shared/data/franka-panda-gaz2019/exciting_traj_torques.txt
        channels: [tau1, tau2, tau3, tau4, tau5, tau6, tau7]
        unit: N m
channels:
  time: t
oe:
  plant:
    model: serial_chain
    chain: ../robots/panda.urdf
    base_parameters: {samples: 100, seed: 1}   # as identify_panda_idim.yaml (the same base set)
    parameters_file: panda_idim_fit.yaml   # written by the idim run above
  initial: given
  excitation: joint_pd
  pd: {Kp: [200, 200, 200, 200, 50, 30, 10], Kd: [20, 20, 20, 20, 3, 2, 0.5]}   # N m/rad, N m s/rad
  sample_period_s: 0.001
  channels:
    outputs: {q1: q1, q2: q2, q3: q3, q4: q4, q5: q5, q6: q6, q7: q7}
    reference: {q1: q1, q2: q2, q3: q3, q4: q4, q5: q5, q6: q6, q7: q7}
    reference_rate: {q1: dq1, q2: dq2, q3: dq3, q4: dq4, q5: dq5, q6: dq6, q7: dq7}
    command: {tau1: tau1, tau2: tau2, tau3: tau3, tau4: tau4, tau5: tau5, tau6: tau6, tau7: tau7}
  initial_state:
    q1: q1
    q2: q2
    q3: q3
    q4: q4
    q5: q5
    q6: q6
    q7: q7
    q1_dot: dq1
    q2_dot: dq2
    q3_dot: dq3
    q4_dot: dq4
    q5_dot: dq5
    q6_dot: dq6
    q7_dot: dq7
  estimate:
    fv_1: {}
    fc_1: {}
    fv_4: {}
    fc_4: {}
  options:
    command_weight: 1.0e-4            # rad^2/(N m)^2
    substeps: 5                       # RK4 steps per 1 ms sample
    max_iterations: 30
