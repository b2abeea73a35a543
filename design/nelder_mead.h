// The reference Nelder-Mead simplex search of benchmark W2 (../shared/spec/benchmarks.md): the
// classic method with reflection, expansion, outside/inside contraction and shrink, in the exact
// order of operations of scipy.optimize.minimize(method='Nelder-Mead') (no bounds, not adaptive),
// with an exact evaluation budget, so that a design can be compared number for number with that
// reference. NLopt's LN_NELDERMEAD (design/optimizer.h) differs in its details.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace adaptune {

struct NelderMeadOptions {
  // The search stops when the next evaluation would be number max_evaluations + 1, also in the
  // middle of a shrink, so exactly max_evaluations are made unless a tolerance stops it first.
  int max_evaluations = 200;  // > 0
  double reflection = 1.0;    // rho [-]; > 0
  double expansion = 2.0;     // chi [-]; > 1 and > rho
  double contraction = 0.5;   // psi [-]; in (0, 1)
  double shrink = 0.5;        // sigma [-]; in (0, 1)
  // Initial simplex: x0 and x0 + initial_step_rel * x0_i * e_i (or zero_step * e_i where
  // x0_i = 0), i = 1..n.
  double initial_step_rel = 0.05;  // [-]; != 0
  double zero_step = 0.00025;      // [unit of x_i]; != 0
  // When true, stop once max_j,i |x_j,i - x_best,i| <= x_tol and max_j |f_j - f_best| <= f_tol
  // over the simplex vertices (scipy's xatol/fatol test); W2 runs with tolerances off.
  bool stop_on_tolerances = false;
  double x_tol = 1e-4;  // [unit of x]; >= 0
  double f_tol = 1e-4;  // [unit of f]; >= 0
  bool IsValid(std::string* why) const;
};

struct NelderMeadSummary {
  enum Status {
    kConverged,        // the tolerance test was met (only with stop_on_tolerances)
    kBudgetExhausted,  // max_evaluations were made
  };
  Status status = kBudgetExhausted;
  std::vector<double> x_best;  // the best evaluated point (the first of equal ones)
  double f_best = 0.0;
  double f_x0 = 0.0;  // at the start point
  int num_evaluations = 0;
  int iterations = 0;  // simplex updates begun (scipy's count minus one)
  int num_shrinks = 0;
  std::vector<double> history;      // f of every evaluation in order, size num_evaluations
  std::string BriefReport() const;  // one line
};

// Minimises f from x0 (size >= 1). f must be deterministic; non-finite values compare as IEEE
// doubles do (NaN is never better). Throws std::invalid_argument for invalid options or an
// empty x0.
NelderMeadSummary NelderMead(const std::function<double(const std::vector<double>&)>& f,
                             const std::vector<double>& x0, const NelderMeadOptions& options);

}  // namespace adaptune
