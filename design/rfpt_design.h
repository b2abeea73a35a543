// What `design` needs to know about the RFPT family (docs/design.md, "RFPT and MRAC bases"): the
// controller types it takes, the sign rule on the decision variables (rfpt.md §2.1), and the
// estimate of the contraction factor G' from a logged run.
//
// The contraction estimate. The per-cycle ratio G_est(n) = Δr(n) / Δr(n-1) that the controllers
// log (Δr(n) = r(n) - r(n-1), r the deformed input) measures G' only while the iteration is away
// from its fixed point; once it has converged (a few cycles at 1 ms), the increments are the
// drift of the moving fixed point, the ratio sits at 1 whatever G' is, and it spikes when Δr(n-1)
// crosses zero. The least-squares ratio over a window,
//   G'_est = sum_n Δr(n)·Δr(n-1) / sum_n |Δr(n-1)|^2,
// weights every cycle by its denominator squared: the cycles with a large residual (the start-up,
// a disturbance step) dominate, the tiny denominators that make the raw ratio spike carry no
// weight, and no floor is needed. Δr is a vector for the MIMO law (one estimate for the vector
// iteration) and a scalar per deformed axis for the component-wise SISO law (one estimate per
// axis); the constraint takes the largest |G'_est|.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "data/sim_config.h"
#include "data/yaml_reader.h"
#include "design/design_problem.h"
#include "models/simulator.h"

namespace adaptune {

// slotine_li, pd and the discrete-time types rfpt, rfpt_underactuated, rfpt_mimo, rfpt_mrac,
// mrac_lyapunov.
bool IsDesignableController(const std::string& type);
// True for the discrete-time types (everything design takes except slotine_li and pd).
bool IsRfptFamily(const std::string& type);

// The RFPT rules on the variables `vf` (parsed into `vars`) of a base of controller type `type`
// (document `base`, with the variables at x0): a variable on controller.B is refused (B = +/-1 is
// fixed by the sign rule, not a continuous variable); a variable on controller.K of the SISO
// laws and the novel MRAC must keep sign(B K) = -1 over its whole range [lower, upper]; and every
// variable's lower and upper bound must give a valid controller (the other variables at x0), so
// that no point of the box fails to build. Throws ConfigError naming the variable's field, the
// value and the rule.
void CheckRfptVariables(const DesignProblem& problem, const std::string& type, const Field& vf);

// The log channels of the deformed input of the base's controller, one group per fixed-point
// iteration (SISO: r_<axis> per deformed axis; MIMO: every r_<axis> in one group; novel MRAC:
// Q_def_<axis> per axis). Throws std::invalid_argument saying why the controller has no
// fixed-point iteration to constrain (slotine_li, pd, mrac_lyapunov, a non-adaptive baseline).
std::vector<std::vector<std::string>> ContractionChannels(const SimulationConfig& base,
                                                          const YAML::Node& base_node);

// max over the groups of |G'_est| (header comment) from the log rows with t in window_s (empty:
// every row; the increments Δr(n), Δr(n-1) of a row need the two rows before it). NaN when a
// channel is missing, fewer than three rows fall in the window or sum |Δr(n-1)|^2 = 0.
double EstimateContraction(const SimulationLog& log,
                           const std::vector<std::vector<std::string>>& channels,
                           const std::vector<double>& window_s);

}  // namespace adaptune
