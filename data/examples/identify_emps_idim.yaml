# EMPS benchmark (Janot, Gautier, Brunot 2019): IDIM-LS of tau = M q'' + Fv q' + Fc sign(q') + offset
# with the benchmark's recipe (../shared/data/emps/README.md): tau = gtau * vir, zero-phase 4th-order
# Butterworth at 100 Hz on qm, central differences twice (dt = 1 ms), drop the first 49 samples,
# decimate every column and the force by 10 (MATLAB decimate), least squares, sigma = std(e) sqrt(diag((X^T X)^-1)).
# Cross-test on DATA_EMPS_PULSES. Paths are relative to this file's folder, then to the current
# folder (run from the project root); override with --set runs.0.file=PATH.
description: "EMPS IDIM-LS, symmetric friction, benchmark recipe with decimation"
method: idim
model: emps                           # parameters M [kg], Fv [N s/m], Fc [N], offset [N]
runs:
  - {file: ../shared/data/emps/DATA_EMPS.mat, label: DATA_EMPS, role: estimation}
  - {file: ../shared/data/emps/DATA_EMPS_PULSES.mat, label: DATA_EMPS_PULSES, role: validation}
channels:
  time: t                             # s
  axes:
    - {position: qm, force: vir, force_scale: gtau, unit: N}   # qm [m]; tau = gtau [N/V] * vir [V]
preprocessing:
  sample_period_s: 0.001              # the nominal 1 kHz period (the stored t jitters by 4e-8 s)
  lowpass: {order: 4, cutoff_hz: 100}
  trim: {start_samples: 49}           # keep samples 50..N (1-based), as the reference script
  decimate: 10                        # Chebyshev I order 8, 0.05 dB, zero phase, end-aligned
idim:
  loss: squared
  noise_variance: matlab_std          # the benchmark script's std(e)
