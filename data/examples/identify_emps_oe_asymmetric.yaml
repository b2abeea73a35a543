# EMPS benchmark, output error in closed loop with direction-dependent friction (the paper's
# asymmetric model, no offset): as identify_emps_oe.yaml, but M, Fv_pos, Fc_pos, Fv_neg, Fc_neg
# are fitted, starting from the idim fit of identify_emps_idim_asymmetric.yaml's recipe. The
# plant's friction parameters are named like the regressor's so that idim's values carry over. The PULSES run is simulated with the fitted parameters as
# the validation. Paths are relative to this file's folder, then to the current folder (run from
# the project root); override with --set runs.0.file=PATH.
description: "EMPS output error, closed loop, asymmetric friction (no offset), from idim"
method: oe
model: emps_asymmetric                # idim model of oe.initial: idim: M [kg], Fv_pos, Fv_neg [N s/m], Fc_pos, Fc_neg [N]
runs:
  - {file: ../shared/data/emps/DATA_EMPS.mat, label: DATA_EMPS, role: estimation}
  - {file: ../shared/data/emps/DATA_EMPS_PULSES.mat, label: DATA_EMPS_PULSES, role: validation}
channels:
  time: t                             # s
  axes:
    - {position: qm, force: vir, force_scale: gtau, unit: N}   # qm [m]; tau = gtau [N/V] * vir [V]
preprocessing:                        # the idim starting point: the benchmark recipe
  sample_period_s: 0.001
  lowpass: {order: 4, cutoff_hz: 100}
  trim: {start_samples: 49}
  decimate: 10
idim:
  noise_variance: matlab_std
oe:
  plant:
    model: emps                       # M q'' = tau - F(q') - offset
    parameters: {offset: 0}           # held at 0 [N], as the benchmark's asymmetric model
    friction:                         # Fc+ sign + Fv+ q' for q' > 0, Fc- sign + Fv- q' for q' < 0
      q: {kind: asymmetric, names: [Fc_pos, Fv_pos, Fc_neg, Fv_neg]}
  initial: idim                       # start from the idim estimate of the spec above
  excitation: emps_cascade            # v = sat_10V(kp kv (qg - q) - kv dq_hat), tau = gtau v
  cascade: {kp: kp, kv: kv, gtau: gtau, saturation_V: 10}   # run scalars [1/s, V/(m/s), N/V]; V
  channels:
    outputs: {q: qm}                  # simulated q [m] against the measured qm [m]
    reference: qg                     # position reference [m]
    command: {tau: {channel: vir, scale: gtau}}   # logged force [N] (for command_weight > 0 and reports)
  sample_period_s: 0.001              # the nominal 1 kHz period (the stored t jitters by 4e-8 s)
  initial_state: {q: qm, q_dot: 0}    # q(0) = qm at the first sample [m]; at rest [m/s]
  estimate:                           # free parameters [kg, N s/m, N, N s/m, N]; offset fixed
    M: {lower: 1}
    Fv_pos: {lower: 0}
    Fc_pos: {lower: 0}
    Fv_neg: {lower: 0}
    Fc_neg: {lower: 0}
  options:
    substeps: 1                       # RK4 steps per 1 ms sample
    max_iterations: 100
