#include "data/chain_plant_config.h"

#include <cmath>
#include <filesystem>
#include <map>

#include "data/config_values.h"
#include "data/serial_chain_io.h"
#include "data/sim_config_schema.h"

namespace adaptune {
namespace {

// `file` relative to the config's folder, else to the current folder.
std::string ResolvePath(const Field& f, const std::string& base_dir) {
  const std::string file = f.AsString();
  namespace fs = std::filesystem;
  if (fs::path(file).is_absolute() || base_dir.empty()) return file;
  const fs::path near = fs::path(base_dir) / file;
  if (fs::exists(near) || !fs::exists(file)) return near.string();
  return file;
}

bool IsYaml(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

}  // namespace

ChainPlantConfig ParseChainPlant(const Field& pf, const std::string& base_dir) {
  const Field cf = pf["chain"];
  if (!cf.IsDefined()) pf.FailMessage("model serial_chain needs chain: PATH (.urdf or DH .yaml)");
  const std::string path = ResolvePath(cf, base_dir);
  SerialChainDescription d;
  try {
    if (!std::filesystem::exists(path))
      cf.FailMessage("cannot read the chain file " + path + ": no such file");
    d = IsYaml(path) ? LoadDhChain(path) : LoadUrdfChain(path);
    if (pf["gravity_m_s2"].IsDefined()) {
      const std::vector<double> g = pf["gravity_m_s2"].AsDoubles();
      if (g.size() != 3) pf["gravity_m_s2"].Fail("3 values [m/s^2], base frame");
      d.gravity = Eigen::Vector3d(g[0], g[1], g[2]);
    }
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(cf.Where() + ": " + e.what());
  } catch (const std::runtime_error& e) {
    throw ConfigError(cf.Where() + ": " + e.what());
  }
  const Field bf = pf["base_parameters"];
  schema::CheckKeys(bf, SimulateConfigSchema().base_parameters);
  BaseParameterOptions bo;
  bo.num_samples = bf.Int("samples", bo.num_samples);
  bo.seed = static_cast<unsigned>(bf.Int("seed", 1));
  bo.rank_tolerance = bf.Double("rank_tolerance", bo.rank_tolerance);
  bo.include_friction = true;
  std::string why;
  if (!bo.IsValid(&why)) bf.FailMessage(why);
  ChainPlantConfig c;
  try {
    c.chain = std::make_shared<const SerialChain>(d);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(cf.Where() + ": " + e.what());
  }
  c.model = std::make_shared<const SerialChainControllerModel>(c.chain,
                                                               ComputeBaseParameters(*c.chain, bo));
  return c;
}

Eigen::VectorXd ChainFullParameters(const Plant& plant, const std::vector<double>& values) {
  const int n = plant.NumDof(), ni = 10 * n;
  Eigen::VectorXd p = Eigen::VectorXd::Zero(13 * n);
  for (int k = 0; k < ni; ++k) p[k] = values[k];
  static const char* const kFriction[3] = {"fv_", "fc_", "fo_"};
  for (int j = 0; j < n; ++j)
    for (int f = 0; f < 3; ++f) {
      const int i = FindParameter(plant.Parameters(), kFriction[f] + std::to_string(j + 1));
      if (i >= 0) p[ni + 3 * j + f] = values[i];
    }
  return p;
}

std::vector<double> ChainParametersFromFile(const Field& field, const std::string& base_dir,
                                            const ChainPlantConfig& config, const Plant& plant,
                                            std::vector<double> values) {
  const Field pf = ParameterFileEntries(field, base_dir, "base parameters");
  const ParameterList& base = config.model->parameters;
  std::map<std::string, double> given;
  for (const auto& key : pf.Keys()) {
    if (FindParameter(base, key) < 0)
      pf[key].FailMessage("not a base parameter of the chain " + config.chain->Description().name +
                          " (plant.base_parameters decides the base set; it must match the "
                          "identification's model.serial_chain.base_parameters); known: " +
                          ParameterNames(base));
    given[key] = ParameterFileValue(pf[key]);
  }
  Eigen::VectorXd beta(base.size());
  for (std::size_t k = 0; k < base.size(); ++k) {
    const auto it = given.find(base[k].name);
    if (it == given.end())
      pf.FailMessage("base parameter " + base[k].name + " (" + base[k].description +
                     ") missing; the file must give all " + std::to_string(base.size()) +
                     " base parameters of the chain");
    beta[static_cast<Eigen::Index>(k)] = it->second;
  }
  const Eigen::VectorXd p =
      StandardFromBase(config.model->base, beta, ChainFullParameters(plant, values));
  const int n = plant.NumDof(), ni = 10 * n;
  for (int k = 0; k < ni; ++k) values[k] = p[k];
  static const char* const kFriction[3] = {"fv_", "fc_", "fo_"};
  for (int j = 0; j < n; ++j)
    for (int f = 0; f < 3; ++f) {
      const std::string name = kFriction[f] + std::to_string(j + 1);
      const int i = FindParameter(plant.Parameters(), name);
      if (i >= 0) {
        values[i] = p[ni + 3 * j + f];
      } else if (p[ni + 3 * j + f] != 0.0) {
        field.FailMessage("the file gives " + name + " = " + FormatValue(p[ni + 3 * j + f]) +
                          "; plant.friction.q" + std::to_string(j + 1) +
                          " has no such parameter (expected kind coulomb_viscous with offset: "
                          "true, the default)");
      }
    }
  return values;
}

}  // namespace adaptune
