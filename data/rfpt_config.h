// The `controller:` section of type rfpt (docs/rfpt.md): the approximate inverse model, the
// kinematic block, the deformation (K, B, A, squash) and the optional tuning of A.
#pragma once

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "data/yaml_reader.h"
#include "models/controller.h"
#include "models/plant.h"
#include "models/rfpt.h"
#include "models/rfpt_mimo.h"
#include "models/rfpt_mrac.h"
#include "models/rfpt_underactuated.h"

namespace adaptune {

// Reads the section into RfptOptions (axis names and units from the plant's outputs); throws
// ConfigError naming the file, line, field, value and rule.
// The keys a section of each type holds come from the schema (data/sim_config_schema.h).
RfptOptions ParseRfptOptions(const Field& cf, const Plant& plant, const std::string& base_dir);

// Type rfpt_underactuated: the SISO options plus `safe_region: {C_per_s, q1_range_rad,
// target_rad}`.
RfptUnderactuatedOptions ParseRfptUnderactuatedOptions(const Field& cf, const Plant& plant,
                                                       const std::string& base_dir);

// The `controller:` section of type rfpt_mimo (the MIMO FPT/SVD controller, docs/rfpt.md).
RfptMimoOptions ParseRfptMimoOptions(const Field& cf, const Plant& plant,
                                     const std::string& base_dir);

// The `controller:` section of types rfpt_mrac (the novel RFPT-based MRAC) and mrac_lyapunov
// (the traditional Lyapunov MRAC), docs/rfpt.md.
MracOptions ParseMracOptions(const Field& cf, const Plant& plant, const std::string& base_dir);

// Types rfpt, rfpt_mimo, rfpt_underactuated, rfpt_mrac and mrac_lyapunov: parses the section and
// builds the controller; `model_parameters` receives the (inverse / approximate) model's
// parameters.
std::unique_ptr<Controller> ParseRfptController(const Field& cf, const Plant& plant,
                                                const std::string& base_dir,
                                                std::vector<double>* model_parameters);

}  // namespace adaptune
