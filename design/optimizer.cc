#include "design/optimizer.h"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "data/interrupt.h"
#include "design/optimizer_backend.h"

namespace adaptune {
namespace {

using optimizer_internal::kFailedValue;
using optimizer_internal::NloptStart;
using optimizer_internal::SolverEvaluator;
using optimizer_internal::SolverTable;
using optimizer_internal::StartOutcome;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// What the optimiser knows about one algorithm name.
struct AlgorithmInfo {
  const char* name;
  bool ipopt;               // else NLopt (optimizer_nlopt.cc maps the name to its algorithm)
  bool native_constraints;  // else the quadratic penalty
  bool stochastic;          // seeded through nlopt_srand
  bool local;               // allowed as local_algorithm
};

// clang-format off
constexpr AlgorithmInfo kAlgorithms[] = {
    // name        ipopt  native stochastic local
    {"bobyqa",     false, false, false,     true},
    {"cobyla",     false, true,  false,     true},
    {"sbplx",      false, false, false,     true},
    {"neldermead", false, false, false,     true},
    {"slsqp",      false, true,  false,     true},
    {"mma",        false, true,  false,     true},
    {"lbfgs",      false, false, false,     true},
    {"direct-l",   false, false, false,     false},
    {"crs2",       false, false, true,      false},
    {"isres",      false, true,  true,      false},
    {"mlsl",       false, false, true,      false},
    {"ipopt",      true,  true,  false,     false},
};
// clang-format on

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
class Evaluator final : public SolverEvaluator {
 public:
  Evaluator(const OptimizationProblem& problem, const OptimizerOptions& options)
      : problem_(problem), options_(options), start_(std::chrono::steady_clock::now()) {
    limit_ = options.max_evaluations;
  }

  double ElapsedS() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  // Budget units used: points evaluated plus exact-derivative evaluations.
  int count() const override { return count_ + derivative_count_; }
  int value_count() const { return count_; }
  int derivative_count() const { return derivative_count_; }
  int remaining() const { return options_.max_evaluations - count(); }
  // Evaluations beyond `limit` are refused (a start's share of the budget); <= max_evaluations.
  void set_limit(int limit) { limit_ = std::min(limit, options_.max_evaluations); }
  int limit() const override { return limit_; }
  bool budget_exhausted() const { return count() >= options_.max_evaluations; }
  bool limit_reached() const override { return count() >= limit_; }
  bool time_exhausted() const override { return time_exhausted_; }
  // True when no further evaluation can be made (share, budget, time or SIGINT/SIGTERM within
  // an InterruptScope).
  bool MustStop() override {
    int flags = (time_exhausted_ ? OptimizerOptions::kStopTime : 0) |
                (interrupted_ ? OptimizerOptions::kStopInterrupt : 0);
    if (options_.max_time_s > 0 && ElapsedS() >= options_.max_time_s)
      flags |= OptimizerOptions::kStopTime;
    if (InterruptRequested()) flags |= OptimizerOptions::kStopInterrupt;
    if (options_.agree_stop) flags = options_.agree_stop(flags);
    time_exhausted_ = (flags & OptimizerOptions::kStopTime) != 0;
    interrupted_ = (flags & OptimizerOptions::kStopInterrupt) != 0;
    return limit_reached() || time_exhausted_ || interrupted_;
  }
  bool interrupted() const { return interrupted_; }

