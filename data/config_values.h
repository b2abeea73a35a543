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
// The `parameters:` map of the fitted-parameter file named by `field` (a relative path is taken
// from `base_dir`); ConfigError naming `field` when the file does not exist, naming the map when it
// is not a map ("a map {NAME: {value: ...}} of fitted <what>").
Field ParameterFileEntries(const Field& field, const std::string& base_dir,
                           const std::string& what);
// The value of one entry of that map: NAME: {value: V, ...} or NAME: V.
double ParameterFileValue(const Field& entry);

std::vector<double> ParametersFromFile(const Field& field, const std::string& base_dir,
                                       const ParameterList& names, std::vector<double> values,
                                       bool strict);

// One value per axis: a list of `axes` values, or a scalar used for every axis.
std::vector<double> PerAxis(const Field& f, int axes);

}  // namespace adaptune
