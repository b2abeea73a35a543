// Static dispatch over the built-in plants: VisitPlant(plant, f) calls f(concrete) with the
// MechanicalPlant<Model> that `plant` is, so templated code (the fast simulator, Ceres cost
// functions, autodiff linearisation) runs on the concrete type.
#pragma once

#include <stdexcept>

#include "models/mechanical_plant.h"
#include "models/plant_models.h"

namespace adaptune {

template <class F>
decltype(auto) VisitPlant(const Plant& plant, F&& f) {
  if (auto* p = dynamic_cast<const MechanicalPlant<RtRobotModel>*>(&plant)) return f(*p);
  if (auto* p = dynamic_cast<const MechanicalPlant<XyTableFlexibleModel>*>(&plant)) return f(*p);
  if (auto* p = dynamic_cast<const MechanicalPlant<XyTableModel>*>(&plant)) return f(*p);
  if (auto* p = dynamic_cast<const MechanicalPlant<XyTableRigModel>*>(&plant)) return f(*p);
  if (auto* p = dynamic_cast<const MechanicalPlant<EmpsModel>*>(&plant)) return f(*p);
  if (auto* p = dynamic_cast<const MechanicalPlant<CartTwoPendulumsModel>*>(&plant)) return f(*p);
  throw std::logic_error("VisitPlant: unknown plant type " + plant.Name());
}

}  // namespace adaptune
