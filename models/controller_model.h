// The controller's model: regressors Y(q, q', q_r', q_r'') a (models/regressors.h) by name, as
// the Slotine-Li law adapts them and the RFPT family uses them as its approximate inverse model
// Q = Y(q, q', q', r) a = M^(q) r + h^(q, q').
#pragma once

#include <string>
#include <vector>

#include "models/parameters.h"

namespace adaptune {

// Names of the regressor models: rt_robot, rt_robot_rigid, mass_coulomb_1..3, emps,
// cart_two_pendulums, agv_omni (emps_asymmetric is an identification-only model).
std::vector<std::string> RegressorNames();
// The regressor's parameter list (names, units, nominal values, which are friction).
ParameterList RegressorParameters(const std::string& model, const std::string& field);
std::vector<bool> RegressorFrictionMask(const std::string& model, const std::string& field);
int RegressorAxes(const std::string& model, const std::string& field);
// Diagonal design inertia of the controller model at `working_point` (task coordinates of the
// design point, e.g. r0 for the RT-robot), from the model parameters a.
std::vector<double> DesignInertia(const std::string& model, const std::vector<double>& a,
                                  const std::vector<double>& working_point);

}  // namespace adaptune
