#include "design/optimizer.h"

#include <nlopt.h>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <utility>

namespace adaptune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// What the backends see for a point that could not be evaluated (Evaluation::ok == false or a
// non-finite value): a large finite number, because some model-based methods (BOBYQA, COBYLA)
// break down on infinities.
constexpr double kFailedValue = 1e20;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// What the optimiser knows about one algorithm name.
struct AlgorithmInfo {
  const char* name;
  nlopt_algorithm nlopt;    // unused for ipopt
  bool native_constraints;  // else the quadratic penalty
  bool stochastic;          // seeded through nlopt_srand
  bool local;               // allowed as local_algorithm
};

constexpr AlgorithmInfo kAlgorithms[] = {
    {"bobyqa", NLOPT_LN_BOBYQA, false, false, true},
    {"cobyla", NLOPT_LN_COBYLA, true, false, true},
    {"sbplx", NLOPT_LN_SBPLX, false, false, true},
    {"neldermead", NLOPT_LN_NELDERMEAD, false, false, true},
    {"direct-l", NLOPT_GN_DIRECT_L, false, false, false},
    {"crs2", NLOPT_GN_CRS2_LM, false, true, false},
    {"isres", NLOPT_GN_ISRES, true, true, false},
    {"mlsl", NLOPT_G_MLSL_LDS, false, true, false},
    {"ipopt", NLOPT_NUM_ALGORITHMS, true, false, false},
};

const AlgorithmInfo* FindAlgorithm(const std::string& name) {
  for (const AlgorithmInfo& a : kAlgorithms)
    if (name == a.name) return &a;
  return nullptr;
}

std::string AlgorithmList(bool local_only) {
  std::string s;
  for (const AlgorithmInfo& a : kAlgorithms) {
    if (local_only && !a.local) continue;
    if (!s.empty()) s += ", ";
    s += a.name;
  }
  return s;
}

double SumSquaredViolation(const std::vector<double>& c) {
  double s = 0.0;
  for (double ci : c) s += ci > 0 ? ci * ci : 0.0;
  return s;
}

double MaxViolation(const std::vector<double>& c) {
  double m = 0.0;
  for (double ci : c) m = std::max(m, ci);
  return m;
}

// Counts, caches and records every evaluation of one Minimize call: the evaluation budget and the
// time budget, the history, the best feasible point and the least infeasible one. Points are
// cached bit for bit, so a backend asking twice for the same x (COBYLA's objective and
// constraints, Ipopt's value and gradient) costs one evaluation.
class Evaluator {
 public:
  Evaluator(const OptimizationProblem& problem, const OptimizerOptions& options)
      : problem_(problem), options_(options), start_(std::chrono::steady_clock::now()) {
    limit_ = options.max_evaluations;
  }

  double ElapsedS() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  int count() const { return count_; }
  int remaining() const { return options_.max_evaluations - count_; }
  // Evaluations beyond `limit` are refused (a start's share of the budget); <= max_evaluations.
  void set_limit(int limit) { limit_ = std::min(limit, options_.max_evaluations); }
  int limit() const { return limit_; }
  bool budget_exhausted() const { return count_ >= options_.max_evaluations; }
  bool limit_reached() const { return count_ >= limit_; }
  bool time_exhausted() const { return time_exhausted_; }
  // True when no further evaluation can be made (share, budget or time).
  bool MustStop() {
    if (options_.max_time_s > 0 && ElapsedS() >= options_.max_time_s) time_exhausted_ = true;
    return limit_reached() || time_exhausted_;
  }

  // Evaluates the batch (cached points are free, the others go to evaluate_batch as one batch).
  // Returns false and evaluates nothing when the new points would exceed the limit or (unless
  // `ignore_time`, for the start points) the time budget is used up.
  bool Evaluate(const std::vector<std::vector<double>>& points, std::vector<Evaluation>* out,
                bool ignore_time = false) {
    std::vector<std::vector<double>> fresh;
    for (const auto& p : points)
      if (!cache_.count(p) && std::find(fresh.begin(), fresh.end(), p) == fresh.end())
        fresh.push_back(p);
    if (!fresh.empty()) {
      if ((!ignore_time && MustStop()) || count_ + static_cast<int>(fresh.size()) > limit_)
        return false;
      std::vector<Evaluation> results;
      problem_.evaluate_batch(fresh, &results);
      if (results.size() != fresh.size())
        throw std::invalid_argument("evaluate_batch returned " + std::to_string(results.size()) +
                                    " evaluations for " + std::to_string(fresh.size()) +
                                    " points; expected one per point");
      for (size_t k = 0; k < fresh.size(); ++k) Record(fresh[k], std::move(results[k]));
      if (options_.progress) {
        OptimizerProgress progress;
        progress.num_evaluations = count_;
        progress.best_objective = has_feasible_ ? best_.objective : kInf;
        progress.elapsed_s = ElapsedS();
        options_.progress(progress);
      }
    }
    out->clear();
    for (const auto& p : points) out->push_back(cache_.at(p));
    return true;
  }

