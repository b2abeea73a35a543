# Thesis §4.4 (slotine-li.md §2): the simulated flexible XY-table under PD (omega0 = 10 rad/s,
# beta = 1) on trajectory (4.8) with Coulomb friction; choose the motor/end-effector feedback
# weighting W_m (W_e = 1 - W_m) that gives the smallest maximum end-effector x error. The thesis
# found about 40 % motor / 60 % end effector. The thesis reports pure end-effector feedback
# (W_m = 0) as unstable; in this model it stays bounded over the run but tracks worse.
description: "§4.4 PD weighting W_m for the smallest max end-effector x error, (4.8)"
base: xy_flex_4_4_pd_weight_40_60.yaml
variables:
  - name: W_m                          # [-] motor weight; W_e = 1 - W_m
    path: controller.motor_weight
    complement_path: controller.end_effector_weight
    lower: 0.0
    upper: 1.0
    x0: 1.0                            # baseline: motor feedback only
objective:
  terms:
    - {output: x_ee, metric: max_abs, scale: 0.01}   # max |x_ee - x_d| / 1 cm
constraints:
  all_stable: true
optimizer:
  algorithm: cobyla
  max_evaluations: 40
  x_tol_rel: 1.0e-4
  seed: 1
