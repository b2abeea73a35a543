// The plant interface: named parameters, state layout, inputs, measured outputs and
// xdot = f(t, x, u, p). Plants are const descriptions; the simulator owns state.
//
// Every plant here is a mechanical system  M(q) q'' + h(q, q') = B u_applied - F_friction(q', z)
// (MechanicalPlant<Model>, mechanical_plant.h) with optional second-order actuator lags per input
// and LuGre bristle states per DOF. `Plant` is the runtime (double) face; the templated
// MechanicalPlant<Model>::Derivatives<T> is what Ceres Jets and the fast simulator use.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "models/actuator.h"
#include "models/friction.h"
#include "models/parameters.h"

namespace adaptune {

// A generalised coordinate of the plant.
struct CoordinateInfo {
  std::string name;           // e.g. "r", "phi", "phi1"
  std::string unit;           // "m" or "rad"
  std::string force_unit;     // generalised force unit: "N" or "N m"
  std::string velocity_unit;  // "m/s" or "rad/s"
};

// An input channel; the generalised force is B u, B given per input as a DOF index.
struct InputInfo {
  std::string name;  // e.g. "F", "M", "T1"
  std::string unit;  // "N" or "N m"
  int dof = 0;       // the generalised coordinate this input drives
};

// A measured output, compared with trajectory axis `axis` for tracking-error metrics.
struct OutputInfo {
  std::string name;  // e.g. "r", "x_motor", "x_ee"
  std::string unit;
  int axis = 0;
};

// Options of the controller's feedback coordinates (slotine-li.md (4.10)-(4.11)).
struct FeedbackOptions {
  double motor_weight = 1.0;         // W_m >= 0
  double end_effector_weight = 0.0;  // W_e >= 0, W_m + W_e > 0
};

struct PlantOptions;

// Runtime description and double-precision dynamics of a plant.
class Plant {
 public:
  virtual ~Plant() = default;

  virtual std::string Name() const = 0;
  virtual std::string Describe() const = 0;  // one paragraph: model, equations, options
  // The same model with other structural options (friction kinds, actuator lags), e.g. a copy
  // without friction for a linearisation; the model's own data (a serial chain) is kept.
  virtual std::unique_ptr<Plant> Rebuild(const PlantOptions& options) const = 0;
  int NumDof() const { return static_cast<int>(coordinates_.size()); }
  int NumInputs() const { return static_cast<int>(inputs_.size()); }
  int NumStates() const { return static_cast<int>(state_names_.size()); }
  int NumParams() const { return static_cast<int>(parameters_.size()); }
  // Number of controlled task axes (= trajectory axes = controller coordinates = inputs).
  int NumAxes() const { return NumInputs(); }
  int NumOutputs() const { return static_cast<int>(outputs_.size()); }

  const std::vector<CoordinateInfo>& Coordinates() const { return coordinates_; }
  const std::vector<InputInfo>& Inputs() const { return inputs_; }
  const std::vector<OutputInfo>& Outputs() const { return outputs_; }
  const ParameterList& Parameters() const { return parameters_; }
  const std::vector<std::string>& StateNames() const { return state_names_; }
  const std::vector<std::string>& StateUnits() const { return state_units_; }
  const std::vector<ActuatorSpec>& Actuators() const { return actuators_; }
  const std::vector<FrictionSpec>& Friction() const { return friction_; }
  std::vector<double> NominalParameters() const { return NominalValues(parameters_); }

  // xdot = f(t, x, u, p); x: NumStates(), u: NumInputs() (commanded), p: NumParams().
  virtual void Derivatives(double t, const double* x, const double* u, const double* p,
                           double* xdot) const = 0;
  // Measured outputs y (NumOutputs()).
  virtual void EvalOutputs(const double* x, const double* p, double* y) const = 0;
  // Controller coordinates and rates (NumAxes() each) from generalised positions q and rates qd.
  virtual void Feedback(const double* q, const double* qd, const FeedbackOptions& options,
                        double* qc, double* qcd) const = 0;
  // Task coordinate (trajectory unit) = TaskScale(axis) * controller coordinate.
  virtual double TaskScale(int axis) const = 0;
  // Initial state: at rest at task position `task_q0` (NumAxes()), actuators and bristles at 0.
  virtual std::vector<double> RestState(const std::vector<double>& task_q0) const = 0;

 protected:
  std::vector<CoordinateInfo> coordinates_;
  std::vector<InputInfo> inputs_;
  std::vector<OutputInfo> outputs_;
  ParameterList parameters_;
  std::vector<std::string> state_names_;
  std::vector<std::string> state_units_;
  std::vector<ActuatorSpec> actuators_;
  std::vector<FrictionSpec> friction_;
};

// Structural options of a plant, filled from a config. Vectors are per DOF (friction, sensors)
// and per input (actuators); empty means the model's defaults.
struct PlantOptions {
  std::vector<FrictionSpec> friction;
  std::vector<ActuatorSpec> actuators;
};

// Names of the built-in plants (models/plant_registry.h): rt_robot, xy_table_flexible, xy_table,
// xy_table_rig, emps, cart_two_pendulums, cart_two_pendulums_underactuated, agv_omni,
// pendulum_sliding_mass.
std::vector<std::string> PlantNames();
// The model's default friction and actuator options (for config defaults and --help).
PlantOptions DefaultPlantOptions(const std::string& name);
// Builds a plant by name; throws std::invalid_argument naming `field` for an unknown name.
std::unique_ptr<Plant> MakePlant(const std::string& name, const PlantOptions& options,
                                 const std::string& field = "plant.model");

}  // namespace adaptune
