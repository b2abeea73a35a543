// The `simulate` configuration file: plant (model, true parameters, friction, actuators,
// sensors), controller (type, model, gains or (omega0, beta) design, Gamma^-1, initial estimates,
// feedback weighting), trajectory, sampling, integrator, duration, seed. The full schema with
// units is in docs/config.md; every field is checked and a bad one is reported with its file,
// line and path.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "data/yaml_reader.h"
#include "models/plant.h"
#include "models/serial_chain_controller.h"
#include "models/simulator.h"
#include "models/slotine_li.h"
#include "models/trajectory.h"

namespace adaptune {

// One observed coordinate of the `observer:` section (docs/config.md), as given. Units follow the
// coordinate: linear m, kg, N; rotary rad, kg m^2, N m.
struct ObserverAxisConfig {
  int dof = 0;            // observed plant coordinate index
  int input = 0;          // plant input index driving the model
  double mass = 0.0;      // design mass [kg] or inertia [kg m^2] of the model, > 0
  double coulomb = 0.0;   // Coulomb level P_f subtracted from the command [N or N m], >= 0
  double Q = 0.0;         // kalman_one_step: process (input force) noise variance [N^2 or (N m)^2]
  double R = 0.0;         // kalman_one_step: measurement noise variance [m^2 or rad^2], > 0
  std::vector<double> K;  // gains: predictor gain [1, 1/s] (estimate predicted)
  std::vector<double> L;  // gains: update gain [1, 1/s] (estimate filtered; K = A L)
  std::vector<double> initial_estimate;  // [position, velocity]; empty = [first measurement, 0]
};

// The `observer:` section as given; turned into SimulationOptions::observer (matrices and gains)
// by DesignLoopObserver (design/observer.h), which `adaptune simulate` calls.
struct ObserverConfig {
  enum class Type {
    kNone,           // no observer section
    kKalmanOneStep,  // gains designed: dlqe on the ZOH model (5.1) with Q, R per axis
    kGains,          // gains given (K or L) for the ZOH model (5.1)
  };
  Type type = Type::kNone;
  ObserverSpec::Estimate estimate = ObserverSpec::Estimate::kPredicted;
  std::vector<ObserverAxisConfig> axes;
};

struct SimulationConfig {
  std::string source;       // config file name
  std::string description;  // free text from the file
  // `units:` of the file ("m"/"N" or "mm"/"mN"); every value here is SI after conversion.
  std::string length_unit = "m";
  std::string force_unit = "N";
  std::unique_ptr<Plant> plant;
  std::vector<double> plant_parameters;  // true parameters, in plant->Parameters() order
  std::string controller_type;           // "slotine_li", "pd" or "rfpt"
  // slotine_li / pd: resolved (gains, Gamma^-1, initial estimates); unused for rfpt.
  SlotineLiOptions controller_options;
  std::vector<double> controller_model_parameters;  // the controller's model a
  // controller.model = serial_chain: the chain and its base parameters (the regressor of a
  // run-time model; null for the static regressors of models/regressors.h).
  std::shared_ptr<const SerialChainControllerModel> chain_controller_model;
  std::unique_ptr<Controller> controller;
  std::unique_ptr<Trajectory> trajectory;
  SimulationOptions options;  // options.observer stays empty until DesignLoopObserver fills it
  ObserverConfig observer;    // the `observer:` section

  SimulationProblem Problem() const {
    return {plant.get(), plant_parameters, controller.get(), trajectory.get()};
  }
};

// Throws ConfigError "FILE: controller.type = TYPE; COMMAND ... expected slotine_li or pd"
// for a config whose controller is not of the Slotine-Li family (RFPT), naming `why` the command
// cannot take it.
void RequireSlotineLiFamily(const SimulationConfig& c, const std::string& command,
                            const std::string& why);

// Reads and validates a configuration (with `--set` overrides applied first). Throws ConfigError
// (file:line:col, field, value, rule) for any bad input.
SimulationConfig LoadSimulationConfig(const std::string& path,
                                      const std::vector<std::string>& overrides = {});
SimulationConfig ParseSimulationConfig(const Field& root);

// Builds a trajectory from its config section (also used by design problems).
std::unique_ptr<Trajectory> ParseTrajectory(const Field& f, const std::string& base_dir);

}  // namespace adaptune
