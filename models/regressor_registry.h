// Static dispatch over the controller models (regressors) by name, so templated design code (the
// autodiff linearisation, the controllers) runs on the concrete Regressor type.
#pragma once

#include <stdexcept>
#include <string>

#include "models/controller_model.h"
#include "models/regressors.h"

namespace adaptune {

// Calls f(Regressor{}) for the regressor named `model` (RegressorNames()); throws
// std::invalid_argument naming `field` for an unknown name.
template <class F>
decltype(auto) VisitRegressor(const std::string& model, const std::string& field, F&& f) {
  if (model == RtRobotRegressor::Name()) return f(RtRobotRegressor{});
  if (model == RtRobotRigidRegressor::Name()) return f(RtRobotRigidRegressor{});
  if (model == MassCoulombRegressor<1>::Name()) return f(MassCoulombRegressor<1>{});
  if (model == MassCoulombRegressor<2>::Name()) return f(MassCoulombRegressor<2>{});
  if (model == MassCoulombRegressor<3>::Name()) return f(MassCoulombRegressor<3>{});
  if (model == EmpsRegressor::Name()) return f(EmpsRegressor{});
  if (model == CartTwoPendulumsRegressor::Name()) return f(CartTwoPendulumsRegressor{});
  if (model == EmpsAsymmetricRegressor::Name()) return f(EmpsAsymmetricRegressor{});
  if (model == AgvOmniRegressor::Name()) return f(AgvOmniRegressor{});
  if (model == PendulumRigidRegressor::Name()) return f(PendulumRigidRegressor{});
  if (model == CartBeamHamperRegressor::Name()) return f(CartBeamHamperRegressor{});
  std::string known;
  for (const auto& n : RegressorNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument(field + " = '" + model + "'; expected one of " + known);
}

}  // namespace adaptune
