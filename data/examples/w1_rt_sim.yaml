# Benchmark W1 'rt-sim' (shared benchmarks.md): RT-robot (3.1) with Coulomb + viscous friction on r,
# 25 rad/s motor lag on M, Slotine-Li adaptive control sampled at 1 kHz, 10 RK4 steps per period.
description: "W1: RT-robot, Slotine-Li from a_hat = (0, 0, 0, 10, 0), 1 kHz, motor lag 25 rad/s"
plant:
  model: rt_robot
  parameters: {P1: 15, P2: 5, P3: 8.333333333333334, P4: 20, P5: 5}  # kg, kg m, kg m^2, N, N s/m
  friction:
    r: {kind: coulomb_viscous}       # P4 sign(r') + P5 r'
  actuators:
    M: {lag: true, omega_rad_s: 25, zeta: 0.7071067811865476}   # (3.12)
  initial_state: [0.25, 0, 0, 0, 0, 0]   # r [m], phi [rad], r' [m/s], phi' [rad/s], y [N m], y' [N m/s]
controller:
  type: slotine_li
  model: rt_robot                        # regressor (A.1)/(A.2), a = (P1..P5)
  gains: {Kd: [300, 133.33333333333334], Lambda: [5, 5]}   # N s/m, N m s/rad; 1/s
  gamma_inv: [3, 3, 3, 500, 500]
  initial_estimates: [0, 0, 0, 10, 0]
trajectory: {type: rt_robot_3_10, duration_s: 1.4}
sampling: {mode: sampled, period_s: 0.001}
integrator: {method: rk4, substeps: 10}
duration_s: 1.4
divergence: {error_bound: 1000}
