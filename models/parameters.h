// Named model parameters: name, SI unit, nominal value, bounds and meaning. Plants, friction
// models, actuators and controller regressors all describe their parameter vectors this way.
#pragma once

#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace adaptune {

struct ParameterInfo {
  std::string name;      // unique within its vector, e.g. "P1", "Fc_r", "omega_M"
  std::string unit;      // SI unit, e.g. "kg", "N", "N s/m", "rad/s"
  double nominal = 0.0;  // default value in `unit`
  double lower = -std::numeric_limits<double>::infinity();  // physical lower bound
  double upper = std::numeric_limits<double>::infinity();   // physical upper bound
  std::string description;                                  // one line
};

using ParameterList = std::vector<ParameterInfo>;

// Index of `name` in `list`, or -1.
inline int FindParameter(const ParameterList& list, std::string_view name) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// Comma-separated names, for error messages ("P1, P2, P3").
inline std::string ParameterNames(const ParameterList& list) {
  std::string out;
  for (const auto& p : list) {
    if (!out.empty()) out += ", ";
    out += p.name;
  }
  return out;
}

// "[1, 2.5, -3]", for error messages.
// One value as in messages ("0.5", "1e-05").
inline std::string FormatValue(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

inline std::string FormatValues(const std::vector<double>& v) {
  std::ostringstream os;
  os << "[";
  for (std::size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  os << "]";
  return os.str();
}

// Nominal values in order.
inline std::vector<double> NominalValues(const ParameterList& list) {
  std::vector<double> v;
  v.reserve(list.size());
  for (const auto& p : list) v.push_back(p.nominal);
  return v;
}

}  // namespace adaptune
