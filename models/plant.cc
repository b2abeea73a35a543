#include "models/plant.h"

#include "models/plant_registry.h"

namespace adaptune {
namespace {
template <class Model>
std::unique_ptr<Plant> Make(const PlantOptions& o) {
  return std::make_unique<MechanicalPlant<Model>>(o);
}
}  // namespace

std::vector<std::string> PlantNames() {
  return {RtRobotModel::Name(), XyTableFlexibleModel::Name(), XyTableModel::Name(),
          XyTableRigModel::Name(), EmpsModel::Name(), CartTwoPendulumsModel::Name()};
}

PlantOptions DefaultPlantOptions(const std::string& name) {
  if (name == RtRobotModel::Name()) return RtRobotModel::DefaultOptions();
  if (name == XyTableFlexibleModel::Name()) return XyTableFlexibleModel::DefaultOptions();
  if (name == XyTableModel::Name()) return XyTableModel::DefaultOptions();
  if (name == XyTableRigModel::Name()) return XyTableRigModel::DefaultOptions();
  if (name == EmpsModel::Name()) return EmpsModel::DefaultOptions();
  if (name == CartTwoPendulumsModel::Name()) return CartTwoPendulumsModel::DefaultOptions();
  std::string known;
  for (const auto& n : PlantNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("plant.model = '" + name + "'; expected one of " + known);
}

std::unique_ptr<Plant> MakePlant(const std::string& name, const PlantOptions& options,
                                 const std::string& field) {
  if (name == RtRobotModel::Name()) return Make<RtRobotModel>(options);
  if (name == XyTableFlexibleModel::Name()) return Make<XyTableFlexibleModel>(options);
  if (name == XyTableModel::Name()) return Make<XyTableModel>(options);
  if (name == XyTableRigModel::Name()) return Make<XyTableRigModel>(options);
  if (name == EmpsModel::Name()) return Make<EmpsModel>(options);
  if (name == CartTwoPendulumsModel::Name()) return Make<CartTwoPendulumsModel>(options);
  std::string known;
  for (const auto& n : PlantNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument(field + " = '" + name + "'; expected one of " + known);
}

}  // namespace adaptune
