# Poles of the Panda under adaptive Slotine-Li about a working point (docs/poles.md,
# docs/serial_chain.md):
#   adaptune poles data/examples/poles_panda_adaptive.yaml --at 0 --mode adaptive
# The linearised loop has the 14 plant states (q, q') and the 64 estimates a_hat (43 base
# parameters + 21 friction): 78 states, differentiated in three passes of 32 state directions.
# At rest at q_wp = (0, 0, 0, -1.6, 0, 1.6, 0.8) rad, s = 0, so a_hat' = -Gamma Y^T s moves only
# along the 7 directions Y(q_wp, 0, 0, 0) excites: the other 57 estimate directions are poles at
# 0 (marginal), and the 14 + 7 others are the PD poles coupled to the adaptation.
description: "Panda adaptive Slotine-Li poles at rest at a working point (78 states)"
plant:
  model: serial_chain
  chain: ../robots/panda.urdf
controller:
  type: slotine_li
  model: serial_chain
  gains: {Kd: 10, Lambda: 5}         # N m s/rad, 1/s per joint
  gamma_inv: 1                       # Gamma = diag(1) for every base parameter (SI units)
trajectory: {type: constant, q: [0, 0, 0, -1.6, 0, 1.6, 0.8], duration_s: 1}
sampling: {mode: sampled, period_s: 0.001}
