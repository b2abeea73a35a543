// Minimisation of a black-box objective with inequality constraints over NLopt (local and
// global algorithms) and Ipopt, with multistart, evaluation/time budgets and batch evaluation.
// The objective comes from simulations, so the problem is stated as a batch evaluator: a batch of
// points can be evaluated in parallel threads (or later dispatched elsewhere) and the optimiser
// stays deterministic because results are consumed in the batch's order.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace adaptune {

// The solver module (NLopt/Ipopt backends, target adaptune_solvers) could not be loaded or is
// from another build: a setup error of the installation, not a failure of the optimisation.
class SolverModuleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The value of the objective and the constraints at one point.
struct Evaluation {
  double objective = 0.0;  // to be minimised [-]
  // c_i(x) <= 0 is feasible; size OptimizationProblem::num_constraints.
  std::vector<double> constraints;
  // false when the point could not be evaluated (e.g. a simulation blew up and the problem has
  // no finite penalty for it); the optimiser treats it as objective = +large, infeasible.
  bool ok = true;
};

// The derivatives at one point, in the optimiser's coordinates.
struct Derivatives {
  std::vector<double> objective;    // df/dx_j, size num_variables
  std::vector<double> constraints;  // dc_i/dx_j at [i * num_variables + j] (row-major)
  bool ok = true;                   // false: not available at this point (e.g. a failed run)
};

// minimise f(x) subject to lower <= x <= upper and c(x) <= 0. The coordinates are the
// optimiser's (already scaled, e.g. log10 of a rate); the caller maps them to physical values.
struct OptimizationProblem {
  int num_variables = 0;
  std::vector<double> lower;  // size num_variables, finite
  std::vector<double> upper;  // size num_variables, finite, > lower
  std::vector<double> x0;     // size num_variables, within the bounds
  int num_constraints = 0;
  std::vector<std::string> variable_names;    // for reports; size num_variables or empty
  std::vector<std::string> constraint_names;  // for reports; size num_constraints or empty
  // Evaluates every point of the batch; out->size() == points.size() on return. Must be
  // deterministic (same point, same result) and safe to call from one thread at a time; it may
  // itself use threads.
  std::function<void(const std::vector<std::vector<double>>& points, std::vector<Evaluation>* out)>
      evaluate_batch;
  // Optional: the exact derivatives of the objective and the constraints at every point of the
  // batch (out->size() == points.size()), for the gradient-based algorithms (slsqp, mma, lbfgs,
  // ipopt); the same contract as evaluate_batch. Empty: they differentiate evaluate_batch by
  // finite differences (fd_step_rel, fd_central).
  std::function<void(const std::vector<std::vector<double>>& points, std::vector<Derivatives>* out)>
      evaluate_derivatives;
  bool IsValid(std::string* why) const;
};

struct OptimizerProgress {
  int num_evaluations = 0;
  double best_objective = 0.0;  // of the best feasible point so far (+inf if none)
  double elapsed_s = 0.0;
};

