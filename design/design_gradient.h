// Exact derivatives of a design point's scenario figures with respect to the decision variables
// (docs/design.md, "Exact gradients"). Each scenario's closed loop runs once more with the
// controller's parameters theta = (Kd, Lambda, Gamma^-1, a_hat(0)) as forward-mode ceres::Jets
// seeded with d theta / d values, through the Slotine-Li/PD law (models/slotine_li.h), the
// zero-order hold, the forward-Euler update of the estimates and the plant's fixed-step RK4 (or
// Euler) integration: one run gives the tracking-error figures and their derivatives, exact for
// the discretised loop up to rounding (not difference quotients). Where the loop is not smooth the
// run takes one branch: max |e| differentiates the first sample of the maximum, a saturated
// command and Coulomb sign(v) have derivative zero (subgradients; docs/design.md lists them).
//
// Covered: the Slotine-Li / PD family in sampled mode with RK4 or Euler, variables on its gains
// (omega0_rad_s, beta, Kd, Lambda, Kp), Gamma^-1 entries and the PD's friction_compensation,
// objective terms at the control instants and the peak-command constraint; ideal sensors (rates
// measured or by backward difference). Anything else (RFPT,
// continuous mode, Dormand-Prince, sensors, observers, disturbances, `at: all` terms, other
// paths) is reported by PlanExactGradients and left to finite differences.
#pragma once

#include <string>
#include <vector>

#include "data/sim_config.h"
#include "design/design_problem.h"

namespace adaptune {

// The most decision variables the exact path takes (the largest Jet dimension built).
inline constexpr int kMaxExactGradientVariables = 16;

// One variable path as the law's parameters see it.
struct GainPath {
  enum Kind {
    kOmega0,               // gains.omega0_rad_s: Kd = 2 beta omega0 I, Lambda = omega0 / (2 beta)
    kBeta,                 // gains.beta
    kKd,                   // gains.Kd of the {Kd, Lambda} form
    kKdWithKp,             // gains.Kd of the {Kp, Kd} form (Lambda = Kp / Kd)
    kLambda,               // gains.Lambda
    kKp,                   // gains.Kp
    kGammaInv,             // gamma_inv
    kFrictionCompensation  // pd friction_compensation: a_hat(0) = f x the model's friction terms
  };
  Kind kind = kOmega0;
  int index = -1;  // axis or parameter; -1 = every one
};

struct ExactGradientPlan {
  std::string unsupported;  // "" = exact gradients available; else why not (for the report)
  std::vector<std::vector<GainPath>> paths;  // per variable
  bool Supported() const { return unsupported.empty(); }
};

// Checks the problem (its base and every scenario built at x0) against what the exact path
// covers and maps the variables' paths.
ExactGradientPlan PlanExactGradients(const DesignProblem& problem);

// theta = [Kd (axes), Lambda (axes), Gamma^-1 (params), a_hat(0) (params)] of `config` and
// d theta / d values (physical), row-major theta.size() x num_variables.
struct GainSensitivity {
  int num_variables = 0;
  std::vector<double> theta;
  std::vector<double> d;
};
GainSensitivity ControllerSensitivity(const ExactGradientPlan& plan, const SimulationConfig& config,
                                      const std::vector<double>& values);

// One scenario's figures with their derivatives with respect to the variable values.
struct ScenarioDerivatives {
  bool ok = false;                   // the run stayed bounded (else no derivatives)
  double value = 0.0;                // ScenarioResult::value as this run computes it [-]
  std::vector<double> d_value;       // size num_variables
  std::vector<double> peak_command;  // max |tau_i| per input [input unit]
  std::vector<std::vector<double>> d_peak_command;  // per input, size num_variables
};

// Runs the scenario `config` with `options` (the evaluator's: window set) and differentiates its
// ScenarioResult::value (the objective terms and the effort) and peak commands.
ScenarioDerivatives DifferentiateScenario(const DesignObjective& objective,
                                          const SimulationConfig& config,
                                          const SimulationOptions& options,
                                          const GainSensitivity& gains);

// One objective term's value weight * figure / scale from the error figures of its output (IAE:
// mean |e| x span_s), for doubles and Jets alike.
template <typename T>
T TermValue(const ObjectiveTerm& term, const T& max_abs, const T& mean_abs, const T& rms,
            double span_s) {
  T figure = max_abs;
  switch (term.metric) {
    case ObjectiveTerm::kMaxAbs:
      figure = max_abs;
      break;
    case ObjectiveTerm::kMeanAbs:
      figure = mean_abs;
      break;
    case ObjectiveTerm::kRms:
      figure = rms;
      break;
    case ObjectiveTerm::kIae:
      figure = mean_abs * span_s;  // rectangle rule over the samples
      break;
  }
  return term.weight * figure / term.scale;
}

}  // namespace adaptune
