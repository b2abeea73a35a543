// Frozen-time linearisation of a closed loop (plant + Slotine-Li/PD law + adaptation law) at a
// point on the desired trajectory (slotine-li.md §0): z' = f(z, t), A = df/dz at z*, t frozen.
// The Jacobian is exact (ceres::Jet automatic differentiation through
// MechanicalPlant<Model>::DerivativesT and SlotineLiLaw<Regressor, T>); d sign(v)/dv = 0. It is
// computed in column blocks of 32 states, so a loop of any size works (the adaptive Panda's 78).
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "data/sim_config.h"

namespace adaptune {

// What a linearisation state (or an analysis coordinate) stands for.
enum class StateKind {
  kControl,     // modelled positions and rates (q, q' of the controlled DOFs)
  kAdaptation,  // parameter estimates a_hat
  kUnmodelled,  // actuator-lag states, LuGre bristle states, spring deflections
};
const char* StateKindName(StateKind kind);  // "control", "adaptation", "unmodelled"

struct LinearisationOptions {
  enum Mode {
    kPd,             // Slotine-Li law with adapt = false and the PD's frozen estimates
    kAdaptationOff,  // Slotine-Li law with a_hat = a* frozen (no a_hat states)
    kAdaptive,       // Slotine-Li law with a_hat states and a_hat' = -Gamma^-1 Y^T s
  };
  double t_s = 0.0;       // frozen time t [s] on the config's trajectory; finite
  Mode mode = kAdaptive;  // default adaptive
  // true: every plant friction force is zero in the linearised plant (plant friction kinds set to
  // none), while the controller keeps its friction columns and estimates (App. D convention).
  bool plant_without_coulomb = false;
  // The estimates at the linearisation point ("100 %" = true parameters of the controller
  // model); empty = the config's controller.model_parameters. Used by kAdaptationOff and
  // kAdaptive (and by kPd only through pd_friction_compensation).
  std::vector<double> a_star;
  // true: keep the plant's actuator-lag states (unmodelled motor dynamics); false: the plant
  // without any lag (the "controller's own model" of App. B).
  bool include_actuator_states = true;
  // true: replace the plant by the controller's design model, decoupled per axis
  // I_i qc_i'' = tau_i with I = DesignInertia(controller model, a*, q_d(t)) ((3.3), (4.7), (5.6)):
  // the "PD on the design model at r0 = r_d(t)" of App. B. Default false (the config's plant).
  bool design_model_plant = false;
  // kPd only. < 0 (default): the config's frozen estimates when controller.type is pd (its
  // friction_compensation), all zero for a slotine_li config (slotine-li.md §0: PD = the law with
  // a_hat = 0). >= 0: a_hat = this fraction of the friction entries of a*, zero elsewhere.
  double pd_friction_compensation = -1.0;
  // State directions seeded per pass of the autodiff Jacobian, 1..32; 0 = 32. Any state count
  // works (a loop of more states takes several passes); every block gives the same Jacobian to
  // the last bit, so this is only for tests of the blocked path.
  int jacobian_block = 0;
  // Returns false and explains in *why (if not null) when a field is out of its domain.
  bool IsValid(std::string* why) const;
};
const char* ModeName(LinearisationOptions::Mode mode);  // "pd", "adaptation-off", "adaptive"
// Parses "pd", "adaptation-off" (or "adaptation_off"), "adaptive"; throws
// std::invalid_argument naming `field`.
LinearisationOptions::Mode ParseMode(const std::string& text, const std::string& field = "mode");

// The linearised closed loop.
struct Linearisation {
  double t_s = 0.0;
  LinearisationOptions::Mode mode = LinearisationOptions::kAdaptive;
  std::string plant;             // plant name ("design_model" with design_model_plant)
  std::string controller_model;  // regressor name
  // z = [plant state x (q, q', lag (y, y') per lagged input, LuGre z per DOF), a_hat (kAdaptive
  // only)]; with design_model_plant x = [qc (axes), qc' (axes)].
  int num_plant_states = 0;
  int num_estimates = 0;
  std::vector<std::string> state_names;  // size nz
  std::vector<std::string> state_units;  // size nz
  std::vector<StateKind> state_kinds;    // size nz
  Eigen::VectorXd z_star;                // the linearisation point, size nz
  Eigen::VectorXd zdot_star;             // f(z*, t) (not zero off an equilibrium)
  std::vector<double> tau_star;          // the command at z* (inputs)
  Eigen::MatrixXd A;                     // df/dz at (z*, t), nz x nz [1/s]
  // The plant alone: d(plant state')/d(plant state) at (x*, tau*) with the command held,
  // num_plant_states square [1/s]. A's plant block minus this is B_p dtau/dx (the feedback).
  Eigen::MatrixXd plant_A;
  // Coordinates for classifying poles: w = basis * z (basis invertible, nz x nz). Identity, except
  // that a DOF without its own input (phi2 of xy_table_flexible, the slides of xy_table_rig)
  // becomes its deflection from the nearest lower-index driven DOF (phi2 - phi1), likewise for
  // its rate, and counts as unmodelled.
  Eigen::MatrixXd basis;
  std::vector<std::string> basis_names;  // size nz
  std::vector<StateKind> basis_kinds;    // size nz
  // The double-precision closed loop z' = f(z, t_s) built from the runtime Plant and Controller
  // (independent of the autodiff path; for cross-checks and simulation of the linearised loop).
  std::function<void(const double* z, double* zdot)> f;
  // LineariseWithGainDerivatives only: d A / d direction j of the law's parameters, one nz x nz
  // matrix per direction [1/s per unit of the direction]; empty otherwise, and when the law's
  // gains cannot be differentiated (the serial chain's law).
  std::vector<Eigen::MatrixXd> A_gain_derivatives;
};

// Linearises the closed loop of `config` at options.t_s. Throws std::invalid_argument (naming the
// option) for invalid options or sizes that do not fit the config.
Linearisation Linearise(const SimulationConfig& config, const LinearisationOptions& options);

// Linearise, and the derivatives of A along `count` directions of the law's parameters
// theta = [Kd (axes), Lambda (axes), Gamma^-1 (estimates), a_hat(0) (estimates)] of
// config.controller_options (d_theta row-major theta.size() x count, the layout of
// design/design_gradient.h's GainSensitivity) into A_gain_derivatives. Exact up to rounding:
// nested forward-mode Jets (ceres::Jet over the states whose scalar carries the directions,
// design/gain_dual.h) through the law, the plant and the motion of the linearisation point with
// the gains (actuator-lag states at tau*, LuGre states). The linearised law sees K_d and Lambda in
// every mode, Gamma^-1 in adaptive mode and a_hat(0) only in pd mode of a pd config (elsewhere the
// estimates are a*, which do not move with theta). A itself is the same as Linearise's. Throws as
// Linearise, and std::invalid_argument when d_theta does not have theta.size() x count entries.
Linearisation LineariseWithGainDerivatives(const SimulationConfig& config,
                                           const LinearisationOptions& options,
                                           const std::vector<double>& d_theta, int count);

}  // namespace adaptune
