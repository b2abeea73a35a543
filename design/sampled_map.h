// The sampled loop's one-cycle map of a discrete-time controller (RFPT, the MIMO FPT/SVD law,
// the MRACs; any sampled loop), linearised numerically around the state that the simulated run
// actually has at a control instant (docs/poles.md "Discrete-time loops").
//
//   z_{k+1} = F_k(z_k),   z = [plant state x(t_k), controller discrete states x_d(k), controller
//                              continuous states x_c(t_k)]
//
// F_k is one cycle of the simulator (models/control_cycle.h: measure, control, hold, integrate),
// so nothing of the loop is re-modelled here. J = dF_k/dz by central differences with a step
// scaled per component. It is the frozen-time local map of a time-varying loop: its eigenvalues
// say whether small deviations from the run's state shrink over this one cycle, not that the run
// is stable.
//
// States that cannot take part in a linear one-cycle map are left out and listed: a controller
// state the cycle leaves unchanged ("held": its row of J is e_j, an eigenvalue z = 1 exactly,
// e.g. a tuned A between tuning acts), one that influences no other state ("not fed back": its
// column is J_jj e_j, e.g. the cycle counter, a running maximum for the report), and one at which
// F is not differentiable (the two one-sided differences disagree, e.g. the integer cycle of the
// last tuning act). Leaving them out does not change the other eigenvalues (J is block
// triangular in them).
//
// The fixed-point iteration's own contraction factor at the instant: with the deformed inputs r
// (states r_<axis> of rfpt, rfpt_mimo, rfpt_underactuated; Q_def_<axis> of rfpt_mrac), the
// derivative G' = dr(k+1)/dr(k) along the loop (the response to r(k) and the kinematic block's
// reaction to it included), from perturbing the stored r(k-1) and running two cycles. It is what
// the controller's logged estimate G_est = (r(k+1) - r(k)) / (r(k) - r(k-1)) estimates.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "design/linearise.h"
#include "models/control_cycle.h"

namespace adaptune {

struct SampledMapOptions {
  double t_s = 0.0;  // requested time [s]; the map is taken at the control instant nearest it
  // Central-difference step of component j: relative_step * max(|z_j|, 1) in the state's SI unit.
  double relative_step = 1e-6;
  // A controller state's column is "not differentiable" when its two one-sided differences differ
  // by more than this fraction of their size [-]; > 0.
  double smoothness_tol = 1e-2;
  bool IsValid(std::string* why) const;
};

// Why a state of z is not in the analysed map.
enum class MapStateRole {
  kAnalysed,
  kHeld,              // unchanged over the cycle: z = 1 exactly
  kNotFedBack,        // influences no other state: z = J_jj
  kNotDifferentiable  // one-sided differences disagree: held at its value
};
const char* MapStateRoleName(MapStateRole role);  // "analysed", "held", "not_fed_back", ...

struct MapState {
  std::string name;  // plant state name or the controller's declared name
  std::string unit;
  // plant: kControl (q, q' of driven DOFs) or kUnmodelled (undriven DOFs, lags, LuGre);
  // controller states: kAdaptation (printed "controller").
  StateKind kind = StateKind::kControl;
  bool controller = false;
  MapStateRole role = MapStateRole::kAnalysed;
  double value = 0.0;     // z_j at the instant
  double diagonal = 0.0;  // J_jj (the eigenvalue of a left-out state)
};
// "plant" (kControl), "controller" (kAdaptation), "unmodelled" (kUnmodelled).
const char* MapKindName(StateKind kind);

struct SampledMapPole {
  double z_re = 0.0, z_im = 0.0;
  double z_abs = 0.0;             // |z|; z = 0 (deadbeat) when |z| < 1e-6, the differences' noise
  double z_angle_rad = 0.0;       // arg z, in (-pi, pi]
  double s_re = 0.0, s_im = 0.0;  // ln(z) / T_s [rad/s] (principal log; NaN for z = 0)
  double natural_frequency_rad_s = 0.0;  // |s|
  double natural_frequency_hz = 0.0;     // |s| / 2 pi
  double damping_ratio = 1.0;            // -Re s / |s| (1 for s = 0)
  // Participation shares of the kinds (index: StateKind; plant, controller, unmodelled), the
  // kind with the largest one and its share. A mode shared between a plant signal and the
  // controller's copy of it (e.g. q' and the previous rate) has no clear kind: `share` says so.
  double kind_shares[3] = {0.0, 0.0, 0.0};
  StateKind kind = StateKind::kControl;
  double share = 0.0;
  std::string dominant_coordinate;                   // the state with the largest participation
  bool Clear() const { return share >= 2.0 / 3.0; }  // one kind holds >= 2/3 of it
};

// dr(k+1)/dr(k) of the fixed-point iteration at the instant.
struct ContractionFactor {
  bool available = false;
  std::string reason;               // why not, when not available
  std::vector<std::string> inputs;  // the deformed-input states (one per deformed axis)
  Eigen::MatrixXd G;                // dr(k+1)/dr(k), inputs x inputs [-]
  double spectral_radius = 0.0;     // max |eig G|; |G'| < 1: contracting
  // The controller's logged estimates at instant k+1 (G_est_<axis>, or the MIMO law's one
  // G_est = |Δr(k+1)| / |Δr(k)|), with their channel names; empty when the law logs none.
  std::vector<std::string> logged_names;
  std::vector<double> logged;
};

struct SampledMapAnalysis {
  double t_requested_s = 0.0;
  double t_s = 0.0;  // the instant t_k
  long k = 0;
  double sample_period_s = 0.0;
  std::string family;                 // the config's controller.type
  std::vector<MapState> states;       // all of z, in order
  Eigen::MatrixXd J;                  // the analysed map (the kAnalysed states), [-]
  std::vector<SampledMapPole> poles;  // sorted by |z| (largest first), then angle
  double spectral_radius = 0.0;       // max |z|
  bool stable = false;                // spectral_radius < 1
  ContractionFactor contraction;
  std::string BriefReport() const;  // one line
};

// The one line that says what this analysis cannot say.
const char* SampledMapCaveat();

// The map of `problem` under `options` (sampled mode) around the given state z (library use,
// e.g. at a chosen point); family names the controller type for the report. Throws
// std::invalid_argument for bad options or sizes, std::runtime_error when the map is not finite.
SampledMapAnalysis AnalyseSampledMapAt(const SimulationProblem& problem,
                                       const SimulationOptions& options, const LoopState& z,
                                       const SampledMapOptions& map_options,
                                       const std::string& family);

// The map of a sampled `config` around the state its simulated run has at the control instant
// nearest map_options.t_s. Throws std::invalid_argument (with the config name) for a continuous-
// mode config or a time outside [0, duration - 2 T_s] (the contraction factor needs cycles k and
// k+1 of the run), std::runtime_error when the run diverges before that instant.
SampledMapAnalysis AnalyseSampledMap(const SimulationConfig& config,
                                     const SampledMapOptions& map_options);

}  // namespace adaptune
