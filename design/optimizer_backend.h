// The boundary between the optimiser core (design/optimizer.cc) and the NLopt and Ipopt backends
// (design/optimizer_nlopt.cc, design/optimizer_ipopt.cc). The backends are built as the module
// adaptune_solvers (a shared object loaded with dlopen on the first Minimize call), so that the
// programs stay free of libnlopt, libipopt and what Ipopt pulls in (MUMPS, SCOTCH) until an
// optimiser actually runs: `adaptune simulate`, `identify` and `poles` never load them.
// See docs/optimizer.md, "How the backends are loaded".
//
// Internal to design/: only optimizer.cc and the module's sources include this header. The core
// and the module are built together from the same sources by the same compiler, so C++ types
// may cross the boundary; the module calls back into the core only through the virtual functions
// of SolverEvaluator (the module links no symbol of the executable), and it reports any exception
// of a start (from evaluate_batch, an allocation, Ipopt) as StartOutcome::error rather than
// letting it cross the boundary (optimizer_solvers.cc).
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "design/optimizer.h"

namespace adaptune::optimizer_internal {

// What the backends see for a point that could not be evaluated (Evaluation::ok == false or a
// non-finite value): a large finite number, because some model-based methods (BOBYQA, COBYLA)
// break down on infinities.
inline constexpr double kFailedValue = 1e20;

// The core's evaluator of one Minimize call as the backends see it: budgets, cache and the
// values they minimise. Implemented by the core (design/optimizer.cc).
class SolverEvaluator {
 public:
  virtual ~SolverEvaluator() = default;
  // Evaluates the batch (cached points are free); false, evaluating nothing, when the new points
  // would exceed the current limit or the time budget is used up. May throw what evaluate_batch
  // throws.
  virtual bool Evaluate(const std::vector<std::vector<double>>& points,
                        std::vector<Evaluation>* out) = 0;
  // True when no further evaluation can be made (share, budget or time).
  virtual bool MustStop() = 0;
  virtual bool limit_reached() const = 0;
  virtual bool time_exhausted() const = 0;
  virtual int limit() const = 0;  // evaluations beyond it are refused (this start's share)
  virtual int count() const = 0;  // evaluations made so far
  virtual double ElapsedS() const = 0;
  // f + penalty_weight * sum(max(0, c_i)^2), f, c_i; kFailedValue for a failed evaluation.
  virtual double Penalised(const Evaluation& e) const = 0;
  virtual double Objective(const Evaluation& e) const = 0;
  virtual double Constraint(const Evaluation& e, int i) const = 0;
  // The derivatives at x (clamped into the bounds by the caller): OptimizationProblem::
  // evaluate_derivatives when the problem has it, else finite differences of Evaluate (one batch
  // of n or 2n points, OptimizerOptions::fd_step_rel / fd_central; steps that would leave the
  // bounds are taken backwards). False when the derivatives are not available: d->ok false when
  // the point (or a difference point) could not be evaluated, d->ok true when the budget or the
  // time is used up (nothing evaluated). May throw.
  virtual bool Differentiate(const std::vector<double>& x, Derivatives* d) = 0;
  // Points one Differentiate call costs in the budget (1 with exact derivatives, else n or 2n).
  virtual int DerivativeCost() const = 0;
};

// How one start ended.
struct StartOutcome {
  enum Kind { kConverged, kBudget, kFailed } kind = kFailed;
  std::string raw_status;
  std::string detail;  // why it failed, or a note on a usable stop (roundoff, tiny step)
  // An exception thrown by evaluate_batch during the start; the core rethrows it.
  std::exception_ptr error;
};

// One NLopt start: the algorithm names are those of OptimizerOptions (already validated).
struct NloptStart {
  std::string algorithm;        // bobyqa, cobyla, ..., mlsl
  std::string local_algorithm;  // mlsl's local optimiser
  bool native_constraints = false;
  bool stochastic = false;  // seeded with nlopt_srand(seed)
  std::uint64_t seed = 1;
};

// Bumped whenever a type above or the table below changes, so that a module from another build
// is refused with a clear message instead of crashing.
inline constexpr int kSolversAbiVersion = 2;

// The sizes of the types that cross the boundary, as a second check that the module and the
// program were built from the same sources (a forgotten version bump, a stale module found
// first on LD_LIBRARY_PATH).
struct SolverTypeSizes {
  std::size_t problem, options, evaluation, outcome, nlopt_start;
  bool operator==(const SolverTypeSizes&) const = default;
};
inline constexpr SolverTypeSizes kSolversTypeSizes = {sizeof(OptimizationProblem),
                                                      sizeof(OptimizerOptions), sizeof(Evaluation),
                                                      sizeof(StartOutcome), sizeof(NloptStart)};

struct SolverTable {
  int abi_version;
  std::size_t table_size;  // sizeof(SolverTable) in the module
  SolverTypeSizes type_sizes;
  StartOutcome (*run_nlopt)(const OptimizationProblem& problem, const OptimizerOptions& options,
                            const NloptStart& start, std::vector<double> x,
                            SolverEvaluator* evaluator);
  StartOutcome (*run_ipopt)(const OptimizationProblem& problem, const OptimizerOptions& options,
                            std::vector<double> x, SolverEvaluator* evaluator);
};

// The module's backends (defined in optimizer_nlopt.cc and optimizer_ipopt.cc).
StartOutcome RunNlopt(const OptimizationProblem& problem, const OptimizerOptions& options,
                      const NloptStart& start, std::vector<double> x, SolverEvaluator* evaluator);
StartOutcome RunIpopt(const OptimizationProblem& problem, const OptimizerOptions& options,
                      std::vector<double> x, SolverEvaluator* evaluator);

}  // namespace adaptune::optimizer_internal

// The module's one exported symbol (optimizer_solvers.cc), looked up with dlsym by this name.
#define ADAPTUNE_SOLVERS_ENTRY_POINT "adaptune_solvers_table"
extern "C" const adaptune::optimizer_internal::SolverTable* adaptune_solvers_table();
