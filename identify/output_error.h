// Output-error (simulation error) identification: choose plant parameters so that the simulated
// outputs of one or more logged runs match the measured ones,
//     min_theta  1/2 sum_runs w_r sum_{k in window_r} ||y_r(t_k) - yhat_r(t_k; theta, x0_r)||^2
//                (+ the controller-command error in closed loop, OutputErrorOptions),
// where yhat comes from a fixed-step RK4 simulation of the whole run (zero-order-hold input)
// excited either by the logged plant inputs (open loop) or by the logged controller driven by the
// logged reference (closed loop). Ceres minimises it with derivatives by automatic
// differentiation through the simulator (ceres::Jet). See docs/output_error.md.
#pragma once

#include <ceres/types.h>

#include <Eigen/Dense>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "identify/covariance.h"
#include "identify/fit_result.h"
#include "models/emps_cascade_controller.h"
#include "models/plant.h"

namespace adaptune {

// How a run's plant inputs are produced.
enum class OeExcitation {
  kOpenLoop,     // the logged plant inputs, held over each sample period (ZOH)
  kEmpsCascade,  // the EMPS cascade P/P controller (models/emps_cascade_controller.h) on the
                 // simulated position, driven by the logged reference
  kJointPd,      // a PD law per input on the simulated coordinates, driven by the logged
                 // reference and its rate (JointPdOptions): for arms, whose open loop drifts off
};

// The kJointPd law, one gain per plant input i acting on coordinate i (a serial chain: torque
// tau_i on joint i), sampled at the run's sample instants and held over each period:
//     u_i(t_k) = kp_i (r_i(t_k) - q_i(t_k)) + kd_i (r'_i(t_k) - q'_i(t_k)).
// The simulator's `controller: {type: pd, model: serial_chain, gains: {Kd, Lambda}}` is this law
// with kp = Kd Lambda, kd = Kd.
struct JointPdOptions {
  std::vector<double> kp;  // [input unit / coordinate unit], >= 0, one per input
  std::vector<double> kd;  // [input unit / coordinate velocity unit], >= 0, one per input
  // True if both have `inputs` finite values >= 0; otherwise false with e.g.
  // "pd.kp: 1 values; expected 2 (one per input)" in *why (if non-null).
  bool IsValid(int inputs, std::string* why) const;
};

// "open_loop", "emps_cascade", "joint_pd".
const char* OeExcitationName(OeExcitation excitation);

// One plant parameter to estimate.
struct OutputErrorParameter {
  std::string name;  // a plant parameter name (Plant::Parameters()), e.g. "M", "k", "sigma0_q"
  // Starting value [unit]; NaN = the problem's value for it (parameter_values or the nominal).
  double initial = std::numeric_limits<double>::quiet_NaN();
  // Bounds [unit]; NaN = the plant's physical bound (ParameterInfo::lower/upper).
  double lower = std::numeric_limits<double>::quiet_NaN();
  double upper = std::numeric_limits<double>::quiet_NaN();
};

// One logged run, resampled on a uniform grid t_k = k sample_period_s, k = 0..N-1 (t_0 = the
// run's first sample; the simulation starts there and covers all N samples).
struct OutputErrorRun {
  std::string name;               // used in reports, e.g. "DATA_EMPS"
  double sample_period_s = 1e-3;  // [s], > 0
  // Open loop: inputs[i][k] = plant input i at sample k [input unit], held over [t_k, t_k+1).
  std::vector<std::vector<double>> inputs;
  // kEmpsCascade: reference[0][k] = the position reference qr(k) [m]. kJointPd: reference[i][k]
  // = the reference of coordinate i [coordinate unit], one per input.
  std::vector<std::vector<double>> reference;
  // kJointPd: reference_rate[i][k] = the reference's rate [coordinate unit / s], one per input.
  std::vector<std::vector<double>> reference_rate;
  // measured[j][k]: the output OutputErrorProblem::outputs[j] at sample k [output unit].
  std::vector<std::vector<double>> measured;
  // Closed loop, optional: the logged controller command per plant input [input unit] (the
  // EMPS force gtau vir [N]); used when OutputErrorOptions::command_weight > 0.
  std::vector<std::vector<double>> command;
  // The plant state at t_0 (Plant::NumStates(), layout Plant::StateNames()) [state units].
  std::vector<double> initial_state;
  // Names of states (Plant::StateNames(), e.g. "phi1_dot") whose initial value is estimated
  // too, per run, starting from `initial_state`.
  std::vector<std::string> estimate_initial_state;
  double weight = 1.0;          // w_r [-], > 0
  double window_start_s = 0.0;  // residuals over t_k in [window_start_s, window_end_s] [s]
  double window_end_s = std::numeric_limits<double>::infinity();
};

// The problem: plant, parameters to estimate, outputs to match, excitation, runs.
struct OutputErrorProblem {
  std::string plant_model;     // MakePlant name, e.g. "emps", "xy_table_flexible"
  PlantOptions plant_options;  // friction and actuator structure (empty = the model's defaults)
  // A plant built by the caller (a serial chain: MakeSerialChainPlant); when set, it is the
  // simulated plant and plant_model, plant_options are not used.
  std::shared_ptr<const Plant> plant;
  // Values of plant parameters [unit] overriding the nominal ones (fixed and starting values).
  std::map<std::string, double> parameter_values;
  std::vector<OutputErrorParameter> estimate;  // the free parameters (>= 1); the rest are fixed
  std::vector<std::string> outputs;  // plant output names matched (Plant::Outputs()), e.g. {"q"}
  OeExcitation excitation = OeExcitation::kOpenLoop;
  EmpsCascadeOptions cascade;        // kEmpsCascade: the logged controller's gains and saturation
  JointPdOptions pd;                 // kJointPd: the gains
  std::vector<OutputErrorRun> runs;  // >= 1; one parameter set is fitted to all jointly
};

// Solver options. Defaults suit the EMPS run at 1 kHz.
// The state of a running fit, reported after every Levenberg-Marquardt iteration.
struct FitProgress {
  int iterations = 0;      // done
  int max_iterations = 0;  // the budget
  double cost = 0.0;       // the cost after the last iteration [-]
  double elapsed_s = 0.0;  // since the solver started [s]
};

struct OutputErrorOptions {
  int substeps = 1;         // RK4 steps per sample period (>= 1)
  int residual_stride = 1;  // use every residual_stride-th sample of each window (>= 1); the
                            // simulation still integrates every sample
  // Closed loop: weight of the command error in the cost, the residual being
  // sqrt(command_weight) (u_sim - u_logged) [(output unit / input unit)^2]; 0 = positions only.
  double command_weight = 0.0;
  int max_iterations = 100;            // Levenberg-Marquardt iterations (>= 1)
  double function_tolerance = 1e-10;   // Ceres: |delta cost| / cost (> 0)
  double gradient_tolerance = 1e-12;   // Ceres: max-norm of the projected gradient (> 0)
  double parameter_tolerance = 1e-10;  // Ceres: |delta x| / (|x| + tol) (> 0)
  int num_threads = 1;                 // Ceres residual/Jacobian threads (>= 1)
  bool compute_covariance = true;      // ceres::Covariance (DENSE_SVD) of the estimates
  // Which covariance is `sigma`: the HAC sandwich over each run's residual samples (default;
  // output-error residuals are coloured by construction) or the classical s^2 (J^T J)^-1.
  // Both are reported (ParameterFit::covariance_classical, covariance_hac).
  SigmaCovariance covariance = SigmaCovariance::kHac;
  HacOptions hac;  // the HAC covariance's bandwidth
  // Lags and confidence of the residual tests of each simulated output (MATLAB resid: whiteness,
  // and independence from the excitation: the open-loop inputs or the closed loop's reference).
  ResidualAnalysisOptions residual_analysis;
  // Relative singular value of the column-scaled Jacobian below which a direction counts as
  // unidentifiable (in (0, 1)).
  double null_space_tolerance = 1e-8;
  // Work limit: the fit is refused before it starts (std::invalid_argument naming the figures)
  // when its estimated integrator steps, samples of all runs x substeps x (max_iterations + 2)
  // cost evaluations (one simulation of every run each, the Jacobian's dual numbers riding in the
  // same pass; the + 2 are the start and the final simulation), pass this (> 0).
  double max_steps = 1e9;
  // Called after every iteration (on the solver's thread); may be empty.
  std::function<void(const FitProgress&)> progress;

