# A realistic simulated XY-table rig (slotine-li.md §3 "unmodelled effects"): belt springs between
# motor carriage and slide, 0.2 mm backlash in x, position-harmonic bearing friction, 5 um encoders,
# velocity from differences of the quantised positions, 125 Hz. The controller is the rigid
# thesis design of xy_table_5_18_adaptive.yaml. The belt, backlash and ripple values are
# assumptions of a typical belt drive, not thesis values.
description: "XY-table rig (belts, backlash, bearing ripple, encoders) under the ch. 5 adaptive design"
plant:
  model: xy_table_rig
  # kg, N/m, N s/m, m. A light motor side (try --set plant.parameters.m_mx=10 and m_sx=36.5)
  # lets the sampled D gain excite the belt mode: the mass estimate then drifts upwards.
  parameters: {m_mx: 25, m_sx: 21.5, m_my: 2.3, m_sy: 2.0, k_x: 2.0e5, c_x: 300, k_y: 5.0e4,
               c_y: 60, backlash_x: 2.0e-4}
  friction:
    xs: {kind: coulomb, Fc: 50, harmonic: true, Fh: 10, harmonic_period: 0.05}   # N, m
    ys: {kind: coulomb, Fc: 15, harmonic: true, Fh: 8, harmonic_period: 0.02}
  actuators:
    Fx: {saturation: 180}
    Fy: {saturation: 180}
  sensors:
    xm: {resolution: 5.0e-6}          # m per encoder count
    ym: {resolution: 5.0e-6}
controller:
  type: slotine_li
  model: mass_coulomb_2
  model_parameters: {P1: 46.5, P2: 4.3, P3: 50, P4: 15}
  gains: {omega0_rad_s: 25.132741228718345, beta: 0.7}
  gamma_inv: [1.0e3, 1.0e2, 1.0e3, 1.0e2]
  initial_estimates: {fraction: 0.0}
trajectory: {type: xy_table_5_18, cycles: 3}
sampling: {mode: sampled, rate_hz: 125, velocity: difference}
integrator: {method: rk4, substeps: 40}       # the belt modes need a finer plant step
metrics: {window_s: [8, 12]}
seed: 1
