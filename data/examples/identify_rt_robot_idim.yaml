# IDIM of the RT-robot regressor (A.1)/(A.2) with Coulomb (P4) and viscous (P5) friction on r from
# the log of identify_rt_robot_sim.yaml (run that first, from the project root:
#   adaptune simulate data/examples/identify_rt_robot_sim.yaml -o rt_robot_log.csv ).
# The torque is a 1 kHz zero-order-hold output, hence zoh_force_average.
description: "RT-robot IDIM from a simulated PD run (known P1..P5 = 15, 5, 8.333, 20, 5)"
method: idim
model: rt_robot                 # P1 [kg], P2 [kg m], P3 [kg m^2], P4 [N], P5 [N s/m]
runs:
  - {file: rt_robot_log.csv, label: rt_robot_sim}
channels:
  time: t
  axes:
    - {position: r_measured, force: F_cmd, unit: N}       # r [m], F [N]
    - {position: phi_measured, force: M_cmd, unit: N m}   # phi [rad], M [N m]
preprocessing:
  lowpass: {order: 4, cutoff_hz: 100}
  trim: {start_samples: 200, end_samples: 100}
  decimate: 10
  zoh_force_average: true
