// The NLopt backend of Minimize (design/optimizer.h): one start of a local or global NLopt
// algorithm through NLopt's C API. Part of the module adaptune_solvers
// (design/optimizer_backend.h).
#include <nlopt.h>

#include <cstddef>
#include <exception>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "design/optimizer_backend.h"

namespace adaptune::optimizer_internal {
namespace {

// The NLopt algorithm of each name of OptimizerOptions::algorithm (ipopt is not one).
struct NloptAlgorithm {
  const char* name;
  nlopt_algorithm algorithm;
};

constexpr NloptAlgorithm kNloptAlgorithms[] = {
    {"bobyqa", NLOPT_LN_BOBYQA},     {"cobyla", NLOPT_LN_COBYLA},
    {"sbplx", NLOPT_LN_SBPLX},       {"neldermead", NLOPT_LN_NELDERMEAD},
    {"direct-l", NLOPT_GN_DIRECT_L}, {"crs2", NLOPT_GN_CRS2_LM},
    {"isres", NLOPT_GN_ISRES},       {"mlsl", NLOPT_G_MLSL_LDS},
    {"slsqp", NLOPT_LD_SLSQP},       {"mma", NLOPT_LD_MMA},
    {"lbfgs", NLOPT_LD_LBFGS},
};

// False for a name that is not an NLopt algorithm (the core validated the name, so only a module
// from another build can get here).
bool FindNloptAlgorithm(const std::string& name, nlopt_algorithm* algorithm) {
  for (const NloptAlgorithm& a : kNloptAlgorithms)
    if (name == a.name) {
      *algorithm = a.algorithm;
      return true;
    }
  return false;
}

// The state shared with NLopt's C callbacks; exceptions thrown by evaluate_batch are parked here
// (they must not cross the C code) and handed to the core once nlopt_optimize has returned.
struct NloptContext {
  SolverEvaluator* evaluator = nullptr;
  nlopt_opt opt = nullptr;  // the outer optimiser (force-stopping it also stops MLSL's local one)
  bool penalised = false;
  int n = 0;
  std::exception_ptr error;
  Evaluation last;  // the evaluation at the last point, for the constraint callback

  // Evaluates x (a batch of one); false when the budget or the time is used up or an error is
  // parked, in which case NLopt has been told to stop.
  bool Eval(const double* x) {
    if (error) {
      nlopt_force_stop(opt);
      return false;
    }
    std::vector<std::vector<double>> batch{std::vector<double>(x, x + n)};
    std::vector<Evaluation> out;
    try {
      if (!evaluator->Evaluate(batch, &out)) {
        nlopt_force_stop(opt);
        return false;
      }
    } catch (...) {
      error = std::current_exception();
      nlopt_force_stop(opt);
      return false;
    }
    last = std::move(out[0]);
    // Stop right after the last allowed evaluation, so NLopt never asks for one more.
    if (evaluator->MustStop()) nlopt_force_stop(opt);
    return true;
  }

  // The derivatives at x into `derivatives` (a gradient-based algorithm asked for them); false
  // (zero derivatives) when they are not available: the budget or the time (NLopt is told to
  // stop), a failed point or a parked error.
  bool Differentiate(const double* x) {
    derivatives.objective.assign(n, 0.0);
    derivatives.constraints.assign(static_cast<std::size_t>(n) * m, 0.0);
    if (error) return false;
    Derivatives d;
    try {
      if (!evaluator->Differentiate(std::vector<double>(x, x + n), &d)) {
        if (d.ok) nlopt_force_stop(opt);
        return false;
      }
    } catch (...) {
      error = std::current_exception();
      nlopt_force_stop(opt);
      return false;
    }
    derivatives = std::move(d);
    if (evaluator->MustStop()) nlopt_force_stop(opt);
    return true;
  }
  int m = 0;                // constraints
  Derivatives derivatives;  // at the last point differentiated
};

// The gradient of the objective NLopt minimises: df, or for the penalised form
// df + 2 penalty_weight sum_{c_i > 0} c_i dc_i.
void ObjectiveGradient(NloptContext* ctx, double penalty_weight, double* grad) {
  const Derivatives& d = ctx->derivatives;
  for (int j = 0; j < ctx->n; ++j) grad[j] = d.objective[j];
  if (!ctx->penalised || !ctx->last.ok) return;
  for (int i = 0; i < ctx->m; ++i) {
    const double c = ctx->last.constraints[i];
    if (c <= 0) continue;
    for (int j = 0; j < ctx->n; ++j)
      grad[j] += 2.0 * penalty_weight * c * d.constraints[static_cast<std::size_t>(i) * ctx->n + j];
  }
}

struct ObjectiveData {
  NloptContext* ctx;
  double penalty_weight;
};

double NloptObjective(unsigned n, const double* x, double* grad, void* data) {
  const auto* od = static_cast<ObjectiveData*>(data);
  NloptContext* ctx = od->ctx;
  (void)n;
  if (!ctx->Eval(x)) return kFailedValue;
  if (grad) {
    ctx->Differentiate(x);
    ObjectiveGradient(ctx, od->penalty_weight, grad);
  }
  return ctx->penalised ? ctx->evaluator->Penalised(ctx->last)
                        : ctx->evaluator->Objective(ctx->last);
}

void NloptConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                      void* data) {
  auto* ctx = static_cast<NloptContext*>(data);
  bool ok = ctx->Eval(x);  // normally a cache hit: NLopt evaluates f first at the same x
  for (unsigned i = 0; i < m; ++i)
    result[i] = ok ? ctx->evaluator->Constraint(ctx->last, static_cast<int>(i)) : kFailedValue;
  if (grad) {
    // Normally the derivatives the objective's callback just took at the same x.
    if (ok) ctx->Differentiate(x);
    for (std::size_t k = 0; k < static_cast<std::size_t>(m) * n; ++k)
      grad[k] = ok ? ctx->derivatives.constraints[k] : 0.0;
  }
}

struct NloptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
using NloptPtr = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, NloptDeleter>;

}  // namespace

