// Figures of pole analyses (`poles`) and of design runs (`design`): s-plane maps with the
// constraint region, loci over a time or Gamma sweep, the optimiser's objective history, the
// baseline and the optimum per scenario and the optimum's tracking errors. Plain data
// (data/figure.h); drawn by the caller.
#pragma once

#include <string>
#include <vector>

#include "data/figure.h"
#include "design/design_run.h"
#include "design/gamma_sweep.h"
#include "design/poles.h"
#include "design/sampled_map.h"

namespace adaptune {

// The region |lambda| <= omega_max, zeta >= zeta_min of the s-plane; a bound <= 0 (omega) or
// < 0 (zeta) is not drawn.
struct PoleRegion {
  double max_abs_rad_s = 0.0;
  double min_damping = -1.0;
  bool Any() const { return max_abs_rad_s > 0.0 || min_damping >= 0.0; }
};

// An s-plane map of the poles of every analysis (a frozen time, or a sweep whose points trace
// the loci), markers by pole kind, with `region` shaded.
plot::Figure PoleMapFigure(const std::vector<PoleAnalysis>& analyses, const PoleRegion& region,
                           const std::string& name, const std::string& title);

// A z-plane map of the sampled-loop map of a discrete-time law (design/sampled_map.h) at each
// analysed instant: the unit circle and the eigenvalues by kind (plant, controller, unmodelled),
// and a second panel zoomed on z = 1, where the eigenvalues of a fast control period cluster.
plot::Figure SampledMapFigure(const std::vector<SampledMapAnalysis>& analyses,
                              const std::string& name, const std::string& title);

// The Gamma sweep: the pole loci over the steps and the adaptation pole against Gamma^-1 with
// its limit (max_adaptation_fraction x control bandwidth).
std::vector<plot::Figure> GammaSweepFigures(const GammaSweepSummary& sweep,
                                            double max_adaptation_fraction);

// `design_history` (objective per evaluation and the best feasible so far), `design_scenarios`
// (baseline vs optimum per scenario), `design_errors` (the optimum's tracking errors per
// scenario, simulated again with logs) and, with pole constraints, `design_poles` (the optimum's
// poles with the constraint region).
std::vector<plot::Figure> DesignFigures(const DesignProblem& problem,
                                        const DesignRunSummary& summary);

}  // namespace adaptune
