// Excitation trajectory design for serial arms (../shared/spec/serial-robots.md, "Excitation
// trajectory design"; Swevers, Ganseman, Tukel, De Schutter, Van Brussel 1997): the finite
// Fourier coefficients a, b (optionally q0) of models/trajectory.h's FourierTrajectory chosen to
// minimise the condition number (or -log det) of the base regressor stacked over the sample
// instants, subject to the position, velocity, acceleration and torque limits of every joint at
// those instants. Solved through the project's optimiser (design/optimizer.h: NLopt COBYLA by
// default, constraints native; Ipopt with finite-difference gradients).
//
// The stacked base regressor W (N n x r) has the rows Y_b(q(t_k), q'(t_k), q''(t_k)) for the N
// instants t_k = k / sample_rate_hz, k = 0 .. floor(duration_s sample_rate_hz), with the chain's
// numerical base parameters (models/base_parameters.h, friction columns included as identification
// uses them). Column scaling (ExcitationColumnScaling) is applied before the singular values:
//   cond = sigma_max(W D) / sigma_min(W D),   -log det = -log det(D W^T W D)    (kUnitNorm),
//   cond = sigma_max(W) / sigma_min(W),       -log det = -log det(W^T W / N)    (kNone),
// D = diag(1 / ||W_:,i||): with kUnitNorm (default) neither figure depends on the units or scale
// of the base parameters nor on N; kNone is the raw regressor in SI units.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "design/optimizer.h"
#include "models/base_parameters.h"
#include "models/serial_chain.h"
#include "models/trajectory.h"

