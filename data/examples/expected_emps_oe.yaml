# Regression check for identify_emps_oe.yaml (`adaptune identify ... --expect THIS`): the EMPS
# closed-loop output-error fit from the idim start, as measured (docs/identify.md, shipped specs).
# The Coulomb sign makes the cost slightly rippled (docs/output_error.md), hence rtol 1e-5 rather
# than the idim file's 1e-6. Units: kg, N s/m, N, N.
rtol: 1.0e-5
parameters:
  M: 95.03446094
  Fv: 206.5912158
  Fc: 20.16659664
  offset: -3.173893733
