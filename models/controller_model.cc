#include "models/controller_model.h"

#include <stdexcept>

#include "models/regressor_registry.h"

namespace adaptune {
namespace {
[[noreturn]] void Fail(const std::string& msg) { throw std::invalid_argument(msg); }
}  // namespace

std::vector<std::string> RegressorNames() {
  return {RtRobotRegressor::Name(),          RtRobotRigidRegressor::Name(),
          MassCoulombRegressor<1>::Name(),   MassCoulombRegressor<2>::Name(),
          MassCoulombRegressor<3>::Name(),   EmpsRegressor::Name(),
          CartTwoPendulumsRegressor::Name(), AgvOmniRegressor::Name(),
          PendulumRigidRegressor::Name(),    CartBeamHamperRegressor::Name()};
}

ParameterList RegressorParameters(const std::string& model, const std::string& field) {
  return VisitRegressor(model, field, [](auto r) { return decltype(r)::Parameters(); });
}

std::vector<bool> RegressorFrictionMask(const std::string& model, const std::string& field) {
  return VisitRegressor(model, field, [](auto r) {
    const auto a = decltype(r)::IsFriction();
    return std::vector<bool>(a.begin(), a.end());
  });
}

int RegressorAxes(const std::string& model, const std::string& field) {
  return VisitRegressor(model, field, [](auto r) { return decltype(r)::kAxes; });
}

std::vector<double> DesignInertia(const std::string& model, const std::vector<double>& a,
                                  const std::vector<double>& working_point) {
  return VisitRegressor(model, "controller.model", [&](auto r) {
    using R = decltype(r);
    if (static_cast<int>(a.size()) != R::kParams)
      Fail("controller.model_parameters = " + FormatValues(a) + "; expected " +
           std::to_string(R::kParams) + " entries for model " + R::Name());
    std::vector<double> wp = working_point;
    wp.resize(R::kAxes, 0.0);
    std::vector<double> inertia(R::kAxes);
    R::DesignInertia(a.data(), wp.data(), inertia.data());
    return inertia;
  });
}

}  // namespace adaptune
