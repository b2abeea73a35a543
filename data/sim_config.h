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
#include "models/controller.h"
#include "models/plant.h"
#include "models/simulator.h"
#include "models/trajectory.h"

namespace adaptune {

struct SimulationConfig {
  std::string source;       // config file name
  std::string description;  // free text from the file
  std::unique_ptr<Plant> plant;
  std::vector<double> plant_parameters;  // true parameters, in plant->Parameters() order
  std::string controller_type;           // "slotine_li" or "pd"
  SlotineLiOptions controller_options;   // resolved (gains, Gamma^-1, initial estimates)
  std::vector<double> controller_model_parameters;  // the controller's model a
  std::unique_ptr<Controller> controller;
  std::unique_ptr<Trajectory> trajectory;
  SimulationOptions options;

  SimulationProblem Problem() const {
    return {plant.get(), plant_parameters, controller.get(), trajectory.get()};
  }
};

// Reads and validates a configuration (with `--set` overrides applied first). Throws ConfigError
// (file:line:col, field, value, rule) for any bad input.
SimulationConfig LoadSimulationConfig(const std::string& path,
                                      const std::vector<std::string>& overrides = {});
SimulationConfig ParseSimulationConfig(const Field& root);

// Builds a trajectory from its config section (also used by design problems).
std::unique_ptr<Trajectory> ParseTrajectory(const Field& f, const std::string& base_dir);

}  // namespace adaptune
