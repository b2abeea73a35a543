// The Ipopt backend of Minimize (design/optimizer.h): one start of Ipopt through its C++ TNLP
// interface, with the core's gradients (exact or finite differences). Part of the module
// adaptune_solvers (design/optimizer_backend.h).
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <exception>
#include <utility>
#include <vector>

#include "design/optimizer_backend.h"

namespace adaptune::optimizer_internal {
namespace {

// Ipopt sees the problem as min f(x), lower <= x <= upper, -inf <= g(x) = c(x) <= 0. Gradients
// of f and the dense constraint Jacobian come from the core (SolverEvaluator::Differentiate):
// the problem's exact derivatives, or one finite-difference batch per point (x and x + h_i e_i,
// or x +- h_i e_i), h_i = fd_step_rel * (upper_i - lower_i). The Hessian is Ipopt's limited-memory
// quasi-Newton approximation. When the budget or the time runs out, evaluations return false and
// the intermediate callback stops Ipopt.
class IpoptProblem : public Ipopt::TNLP {
 public:
  IpoptProblem(const OptimizationProblem& problem, const OptimizerOptions& options,
               std::vector<double> x0, SolverEvaluator* evaluator)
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
  }  // the core's evaluator already holds the best feasible point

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

  // The core's derivatives at x (exact, or one finite-difference batch), kept for the pair of
  // calls (gradient, Jacobian) Ipopt makes at the same point.
  bool Differentiate(const Ipopt::Number* x) {
    std::vector<double> p = Point(x);
    if (have_derivatives_ && p == derivative_point_) return true;
    if (stopped_ || error_) return false;
    Derivatives d;
    try {
      if (!evaluator_->Differentiate(p, &d)) {
        if (d.ok) stopped_ = true;  // the budget or the time, not a failed point
        return false;
      }
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
    grad_f_ = std::move(d.objective);
    jac_g_ = std::move(d.constraints);
    derivative_point_ = std::move(p);
    have_derivatives_ = true;
    return true;
  }

  const OptimizationProblem& problem_;
  const OptimizerOptions& options_;
  std::vector<double> x0_;
  SolverEvaluator* evaluator_;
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

}  // namespace

StartOutcome RunIpopt(const OptimizationProblem& problem, const OptimizerOptions& options,
                      std::vector<double> x, SolverEvaluator* evaluator) {
  StartOutcome outcome;
  Ipopt::SmartPtr<IpoptProblem> nlp = new IpoptProblem(problem, options, std::move(x), evaluator);
  // No console journalist: nothing below cli/ prints.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
      new Ipopt::IpoptApplication(/*create_console_out=*/false);
  Ipopt::SmartPtr<Ipopt::OptionsList> o = app->Options();
  const int per_gradient = evaluator->DerivativeCost();
  const int share = evaluator->limit() - evaluator->count();
  o->SetIntegerValue("print_level", 0);
  o->SetStringValue("sb", "yes");
  o->SetStringValue("hessian_approximation", "limited-memory");
  // Every iteration costs at least one trial point and one gradient.
  o->SetIntegerValue("max_iter", std::max(1, share / (per_gradient + 1)));
  o->SetNumericValue("tol", std::max(options.f_tol_rel, 1e-12));
  o->SetNumericValue("acceptable_tol", std::max(options.x_tol_rel, 1e-10));
  o->SetNumericValue("constr_viol_tol", std::max(options.constraint_tol, 1e-12));
  o->SetNumericValue("bound_relax_factor", 0.0);
  if (options.max_time_s > 0)
    o->SetNumericValue("max_cpu_time", std::max(1e-3, options.max_time_s - evaluator->ElapsedS()));
  Ipopt::ApplicationReturnStatus status = app->Initialize("");
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(nlp);
  if (nlp->error()) {
    outcome.error = nlp->error();
    return outcome;
  }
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

}  // namespace adaptune::optimizer_internal
