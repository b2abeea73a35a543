# Actual XY-table, thesis §5.3 / App. E (slotine-li.md §3): steady-state Kalman one-step-ahead
# observer per axis, dlqe(A_d, G_d, C_d, Q, R) with K = A_d L.
# Run:  adaptune observer data/examples/observer_app_e.yaml [--json]
# UNITS: these are the thesis's numbers in its units as printed: state in mm (x, x' in mm, mm/s),
# force (and hence the process noise) in mN, so that mN / kg = mm/s^2 and B_d = [Ts^2/2; Ts]/P_m
# maps mN to mm. Q is in mN^2, R in mm^2. (The gains the thesis prints are not reproducible by
# any consistent convention; this file checks the dlqe convention, see docs/observer.md.)
description: "App. E: Kalman observer inputs of the actual XY-table, mm/mN units as printed"
sample_period_s: 0.008          # 1/125 s
axes:
  - {name: x, mass_kg: 46.5, Q: 3.0e8, R: 3.5e-6}   # P1 = 46.5 kg
  - {name: y, mass_kg: 4.3, Q: 1.3e7, R: 8.4e-5}    # P2 = 4.3 kg
