#include "data/config_values.h"

#include <filesystem>

namespace adaptune {

// Values given as a list (in order) or as a map {name: value} over `names`, starting from
// `defaults`.
std::vector<double> NamedValues(const Field& f, const ParameterList& names,
                                std::vector<double> values) {
  if (!f.IsDefined()) return values;
  if (f.IsSequence() || f.IsScalar()) {
    std::vector<double> v = f.AsDoubles();
    if (v.size() != names.size())
      f.Fail(std::to_string(names.size()) + " values (" + ParameterNames(names) + ")");
    return v;
  }
  if (!f.IsMap()) f.Fail("a list or a map of " + ParameterNames(names));
  for (const auto& key : f.Keys()) {
    const int i = FindParameter(names, key);
    if (i < 0) f[key].FailMessage("unknown parameter; known: " + ParameterNames(names));
    values[i] = f[key].AsDouble();
  }
  return values;
}

// Values of a fitted-parameter file (written by `adaptune identify`, docs/identify.md):
// `parameters: {NAME: {value: V, ...}}` (or NAME: V). Entries whose NAME is in `names` replace
// `values`; with `strict`, any other name is an error. `field` is the config key naming the file.
Field ParameterFileEntries(const Field& field, const std::string& base_dir,
                           const std::string& what) {
  std::string file = field.AsString();
  if (!std::filesystem::path(file).is_absolute() && !base_dir.empty())
    file = (std::filesystem::path(base_dir) / file).string();
  if (!std::filesystem::exists(file))
    field.FailMessage("cannot read the parameter file " + file + ": no such file");
  const Field pf = LoadYamlFile(file, {})["parameters"];
  if (!pf.IsMap()) pf.Fail("a map {NAME: {value: ...}} of fitted " + what);
  return pf;
}

double ParameterFileValue(const Field& entry) {
  return entry.IsMap() ? entry["value"].AsDouble() : entry.AsDouble();
}

std::vector<double> ParametersFromFile(const Field& field, const std::string& base_dir,
                                       const ParameterList& names, std::vector<double> values,
                                       bool strict) {
  const Field pf = ParameterFileEntries(field, base_dir, "parameters");
  for (const auto& key : pf.Keys()) {
    const int i = FindParameter(names, key);
    if (i < 0) {
      if (strict) pf[key].FailMessage("unknown parameter; known: " + ParameterNames(names));
      continue;
    }
    values[static_cast<std::size_t>(i)] = ParameterFileValue(pf[key]);
  }
  return values;
}

// One value per axis: a list of NumAxes, or a scalar used for every axis.
std::vector<double> PerAxis(const Field& f, int axes) {
  std::vector<double> v = f.AsDoubles();
  if (v.size() == 1 && axes > 1) v.assign(axes, v[0]);
  if (static_cast<int>(v.size()) != axes) f.Fail(std::to_string(axes) + " values, one per axis");
  return v;
}

}  // namespace adaptune
