// Shared readers of config values: named parameter vectors, fitted-parameter files, per-axis
// values. Errors are ConfigError naming the file, line, field, value and rule.
#pragma once

#include <string>
#include <vector>

#include "data/yaml_reader.h"
#include "models/parameters.h"

namespace adaptune {

// Values given as a list (in order) or as a map {name: value} over `names`, starting from
// `values`.
std::vector<double> NamedValues(const Field& f, const ParameterList& names,
                                std::vector<double> values);

// Values of a fitted-parameter file (written by `adaptune identify`, docs/identify.md):
// `parameters: {NAME: {value: V, ...}}` (or NAME: V). Entries whose NAME is in `names` replace
// `values`; with `strict`, any other name is an error. `field` is the config key naming the file,
// relative paths are taken from `base_dir`.
std::vector<double> ParametersFromFile(const Field& field, const std::string& base_dir,
                                       const ParameterList& names, std::vector<double> values,
                                       bool strict);

// One value per axis: a list of `axes` values, or a scalar used for every axis.
std::vector<double> PerAxis(const Field& f, int axes);

}  // namespace adaptune
