// The EMPS benchmark run as an output-error problem (../shared/data/emps/README.md): the
// closed-loop cascade P/P controller driven by the logged reference qg, matching the measured
// position qm (and optionally the drive force gtau vir).
#pragma once

#include "data/logged_run.h"
#include "identify/output_error.h"

namespace adaptune {

// How the EMPS run is turned into an OutputErrorProblem.
struct EmpsOutputErrorOptions {
  bool asymmetric = false;  // friction kind `asymmetric` (Fcp, Fvp, Fcn, Fvn) instead of Fc, Fv
  // Starting values [kg, N s/m, N, N] (defaults: the idim estimate of the decimated recipe).
  // Asymmetric: Fc and Fv start both directions.
  double M = 95.109, Fv = 203.50, Fc = 20.393, offset = -3.165;
  double sample_period_s = 1e-3;  // the nominal 1 kHz period (the stored t jitters) [s]
};

// Plant emps, outputs {"q"}, excitation kEmpsCascade with kp, kv, gtau from the run's scalars
// (the benchmark values when absent), one run: reference = qg, measured = qm, command =
// gtau vir [N], initial state [qm(0), 0]. Estimates M, Fv, Fc, offset (asymmetric: M, Fvp, Fcp,
// Fvn, Fcn with the offset held at 0, as the benchmark's asymmetric model). Throws
// std::invalid_argument naming the file when a channel is missing.
OutputErrorProblem MakeEmpsOutputErrorProblem(const LoggedRun& run,
                                              const EmpsOutputErrorOptions& options = {});

}  // namespace adaptune
