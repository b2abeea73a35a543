#!/usr/bin/python3
"""Scripted design with the adaptune Python module (docs/python.md).

Thesis §4.4 on the simulated flexible XY-table: choose the motor/end-effector feedback weighting
W_m of a PD loop for the smallest maximum end-effector x error, then check the designed
controller in simulation and its frozen-time poles, and compare it with pure motor feedback.

Run from the project root after a build (the module is build/python/adaptune*.so):

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/python_design.py

or, with the Debian packages installed, `python3 python_design.py /usr/share/adaptune/examples`.
"""

import os
import sys

import numpy as np

import adaptune

here = os.path.dirname(os.path.abspath(__file__))
examples = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "data", "examples")
problem = os.path.join(examples, "design_xy_flex_weighting.yaml")

# 1. Design: the optimiser's best W_m within a budget of 25 simulations.
design = adaptune.design(problem, set=["optimizer.max_evaluations=25"])
print(f"design: {design['status']} after {design['optimizer']['evaluations']} evaluations")
for name, value in design["gains"].items():
    print(f"  {name} = {value:.4f}")
objective = design["objective"]
print(f"  objective {objective['baseline']:.4f} (baseline) -> {objective['optimum']:.4f}, "
      f"ratio {objective['ratio']:.3f}")

# 2. Simulate the designed controller config (what `adaptune design -o` writes) and the baseline.
designed = adaptune.simulate(text=design["controller_yaml"])
baseline = adaptune.simulate(os.path.join(examples, "xy_flex_4_4_pd_weight_40_60.yaml"),
                             set=["controller.motor_weight=1", "controller.end_effector_weight=0"])
for label, run in (("motor only", baseline), ("designed", designed)):
    e = run["log"]["e_x_ee"]  # end-effector x error, in run["log_units"]["e_x_ee"] (m)
    t_peak = run["time"][np.argmax(np.abs(e))]
    print(f"{label:>10}: max|e_x_ee| = {np.max(np.abs(e)) * 1e3:.3f} mm at t = {t_peak:.3f} s, "
          f"rms {np.sqrt(np.mean(e ** 2)) * 1e3:.3f} mm")

# 3. Frozen-time poles of the designed loop at t = 0.5 s.
path = os.path.join(os.getcwd(), "designed_weighting.yaml")
with open(path, "w") as f:
    f.write(design["controller_yaml"])
try:
    poles = adaptune.poles(path, at=0.5, mode="pd")
finally:
    os.remove(path)
lam = poles["eigenvalues"]
print(f"poles at t = 0.5 s: {'stable' if poles['stable'] else 'UNSTABLE'}, "
      f"slowest |Re| = {np.min(np.abs(lam.real[lam.real != 0])):.3f} rad/s, "
      f"least damping {min(p['damping_ratio'] for p in poles['poles']):.3f}")