  // The objective the unconstrained backends minimise: f + w * sum(max(0, c_i)^2).
  double Penalised(const Evaluation& e) const {
    if (!e.ok) return kFailedValue;
    return e.objective + options_.penalty_weight * SumSquaredViolation(e.constraints);
  }
  double Objective(const Evaluation& e) const { return e.ok ? e.objective : kFailedValue; }
  double Constraint(const Evaluation& e, int i) const {
    return e.ok ? e.constraints[i] : kFailedValue;
  }

  bool has_feasible() const { return has_feasible_; }
  bool has_any() const { return has_any_; }
  const std::vector<double>& x_best() const { return has_feasible_ ? x_best_ : x_least_; }
  const Evaluation& best() const { return has_feasible_ ? best_ : least_; }
  double least_violation() const { return least_violation_; }
  std::vector<OptimizerHistoryEntry> TakeHistory() { return std::move(history_); }

 private:
  void Record(const std::vector<double>& x, Evaluation e) {
    if (static_cast<int>(e.constraints.size()) != problem_.num_constraints)
      throw std::invalid_argument("evaluate_batch returned " +
                                  std::to_string(e.constraints.size()) +
                                  " constraint values; expected num_constraints = " +
                                  std::to_string(problem_.num_constraints));
    if (!std::isfinite(e.objective)) e.ok = false;
    for (double c : e.constraints)
      if (!std::isfinite(c)) e.ok = false;
    ++count_;
    double violation = e.ok ? MaxViolation(e.constraints) : kInf;
    bool feasible = e.ok && violation <= options_.constraint_tol;
    if (feasible && (!has_feasible_ || e.objective < best_.objective)) {
      has_feasible_ = true;
      best_ = e;
      x_best_ = x;
    }
    if (!has_any_ || violation < least_violation_ ||
        (violation == least_violation_ && e.ok && least_.ok && e.objective < least_.objective)) {
      has_any_ = true;
      least_violation_ = violation;
      least_ = e;
      x_least_ = x;
    }
    OptimizerHistoryEntry h;
    h.evaluation = count_;
    h.objective = e.ok ? e.objective : kInf;
    h.best_feasible = has_feasible_ ? best_.objective : kInf;
    history_.push_back(h);
    cache_.emplace(x, std::move(e));
  }

  const OptimizationProblem& problem_;
  const OptimizerOptions& options_;
  std::chrono::steady_clock::time_point start_;
  int count_ = 0;
  int limit_ = 0;
  bool time_exhausted_ = false;
  std::map<std::vector<double>, Evaluation> cache_;
  bool has_feasible_ = false, has_any_ = false;
  Evaluation best_, least_;
  std::vector<double> x_best_, x_least_;
  double least_violation_ = kInf;
  std::vector<OptimizerHistoryEntry> history_;
};

// How one start ended.
struct StartOutcome {
  enum Kind { kConverged, kBudget, kFailed } kind = kFailed;
  std::string raw_status;
  std::string detail;  // why it failed, or a note on a usable stop (roundoff, tiny step)
};

// ---------------------------------------------------------------------------------------------
// NLopt backend

// The state shared with NLopt's C callbacks; exceptions thrown by evaluate_batch are parked here
// (they must not cross the C code) and rethrown once nlopt_optimize has returned.
struct NloptContext {
  Evaluator* evaluator = nullptr;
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
};

double NloptObjective(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto* ctx = static_cast<NloptContext*>(data);
  (void)n;
  if (!ctx->Eval(x)) return kFailedValue;
  return ctx->penalised ? ctx->evaluator->Penalised(ctx->last)
                        : ctx->evaluator->Objective(ctx->last);
}

