// Fixed-step integration templated on the scalar, so automatic-differentiation types
// (ceres::Jet) flow through a whole simulated run: classic RK4 with the input held over the step
// (zero-order hold), as the output-error fit and other sensitivity code need.
#pragma once

#include <vector>

namespace adaptune {

// Classic fourth-order Runge-Kutta step for xdot = f(x) (the input is held inside f), with
// work arrays allocated once per integrator. T: double, ceres::Jet, ...
template <typename T>
class FixedStepRk4 {
 public:
  // n: state dimension (>= 1).
  explicit FixedStepRk4(int n) : n_(n), k1_(n), k2_(n), k3_(n), k4_(n), tmp_(n) {}

  int NumStates() const { return n_; }

  // Advances x (n entries) by one step of h [s]: x += h/6 (k1 + 2 k2 + 2 k3 + k4), with
  // f(const T* x, T* xdot) evaluated at x, x + h/2 k1, x + h/2 k2, x + h k3. x must not alias
  // the integrator's work arrays.
  template <class F>
  void Step(F&& f, double h, T* x) {
    const double h2 = 0.5 * h, h6 = h / 6.0;
    T* k1 = k1_.data();
    T* k2 = k2_.data();
    T* k3 = k3_.data();
    T* k4 = k4_.data();
    T* tmp = tmp_.data();
    f(x, k1);
    for (int i = 0; i < n_; ++i) tmp[i] = x[i] + h2 * k1[i];
    f(tmp, k2);
    for (int i = 0; i < n_; ++i) tmp[i] = x[i] + h2 * k2[i];
    f(tmp, k3);
    for (int i = 0; i < n_; ++i) tmp[i] = x[i] + h * k3[i];
    f(tmp, k4);
    for (int i = 0; i < n_; ++i) x[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }

  // `steps` (>= 1) consecutive steps of h each.
  template <class F>
  void Steps(F&& f, double h, int steps, T* x) {
    for (int s = 0; s < steps; ++s) Step(f, h, x);
  }

 private:
  int n_;
  std::vector<T> k1_, k2_, k3_, k4_, tmp_;
};

}  // namespace adaptune
