// The `plant:` section of a serial chain in a simulate config (docs/config.md, "Serial chain
// plant"): `model: serial_chain`, `chain: PATH` (URDF, or a modified-DH YAML), optional
// `gravity_m_s2` and `base_parameters: {samples, seed, rank_tolerance}` (the base set that
// `parameters_file` names: the same options as identify's model.serial_chain.base_parameters).
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "data/yaml_reader.h"
#include "models/base_parameters.h"
#include "models/plant.h"
#include "models/serial_chain.h"
#include "models/serial_chain_controller.h"

namespace adaptune {

struct ChainPlantConfig {
  std::shared_ptr<const SerialChain> chain;
  // The chain's base parameters (rigid body and friction): the parameterisation of identify's
  // output and of the chain controller.
  std::shared_ptr<const SerialChainControllerModel> model;
};

// Reads plant.chain (relative to `base_dir`, then to the current folder), gravity_m_s2 and
// base_parameters. Throws ConfigError naming the field.
ChainPlantConfig ParseChainPlant(const Field& plant, const std::string& base_dir);

// The chain's full parameter vector p (13 n: standard, then fv, fc, fo per joint) of the plant
// parameters `values` (plant->Parameters() order): the model parameters, and the friction
// parameters fv_j, fc_j, fo_j where the plant has them (0 otherwise).
Eigen::VectorXd ChainFullParameters(const Plant& plant, const std::vector<double>& values);

// plant.parameters_file for a chain: a fitted-parameter YAML of identify (every base parameter
// of `config.model` by name, friction included) mapped to plant parameters: the standard
// parameters nearest the current `values` that give these base parameters (StandardFromBase),
// the friction into fc_j, fv_j, fo_j. Throws ConfigError naming the file and the parameter.
std::vector<double> ChainParametersFromFile(const Field& field, const std::string& base_dir,
                                            const ChainPlantConfig& config, const Plant& plant,
                                            std::vector<double> values);

}  // namespace adaptune
