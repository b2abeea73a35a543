# Excitation trajectory for the Franka Emika Panda (../shared/spec/serial-robots.md, "Excitation
# trajectory design"): the finite Fourier series of Swevers et al. (1997) with the paper's shape
# (Gaz et al. 2019: L = 5 harmonics of omega_f = 0.15 pi rad/s, 21 s, q(0) = gen_q0), its
# coefficients chosen to minimise the condition number of the base regressor (43 dynamic + 21
# friction base parameters of the project's Panda, as `identify` uses them) within the
# datasheet's position, velocity, acceleration and torque limits.
#
# Baseline: the paper's own coefficients (gen_params.txt, gen_q0.txt of the shared data set),
# measured with the same regressor on the same instants; they are also the starting point.
# Paths are relative to this file's folder, then to the current folder (run from the project
# root); override with --set baseline.coefficients_file=PATH --set baseline.q0_file=PATH.
#
#   adaptune excite data/examples/excite_panda.yaml -o traj.csv --coefficients excitation.yaml
#
# Every limit is checked three ways: as constraints at the design instants (10 Hz) and at the
# instants the refinement adds where the trajectory exceeds a margin between them; on the 1 kHz
# check grid; and in the closed loop: the Panda plant tracking the design under adaptive
# Slotine-Li (panda_slotine_li_excitation.yaml with its trajectory replaced by the design),
# its simulated q, q', q'' and commanded torques against the datasheet limits. Exit 1 when a
# limit is exceeded on the grid or in the loop.
description: "Panda excitation: min cond of the base regressor within the datasheet limits"
chain:
  dh: ../robots/panda_dh.yaml       # the URDF has no acceleration limits; the DH table has them
  base_parameters: {samples: 100, seed: 1}   # as identify_panda_idim.yaml
trajectory:
  harmonics: 5
  omega_f_rad_s: 0.47123889803846897   # 0.15 pi
  duration_s: 21
  q0_is: start                        # q(0) = q0 (the paper's q0, taken from the baseline)
  optimise_q0: false
sample_rate_hz: 10                    # 211 instants for the objective and the constraints
check_rate_hz: 1000                   # the limit check after the design (the robot's 1 kHz)
output_rate_hz: 1000                  # rows of the CSV table
limits:
  position_margin: 0.95               # fractions of each limit the design may use
  velocity_margin: 0.95
  acceleration_margin: 0.95
  torque_margin: 0.95
  torque: true                        # with the chain's nominal (placeholder) inertials unless
  # torque_parameters_file: fitted.yaml  # an `adaptune identify` result is given
objective: condition_number           # or neg_log_det
column_scaling: unit_norm             # or none (raw SI columns)
constraint_refinement:                # where the check grid exceeds a margin between the design
  rounds: 3                           # instants, those peaks become constraint instants and the
  evaluations: 500                    # design is solved again (evaluations per round); 0 = off
closed_loop:
  config: panda_slotine_li_excitation.yaml   # simulate config: plant, controller, sampling
  # Overrides of that config: the estimates start at the plant's values (the model the torque
  # limits use). From its 50 % the adaptation transient alone exceeds joint 2's acceleration
  # limit (docs/serial_chain.md, "Closed-loop check").
  set: ["controller.initial_estimates.fraction=1"]
  max_usage: 1.0                      # the usage of any limit the simulated loop may reach
optimizer:
  algorithm: cobyla
  max_evaluations: 3000
  seed: 1
baseline:
  type: fourier
  omega_f_rad_s: 0.47123889803846897
  duration_s: 21
  q0_is: start
  coefficients_file: ../shared/data/franka-panda-gaz2019/gen_params.txt
  q0_file: ../shared/data/franka-panda-gaz2019/gen_q0.txt
