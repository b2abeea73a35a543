// The entry point of the module adaptune_solvers (design/optimizer_backend.h): the one symbol the
// optimiser core looks up with dlsym after loading the module on first use.
#include <IpException.hpp>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

#include "design/optimizer_backend.h"

namespace oi = adaptune::optimizer_internal;

namespace {

// Runs one backend start and reports any exception (an allocation failure, an Ipopt exception,
// which derives from no standard class, ...) as the outcome's error, which the core rethrows, so
// that nothing but a StartOutcome leaves the module.
template <typename F>
oi::StartOutcome Guarded(const char* backend, F&& run) {
  oi::StartOutcome failed;
  failed.kind = oi::StartOutcome::kFailed;
  try {
    return run();
  } catch (const std::exception&) {
    failed.error = std::current_exception();
  } catch (const Ipopt::IpoptException& e) {
    failed.error =
        std::make_exception_ptr(std::runtime_error(std::string(backend) + ": " + e.Message()));
  } catch (...) {
    failed.error =
        std::make_exception_ptr(std::runtime_error(std::string(backend) + ": unknown exception"));
  }
  return failed;
}

oi::StartOutcome GuardedNlopt(const adaptune::OptimizationProblem& problem,
                              const adaptune::OptimizerOptions& options,
                              const oi::NloptStart& start, std::vector<double> x,
                              oi::SolverEvaluator* evaluator) {
  return Guarded("NLopt",
                 [&] { return oi::RunNlopt(problem, options, start, std::move(x), evaluator); });
}

oi::StartOutcome GuardedIpopt(const adaptune::OptimizationProblem& problem,
                              const adaptune::OptimizerOptions& options, std::vector<double> x,
                              oi::SolverEvaluator* evaluator) {
  return Guarded("Ipopt", [&] { return oi::RunIpopt(problem, options, std::move(x), evaluator); });
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const oi::SolverTable* adaptune_solvers_table() {
  static const oi::SolverTable table = {oi::kSolversAbiVersion, sizeof(oi::SolverTable),
                                        oi::kSolversTypeSizes, &GuardedNlopt, &GuardedIpopt};
  return &table;
}
