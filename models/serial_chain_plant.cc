#include "models/serial_chain_plant.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "models/plant_registry.h"

namespace adaptune {
namespace chain_plant_detail {
namespace {

bool Prismatic(const SerialChain& chain, int j) {
  return chain.Description().joints[j].type == JointType::kPrismatic;
}

}  // namespace

CoordinateInfo Coordinate(const SerialChain& chain, int j) {
  const std::string name = "q" + std::to_string(j + 1);
  if (Prismatic(chain, j)) return {name, "m", "N", "m/s"};
  return {name, "rad", "N m", "rad/s"};
}

InputInfo Input(const SerialChain& chain, int j) {
  return {"tau" + std::to_string(j + 1), Prismatic(chain, j) ? "N" : "N m", j};
}

OutputInfo Output(const SerialChain& chain, int j) {
  return {"q" + std::to_string(j + 1), Prismatic(chain, j) ? "m" : "rad", j};
}

ParameterList ModelParameters(const SerialChain& chain) {
  ParameterList all = chain.Parameters();
  all.resize(chain.NumInertialParameters());
  return all;
}

PlantOptions DefaultOptions(const SerialChain& chain) {
  PlantOptions o;
  for (int j = 0; j < chain.NumJoints(); ++j) {
    const SerialJoint& joint = chain.Description().joints[j];
    const std::string id = std::to_string(j + 1);
    FrictionSpec f;
    f.kind = FrictionKind::kCoulombViscous;
    f.Fc = joint.coulomb;
    f.Fv = joint.viscous;
    f.offset = true;
    f.signed_coefficients = true;
    f.names = {"fc_" + id, "fv_" + id, "fo_" + id};
    o.friction.push_back(f);
    ActuatorSpec a;
    if (std::isfinite(joint.limits.effort)) a.saturation = joint.limits.effort;
    o.actuators.push_back(a);
  }
  return o;
}

std::string Describe(const SerialChain& chain) {
  const SerialChainDescription& d = chain.Description();
  std::ostringstream os;
  os << "Serial chain '" << d.name << "' from " << d.source << ": " << chain.NumJoints()
     << " joints (";
  for (int j = 0; j < chain.NumJoints(); ++j)
    os << (j ? ", " : "") << "q" << j + 1 << " = " << d.joints[j].name << " "
       << JointTypeName(d.joints[j].type);
  os << "); M(q) q'' + C(q, q') q' + g(q) = tau - tau_f by recursive Newton-Euler and the "
        "composite rigid body algorithm, gravity ("
     << d.gravity[0] << ", " << d.gravity[1] << ", " << d.gravity[2]
     << ") m/s^2 in the base frame; parameters: 10 standard inertial parameters per link "
        "(docs/serial_chain.md), then the friction of each joint (default fc sign(q') + fv q' "
        "+ fo); inputs saturated at the joint effort limits.";
  return os.str();
}

}  // namespace chain_plant_detail

namespace {

template <class... Chains>
std::unique_ptr<Plant> MakeSized(std::shared_ptr<const SerialChain> chain,
                                 const PlantOptions& options, PlantModelList<Chains...>) {
  std::unique_ptr<Plant> plant;
  auto one = [&](auto model) {
    using Model = decltype(model);
    if (plant || chain->NumJoints() != Model::kDof) return;
    model.chain = chain;
    plant = std::make_unique<MechanicalPlant<Model>>(options, model);
  };
  (one(Chains{}), ...);
  return plant;
}

template <class... Chains>
std::shared_ptr<const SerialChain> ChainOf(const Plant& plant, PlantModelList<Chains...>) {
  std::shared_ptr<const SerialChain> chain;
  auto one = [&](auto model) {
    using Model = decltype(model);
    if (auto* p = dynamic_cast<const MechanicalPlant<Model>*>(&plant)) chain = p->model().chain;
  };
  (one(Chains{}), ...);
  return chain;
}

template <class... Chains>
std::string Sizes(PlantModelList<Chains...>) {
  std::string s;
  ((s += (s.empty() ? "" : ", ") + std::to_string(Chains::kDof)), ...);
  return s;
}

}  // namespace

std::unique_ptr<Plant> MakeSerialChainPlant(std::shared_ptr<const SerialChain> chain,
                                            const PlantOptions& options, const std::string& field) {
  if (!chain) throw std::invalid_argument(field + ": no chain");
  std::unique_ptr<Plant> plant = MakeSized(chain, options, ChainPlantModels{});
  if (!plant)
    throw std::invalid_argument(
        field + " = " + chain->Description().source + ": " + std::to_string(chain->NumJoints()) +
        " movable joints; the serial_chain plant is built for " + SerialChainPlantSizes() +
        " joints (models/plant_registry.h, ChainPlantModels)");
  return plant;
}

PlantOptions SerialChainPlantOptions(const SerialChain& chain) {
  return chain_plant_detail::DefaultOptions(chain);
}

std::shared_ptr<const SerialChain> PlantSerialChain(const Plant& plant) {
  return ChainOf(plant, ChainPlantModels{});
}

std::string SerialChainPlantSizes() { return Sizes(ChainPlantModels{}); }

}  // namespace adaptune
