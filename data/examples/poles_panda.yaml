# Poles of the Panda under PD about a working point (docs/poles.md):
#   adaptune poles data/examples/poles_panda.yaml --at 0 --mode pd
# At rest at q_wp = (0, 0, 0, -1.6, 0, 1.6, 0.8) rad the loop is M(q_wp) e'' + Kd e' + Kp e = 0
# linearised with gravity's stiffness dg/dq: 14 poles. The adaptive loop (14 + 64 states) is
# data/examples/poles_panda_adaptive.yaml (a slotine_li controller with Gamma).
description: "Panda PD poles at rest at a working point"
plant:
  model: serial_chain
  chain: ../robots/panda.urdf
controller:
  type: pd
  model: serial_chain
  gains: {Kd: 10, Lambda: 5}
trajectory: {type: constant, q: [0, 0, 0, -1.6, 0, 1.6, 0.8], duration_s: 1}
sampling: {mode: sampled, period_s: 0.001}
