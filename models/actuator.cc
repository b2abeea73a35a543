#include "models/actuator.h"

#include <sstream>
#include <stdexcept>

namespace adaptune {
namespace {
[[noreturn]] void Fail(const std::string& prefix, const char* field, double value,
                       const char* rule) {
  std::ostringstream os;
  os << prefix << "." << field << " = " << value << "; expected " << rule;
  throw std::invalid_argument(os.str());
}
}  // namespace

void ActuatorSpec::Validate(const std::string& prefix) const {
  if (lag && !(omega_rad_s > 0)) Fail(prefix, "omega_rad_s", omega_rad_s, "> 0");
  if (lag && !(zeta > 0)) Fail(prefix, "zeta", zeta, "> 0");
  if (!(saturation >= 0)) Fail(prefix, "saturation", saturation, ">= 0 (0 = none)");
}

void SensorSpec::Validate(const std::string& prefix) const {
  if (!(resolution >= 0)) Fail(prefix, "resolution", resolution, ">= 0 (0 = none)");
  if (!(noise_std >= 0)) Fail(prefix, "noise_std", noise_std, ">= 0");
  if (!(velocity_noise_std >= 0)) Fail(prefix, "velocity_noise_std", velocity_noise_std, ">= 0");
}

}  // namespace adaptune
