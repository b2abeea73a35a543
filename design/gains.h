// (omega0, beta) <-> (Kp, Kd, Lambda) per axis on the controller's design model
// I_i q_i'' = tau_i ((3.3)-(3.7), (4.7), (5.6)); the forward direction is Gains::FromBandwidth.
#pragma once

#include <complex>
#include <vector>

#include "models/slotine_li.h"

namespace adaptune {

// Bandwidth and damping per axis of PD gains on a design model.
struct BandwidthDamping {
  std::vector<double> omega0_rad_s;  // sqrt(Kp / I) [rad/s]
  std::vector<double> beta;          // Kd / (2 sqrt(Kp I)) [-]
};

// The inverse of Gains::FromBandwidth: omega0 = sqrt(Kp / I), beta = Kd / (2 sqrt(Kp I)), with I
// the design inertia per axis (DesignInertia()). Throws std::invalid_argument on size mismatch or
// Kp <= 0, I <= 0.
BandwidthDamping BandwidthFromGains(const Gains& gains, const std::vector<double>& inertia);

// The two closed-loop poles of PD on one design-model axis, -omega0 (beta +- sqrt(beta^2 - 1))
// [rad/s], the more negative (or the one with positive imaginary part) first.
std::vector<std::complex<double>> DesignModelPdPoles(double omega0_rad_s, double beta);

}  // namespace adaptune
