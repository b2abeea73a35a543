# Franka Emika Panda, exciting trajectory 1 of Gaz et al. 2019 (RA-L 4(4), real robot; the log is
# in ../shared/data/franka-panda-gaz2019/, README there). IDIM least squares of
#   tau = Y_b(q, q', q'') beta + fv q' + fc sign(q') + fo
# in the chain's 43 base parameters plus 21 friction parameters (64), from the project's Panda
# URDF (kinematics from the modified-DH table of the README), then the physically feasible fit
# (log-Cholesky pseudo-inertias). The paper's classical LS: condition number 121.88, relative
# error 1.41 % (../shared/spec/serial-robots.md); its filter settings are not published, so every
# choice below is ours and is repeated in the report JSON.
#
# Log format (data-set specific, hence here): four text files, one number per line, the seven
# joints interleaved joint-fastest; t in s, q in rad, q' in rad/s (measured by the robot),
# tau in N m (link-side torque sensors). Paths are relative to this file's folder, then to the
# current folder (run from the project root); override with --set runs.0.text_files.0.file=PATH.
description: "Panda IDIM-LS on the base parameters + friction, then the feasible fit"
method: idim
model:
  serial_chain:
    urdf: ../robots/panda.urdf        # gravity -9.81 m/s^2 along base z
    base_parameters: {samples: 100, seed: 1}
    feasible: {enabled: true, start_eigenvalue_floor: 0.2}   # 1e-3 (default) starts at the boundary: +34 % residual after 500 iterations
runs:
  - label: gaz2019_trajectory_1
    role: estimation
    text_files:
      - {file: ../shared/data/franka-panda-gaz2019/exciting_traj_time.txt, channels: [t], unit: s}
      - file: ../shared/data/franka-panda-gaz2019/exciting_traj_positions.txt
        channels: [q1, q2, q3, q4, q5, q6, q7]
        unit: rad
      - file: ../shared/data/franka-panda-gaz2019/exciting_traj_torques.txt
        channels: [tau1, tau2, tau3, tau4, tau5, tau6, tau7]
        unit: N m
channels:
  time: t
  axes:
    - {position: q1, force: tau1}
    - {position: q2, force: tau2}
    - {position: q3, force: tau3}
    - {position: q4, force: tau4}
    - {position: q5, force: tau5}
    - {position: q6, force: tau6}
    - {position: q7, force: tau7}
preprocessing:
  # The robot samples on whole 1 ms ticks and the logged times jitter by ~0.3 ms around them:
  # stale repeats (1131 samples) are dropped, the times snapped to the tick, and the record
  # interpolated onto the uniform 1 ms grid on those times (gaps up to 8.8 ms are bridged).
  drop_repeated_samples: true
  snap_time_s: 0.001
  resample_s: 0.001
  # Positions: zero-phase 4th-order Butterworth at 10 Hz (the excitation's highest harmonic is
  # 5 x 0.075 Hz); q' and q'' by central differences of the filtered positions, so q, q', q''
  # and tau share one time base (the robot's measured velocity lags them by ~5 ms).
  lowpass: {order: 4, cutoff_hz: 10}
  trim: {start_samples: 100, end_samples: 100}   # the filters' edges
  # Regressor columns and torques decimated by 10 in parallel (zero-phase Chebyshev I, 40 Hz),
  # the torque-side low-pass of the README's recommendation.
  decimate: 10
idim:
  loss: squared