namespace adaptune {

enum class ExcitationObjective {
  kConditionNumber,  // minimise log(cond(W D)) (the default; log for a better-scaled objective)
  kLogDet,           // minimise -log det (D-optimal design; see the file comment)
};

enum class ExcitationColumnScaling {
  kUnitNorm,  // every column of W scaled to unit Euclidean norm (default)
  kNone,      // W as it is (SI units of the base parameters)
};

// Limit usages of one joint [-], 1 = at the limit: position |q - m| / h with m, h the midpoint and
// half-width of [q_min, q_max]; velocity |q'| / q'_max; acceleration |q''| / q''_max; torque
// |tau| / tau_max. 0 when the limit is infinite (not constrained).
struct JointLimitUsage {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
  double torque = 0.0;
};

// The largest entry of `usage` (0 when empty).
double MaxUsage(const std::vector<JointLimitUsage>& usage);

// Raises the usages in *u to those of one sample (q, q', q'', tau) of a joint with limits l.
void AddUsage(const JointLimits& l, double q, double qd, double qdd, double tau,
              JointLimitUsage* u);

// The figures of one trajectory on one set of instants.
struct ExcitationMetrics {
  int num_samples = 0;                 // N instants
  double condition_number = 0.0;       // cond(W D) with the options' scaling [-]
  double condition_number_raw = 0.0;   // cond(W) unscaled [-]
  double condition_number_unit = 0.0;  // cond(W D) with unit-norm columns [-]
  double neg_log_det = 0.0;            // -log det (see the file comment), options' scaling
  std::vector<JointLimitUsage> usage;  // max over the instants, per joint
  double MaxUsage() const;             // the largest entry of `usage`
};

struct ExcitationOptions {
  int num_harmonics = 5;               // L; >= 1
  double omega_f_rad_s = 0.15 * M_PI;  // fundamental [rad/s]; > 0
  double duration_s = 21.0;            // trajectory length [s]; > 0
  double sample_rate_hz = 10.0;        // instants of the objective and constraints [Hz]; > 0
  FourierOffset offset = FourierOffset::kStart;  // what q0 means (models/trajectory.h)
  std::vector<double> q0;    // per joint [rad or m]; empty = the range midpoints
  bool optimise_q0 = false;  // q0 becomes a variable within the position limits
  // Usable fraction of each limit (1 = the full limit) [-]; in (0, 1].
  double position_margin = 0.95;
  double velocity_margin = 0.95;
  double acceleration_margin = 0.95;
  double torque_margin = 0.95;
  bool torque_limits = true;  // constrain |tau| <= torque_margin * effort where effort is finite
  // Base parameters for the torques tau = Y_b beta (size base.rank); empty = K * the chain's
  // nominal parameters (models/base_parameters.h).
  Eigen::VectorXd torque_parameters;
  ExcitationObjective objective = ExcitationObjective::kConditionNumber;
  ExcitationColumnScaling scaling = ExcitationColumnScaling::kUnitNorm;
  // Constraint refinement (docs/serial_chain.md, "Constraints between the instants"): after a
  // solve the trajectory is evaluated on the instants k / refine_rate_hz; each local maximum
  // there of a usage above its margin (by more than optimizer.constraint_tol) adds its instant to
  // the constraint instants (constraints only: the objective stays on the sample instants) and
  // the problem is solved again from the last point with refine_evaluations evaluations, up to
  // refine_rounds times (0 = off).
  int refine_rounds = 0;           // >= 0
  double refine_rate_hz = 1000.0;  // > 0
  int refine_evaluations = 500;    // per round; > 0
  // The initial step of a round's solve in the optimiser's coordinates ([-1, 1] per variable);
  // > 0. A round starts from the last point shrunk towards q0 (a and b divided by the largest
  // usage / margin on the refinement grid), which is within the margins there to first order.
  double refine_initial_step = 0.02;
  // The optimiser (cobyla: constraints native). max_evaluations is the total over all starts.
  OptimizerOptions optimizer = [] {
    OptimizerOptions o;
    o.algorithm = "cobyla";
    o.max_evaluations = 3000;
    o.x_tol_rel = 1e-6;
    o.f_tol_rel = 1e-8;
    return o;
  }();
  // False with the field, value and rule for bad options.
  bool IsValid(int num_joints, std::string* why) const;
};

// One round of constraint refinement.
struct ExcitationRefinement {
  int added_instants = 0;      // constraint instants added before this round's solve
  double max_usage_ratio = 0;  // before it: max usage / margin on the refinement grid [-]
  int num_evaluations = 0;     // of its solve
};

struct ExcitationSummary {
  OptimizerSummary optimizer;  // the last solve's own summary (status, evaluations, time)
  int total_evaluations = 0;   // over the first solve and every refinement round
  std::vector<ExcitationRefinement> refinements;  // the rounds that ran
  std::vector<double> constraint_instants;        // added by refinement [s], sorted
  double refined_max_usage_ratio = 0;             // after the last solve: max usage / margin on the
                                                  // refinement grid (0 when refinement is off) [-]
  FourierOptions coefficients;                    // the designed trajectory
  ExcitationMetrics optimised;                    // on the design instants
  bool has_baseline = false;
  FourierOptions baseline_coefficients;
  ExcitationMetrics baseline;  // the baseline on the same instants (when given)
  double time_s = 0.0;         // wall-clock time of DesignExcitation [s]
  // Usable when the optimiser's point is usable and satisfies every limit at the instants.
  bool IsSolutionUsable() const;
  std::string BriefReport() const;  // one line
};

// The instants t_k = k / rate, k = 0..floor(duration rate) (within 1e-9 s of the end included).
std::vector<double> SampleInstants(double duration_s, double sample_rate_hz);

// Evaluates `traj` on `instants`: the stacked base regressor's conditioning and the limit usage
// per joint (torques from `torque_parameters`, size base.rank). Throws std::invalid_argument when
// the trajectory's axes differ from the chain's joints or the sizes do not match.
ExcitationMetrics EvaluateExcitation(const SerialChain& chain, const BaseParameters& base,
                                     const Trajectory& traj, const std::vector<double>& instants,
                                     const Eigen::VectorXd& torque_parameters,
                                     ExcitationColumnScaling scaling);

// Optimises the coefficients. `baseline` (may be null) is evaluated on the same instants and,
// when it has options.num_harmonics harmonics, is the starting point (clamped into the bounds);
// otherwise the start is a fixed-seed pseudo-random point. Throws std::invalid_argument for bad
// options (naming the field) and SolverModuleError when the solver module cannot be loaded;
// solver outcomes are statuses in the summary.
ExcitationSummary DesignExcitation(const SerialChain& chain, const BaseParameters& base,
                                   const ExcitationOptions& options,
                                   const FourierOptions* baseline = nullptr);

}  // namespace adaptune
