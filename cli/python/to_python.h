// Conversions from the library's results to Python objects for the adaptune module.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <vector>

namespace adaptune::python {

// A JSON report as the dict `json.loads` would give for the CLI's output: objects become dicts
// (keys in the report's order), arrays lists, numbers int or float, null None. A non-finite
// number becomes None, as the CLI prints it (null).
pybind11::object ToPython(const nlohmann::json& j);

// A copy as a 1-D float64 array.
pybind11::array_t<double> ToArray(const std::vector<double>& v);

// A copy as a 2-D float64 array (row-major, the matrix's shape).
pybind11::array_t<double> ToArray(const Eigen::MatrixXd& m);

}  // namespace adaptune::python
