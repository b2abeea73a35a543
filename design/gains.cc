#include "design/gains.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace adaptune {

BandwidthDamping BandwidthFromGains(const Gains& g, const std::vector<double>& inertia) {
  const std::size_t n = inertia.size();
  if (g.Kp.size() != n || g.Kd.size() != n)
    throw std::invalid_argument("gains: " + std::to_string(g.Kp.size()) + " Kp / " +
                                std::to_string(g.Kd.size()) + " Kd entries; expected " +
                                std::to_string(n) + " (one per axis)");
  BandwidthDamping out;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(g.Kp[i] > 0))
      throw std::invalid_argument("gains.Kp[" + std::to_string(i) +
                                  "] = " + std::to_string(g.Kp[i]) + "; expected > 0");
    if (!(inertia[i] > 0))
      throw std::invalid_argument("design inertia[" + std::to_string(i) +
                                  "] = " + std::to_string(inertia[i]) + "; expected > 0");
    out.omega0_rad_s.push_back(std::sqrt(g.Kp[i] / inertia[i]));
    out.beta.push_back(g.Kd[i] / (2.0 * std::sqrt(g.Kp[i] * inertia[i])));
  }
  return out;
}

std::vector<std::complex<double>> DesignModelPdPoles(double w0, double beta) {
  const std::complex<double> root = std::sqrt(std::complex<double>(beta * beta - 1.0, 0.0));
  return {-w0 * (beta + root), -w0 * (beta - root)};
}

}  // namespace adaptune