  // Evaluates the batch (cached points are free, the others go to evaluate_batch as one batch).
  // Returns false and evaluates nothing when the new points would exceed the limit or (unless
  // `ignore_time`, for the start points) the time budget is used up.
  bool Evaluate(const std::vector<std::vector<double>>& points,
                std::vector<Evaluation>* out) override {
    return Evaluate(points, out, /*ignore_time=*/false);
  }
  bool Evaluate(const std::vector<std::vector<double>>& points, std::vector<Evaluation>* out,
                bool ignore_time) {
    std::vector<std::vector<double>> fresh;
    for (const auto& p : points)
      if (!cache_.count(p) && std::find(fresh.begin(), fresh.end(), p) == fresh.end())
        fresh.push_back(p);
    if (!fresh.empty()) {
      if ((!ignore_time && MustStop()) || count() + static_cast<int>(fresh.size()) > limit_)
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
  double Penalised(const Evaluation& e) const override {
    if (!e.ok) return kFailedValue;
    return e.objective + options_.penalty_weight * SumSquaredViolation(e.constraints);
  }
  double Objective(const Evaluation& e) const override { return e.ok ? e.objective : kFailedValue; }
  double Constraint(const Evaluation& e, int i) const override {
    return e.ok ? e.constraints[i] : kFailedValue;
  }

  int DerivativeCost() const override {
    if (problem_.evaluate_derivatives) return 1;
    return options_.fd_central ? 2 * problem_.num_variables : problem_.num_variables;
  }

  bool Differentiate(const std::vector<double>& x, Derivatives* d) override {
    if (problem_.evaluate_derivatives) return Exact(x, d);
    return FiniteDifferences(x, d);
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

  // evaluate_derivatives at x, cached like the values; one budget unit.
  bool Exact(const std::vector<double>& x, Derivatives* d) {
    d->ok = true;
    auto it = derivative_cache_.find(x);
    if (it == derivative_cache_.end()) {
      if (MustStop() || count() + 1 > limit_) return false;
      std::vector<Derivatives> out;
      problem_.evaluate_derivatives({x}, &out);
      const std::size_t n = static_cast<std::size_t>(problem_.num_variables);
      const std::size_t m = static_cast<std::size_t>(problem_.num_constraints);
      if (out.size() != 1 ||
          (out[0].ok && (out[0].objective.size() != n || out[0].constraints.size() != n * m)))
        throw std::invalid_argument(
            "evaluate_derivatives returned " + std::to_string(out.size()) +
            " results or results of the wrong size for one point; expected one with " +
            std::to_string(n) + " objective and " + std::to_string(n * m) +
            " constraint derivatives");
      ++derivative_count_;
      for (double v : out[0].objective) out[0].ok &= std::isfinite(v);
      for (double v : out[0].constraints) out[0].ok &= std::isfinite(v);
      it = derivative_cache_.emplace(x, std::move(out[0])).first;
    }
    *d = it->second;
    return d->ok;
  }

  // One batch: x, then per coordinate the forward point and the backward one (the backward one
  // only for central differences or when the forward step would leave the bounds);
  // d = (e_hi - e_lo) / (x_hi - x_lo) with the points actually used.
  bool FiniteDifferences(const std::vector<double>& p, Derivatives* d) {
    const int n = problem_.num_variables, m = problem_.num_constraints;
    const bool central = options_.fd_central;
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
    d->ok = true;
    if (!Evaluate(batch, &out)) return false;
    for (const Evaluation& e : out)
      if (!e.ok) d->ok = false;
    if (!d->ok) return false;
    d->objective.assign(n, 0.0);
    d->constraints.assign(static_cast<size_t>(n) * m, 0.0);
    for (int i = 0; i < n; ++i) {
      const Evaluation& hi = plus[i] >= 0 ? out[plus[i]] : out[0];
      const Evaluation& lo = minus[i] >= 0 ? out[minus[i]] : out[0];
      double dx =
          (plus[i] >= 0 ? batch[plus[i]][i] : p[i]) - (minus[i] >= 0 ? batch[minus[i]][i] : p[i]);
      d->objective[i] = (hi.objective - lo.objective) / dx;
      for (int j = 0; j < m; ++j)
        d->constraints[static_cast<size_t>(j) * n + i] =
            (hi.constraints[j] - lo.constraints[j]) / dx;
    }
    return true;
  }

  const OptimizationProblem& problem_;
  const OptimizerOptions& options_;
  std::chrono::steady_clock::time_point start_;
  int count_ = 0;
  int derivative_count_ = 0;
  std::map<std::vector<double>, Derivatives> derivative_cache_;
  int limit_ = 0;
  bool time_exhausted_ = false;
  bool interrupted_ = false;
  std::map<std::vector<double>, Evaluation> cache_;
  bool has_feasible_ = false, has_any_ = false;
  Evaluation best_, least_;
  std::vector<double> x_best_, x_least_;
  double least_violation_ = kInf;
  std::vector<OptimizerHistoryEntry> history_;
};

// ---------------------------------------------------------------------------------------------
// The solver module

// The NLopt and Ipopt backends live in the module adaptune_solvers (design/optimizer_backend.h),
// loaded here on the first Minimize call and kept for the life of the process (never dlclose'd:
// both libraries keep global state). Linking them into the programs would make every start of
// `adaptune simulate`, `identify` or `poles` load libipopt, MUMPS, SCOTCH and libnlopt for
// nothing (docs/optimizer.md, "How the backends are loaded").
//
// Where it is looked for, first match wins:
//  1. ADAPTUNE_SOLVERS_MODULE, when set: that file (a path, or a name for the loader's search);
//  2. relative to the running program, <program dir>/ADAPTUNE_SOLVERS_RELATIVE_DIR/<module>
//     (the installed layout, bin/ -> lib/adaptune/), so an installed tree works wherever it is
//     copied; or, when an embedding shared object named it (SetSolversModuleCandidate), the path
//     it gave;
//  3. the program's library search path (LD_LIBRARY_PATH, its RUNPATH with $ORIGIN expanded,
//     the system folders) as the dynamic loader reports it for the program (dlinfo): the first
//     folder holding the module, loaded by its full path. The build tree gives every program
//     the module's build folder in its RUNPATH, and the exported CMake package gives programs
//     linked to adaptune::design the installed module folder. The folders are walked here
//     rather than left to dlopen's own search, because that search uses the RUNPATH of the
//     object calling dlopen, and a sanitizer runtime that interposes dlopen (GCC's shared
//     libasan) is that caller, not the program;
//  4. the bare file name through dlopen's own search (ld.so.cache).

// The folder of the running program ("" when /proc/self/exe cannot be read).
std::filesystem::path ProgramDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

// The folders the dynamic loader searches for the program's own dependencies, in its order
// (empty when the loader cannot tell).
std::vector<std::filesystem::path> ProgramLibrarySearchPath() {
  void* program = ::dlopen(nullptr, RTLD_LAZY);
  if (!program) return {};
  Dl_serinfo size{};
  if (::dlinfo(program, RTLD_DI_SERINFOSIZE, &size) != 0 || size.dls_size < sizeof(Dl_serinfo))
    return {};
  // Dl_serinfo ends in a flexible array with the strings behind it: a buffer of dls_size bytes,
  // aligned for the struct.
  std::vector<std::max_align_t> buffer((size.dls_size + sizeof(std::max_align_t) - 1) /
                                       sizeof(std::max_align_t));
  auto* info = reinterpret_cast<Dl_serinfo*>(buffer.data());
  *info = size;
  if (::dlinfo(program, RTLD_DI_SERINFOSIZE, info) != 0 ||
      ::dlinfo(program, RTLD_DI_SERINFO, info) != 0)
    return {};
  std::vector<std::filesystem::path> dirs;
  for (unsigned i = 0; i < info->dls_cnt; ++i) dirs.emplace_back(info->dls_serpath[i].dls_name);
  return dirs;
}

// The module's file in the first folder of `dirs` that holds it ("" when none does).
std::string FindInFolders(const std::vector<std::filesystem::path>& dirs) {
  for (const std::filesystem::path& dir : dirs) {
    const std::filesystem::path candidate = dir / ADAPTUNE_SOLVERS_MODULE_NAME;
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate.string();
  }
  return {};
}

std::string ModuleDescription(const std::string& file) {
  return "the optimiser module " + file +
         " (NLopt and Ipopt backends, built as the target adaptune_solvers)";
}

// Set by SetSolversModuleCandidate: replaces the program-relative path of step 2.
std::optional<std::filesystem::path>& EmbedderCandidate() {
  static std::optional<std::filesystem::path> candidate;
  return candidate;
}

// Step 2's path: the embedder's, else <program dir>/ADAPTUNE_SOLVERS_RELATIVE_DIR/<module>; ""
// when there is none.
std::filesystem::path InstalledCandidate() {
  if (EmbedderCandidate()) return *EmbedderCandidate();
  const std::filesystem::path dir = ProgramDir();
  if (dir.empty()) return {};
  return (dir / ADAPTUNE_SOLVERS_RELATIVE_DIR / ADAPTUNE_SOLVERS_MODULE_NAME).lexically_normal();
}

const SolverTable* LoadSolvers() {
  const char* env = std::getenv("ADAPTUNE_SOLVERS_MODULE");
  std::string file;
  std::string tried;
  if (env && *env) {
    file = env;
  } else {
    const std::filesystem::path installed = InstalledCandidate();
    if (!installed.empty()) {
      std::error_code ec;
      if (std::filesystem::is_regular_file(installed, ec)) file = installed.string();
      tried = installed.string() + (EmbedderCandidate() ? " (installed beside this module), "
                                                        : " (next to the program), ");
    }
    if (file.empty()) file = FindInFolders(ProgramLibrarySearchPath());
    if (file.empty()) file = ADAPTUNE_SOLVERS_MODULE_NAME;
  }
  const std::string what = ModuleDescription(file);
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* error = ::dlerror();
    throw SolverModuleError(
        "cannot load " + what + ": " + (error ? error : "unknown dlopen error") +
        (env && *env ? std::string()
                     : "; looked for " + tried +
                           "then in the program's library search path (its RUNPATH: the build "
                           "folder of design/ in a build tree); set ADAPTUNE_SOLVERS_MODULE to its "
                           "path to load it from "
                           "elsewhere"));
  }
  void* symbol = ::dlsym(handle, ADAPTUNE_SOLVERS_ENTRY_POINT);
  if (!symbol) {
    const char* error = ::dlerror();
    throw SolverModuleError("cannot use " + what + ": " +
                            (error ? error : "no symbol " ADAPTUNE_SOLVERS_ENTRY_POINT));
  }
  const auto entry = reinterpret_cast<const SolverTable* (*)()>(symbol);
  const SolverTable* table = entry();
  if (!table || table->abi_version != optimizer_internal::kSolversAbiVersion ||
      table->table_size != sizeof(SolverTable))
    throw SolverModuleError("cannot use " + what + ": its interface version is " +
                            (table ? std::to_string(table->abi_version) : std::string("unknown")) +
                            "; expected " + std::to_string(optimizer_internal::kSolversAbiVersion) +
                            " (a module from another build; rebuild adaptune_solvers)");
  if (!(table->type_sizes == optimizer_internal::kSolversTypeSizes))
    throw SolverModuleError("cannot use " + what +
                            ": its types differ in size from this program's (a module from "
                            "another build; rebuild adaptune_solvers)");
  return table;
}

// Loaded once per process (a thread-safe static); a failed load throws and is tried again on the
// next call.
const SolverTable& Solvers() {
  static const SolverTable* const table = LoadSolvers();
  return *table;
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
  s += ", " + std::to_string(num_evaluations) + " evaluations, ";
  if (num_derivative_evaluations > 0)
    s += std::to_string(num_derivative_evaluations) + " exact gradients, ";
  s += std::to_string(num_starts) + (num_starts == 1 ? " start, " : " starts, ") + Num(time_s) +
       " s";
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

  // Before any evaluation: a missing module is reported at once, not after the start points.
  const SolverTable& solvers = Solvers();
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
    StartOutcome outcome;
    if (algo.ipopt) {
      outcome = solvers.run_ipopt(problem, options, starts[k], &evaluator);
    } else {
      NloptStart start;
      start.algorithm = options.algorithm;
      start.local_algorithm = options.local_algorithm;
      start.native_constraints = algo.native_constraints;
      start.stochastic = algo.stochastic;
      start.seed = options.seed + k;
      outcome = solvers.run_nlopt(problem, options, start, starts[k], &evaluator);
    }
    if (outcome.error) std::rethrow_exception(outcome.error);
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
  summary.num_evaluations = evaluator.value_count();
  summary.num_derivative_evaluations = evaluator.derivative_count();
  summary.x_best = evaluator.x_best();
  summary.best = evaluator.best();
  summary.history = evaluator.TakeHistory();
  summary.time_s = evaluator.ElapsedS();

  const std::string counts =
      std::to_string(summary.num_evaluations) + " evaluations, " +
      (summary.num_derivative_evaluations > 0
           ? std::to_string(summary.num_derivative_evaluations) + " exact-gradient evaluations, "
           : std::string()) +
      std::to_string(summary.num_starts) + " of " + std::to_string(options.num_starts) + " starts";
  if (!evaluator.has_feasible()) {
    summary.status = OptimizerSummary::kInfeasible;
    summary.message =
        "no evaluated point satisfies the constraints (c_i <= " + Num(options.constraint_tol) +
        "); least max violation " + Num(evaluator.least_violation()) + " (" + counts + ")";
  } else if (evaluator.interrupted()) {
    summary.status = OptimizerSummary::kBudgetExhausted;
    summary.interrupted = true;
    summary.message = std::string("interrupted by ") +
                      (InterruptSignal() == SIGTERM ? "SIGTERM" : "SIGINT") +
                      "; the best point so far (" + counts + ")";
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
  // An interrupted start stops like a failed one (NLopt's FORCED_STOP): not worth a mention.
  if (failed > 0 && summary.status != OptimizerSummary::kFailed && !summary.interrupted)
    summary.message += "; " + std::to_string(failed) + " start(s) failed: " + first_failure;
  return summary;
}

void SetSolversModuleCandidate(const std::string& file) {
  EmbedderCandidate() = std::filesystem::path(file);
}

}  // namespace adaptune
