# Output error, open loop: the spring stiffness k of the flexible XY-table from the log of
# identify_xy_flex_sim.yaml (run that first, from the project root:
#   adaptune simulate data/examples/identify_xy_flex_sim.yaml -o xy_flex_log.csv ).
# The logged (held) commands T1, T3 drive the plant over three 0.5 s segments; the simulated
# x_motor, x_slide2, y are matched to r phi1, r phi2, r phi3 (r = 0.01 m) from the encoders. Each
# segment estimates its full initial state, starting from the measured angles and +-10-sample
# rates. Masses and friction are held at their nominal (true) values.
description: "Flexible XY-table k by open-loop output error on three segments (true k = 0.2 N m/rad)"
method: oe
runs:                                 # one log, three segments (window_s [s])
  - {file: xy_flex_log.csv, label: seg_0.4s, window_s: [0.4, 0.899]}
  - {file: xy_flex_log.csv, label: seg_1.2s, window_s: [1.2, 1.699]}
  - {file: xy_flex_log.csv, label: seg_2.0s, window_s: [2.0, 2.499]}
channels:
  time: t                             # s
oe:
  plant:
    model: xy_table_flexible          # nominal m1, m2, me, my [kg], J1, J3 [kg m^2], Coulomb W1..W3 [N m]
  initial: given
  excitation: open_loop
  channels:
    inputs: {T1: T1_cmd, T3: T3_cmd}  # logged motor torques [N m], held over each 1 ms period
    outputs:                          # plant output [m] = 0.01 m * encoder angle [rad]
      x_motor: {channel: phi1_measured, scale: 0.01}
      x_slide2: {channel: phi2_measured, scale: 0.01}
      y: {channel: phi3_measured, scale: 0.01}
  initial_state:                      # at each segment's first sample [rad, rad/s]
    phi1: phi1_measured
    phi2: phi2_measured
    phi3: phi3_measured
    phi1_dot: {channel: phi1_measured, derivative: 1, half_width_samples: 10}
    phi2_dot: {channel: phi2_measured, derivative: 1, half_width_samples: 10}
    phi3_dot: {channel: phi3_measured, derivative: 1, half_width_samples: 10}
  estimate_initial_state: [phi1, phi2, phi3, phi1_dot, phi2_dot, phi3_dot]
  estimate:
    k: {initial: 0.14, lower: 0.01, upper: 2}   # N m/rad
  options:
    substeps: 10                      # RK4 steps per 1 ms sample
