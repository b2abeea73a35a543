// Evaluation of a design point: the variables applied to the base, every scenario simulated
// (by a BatchExecutor: in parallel threads, or spread over processes; results consumed in
// scenario order, so the outcome is deterministic), the
// objective aggregated over the scenarios and the constraints (scenario stability, frozen-time
// poles, peak command, contraction factor) as c_i <= 0 values for the optimiser
// (design/optimizer.h).
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "design/batch_executor.h"
#include "design/design_gradient.h"
#include "design/design_problem.h"
#include "design/observer.h"
#include "design/optimizer.h"
#include "design/poles.h"
#include "models/simulator.h"

namespace adaptune {

// One scenario's simulation at one design point.
struct ScenarioResult {
  std::string name;
  SimulationStatus status = SimulationStatus::kOk;
  std::string message;    // the simulator's (divergence) message
  bool observer = false;  // an observer was in the loop (the config has one)
  // Non-empty: the observer design failed (no simulation ran; the scenario counts as failed).
  std::string observer_error;
  double diverged_at_s = 0.0;           // NaN when not diverged
  std::vector<OutputMetrics> metrics;   // per plant output
  std::vector<double> peak_command;     // max |tau_i| per input [input unit]
  std::vector<double> final_estimates;  // a_hat at the end
  std::vector<double> term_values;      // weight * figure / scale per objective term [-]
  double effort_value = 0.0;            // the effort term [-]
  double value = 0.0;  // sum of the terms and the effort, or objective.diverged_value [-]
  // max |G'_est| over the contraction window (design/rfpt_design.h); NaN when not constrained,
  // not simulated or not estimable.
  double contraction = std::numeric_limits<double>::quiet_NaN();
  // The simulation ran and stayed bounded.
  bool Ok() const { return observer_error.empty() && status == SimulationStatus::kOk; }
};

// One frozen-time pole analysis of a pole constraint.
struct PoleCheck {
  int constraint = 0;  // index into DesignConstraints::poles
  double t_s = 0.0;
  bool ok = false;    // the linearisation succeeded
  std::string error;  // why not
  PoleAnalysis analysis;
  double max_abs_rad_s = 0.0;        // largest |lambda| (structural zeros excluded)
  double min_damping = 1.0;          // smallest zeta (structural zeros excluded)
  double max_real_rad_s = 0.0;       // largest Re lambda (structural zeros excluded)
  double adaptation_fraction = 0.0;  // max adaptation |lambda| / min control |lambda|
};

// Everything about one design point.
struct DesignPointResult {
  std::vector<double> values;  // physical variable values
  std::vector<ScenarioResult> scenarios;
  std::vector<PoleCheck> poles;
  double objective = 0.0;           // aggregated over the scenarios [-]
  std::vector<double> constraints;  // c_i [-], feasible when <= 0
  bool feasible = false;            // every c_i <= constraint_tol
  std::string error;                // non-empty: the point could not be built into a config
};

class DesignEvaluator {
 public:
  // `executor` runs the simulations and pole checks; empty: problem.threads threads of this
  // process (ThreadBatchExecutor).
  explicit DesignEvaluator(const DesignProblem& problem,
                           std::shared_ptr<BatchExecutor> executor = nullptr);
  BatchExecutor& Executor() const { return *executor_; }

  const DesignProblem& Problem() const { return problem_; }
  int NumConstraints() const { return static_cast<int>(constraint_names_.size()); }
  // "all_stable", "poles[i] |lambda| <= W at t = T s", "peak F <= L N", ...
  const std::vector<std::string>& ConstraintNames() const { return constraint_names_; }

  std::vector<double> ToCoordinates(const std::vector<double>& values) const;
  std::vector<double> FromCoordinates(const std::vector<double>& coordinates) const;

  // Evaluates points given in physical values (the pole checks with their full analysis).
  std::vector<DesignPointResult> EvaluateValues(
      const std::vector<std::vector<double>>& values) const;
  DesignPointResult EvaluateValues(const std::vector<double>& values) const;
  // The optimiser's batch evaluator: points in optimiser coordinates.
  void EvaluateBatch(const std::vector<std::vector<double>>& coordinates,
                     std::vector<Evaluation>* out) const;
  // Constraints the optimiser sees: NumConstraints(), plus one per scenario in the epigraph form.
  int NumOptimizerConstraints() const;
  // Observer designs run so far (distinct observer sections and sample periods; each is designed
  // once and reused by every evaluation that has the same one).
  int NumObserverDesigns() const;
  // The problem in optimiser coordinates, with evaluate_batch (and, with exact gradients,
  // evaluate_derivatives) bound to this evaluator (which must outlive it).
  OptimizationProblem MakeOptimizationProblem() const;

