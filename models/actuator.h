// Actuators and sensors around a plant: a second-order lag per input (unmodelled motor dynamics,
// slotine-li.md (3.12)), command saturation, encoder quantisation and seeded measurement noise.
#pragma once

#include <string>

namespace adaptune {

// One input channel's actuator. The lag  y'' + 2 zeta omega y' + omega^2 y = omega^2 u  adds two
// plant states [y, y'] and two parameters [omega_<input>, zeta_<input>]; y(0) = y'(0) = 0.
struct ActuatorSpec {
  bool lag = false;
  double omega_rad_s = 25.0;  // lag natural frequency [rad/s], > 0
  double zeta = 0.7071067811865476;  // lag damping ratio [-], > 0 (thesis: sqrt(2)/2)
  // Command saturation |u| <= limit, in the input's unit (N, N m, V); 0 = none. Applied by the
  // simulator to the controller's command before it reaches the plant.
  double saturation = 0.0;
  void Validate(const std::string& field_prefix) const;
};

// One measured coordinate's sensor (applied to the plant's generalised coordinates in sampled
// control). Quantisation rounds to a multiple of `resolution`; noise is Gaussian with the given
// standard deviation, from the simulation's seeded generator.
struct SensorSpec {
  double resolution = 0.0;      // encoder step [m or rad]; 0 = none
  double noise_std = 0.0;       // position noise standard deviation [m or rad]; 0 = none
  double velocity_noise_std = 0.0;  // velocity noise [m/s or rad/s]; 0 = none
  void Validate(const std::string& field_prefix) const;
};

}  // namespace adaptune