  // True if every field is in its domain; otherwise false with e.g.
  // "substeps = 0; expected >= 1" in *why (if non-null).
  bool IsValid(std::string* why) const;
};

// The simulated outputs of one run, at every sample (for plots and validation).
struct OutputErrorRunResult {
  std::string name;
  std::vector<double> t;                       // t_k [s], from 0
  std::vector<std::string> outputs, units;     // the matched outputs
  std::vector<std::vector<double>> measured;   // [output][k]
  std::vector<std::vector<double>> simulated;  // [output][k]
  std::vector<std::vector<double>> command;    // the simulated plant inputs [input][k]
  std::vector<double> initial_state;           // the (fitted) initial state
  bool ok = true;       // false when the simulation produced a non-finite state
  std::string message;  // why not ok
};

// What FitOutputError returns.
struct OutputErrorSummary {
  ceres::TerminationType termination = ceres::FAILURE;  // Ceres' raw status
  std::string message;                                  // Ceres' message, or why no solve ran
  int iterations = 0;
  double initial_cost = 0.0;  // 1/2 sum of squared weighted residuals at the start
  double final_cost = 0.0;    // ... at the estimate
  int num_residuals = 0;
  double time_s = 0.0;  // wall time of the whole fit (solve, covariance, final simulation) [s]
  // method "oe"; all plant parameters (fixed ones with sigma 0); quality: one entry per matched
  // output and run (signal "<output>", or "<run name>/<output>" with several runs), plus the
  // command per input when command_weight > 0.
  ParameterFit fit;
  std::vector<OutputErrorRunResult> runs;

