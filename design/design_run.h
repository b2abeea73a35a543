// One design run: the baseline (the problem's x0) evaluated, the optimiser run over the
// DesignEvaluator, the optimum evaluated in full, and the designed controller config written as
// the base with the optimum applied plus a `design:` provenance block (which `simulate` and
// `poles` accept and ignore).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "design/design_evaluator.h"
#include "design/design_problem.h"
#include "design/optimizer.h"

namespace adaptune {

struct DesignRunOptions {
  // Called after every optimiser batch (on the calling thread); may be empty.
  std::function<void(const OptimizerProgress&)> progress;
  // Runs the simulations and pole checks of every evaluation; empty: problem.threads threads of
  // this process. With several processes (mpi/), each runs the same optimiser in step and gets
  // the same summary.
  std::shared_ptr<BatchExecutor> executor;
};

struct DesignRunSummary {
  OptimizerSummary optimizer;
  std::vector<std::string> variable_names;
  std::vector<double> baseline_values;  // the variables' x0 (physical)
  std::vector<double> optimum_values;   // the best point (physical); x0 when none is usable
  DesignPointResult baseline;
  DesignPointResult optimum;
  std::vector<std::string> constraint_names;
  std::string execution;  // where the evaluations ran (BatchExecutor::Describe)
  // How the gradients were taken when the problem asked for exact ones (and why not, when they
  // were not available); "" otherwise (DesignEvaluator::GradientNote).
  std::string gradient_note;
  // optimum.objective / baseline.objective [-] (NaN when the baseline objective is 0).
  double ratio = 0.0;
  bool IsSolutionUsable() const { return optimizer.IsSolutionUsable() && optimum.feasible; }
  std::string BriefReport() const;  // one line
};

// Runs the design. Throws std::invalid_argument for an invalid problem; optimiser outcomes are
// statuses in the summary.
DesignRunSummary RunDesign(const DesignProblem& problem, const DesignRunOptions& options = {});

// Provenance recorded in the designed config.
struct DesignProvenance {
  std::string problem_file;
  std::string problem_sha256;  // of the problem file's bytes
  std::string tool;            // "adaptune VERSION"
};

// The designed controller config as YAML text: the base config with `values` applied (no
// scenario) and a `design:` block (provenance, optimiser, objective, variables and the resolved
// gains). Deterministic: the same inputs give the same bytes.
std::string DesignedConfigYaml(const DesignProblem& problem, const DesignRunSummary& summary,
                               const DesignProvenance& provenance);

}  // namespace adaptune
