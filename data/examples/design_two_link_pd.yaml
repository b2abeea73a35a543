# Gains of the two-link arm's PD (two_link_pd.yaml): Kd and Lambda per joint for the smallest
# RMS tracking error of both joints over [2, 4] s, every run bounded. Coulomb friction is off so
# the objective is smooth.
description: "two-link arm PD: (Kd, Lambda) per joint for the smallest RMS error"
base:
  config: two_link_pd.yaml
  set:
    plant.parameters: {fc_1: 0, fc_2: 0}
    duration_s: 4.0
    metrics: {window_s: [2, 4]}
variables:
  - {name: Kd1, path: controller.gains.Kd.0, lower: 5, upper: 60, x0: 20}
  - {name: Kd2, path: controller.gains.Kd.1, lower: 2, upper: 30, x0: 10}
  - {name: Lambda1, path: controller.gains.Lambda.0, lower: 1, upper: 20, x0: 5}
  - {name: Lambda2, path: controller.gains.Lambda.1, lower: 1, upper: 20, x0: 5}
objective:
  terms:
    - {output: q1, metric: rms, scale: 0.01}   # [rad]
    - {output: q2, metric: rms, scale: 0.01}
constraints:
  all_stable: true
optimizer:
  algorithm: bobyqa
  max_evaluations: 60
  seed: 1