void NloptConstraints(unsigned m, double* result, unsigned /*n*/, const double* x, double* /*grad*/,
                      void* data) {
  auto* ctx = static_cast<NloptContext*>(data);
  bool ok = ctx->Eval(x);  // normally a cache hit: NLopt evaluates f first at the same x
  for (unsigned i = 0; i < m; ++i)
    result[i] = ok ? ctx->evaluator->Constraint(ctx->last, static_cast<int>(i)) : kFailedValue;
}

struct NloptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
using NloptPtr = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, NloptDeleter>;

StartOutcome RunNlopt(const OptimizationProblem& problem, const OptimizerOptions& options,
                      const AlgorithmInfo& algo, std::vector<double> x, std::uint64_t seed,
                      Evaluator* evaluator) {
  const unsigned n = static_cast<unsigned>(problem.num_variables);
  NloptPtr opt(nlopt_create(algo.nlopt, n));
  NloptPtr local;
  StartOutcome outcome;
  if (!opt) {
    outcome.raw_status = "NLOPT_FAILURE";
    outcome.detail = "nlopt_create failed";
    return outcome;
  }
  NloptContext ctx;
  ctx.evaluator = evaluator;
  ctx.opt = opt.get();
  ctx.n = problem.num_variables;
  ctx.penalised = !algo.native_constraints && problem.num_constraints > 0;
  nlopt_set_lower_bounds(opt.get(), problem.lower.data());
  nlopt_set_upper_bounds(opt.get(), problem.upper.data());
  nlopt_set_min_objective(opt.get(), NloptObjective, &ctx);
  if (algo.native_constraints && problem.num_constraints > 0) {
    std::vector<double> tol(problem.num_constraints, 0.0);
    nlopt_add_inequality_mconstraint(opt.get(), static_cast<unsigned>(problem.num_constraints),
                                     NloptConstraints, &ctx, tol.data());
  }
  nlopt_set_xtol_rel(opt.get(), options.x_tol_rel);
  nlopt_set_ftol_rel(opt.get(), options.f_tol_rel);
  if (!options.initial_step.empty()) nlopt_set_initial_step(opt.get(), options.initial_step.data());
  if (algo.nlopt == NLOPT_G_MLSL_LDS) {
    const AlgorithmInfo* la = FindAlgorithm(options.local_algorithm);
    local.reset(nlopt_create(la->nlopt, n));
    nlopt_set_xtol_rel(local.get(), options.x_tol_rel);
    nlopt_set_ftol_rel(local.get(), options.f_tol_rel);
    if (!options.initial_step.empty())
      nlopt_set_initial_step(local.get(), options.initial_step.data());
    nlopt_set_local_optimizer(opt.get(), local.get());
  }
  if (algo.stochastic) nlopt_srand(static_cast<unsigned long>(seed));

  double f = 0.0;
  nlopt_result r = nlopt_optimize(opt.get(), x.data(), &f);
  if (ctx.error) std::rethrow_exception(ctx.error);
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

// ---------------------------------------------------------------------------------------------
// Ipopt backend

// Ipopt sees the problem as min f(x), lower <= x <= upper, -inf <= g(x) = c(x) <= 0. Gradients
// of f and the dense constraint Jacobian come from one finite-difference batch per point
// (x and x + h_i e_i, or x +- h_i e_i), h_i = fd_step_rel * (upper_i - lower_i); steps that would
// leave the bounds are taken backwards (one-sided). The Hessian is Ipopt's limited-memory
// quasi-Newton approximation. When the budget or the time runs out, evaluations return false and
// the intermediate callback stops Ipopt.
class IpoptProblem : public Ipopt::TNLP {
 public:
  IpoptProblem(const OptimizationProblem& problem, const OptimizerOptions& options,
               std::vector<double> x0, Evaluator* evaluator)
      : problem_(problem), options_(options), x0_(std::move(x0)), evaluator_(evaluator) {}

  bool stopped() const { return stopped_; }
  const std::exception_ptr& error() const { return error_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = problem_.num_variables;
    m = problem_.num_constraints;
    nnz_jac_g = n * m;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (Ipopt::Index i = 0; i < n; ++i) x_l[i] = problem_.lower[i], x_u[i] = problem_.upper[i];
    for (Ipopt::Index i = 0; i < m; ++i) g_l[i] = -2e19, g_u[i] = 0.0;  // below -1e19: no bound
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool init_lambda,
                          Ipopt::Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    std::copy(x0_.begin(), x0_.begin() + n, x);
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) override {
    const Evaluation* e = At(x);
    if (!e) return false;
    obj_value = e->objective;
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* g) override {
    const Evaluation* e = At(x);
    if (!e) return false;
    std::copy(e->constraints.begin(), e->constraints.begin() + m, g);
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) override {
    if (!Differentiate(x)) return false;
    std::copy(grad_f_.begin(), grad_f_.begin() + n, grad_f);
    return true;
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (!values) {  // the dense structure, row-major
      for (Ipopt::Index i = 0; i < m; ++i)
        for (Ipopt::Index j = 0; j < n; ++j) iRow[i * n + j] = i, jCol[i * n + j] = j;
      return true;
    }
    if (!Differentiate(x)) return false;
    std::copy(jac_g_.begin(), jac_g_.end(), values);
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index*, Ipopt::Index*,
              Ipopt::Number*) override {
    return false;  // limited-memory Hessian
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (evaluator_->MustStop()) stopped_ = true;
    return !stopped_ && !error_;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number*,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
  }  // the Evaluator already holds the best feasible point

 private:
  std::vector<double> Point(const Ipopt::Number* x) const {
    std::vector<double> p(x, x + problem_.num_variables);
    for (int i = 0; i < problem_.num_variables; ++i)
      p[i] = std::clamp(p[i], problem_.lower[i], problem_.upper[i]);
    return p;
  }

  // Evaluates a batch; false (and stop) on budget, time or an evaluator exception.
  bool Batch(const std::vector<std::vector<double>>& points, std::vector<Evaluation>* out) {
    if (stopped_ || error_) return false;
    try {
      if (!evaluator_->Evaluate(points, out)) {
        stopped_ = true;
        return false;
      }
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
    return true;
  }

  const Evaluation* At(const Ipopt::Number* x) {
    std::vector<Evaluation> out;
    if (!Batch({Point(x)}, &out)) return nullptr;
    value_ = std::move(out[0]);
    return value_.ok ? &value_ : nullptr;  // false: Ipopt cuts the step back
  }

  bool Differentiate(const Ipopt::Number* x) {
    std::vector<double> p = Point(x);
    if (have_derivatives_ && p == derivative_point_) return true;
    const int n = problem_.num_variables, m = problem_.num_constraints;
    const bool central = options_.fd_central;
    // Per coordinate: the forward and the backward point (the backward one only for central
    // differences or when the forward step would leave the bounds).
    std::vector<std::vector<double>> batch{p};
    std::vector<int> plus(n, -1), minus(n, -1);
    std::vector<double> h(n);
    for (int i = 0; i < n; ++i) {
      h[i] = options_.fd_step_rel * (problem_.upper[i] - problem_.lower[i]);
      bool can_plus = p[i] + h[i] <= problem_.upper[i];
      bool can_minus = p[i] - h[i] >= problem_.lower[i];
      if (can_plus) {
        plus[i] = static_cast<int>(batch.size());
        batch.push_back(p);
        batch.back()[i] = p[i] + h[i];
      }
      if (can_minus && (central || plus[i] < 0)) {
        minus[i] = static_cast<int>(batch.size());
        batch.push_back(p);
        batch.back()[i] = p[i] - h[i];
      }
    }
    std::vector<Evaluation> out;
    if (!Batch(batch, &out)) return false;
    for (const Evaluation& e : out)
      if (!e.ok) return false;
    grad_f_.assign(n, 0.0);
    jac_g_.assign(static_cast<size_t>(n) * m, 0.0);
    for (int i = 0; i < n; ++i) {
      // d = (e_hi - e_lo) / (x_hi - x_lo) with the points actually used.
      const Evaluation& hi = plus[i] >= 0 ? out[plus[i]] : out[0];
      const Evaluation& lo = minus[i] >= 0 ? out[minus[i]] : out[0];
      double dx =
          (plus[i] >= 0 ? batch[plus[i]][i] : p[i]) - (minus[i] >= 0 ? batch[minus[i]][i] : p[i]);
      grad_f_[i] = (hi.objective - lo.objective) / dx;
      for (int j = 0; j < m; ++j)
        jac_g_[static_cast<size_t>(j) * n + i] = (hi.constraints[j] - lo.constraints[j]) / dx;
    }
    derivative_point_ = std::move(p);
    have_derivatives_ = true;
    return true;
  }

  const OptimizationProblem& problem_;
  const OptimizerOptions& options_;
  std::vector<double> x0_;
  Evaluator* evaluator_;
  bool stopped_ = false;
  std::exception_ptr error_;
  Evaluation value_;
  bool have_derivatives_ = false;
  std::vector<double> derivative_point_, grad_f_, jac_g_;
};

const char* IpoptStatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Ipopt_Status";
}

StartOutcome RunIpopt(const OptimizationProblem& problem, const OptimizerOptions& options,
                      std::vector<double> x, Evaluator* evaluator) {
  StartOutcome outcome;
  Ipopt::SmartPtr<IpoptProblem> nlp = new IpoptProblem(problem, options, std::move(x), evaluator);
  // No console journalist: nothing below cli/ prints.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
      new Ipopt::IpoptApplication(/*create_console_out=*/false);
  Ipopt::SmartPtr<Ipopt::OptionsList> o = app->Options();
  const int n = problem.num_variables;
  const int per_gradient = options.fd_central ? 2 * n : n;
  const int share = evaluator->limit() - evaluator->count();
  o->SetIntegerValue("print_level", 0);
  o->SetStringValue("sb", "yes");
  o->SetStringValue("hessian_approximation", "limited-memory");
  // Every iteration costs at least one trial point and one finite-difference gradient.
  o->SetIntegerValue("max_iter", std::max(1, share / (per_gradient + 1)));
  o->SetNumericValue("tol", std::max(options.f_tol_rel, 1e-12));
  o->SetNumericValue("acceptable_tol", std::max(options.x_tol_rel, 1e-10));
  o->SetNumericValue("constr_viol_tol", std::max(options.constraint_tol, 1e-12));
  o->SetNumericValue("bound_relax_factor", 0.0);
  if (options.max_time_s > 0)
    o->SetNumericValue("max_cpu_time", std::max(1e-3, options.max_time_s - evaluator->ElapsedS()));
  Ipopt::ApplicationReturnStatus status = app->Initialize("");
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(nlp);
  if (nlp->error()) std::rethrow_exception(nlp->error());
  outcome.raw_status = IpoptStatusName(status);
  if (nlp->stopped() || evaluator->limit_reached() || evaluator->time_exhausted()) {
    outcome.kind = StartOutcome::kBudget;
    return outcome;
  }
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Feasible_Point_Found:
      outcome.kind = StartOutcome::kConverged;
      break;
    case Ipopt::Search_Direction_Becomes_Too_Small:
      // As precise as the finite differences allow; the point is usable.
      outcome.kind = StartOutcome::kConverged;
      outcome.detail = "the search direction became too small";
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      outcome.kind = StartOutcome::kBudget;
      break;
    default:
      outcome.kind = StartOutcome::kFailed;
      break;
  }
  return outcome;
}