StartOutcome RunNlopt(const OptimizationProblem& problem, const OptimizerOptions& options,
                      const NloptStart& start, std::vector<double> x, SolverEvaluator* evaluator) {
  StartOutcome outcome;
  nlopt_algorithm algorithm = NLOPT_LN_BOBYQA, local_algorithm = NLOPT_LN_BOBYQA;
  if (!FindNloptAlgorithm(start.algorithm, &algorithm) ||
      !FindNloptAlgorithm(start.local_algorithm, &local_algorithm)) {
    outcome.raw_status = "NLOPT_INVALID_ARGS";
    outcome.detail = "the solver module knows no NLopt algorithm '" + start.algorithm + "' or '" +
                     start.local_algorithm + "'";
    return outcome;
  }
  const unsigned n = static_cast<unsigned>(problem.num_variables);
  NloptPtr opt(nlopt_create(algorithm, n));
  NloptPtr local;
  if (!opt) {
    outcome.raw_status = "NLOPT_FAILURE";
    outcome.detail = "nlopt_create failed";
    return outcome;
  }
  NloptContext ctx;
  ctx.evaluator = evaluator;
  ctx.opt = opt.get();
  ctx.n = problem.num_variables;
  ctx.m = problem.num_constraints;
  ctx.penalised = !start.native_constraints && problem.num_constraints > 0;
  ObjectiveData objective{&ctx, options.penalty_weight};
  nlopt_set_lower_bounds(opt.get(), problem.lower.data());
  nlopt_set_upper_bounds(opt.get(), problem.upper.data());
  nlopt_set_min_objective(opt.get(), NloptObjective, &objective);
  if (start.native_constraints && problem.num_constraints > 0) {
    std::vector<double> tol(problem.num_constraints, 0.0);
    nlopt_add_inequality_mconstraint(opt.get(), static_cast<unsigned>(problem.num_constraints),
                                     NloptConstraints, &ctx, tol.data());
  }
  nlopt_set_xtol_rel(opt.get(), options.x_tol_rel);
  nlopt_set_ftol_rel(opt.get(), options.f_tol_rel);
  if (!options.initial_step.empty()) nlopt_set_initial_step(opt.get(), options.initial_step.data());
  if (algorithm == NLOPT_G_MLSL_LDS) {
    local.reset(nlopt_create(local_algorithm, n));
    nlopt_set_xtol_rel(local.get(), options.x_tol_rel);
    nlopt_set_ftol_rel(local.get(), options.f_tol_rel);
    if (!options.initial_step.empty())
      nlopt_set_initial_step(local.get(), options.initial_step.data());
    nlopt_set_local_optimizer(opt.get(), local.get());
  }
  if (start.stochastic) nlopt_srand(static_cast<unsigned long>(start.seed));

  double f = 0.0;
  nlopt_result r = nlopt_optimize(opt.get(), x.data(), &f);
  if (ctx.error) {
    outcome.error = ctx.error;
    return outcome;
  }
  outcome.raw_status = nlopt_result_to_string(r);
  switch (r) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
      outcome.kind = StartOutcome::kConverged;
      break;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED:
      outcome.kind = StartOutcome::kBudget;
      break;
    case NLOPT_ROUNDOFF_LIMITED:
      // NLopt's documentation: the result is usually still useful; no further progress possible.
      outcome.kind = StartOutcome::kConverged;
      outcome.detail = "roundoff errors limited progress";
      break;
    case NLOPT_FORCED_STOP:
      if (evaluator->limit_reached() || evaluator->time_exhausted()) {
        outcome.kind = StartOutcome::kBudget;
      } else {
        outcome.kind = StartOutcome::kFailed;
        outcome.detail = "stopped without reaching a budget";
      }
      break;
    default:
      outcome.kind = StartOutcome::kFailed;
      outcome.detail = nlopt_get_errmsg(opt.get()) ? nlopt_get_errmsg(opt.get()) : "";
      break;
  }
  return outcome;
}

}  // namespace adaptune::optimizer_internal
