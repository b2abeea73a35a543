// Fixed-step RK4 and forward Euler, and error-controlled Dormand-Prince 5(4) integration of x' =
// f(t, x), as the simulator's integrate phase uses them. f(t, x, dx) writes dx from x (raw arrays).
#pragma once

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <vector>

namespace adaptune {
namespace integrate {

// Classic RK4 on a fixed-size work area; no allocation per step.
class Rk4 {
 public:
  explicit Rk4(int n) : k1_(n), k2_(n), k3_(n), k4_(n), tmp_(n) {}
  template <class F>
  void Step(F& f, double t, double h, std::vector<double>& xv) {
    const int n = static_cast<int>(xv.size());
    double* __restrict x = xv.data();
    double* __restrict k1 = k1_.data();
    double* __restrict k2 = k2_.data();
    double* __restrict k3 = k3_.data();
    double* __restrict k4 = k4_.data();
    double* __restrict tmp = tmp_.data();
    const double h2 = 0.5 * h;
    f(t, x, k1);
    for (int i = 0; i < n; ++i) tmp[i] = x[i] + h2 * k1[i];
    f(t + h2, tmp, k2);
    for (int i = 0; i < n; ++i) tmp[i] = x[i] + h2 * k2[i];
    f(t + h2, tmp, k3);
    for (int i = 0; i < n; ++i) tmp[i] = x[i] + h * k3[i];
    f(t + h, tmp, k4);
    const double h6 = h / 6.0;
    for (int i = 0; i < n; ++i) x[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }

 private:
  std::vector<double> k1_, k2_, k3_, k4_, tmp_;
};

// A post-step hook that does nothing (the default of the multi-step integrators below).
struct NoStepHook {
  void operator()(double, const double*) const {}
};

// The multi-step integrators call `after(t, x)` after every step but the last of a call (the
// interior points of [t, t + steps h]); with NoStepHook the loop is the plain one.

// `steps` RK4 steps of size h from t, with the state size N known at compile time (unrolled,
// register-resident stages); the common plant sizes take this path.
template <int N, class F, class Hook = NoStepHook>
void Rk4StepsFixed(F& f, double t, double h, int steps, double* __restrict x,
                   const Hook& after = {}) {
  double k1[N], k2[N], k3[N], k4[N], tmp[N];
  const double h2 = 0.5 * h, h6 = h / 6.0;
  for (int s = 0; s < steps; ++s) {
    const double ts = t + s * h;
    f(ts, x, k1);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + h2 * k1[i];
    f(ts + h2, tmp, k2);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + h2 * k2[i];
    f(ts + h2, tmp, k3);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + h * k3[i];
    f(ts + h, tmp, k4);
    for (int i = 0; i < N; ++i) x[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    if (s + 1 < steps) after(ts + h, x);
  }
}

template <class F, class Hook = NoStepHook>
void Rk4Steps(F& f, double t, double h, int steps, std::vector<double>& x, Rk4& generic,
              const Hook& after = {}) {
  switch (x.size()) {
    case 2:
      return Rk4StepsFixed<2>(f, t, h, steps, x.data(), after);
    case 3:
      return Rk4StepsFixed<3>(f, t, h, steps, x.data(), after);
    case 4:
      return Rk4StepsFixed<4>(f, t, h, steps, x.data(), after);
    case 5:
      return Rk4StepsFixed<5>(f, t, h, steps, x.data(), after);
    case 6:
      return Rk4StepsFixed<6>(f, t, h, steps, x.data(), after);
    case 7:
      return Rk4StepsFixed<7>(f, t, h, steps, x.data(), after);
    case 8:
      return Rk4StepsFixed<8>(f, t, h, steps, x.data(), after);
    case 9:
      return Rk4StepsFixed<9>(f, t, h, steps, x.data(), after);
    case 10:
      return Rk4StepsFixed<10>(f, t, h, steps, x.data(), after);
    case 12:
      return Rk4StepsFixed<12>(f, t, h, steps, x.data(), after);
    default:
      for (int s = 0; s < steps; ++s) {
        generic.Step(f, t + s * h, h, x);
        if (s + 1 < steps) after(t + (s + 1) * h, x.data());
      }
  }
}

// `steps` forward-Euler steps of size h from t.
template <class F, class Hook = NoStepHook>
void EulerSteps(F& f, double t, double h, int steps, std::vector<double>& x,
                std::vector<double>& dx, const Hook& after = {}) {
  const std::size_t n = x.size();
  dx.resize(n);
  for (int s = 0; s < steps; ++s) {
    f(t + s * h, x.data(), dx.data());
    for (std::size_t i = 0; i < n; ++i) x[i] += h * dx[i];
    if (s + 1 < steps) after(t + (s + 1) * h, x.data());
  }
}

// Integrates x over [t0, t1] with the Dormand-Prince 5(4) controlled stepper; `after(t, x)`
// after every accepted step that ends before t1.
template <class F, class Hook = NoStepHook>
void IntegrateAdaptive(F& f, double t0, double t1, double max_step, double abs_tol, double rel_tol,
                       std::vector<double>& x, const Hook& after = {}) {
  namespace ode = boost::numeric::odeint;
  using State = std::vector<double>;
  auto sys = [&](const State& xx, State& dx, double t) {
    dx.resize(xx.size());
    f(t, xx.data(), dx.data());
  };
  auto stepper = ode::make_controlled(abs_tol, rel_tol, ode::runge_kutta_dopri5<State>());
  double t = t0;
  double dt = std::min(max_step, t1 - t0);
  int rejects = 0;
  const double end = t1 - 1e-15 * std::max(1.0, std::abs(t1));
  while (t < end) {
    dt = std::min({dt, max_step, t1 - t});
    if (stepper.try_step(sys, x, t, dt) == ode::success) {
      rejects = 0;
      if (t < end) after(t, x.data());
    } else if (++rejects > 500 || dt < 1e-14) {
      // The step size collapsed (a non-finite state or an extremely stiff point): stop, the
      // caller's divergence check reports it.
      for (double& v : x) v = std::numeric_limits<double>::quiet_NaN();
      return;
    }
  }
}

}  // namespace integrate
}  // namespace adaptune