// Uniform in [0, 1) from the top 53 bits (the same on every standard library, unlike
// std::uniform_real_distribution).
double Uniform01(std::mt19937_64* rng) { return static_cast<double>((*rng)() >> 11) * 0x1p-53; }

const char* StatusName(OptimizerSummary::Status s) {
  switch (s) {
    case OptimizerSummary::kConverged:
      return "CONVERGED";
    case OptimizerSummary::kBudgetExhausted:
      return "BUDGET_EXHAUSTED";
    case OptimizerSummary::kInfeasible:
      return "INFEASIBLE";
    case OptimizerSummary::kFailed:
      return "FAILED";
  }
  return "?";
}

}  // namespace

bool OptimizationProblem::IsValid(std::string* why) const {
  auto bad = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (num_variables <= 0)
    return bad("num_variables = " + std::to_string(num_variables) + "; expected > 0");
  const size_t n = static_cast<size_t>(num_variables);
  auto check_size = [&](const char* name, size_t size, size_t expected, const char* what) {
    if (size == expected) return true;
    if (why)
      *why = std::string(name) + " has " + std::to_string(size) + " entries; expected " + what +
             " = " + std::to_string(expected);
    return false;
  };
  if (!check_size("lower", lower.size(), n, "num_variables")) return false;
  if (!check_size("upper", upper.size(), n, "num_variables")) return false;
  if (!check_size("x0", x0.size(), n, "num_variables")) return false;
  for (size_t i = 0; i < n; ++i) {
    std::string at = "[";  // built in steps: GCC 12 warns falsely on "[" + to_string(i)
    at += std::to_string(i);
    at += ']';
    if (!std::isfinite(lower[i]))
      return bad("lower" + at + " = " + Num(lower[i]) + "; expected finite");
    if (!std::isfinite(upper[i]))
      return bad("upper" + at + " = " + Num(upper[i]) + "; expected finite");
    if (!(upper[i] > lower[i]))
      return bad("upper" + at + " = " + Num(upper[i]) + "; expected > lower" + at + " = " +
                 Num(lower[i]));
    if (!(x0[i] >= lower[i] && x0[i] <= upper[i]))
      return bad("x0" + at + " = " + Num(x0[i]) + "; expected within [lower, upper] = [" +
                 Num(lower[i]) + ", " + Num(upper[i]) + "]");
  }
  if (num_constraints < 0)
    return bad("num_constraints = " + std::to_string(num_constraints) + "; expected >= 0");
  if (!variable_names.empty() &&
      !check_size("variable_names", variable_names.size(), n, "empty or num_variables"))
    return false;
  if (!constraint_names.empty() &&
      !check_size("constraint_names", constraint_names.size(), static_cast<size_t>(num_constraints),
                  "empty or num_constraints"))
    return false;
  if (!evaluate_batch) return bad("evaluate_batch is empty; expected a function");
  return true;
}

