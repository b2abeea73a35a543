// A dual number with derivatives along up to kGainDualDirections directions: the inner scalar of
// the nested Jets ceres::Jet<GainDual, N> that differentiate a frozen-time Jacobian A = df/dz with
// respect to the control law's gains (design/linearise.h, LinearisationGainDerivatives). Unlike
// ceres::Jet it converts implicitly from double, so ceres::Jet<GainDual, N>(0.5) and the models'
// T(0) compile, and it default-constructs to zero. It provides what the templated models and
// ceres::Jet's own functions call on their scalar: + - * / (also with double on either side of a
// Jet), comparisons by value, sin, cos, exp, sqrt, tanh and log.
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>

namespace adaptune {

inline constexpr int kGainDualDirections = 4;

struct GainDual {
  double a = 0.0;                               // the value
  std::array<double, kGainDualDirections> v{};  // d value / d direction k
  GainDual() = default;
  GainDual(double value) : a(value) {}  // NOLINT(google-explicit-constructor): T(0.5) in models
};

// d(f(x)) = f'(x) dx.
inline GainDual Chain(const GainDual& x, double f, double df) {
  GainDual r(f);
  for (int k = 0; k < kGainDualDirections; ++k) r.v[k] = df * x.v[k];
  return r;
}

inline GainDual operator+(const GainDual& x) { return x; }
inline GainDual operator-(const GainDual& x) { return Chain(x, -x.a, -1.0); }
inline GainDual operator+(const GainDual& x, const GainDual& y) {
  GainDual r(x.a + y.a);
  for (int k = 0; k < kGainDualDirections; ++k) r.v[k] = x.v[k] + y.v[k];
  return r;
}
inline GainDual operator-(const GainDual& x, const GainDual& y) {
  GainDual r(x.a - y.a);
  for (int k = 0; k < kGainDualDirections; ++k) r.v[k] = x.v[k] - y.v[k];
  return r;
}
inline GainDual operator*(const GainDual& x, const GainDual& y) {
  GainDual r(x.a * y.a);
  for (int k = 0; k < kGainDualDirections; ++k) r.v[k] = x.a * y.v[k] + x.v[k] * y.a;
  return r;
}
inline GainDual operator/(const GainDual& x, const GainDual& y) {
  const double q = x.a / y.a;
  GainDual r(q);
  for (int k = 0; k < kGainDualDirections; ++k) r.v[k] = (x.v[k] - q * y.v[k]) / y.a;
  return r;
}
inline GainDual& operator+=(GainDual& x, const GainDual& y) { return x = x + y; }
inline GainDual& operator-=(GainDual& x, const GainDual& y) { return x = x - y; }
inline GainDual& operator*=(GainDual& x, const GainDual& y) { return x = x * y; }
inline GainDual& operator/=(GainDual& x, const GainDual& y) { return x = x / y; }

inline bool operator<(const GainDual& x, const GainDual& y) { return x.a < y.a; }
inline bool operator>(const GainDual& x, const GainDual& y) { return x.a > y.a; }
inline bool operator<=(const GainDual& x, const GainDual& y) { return x.a <= y.a; }
inline bool operator>=(const GainDual& x, const GainDual& y) { return x.a >= y.a; }
inline bool operator==(const GainDual& x, const GainDual& y) { return x.a == y.a; }
inline bool operator!=(const GainDual& x, const GainDual& y) { return x.a != y.a; }

inline GainDual sin(const GainDual& x) { return Chain(x, std::sin(x.a), std::cos(x.a)); }
inline GainDual cos(const GainDual& x) { return Chain(x, std::cos(x.a), -std::sin(x.a)); }
inline GainDual exp(const GainDual& x) {
  const double e = std::exp(x.a);
  return Chain(x, e, e);
}
inline GainDual log(const GainDual& x) { return Chain(x, std::log(x.a), 1.0 / x.a); }
inline GainDual sqrt(const GainDual& x) {
  const double s = std::sqrt(x.a);
  return Chain(x, s, 0.5 / s);
}
inline GainDual tanh(const GainDual& x) {
  const double t = std::tanh(x.a);
  return Chain(x, t, 1.0 - t * t);
}

// A Jet over GainDual with a double on either side (the models write x * 2.0 for Jet<double>).
template <int N>
ceres::Jet<GainDual, N> operator+(const ceres::Jet<GainDual, N>& f, double s) {
  return f + GainDual(s);
}
template <int N>
ceres::Jet<GainDual, N> operator+(double s, const ceres::Jet<GainDual, N>& f) {
  return GainDual(s) + f;
}
template <int N>
ceres::Jet<GainDual, N> operator-(const ceres::Jet<GainDual, N>& f, double s) {
  return f - GainDual(s);
}
template <int N>
ceres::Jet<GainDual, N> operator-(double s, const ceres::Jet<GainDual, N>& f) {
  return GainDual(s) - f;
}
template <int N>
ceres::Jet<GainDual, N> operator*(const ceres::Jet<GainDual, N>& f, double s) {
  return f * GainDual(s);
}
template <int N>
ceres::Jet<GainDual, N> operator*(double s, const ceres::Jet<GainDual, N>& f) {
  return GainDual(s) * f;
}
template <int N>
ceres::Jet<GainDual, N> operator/(const ceres::Jet<GainDual, N>& f, double s) {
  return f / GainDual(s);
}
template <int N>
ceres::Jet<GainDual, N> operator/(double s, const ceres::Jet<GainDual, N>& f) {
  return GainDual(s) / f;
}

}  // namespace adaptune

namespace Eigen {
template <>
struct NumTraits<adaptune::GainDual> : GenericNumTraits<adaptune::GainDual> {
  using Real = adaptune::GainDual;
  using NonInteger = adaptune::GainDual;
  using Nested = adaptune::GainDual;
  using Literal = adaptune::GainDual;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1 + adaptune::kGainDualDirections,
    AddCost = 1 + adaptune::kGainDualDirections,
    MulCost = 3 * (1 + adaptune::kGainDualDirections)
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static inline int digits10() { return std::numeric_limits<double>::digits10; }
};
}  // namespace Eigen
