# IDIM of the actual XY-table, per axis P_m x'' + P_f sign(x') = F (model xy_table = mass_coulomb_2,
# (5.1)/(F.1)), from the log of identify_xy_table_sim.yaml (run that first, from the project root:
#   adaptune simulate data/examples/identify_xy_table_sim.yaml -o xy_table_log.csv ).
description: "XY-table IDIM from a simulated PD run (known P1..P4 = 46.5, 4.3, 50, 15)"
method: idim
model: xy_table                 # P1, P2 [kg] masses of x, y; P3, P4 [N] Coulomb friction of x, y
runs:
  - {file: xy_table_log.csv, label: xy_table_sim}
channels:
  time: t
  axes:
    - {position: x_measured, force: Fx_cmd, unit: N}
    - {position: y_measured, force: Fy_cmd, unit: N}
preprocessing:
  lowpass: {order: 4, cutoff_hz: 100}
  trim: {start_samples: 200, end_samples: 100}
  decimate: 10
  zoh_force_average: true