bool OptimizerOptions::IsValid(std::string* why) const {
  auto bad = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  const AlgorithmInfo* algo = FindAlgorithm(algorithm);
  if (!algo) return bad("algorithm = '" + algorithm + "'; expected one of " + AlgorithmList(false));
  const AlgorithmInfo* local = FindAlgorithm(local_algorithm);
  if (!local || !local->local)
    return bad("local_algorithm = '" + local_algorithm + "'; expected one of " +
               AlgorithmList(true));
  if (max_evaluations <= 0)
    return bad("max_evaluations = " + std::to_string(max_evaluations) + "; expected > 0");
  if (!(max_time_s >= 0) || !std::isfinite(max_time_s))
    return bad("max_time_s = " + Num(max_time_s) + "; expected >= 0 (0 = no limit)");
  if (!(x_tol_rel >= 0)) return bad("x_tol_rel = " + Num(x_tol_rel) + "; expected >= 0");
  if (!(f_tol_rel >= 0)) return bad("f_tol_rel = " + Num(f_tol_rel) + "; expected >= 0");
  if (num_starts < 1) return bad("num_starts = " + std::to_string(num_starts) + "; expected >= 1");
  if (max_evaluations < num_starts)
    return bad("max_evaluations = " + std::to_string(max_evaluations) +
               "; expected >= num_starts = " + std::to_string(num_starts) +
               " (every start point is evaluated)");
  if (!(penalty_weight >= 0) || !std::isfinite(penalty_weight))
    return bad("penalty_weight = " + Num(penalty_weight) + "; expected finite and >= 0");
  if (!(constraint_tol >= 0) || !std::isfinite(constraint_tol))
    return bad("constraint_tol = " + Num(constraint_tol) + "; expected finite and >= 0");
  if (!(fd_step_rel > 0) || !(fd_step_rel < 1))
    return bad("fd_step_rel = " + Num(fd_step_rel) + "; expected in (0, 1)");
  return true;
}

