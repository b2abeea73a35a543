# Franka Emika Panda (data/robots/panda.urdf) under adaptive Slotine-Li tracking the excitation
# trajectory of the shared log (serial-robots.md: L = 5 harmonics of omega_f = 0.15 pi rad/s,
# 21 s, the coefficients gen_params.txt and q0 gen_q0.txt of Gaz et al. 2019, q(0) = q0 as the
# robot was commanded). The estimates adapt the 43 base parameters + 21 friction parameters
# from 50 % of the plant's values. The coefficient files are read from the shared data set
# beside the project (../shared/data); elsewhere give them with
#   --set trajectory.coefficients_file=PATH --set trajectory.q0_file=PATH
# With the identified arm (`adaptune identify data/examples/identify_panda_idim.yaml -o
# panda_fit.yaml`, the feasible fit): --set plant.parameters_file=$PWD/panda_fit.yaml.
# The optimised excitation (`adaptune excite data/examples/excite_panda.yaml --coefficients
# c.yaml`) is a trajectory of the same type: the `trajectory:` section of c.yaml replaces this one.
description: "Panda, Slotine-Li from 50 % estimates on the log's Fourier excitation (21 s)"
plant:
  model: serial_chain
  chain: ../robots/panda.urdf
controller:
  type: slotine_li
  model: serial_chain
  gains: {Kd: 10, Lambda: 5}         # N m s/rad, 1/s per joint
  gamma_inv: 1                       # Gamma = diag(1) for every base parameter (SI units)
  initial_estimates: {fraction: 0.5}
trajectory:
  type: fourier
  omega_f_rad_s: 0.47123889803846897   # 0.15 pi
  duration_s: 21
  q0_is: start
  coefficients_file: ../../../shared/data/franka-panda-gaz2019/gen_params.txt
  q0_file: ../../../shared/data/franka-panda-gaz2019/gen_q0.txt
sampling: {mode: sampled, period_s: 0.001}   # 1 kHz, the Panda's control rate
integrator: {method: rk4, substeps: 1}
duration_s: 21
metrics: {window_s: [10, 21]}      # after the estimates have settled
