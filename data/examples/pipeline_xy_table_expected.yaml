# Regression check for the identify step of pipeline_xy_table.yaml: the true parameters of the
# synthesised XY-table log (identify_xy_table_sim.yaml). The fit from the noisy, quantised log
# is within 1 % of P1, P3, P4 and 2 % of the lightly excited P2. Units: kg, kg, N, N.
rtol: 0.01
parameters:
  P1: 46.5
  P2: {value: 4.3, rtol: 0.02}
  P3: 50
  P4: 15
