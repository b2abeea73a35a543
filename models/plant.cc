#include "models/plant.h"

#include "models/plant_registry.h"

namespace adaptune {
namespace {

std::string KnownPlants() {
  std::string known;
  for (const auto& n : PlantNames()) known += (known.empty() ? "" : ", ") + n;
  return known;
}

}  // namespace

std::vector<std::string> PlantNames() {
  std::vector<std::string> names;
  ForEachPlantModel([&](auto m) { names.push_back(decltype(m)::Name()); });
  return names;
}

PlantOptions DefaultPlantOptions(const std::string& name) {
  PlantOptions options;
  bool found = false;
  ForEachPlantModel([&](auto m) {
    using Model = decltype(m);
    if (!found && name == Model::Name()) {
      options = Model::DefaultOptions();
      found = true;
    }
  });
  if (!found)
    throw std::invalid_argument("plant.model = '" + name + "'; expected one of " + KnownPlants());
  return options;
}

std::unique_ptr<Plant> MakePlant(const std::string& name, const PlantOptions& options,
                                 const std::string& field) {
  std::unique_ptr<Plant> plant;
  ForEachPlantModel([&](auto m) {
    using Model = decltype(m);
    if (!plant && name == Model::Name()) plant = std::make_unique<MechanicalPlant<Model>>(options);
  });
  if (!plant)
    throw std::invalid_argument(field + " = '" + name + "'; expected one of " + KnownPlants());
  return plant;
}

}  // namespace adaptune