  // Ceres converged (or hit the iteration limit) and every estimate and simulation is finite.
  bool IsSolutionUsable() const;
  // A few lines: status, cost, estimates +- sigma, fit % per output, warnings.
  std::string BriefReport() const;
};

// Fits the problem. Bad input (invalid options, unknown plant/parameter/output/state names, sizes
// that disagree, an initial value outside its bounds) throws std::invalid_argument naming the
// field, value and rule; solver outcomes (no convergence, a diverging simulation) are statuses.
OutputErrorSummary FitOutputError(const OutputErrorProblem& problem,
                                  const OutputErrorOptions& options);

// Simulates every run with the full plant parameter vector `parameters` (plant order, empty =
// the problem's values) from each run's `initial_state`. Throws as FitOutputError.
std::vector<OutputErrorRunResult> SimulateOutputErrorRuns(const OutputErrorProblem& problem,
                                                          const OutputErrorOptions& options,
                                                          const std::vector<double>& parameters);

// The weighted residual vector and its Jacobian (automatic differentiation) with respect to the
// free parameters in physical units, in the order of problem.estimate, at `values` (one per
// estimated parameter; initial states at the runs' `initial_state`). For tests and diagnostics.
struct OutputErrorJacobian {
  Eigen::VectorXd residuals;
  Eigen::MatrixXd jacobian;  // residuals x estimate.size() [residual unit / parameter unit]
  bool ok = true;            // false when a simulation was non-finite
};
OutputErrorJacobian EvaluateOutputError(const OutputErrorProblem& problem,
                                        const OutputErrorOptions& options,
                                        const std::vector<double>& values);

}  // namespace adaptune