  // optimizer.gradient = exact and the problem allows it (design/design_gradient.h).
  bool UsesExactGradients() const {
    return problem_.gradient == GradientMode::kExact && plan_.Supported();
  }
  // For the report: how the gradients are taken when the problem asks for exact ones, and why
  // not when they are not available; "" when it does not ask.
  std::string GradientNote() const;
  // The optimiser's evaluate_derivatives: points in optimiser coordinates. The scenario values'
  // gradients are exact (forward-mode Jets); the pole constraints' rows are eigenvalue
  // sensitivities of the linearisation (design/pole_sensitivity.h), or central differences of
  // the pole check (step fd_step_rel x the coordinate range) where an active eigenvalue is
  // (near-)repeated or the linearisation fails; stability rows are zero.
  void DerivativesBatch(const std::vector<std::vector<double>>& coordinates,
                        std::vector<Derivatives>* out) const;
  // Pole checks whose rows DerivativesBatch took by central differences, and all it took, so far.
  int NumPoleDifferenceFallbacks() const { return pole_fallbacks_; }
  int NumPoleRowChecks() const { return pole_row_checks_; }

 private:
  void Finish(DesignPointResult* r) const;
  // The scenario's simulation options as the evaluator runs them (objective window, log
  // decimation, inter-sample metrics).
  SimulationOptions ScenarioOptions(const SimulationConfig& c) const;
  std::vector<PoleCheck> PoleChecks() const;  // one unevaluated check per constraint and time
  // kinds_by_branch: the poles' kinds as AnalysePoles gives them by default; false: by
  // participation (the figures other than the adaptation fraction are the same).
  void RunPoleCheck(const SimulationConfig& base, PoleCheck* pc, bool kinds_by_branch = true) const;
  // EvaluateValues, with the pole checks' kinds by branch only when `pole_kinds` (else only where
  // a constraint bounds the adaptation fraction, which reads them).
  std::vector<DesignPointResult> EvaluatePoints(const std::vector<std::vector<double>>& values,
                                                bool pole_kinds) const;
  bool ConstraintsReadPoleKinds() const;
  void AppendPoleConstraints(const std::vector<PoleCheck>& poles, std::vector<double>* c) const;
  // One check's constraint values (1 where its linearisation failed).
  void AppendCheckConstraints(const PoleCheck& pc, std::vector<double>* c) const;
  // One pole check's rows of the optimiser's Jacobian at a point (values, coordinates; `base` its
  // config), row-major (the check's constraints) x (variables): eigenvalue sensitivities, or
  // central differences between the coordinates lo and hi (per variable) when they do not apply
  // (*fell_back then true).
  std::vector<double> PoleCheckRows(const SimulationConfig& base, const std::vector<double>& values,
                                    const std::vector<double>& coordinates, int check,
                                    const std::vector<double>& lo, const std::vector<double>& hi,
                                    bool* fell_back) const;
  // d value / d coordinate per variable: 1, or value ln 10 on a log scale.
  std::vector<double> ChainFactors(const std::vector<double>& values) const;
  // The optimiser's derivatives at one point from its scenarios' derivatives and the pole
  // checks' rows (PoleCheckRows, in check order).
  Derivatives AssembleDerivatives(const std::vector<double>& values,
                                  const std::vector<ScenarioDerivatives>& scenarios,
                                  const std::vector<std::vector<double>>& pole_rows) const;
  ExactGradientPlan plan_;
  // DesignLoopObserver(config.observer, Ts) as `simulate` runs it, cached by its inputs.
  std::shared_ptr<const LoopObserverDesign> ObserverFor(const SimulationConfig& config) const;
  DesignProblem problem_;
  std::shared_ptr<BatchExecutor> executor_;
  std::vector<std::string> constraint_names_;
  std::vector<int> peak_inputs_;                          // inputs with a peak-command limit
  mutable double epigraph_scale_ = 1.0;                   // J(x0), set by MakeOptimizationProblem
  mutable int pole_fallbacks_ = 0, pole_row_checks_ = 0;  // DerivativesBatch's pole checks
  mutable std::mutex observer_mutex_;
  mutable std::map<std::string, std::shared_ptr<const LoopObserverDesign>> observers_;
};

}  // namespace adaptune
