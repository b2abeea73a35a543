# EMPS positioning axis (shared/data/emps/README.md) moved 0.1 m in 0.5 s and back under PD with
# full friction compensation, 1 kHz, +-352 N (= 10 V x gtau) force limit.
description: "EMPS axis, PD 20 Hz, quintic 0 -> 0.1 m -> 0, 1 kHz"
plant:
  model: emps
  parameters: {M: 95.1, offset: -3.17}      # kg, N
  friction:
    q: {kind: coulomb_viscous, Fc: 20.3, Fv: 204.6}   # N, N s/m
  actuators:
    tau: {saturation: 351.5}                 # N
controller:
  type: pd
  model: emps                                # a = (M, Fv, Fc, offset)
  model_parameters: {M: 95.1, Fv: 204.6, Fc: 20.3, offset: -3.17}
  gains: {omega0_rad_s: 125.66370614359172, beta: 1}   # 20 Hz
  friction_compensation: 1.0
trajectory:
  type: piecewise
  segments:
    - {type: quintic, q0: [0], q1: [0.1], duration_s: 0.5}
    - {type: constant, q: [0.1], duration_s: 0.5}
    - {type: quintic, q0: [0.1], q1: [0], duration_s: 0.5}
    - {type: constant, q: [0], duration_s: 0.5}
sampling: {mode: sampled, period_s: 0.001}
integrator: {method: rk4, substeps: 10}
