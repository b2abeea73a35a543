// Scalar helpers shared by every templated model: they work for double and for automatic
// differentiation types (ceres::Jet, Eigen::AutoDiffScalar) alike.
#pragma once

#include <cmath>

namespace adaptune {

// sign(v) with sign(0) = 0 (the thesis and benchmark W1 convention). Its derivative is 0 for
// v != 0, which is the frozen-time linearisation convention of slotine-li.md §0.
template <typename T>
T Sign(const T& v) {
  if (v > T(0)) return T(1);
  if (v < T(0)) return T(-1);
  return T(0);
}

// Smooth replacement of sign(v): tanh(v / width). width (same unit as v) > 0 turns smoothing on;
// width <= 0 gives the exact Sign(). Smoothing makes Coulomb friction differentiable for fitting.
template <typename T>
T SmoothSign(const T& v, double width) {
  using std::tanh;
  if (width > 0.0) return tanh(v / T(width));
  return Sign(v);
}

template <typename T>
T Abs(const T& v) {
  return v < T(0) ? T(-v) : v;
}

}  // namespace adaptune
