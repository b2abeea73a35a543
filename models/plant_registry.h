// The built-in plants, registered once in BuiltinPlantModels: PlantNames, DefaultPlantOptions and
// MakePlant (plant.cc) and the static dispatch VisitPlant(plant, f) all derive from this list.
// VisitPlant calls f(concrete) with the MechanicalPlant<Model> that `plant` is, so templated code
// (the fast simulator, Ceres cost functions, autodiff linearisation) runs on the concrete type.
// Adding a plant: one Model struct (plant_models.h) and one entry here. Models that carry data
// (a serial chain, built from its description by MakeSerialChainPlant, not by name) are listed
// in ChainPlantModels: VisitPlant dispatches them too, PlantNames/MakePlant do not.
#pragma once

#include <stdexcept>

#include "models/mechanical_plant.h"
#include "models/plant_models.h"
#include "models/serial_chain_plant.h"

namespace adaptune {

template <class... Models>
struct PlantModelList {};

using BuiltinPlantModels =
    PlantModelList<RtRobotModel, XyTableFlexibleModel, XyTableModel, XyTableRigModel, EmpsModel,
                   CartTwoPendulumsModel, CartTwoPendulumsUnderactuatedModel, AgvOmniModel,
                   PendulumSlidingMassModel, CartBeamHamperModel>;

// Serial chains with a plant instantiation: the 2-joint arm (closed-form tests) and the 7-joint
// Panda. Each size costs one instantiation of every templated consumer (simulator, linearisation,
// output error); add a size only when an arm needs it.
using ChainPlantModels = PlantModelList<SerialChainModel<2>, SerialChainModel<7>>;

namespace plant_registry_detail {
template <class F, class Model, class... Rest>
decltype(auto) Visit(const Plant& plant, F& f) {
  if (auto* p = dynamic_cast<const MechanicalPlant<Model>*>(&plant)) return f(*p);
  if constexpr (sizeof...(Rest) > 0) {
    return Visit<F, Rest...>(plant, f);
  } else {
    throw std::logic_error("VisitPlant: unknown plant type " + plant.Name());
  }
}
template <class F, class... Models, class... Chains>
decltype(auto) VisitList(const Plant& plant, F& f, PlantModelList<Models...>,
                         PlantModelList<Chains...>) {
  return Visit<F, Models..., Chains...>(plant, f);
}
}  // namespace plant_registry_detail

template <class F>
decltype(auto) VisitPlant(const Plant& plant, F&& f) {
  return plant_registry_detail::VisitList(plant, f, BuiltinPlantModels{}, ChainPlantModels{});
}

namespace plant_registry_detail {
template <class F, class... Models>
void ForEach(F& f, PlantModelList<Models...>) {
  (f(Models{}), ...);
}
}  // namespace plant_registry_detail

// Calls f(Model{}) for every registered model, in order.
template <class F>
void ForEachPlantModel(F&& f) {
  plant_registry_detail::ForEach(f, BuiltinPlantModels{});
}

}  // namespace adaptune
