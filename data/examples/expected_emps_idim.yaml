# Regression check for identify_emps_idim.yaml (`adaptune identify ... --expect THIS`): the EMPS
# benchmark's IDIM-LS recipe with decimation, as computed by the plain least squares of
# identify/emps_ols.h (tests/identify/emps_ols_test.cc). Units: kg, N s/m, N, N.
rtol: 1.0e-6
parameters:
  M: 95.10893511
  Fv: 203.5034388
  Fc: 20.39345274
  offset: -3.164807284
