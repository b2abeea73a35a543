// Random link parameters for the serial-chain tests (tests/models, tests/design).
#pragma once

#include <Eigen/Dense>
#include <random>

#include "models/serial_chain.h"

namespace adaptune {

// Physically consistent random link parameters of n links (10 each): mass in [0.5, 4] kg,
// centre of mass within 0.1 m of the origin, a positive definite inertia about it.
inline Eigen::VectorXd RandomInertials(int n, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd pi(10 * n);
  for (int i = 0; i < n; ++i) {
    const double m = 2.25 + 1.75 * u(*rng);
    const Eigen::Vector3d c(0.1 * u(*rng), 0.1 * u(*rng), 0.1 * u(*rng));
    Eigen::Matrix3d A;
    for (int k = 0; k < 9; ++k) A.data()[k] = 0.1 * u(*rng);
    const Eigen::Matrix3d Ic = A * A.transpose() + 0.01 * Eigen::Matrix3d::Identity();
    pi.segment<10>(10 * i) = InertialFromCom(m, c, Ic);
  }
  return pi;
}

}  // namespace adaptune