std::string OptimizerSummary::BriefReport() const {
  std::string s = algorithm + ": " + StatusName(status);
  if (!raw_status.empty()) s += " (" + raw_status + ")";
  s += ", f(x0) = " + Num(initial_objective);
  s += status == kInfeasible ? ", least infeasible f = " : ", f_best = ";
  s += Num(best.objective);
  s += ", " + std::to_string(num_evaluations) + " evaluations, " + std::to_string(num_starts) +
       (num_starts == 1 ? " start, " : " starts, ") + Num(time_s) + " s";
  return s;
}

OptimizerSummary Minimize(const OptimizationProblem& problem, const OptimizerOptions& options) {
  std::string why;
  if (!problem.IsValid(&why)) throw std::invalid_argument("optimization problem: " + why);
  if (!options.IsValid(&why)) throw std::invalid_argument("optimizer options: " + why);
  const AlgorithmInfo& algo = *FindAlgorithm(options.algorithm);
  const int n = problem.num_variables;
  if (!options.initial_step.empty()) {
    if (static_cast<int>(options.initial_step.size()) != n)
      throw std::invalid_argument(
          "optimizer options: initial_step has " + std::to_string(options.initial_step.size()) +
          " entries; expected empty or num_variables = " + std::to_string(n));
    for (int i = 0; i < n; ++i)
      if (!(options.initial_step[i] > 0) || !std::isfinite(options.initial_step[i]))
        throw std::invalid_argument("optimizer options: initial_step[" + std::to_string(i) +
                                    "] = " + Num(options.initial_step[i]) +
                                    "; expected finite and > 0");
  }

  OptimizerSummary summary;
  summary.algorithm = options.algorithm;
  Evaluator evaluator(problem, options);

  // Start points: x0, then uniform points in the bounds from the seeded generator; all of them
  // are evaluated as one batch.
  std::mt19937_64 rng(options.seed);
  std::vector<std::vector<double>> starts{problem.x0};
  for (int k = 1; k < options.num_starts; ++k) {
    std::vector<double> p(n);
    for (int i = 0; i < n; ++i)
      p[i] = problem.lower[i] + Uniform01(&rng) * (problem.upper[i] - problem.lower[i]);
    starts.push_back(std::move(p));
  }
  std::vector<Evaluation> start_evals;
  // Always within the budget (max_evaluations >= num_starts) and done even when the time budget
  // is tiny, so there is a best point to report.
  evaluator.Evaluate(starts, &start_evals, /*ignore_time=*/true);
  summary.initial_objective = start_evals[0].objective;

  int converged = 0, budget = 0, failed = 0;
  std::string first_failure, last_raw, note;
  for (int k = 0; k < options.num_starts; ++k) {
    if (evaluator.budget_exhausted()) break;
    // The remaining budget is shared evenly by the remaining starts; what a start leaves unused
    // goes to the next ones.
    const int starts_left = options.num_starts - k;
    evaluator.set_limit(evaluator.count() + std::max(1, evaluator.remaining() / starts_left));
    if (evaluator.MustStop()) break;  // the time budget
    StartOutcome outcome =
        algo.nlopt == NLOPT_NUM_ALGORITHMS
            ? RunIpopt(problem, options, starts[k], &evaluator)
            : RunNlopt(problem, options, algo, starts[k], options.seed + k, &evaluator);
    ++summary.num_starts;
    last_raw = outcome.raw_status;
    switch (outcome.kind) {
      case StartOutcome::kConverged:
        ++converged;
        if (!outcome.detail.empty()) note = outcome.detail;
        break;
      case StartOutcome::kBudget:
        ++budget;
        break;
      case StartOutcome::kFailed:
        ++failed;
        if (first_failure.empty())
          first_failure =
              outcome.raw_status + (outcome.detail.empty() ? "" : ": " + outcome.detail);
        break;
    }
  }
  evaluator.set_limit(options.max_evaluations);

  summary.raw_status = last_raw;
  summary.num_evaluations = evaluator.count();
  summary.x_best = evaluator.x_best();
  summary.best = evaluator.best();
  summary.history = evaluator.TakeHistory();
  summary.time_s = evaluator.ElapsedS();

  const std::string counts = std::to_string(summary.num_evaluations) + " evaluations, " +
                             std::to_string(summary.num_starts) + " of " +
                             std::to_string(options.num_starts) + " starts";
  if (!evaluator.has_feasible()) {
    summary.status = OptimizerSummary::kInfeasible;
    summary.message =
        "no evaluated point satisfies the constraints (c_i <= " + Num(options.constraint_tol) +
        "); least max violation " + Num(evaluator.least_violation()) + " (" + counts + ")";
  } else if (evaluator.budget_exhausted() || evaluator.time_exhausted()) {
    summary.status = OptimizerSummary::kBudgetExhausted;
    summary.message =
        evaluator.time_exhausted()
            ? "time budget of " + Num(options.max_time_s) + " s reached (" + counts + ")"
            : "evaluation budget of " + std::to_string(options.max_evaluations) + " reached (" +
                  counts + ")";
  } else if (converged + budget > 0) {
    summary.status =
        converged > 0 ? OptimizerSummary::kConverged : OptimizerSummary::kBudgetExhausted;
    summary.message = std::to_string(converged) + " start(s) met a tolerance (" + counts + ")";
    if (!note.empty()) summary.message += "; " + note;
  } else {
    summary.status = OptimizerSummary::kFailed;
    summary.message = "every start failed: " + first_failure + " (" + counts + ")";
  }
  if (failed > 0 && summary.status != OptimizerSummary::kFailed)
    summary.message += "; " + std::to_string(failed) + " start(s) failed: " + first_failure;
  return summary;
}

}  // namespace adaptune