struct OptimizerOptions {
  // One of: bobyqa, cobyla, sbplx, neldermead (NLopt local, derivative-free), slsqp, mma, lbfgs
  // (NLopt local, gradient-based), direct-l, crs2, isres, mlsl (NLopt global; mlsl runs
  // local_algorithm from its sample points), ipopt (interior point). The gradient-based ones use
  // OptimizationProblem::evaluate_derivatives when given, else finite differences of
  // evaluate_batch.
  std::string algorithm = "bobyqa";
  std::string local_algorithm = "bobyqa";  // the local optimiser of mlsl
  int max_evaluations = 200;               // total over all starts; > 0
  double max_time_s = 0.0;                 // wall-clock budget [s]; 0 = none; >= 0
  double x_tol_rel = 1e-6;                 // relative step tolerance [-]; >= 0
  double f_tol_rel = 1e-9;                 // relative objective tolerance [-]; >= 0
  // NLopt: the initial step per variable (optimiser coordinates; e.g. the size of the initial
  // simplex); empty = NLopt's default from the bounds and x0; else size num_variables, > 0.
  std::vector<double> initial_step;
  // Starts: x0 first, then num_starts - 1 points drawn uniformly in the bounds with seed.
  int num_starts = 1;  // >= 1
  std::uint64_t seed = 1;
  // Algorithms without native constraints (bobyqa, sbplx, neldermead, lbfgs, direct-l, crs2, mlsl)
  // minimise f + penalty_weight * sum(max(0, c_i)^2); cobyla, slsqp, mma, isres and ipopt take
  // the constraints natively.
  double penalty_weight = 1e4;   // >= 0
  double constraint_tol = 1e-6;  // a point is feasible when every c_i <= constraint_tol
  // Finite-difference gradients (ipopt, slsqp, mma, lbfgs without evaluate_derivatives):
  // forward-difference step relative to the bound range [-]; > 0.
  double fd_step_rel = 1e-6;
  // Finite-difference gradients: central differences (2n points per gradient, error O(h^2)) instead
  // of forward ones (n points, error O(h)).
  bool fd_central = false;
  // Called after every batch (on the calling thread); may be empty.
  std::function<void(const OptimizerProgress&)> progress;
  // For one optimisation run in step on several processes (docs/design.md "Running across
  // ranks"): given this process's reasons to stop (kStopTime | kStopInterrupt), returns those all
  // processes act on (their union), so that every process stops at the same evaluation; empty =
  // this process's own.
  std::function<int(int flags)> agree_stop;
  static constexpr int kStopTime = 1, kStopInterrupt = 2;
  bool IsValid(std::string* why) const;
};

struct OptimizerHistoryEntry {
  int evaluation = 0;          // 1-based count
  double objective = 0.0;      // at this evaluation
  double best_feasible = 0.0;  // best feasible objective so far (+inf if none)
};

struct OptimizerSummary {
  enum Status {
    kConverged,        // a tolerance was met
    kBudgetExhausted,  // max_evaluations or max_time_s reached (the best point is still usable)
    kInfeasible,       // no evaluated point satisfied the constraints
    kFailed,           // the backend failed (message says why)
  };
  Status status = kFailed;
  std::string raw_status;  // the backend's own status text (e.g. "NLOPT_XTOL_REACHED")
  std::string message;
  std::string algorithm;
  std::vector<double> x_best;          // best feasible point (or least infeasible when kInfeasible)
  Evaluation best;                     // its evaluation
  double initial_objective = 0.0;      // at x0
  int num_evaluations = 0;             // of evaluate_batch (points)
  int num_derivative_evaluations = 0;  // of evaluate_derivatives (points; each counts in the
                                       // max_evaluations budget as one evaluation)
  int num_starts = 0;
  double time_s = 0.0;
  std::vector<OptimizerHistoryEntry> history;
  // Stopped early by SIGINT/SIGTERM within an InterruptScope (data/interrupt.h): status is
  // kBudgetExhausted and x_best the best point so far.
  bool interrupted = false;
  bool IsSolutionUsable() const { return status == kConverged || status == kBudgetExhausted; }
  std::string BriefReport() const;  // one line
};

// Runs the chosen algorithm. Throws std::invalid_argument for an invalid problem or options, and
// SolverModuleError (a std::runtime_error) when the module holding the NLopt and Ipopt backends
// (adaptune_solvers,
// loaded on the first call; docs/optimizer.md) cannot be loaded; solver outcomes are statuses in
// the summary.
OptimizerSummary Minimize(const OptimizationProblem& problem, const OptimizerOptions& options);

// For a shared object that embeds the optimiser (the Python module, cli/python) and whose running
// program is an interpreter: the path of the solver module relative to that object replaces the
// one relative to the running program (step 2 of the search in design/optimizer.cc); "" drops
// that step, leaving ADAPTUNE_SOLVERS_MODULE and the loader's search. Call before the first
// Minimize.
void SetSolversModuleCandidate(const std::string& file);

}  // namespace adaptune
