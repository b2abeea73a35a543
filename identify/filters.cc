#include "identify/filters.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace adaptune {
namespace {

using Complex = std::complex<double>;

std::string Str(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

void CheckOrderAndCutoff(const char* who, int order, double wn) {
  if (order < 1 || order > 20) {
    throw std::invalid_argument(std::string(who) + ": order = " + std::to_string(order) +
                                "; expected 1..20");
  }
  if (!(wn > 0.0 && wn < 1.0)) {
    throw std::invalid_argument(std::string(who) + ": wn = " + Str(wn) +
                                "; expected a normalised cut-off in (0, 1) (1 = Nyquist)");
  }
}

// Coefficients of prod_k (1 - r_k z^-1), expanded in the order of `roots` (numpy.poly).
std::vector<Complex> Poly(const std::vector<Complex>& roots) {
  std::vector<Complex> c{Complex(1.0, 0.0)};
  for (const Complex& r : roots) {
    c.push_back(Complex(0.0, 0.0));
    for (std::size_t i = c.size() - 1; i > 0; --i) c[i] -= r * c[i - 1];
  }
  return c;
}

// a / b with numpy's complex division (Smith's algorithm, multiplying by the reciprocal), so
// that the designs reproduce scipy's coefficients to the last bit where possible: high-order
// low cut-off designs in b/a form are so ill-conditioned that one ulp in a coefficient moves
// filtered outputs by ~1e-8.
Complex Divide(const Complex& a, const Complex& b) {
  const double br = b.real(), bi = b.imag();
  if (std::abs(br) >= std::abs(bi)) {
    const double rat = bi / br;
    const double scl = 1.0 / (br + bi * rat);
    return Complex((a.real() + a.imag() * rat) * scl, (a.imag() - a.real() * rat) * scl);
  }
  const double rat = br / bi;
  const double scl = 1.0 / (bi + br * rat);
  return Complex((a.real() * rat + a.imag()) * scl, (a.imag() * rat - a.real()) * scl);
}

// Digital low-pass from analog prototype poles (no finite zeros) and gain, normalised to a unit
// cut-off: frequency scaling to the prewarped cut-off, bilinear transform with fs = 2.
TransferFunction DigitalFromPrototype(std::vector<Complex> poles, double gain, double wn) {
  constexpr double kFs = 2.0;
  const double warped = 2.0 * kFs * std::tan(std::numbers::pi * wn / kFs);
  const int degree = static_cast<int>(poles.size());
  for (Complex& p : poles) p *= warped;
  gain *= std::pow(warped, degree);

  constexpr double kFs2 = 2.0 * kFs;
  std::vector<Complex> zd(poles.size(), Complex(-1.0, 0.0));
  std::vector<Complex> pd;
  pd.reserve(poles.size());
  Complex denominator(1.0, 0.0);
  for (const Complex& p : poles) {
    pd.push_back(Divide(kFs2 + p, kFs2 - p));
    denominator *= (kFs2 - p);
  }
  const double kd = gain * Divide(Complex(1.0, 0.0), denominator).real();

  const std::vector<Complex> bc = Poly(zd);
  const std::vector<Complex> ac = Poly(pd);
  TransferFunction tf;
  tf.b.reserve(bc.size());
  tf.a.reserve(ac.size());
  for (const Complex& c : bc) tf.b.push_back(kd * c.real());
  for (const Complex& c : ac) tf.a.push_back(c.real());
  return tf;
}

// Validates b and a and returns both padded to a common length and normalised by a[0].
void Normalise(const std::vector<double>& b, const std::vector<double>& a, std::vector<double>* bn,
               std::vector<double>* an) {
  if (b.empty()) throw std::invalid_argument("filter: b is empty; expected >= 1 coefficient");
  if (a.empty()) throw std::invalid_argument("filter: a is empty; expected >= 1 coefficient");
  if (a[0] == 0.0 || !std::isfinite(a[0])) {
    throw std::invalid_argument("filter: a[0] = " + Str(a[0]) + "; expected finite and non-zero");
  }
  const std::size_t n = std::max(a.size(), b.size());
  bn->assign(n, 0.0);
  an->assign(n, 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) (*bn)[i] = b[i] / a[0];
  for (std::size_t i = 0; i < a.size(); ++i) (*an)[i] = a[i] / a[0];
}

// Direct form II transposed on normalised, equally long b and a; z is the state (size n - 1),
// updated in place.
void FilterInPlace(const std::vector<double>& b, const std::vector<double>& a,
                   std::vector<double>* z, std::vector<double>* x) {
  const std::size_t order = b.size() - 1;
  double* zs = z->data();
  for (double& sample : *x) {
    const double xn = sample;
    if (order == 0) {
      sample = b[0] * xn;
      continue;
    }
    const double yn = zs[0] + b[0] * xn;
    for (std::size_t i = 0; i + 1 < order; ++i) zs[i] = zs[i + 1] + b[i + 1] * xn - a[i + 1] * yn;
    zs[order - 1] = b[order] * xn - a[order] * yn;
    sample = yn;
  }
}

// |H(e^{j pi f})| in dB.
double MagnitudeDb(const TransferFunction& tf, double f) {
  const double w = std::numbers::pi * f;
  auto eval = [w](const std::vector<double>& c) {
    Complex s(0.0, 0.0);
    for (std::size_t k = 0; k < c.size(); ++k) s += c[k] * std::polar(1.0, -w * double(k));
    return s;
  };
  return 20.0 * std::log10(std::abs(eval(tf.b) / eval(tf.a)));
}

}  // namespace

TransferFunction ButterLowPass(int order, double wn) {
  CheckOrderAndCutoff("ButterLowPass", order, wn);
  std::vector<Complex> poles;
  for (int m = -order + 1; m < order; m += 2) {
    poles.push_back(-std::exp(Complex(0.0, std::numbers::pi * m / (2.0 * order))));
  }
  return DigitalFromPrototype(std::move(poles), 1.0, wn);
}

TransferFunction Cheby1LowPass(int order, double ripple_db, double wn) {
  CheckOrderAndCutoff("Cheby1LowPass", order, wn);
  if (!(ripple_db > 0.0) || !std::isfinite(ripple_db)) {
    throw std::invalid_argument("Cheby1LowPass: ripple_db = " + Str(ripple_db) +
                                "; expected finite and > 0");
  }
  const double eps = std::sqrt(std::pow(10.0, 0.1 * ripple_db) - 1.0);
  const double mu = 1.0 / order * std::asinh(1.0 / eps);
  std::vector<Complex> poles;
  Complex prod(1.0, 0.0);
  for (int m = -order + 1; m < order; m += 2) {
    const double theta = std::numbers::pi * m / (2.0 * order);
    const Complex p = -std::sinh(Complex(mu, theta));
    poles.push_back(p);
    prod *= -p;
  }
  double gain = prod.real();
  if (order % 2 == 0) gain /= std::sqrt(1.0 + eps * eps);
  return DigitalFromPrototype(std::move(poles), gain, wn);
}

std::vector<double> Filter(const std::vector<double>& b, const std::vector<double>& a,
                           const std::vector<double>& x, const std::vector<double>* zi,
                           std::vector<double>* zf) {
  std::vector<double> bn, an;
  Normalise(b, a, &bn, &an);
  std::vector<double> z(bn.size() - 1, 0.0);
  if (zi != nullptr) {
    if (zi->size() != z.size()) {
      throw std::invalid_argument(
          "Filter: zi has " + std::to_string(zi->size()) +
          " entries; expected max(len(a), len(b)) - 1 = " + std::to_string(z.size()));
    }
    z = *zi;
  }
  std::vector<double> y = x;
  FilterInPlace(bn, an, &z, &y);
  if (zf != nullptr) *zf = std::move(z);
  return y;
}

std::vector<double> FilterSteadyStateState(const std::vector<double>& b,
                                           const std::vector<double>& a) {
  std::vector<double> bn, an;
  Normalise(b, a, &bn, &an);
  const int n = static_cast<int>(bn.size()) - 1;
  if (n == 0) return {};
  // I - companion(a)^T: companion^T has -a[1:] in its first column and ones above the diagonal.
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd rhs(n);
  for (int i = 0; i < n; ++i) {
    m(i, 0) += an[i + 1];
    if (i + 1 < n) m(i, i + 1) -= 1.0;
    rhs(i) = bn[i + 1] - an[i + 1] * bn[0];
  }
  const Eigen::VectorXd zi = m.partialPivLu().solve(rhs);
  return std::vector<double>(zi.data(), zi.data() + n);
}

std::vector<double> FiltFilt(const std::vector<double>& b, const std::vector<double>& a,
                             const std::vector<double>& x) {
  std::vector<double> bn, an;
  Normalise(b, a, &bn, &an);
  const std::size_t nfact = 3 * (bn.size() - 1);
  const std::size_t n = x.size();
  if (n <= nfact) {
    throw std::invalid_argument(
        "FiltFilt: x has " + std::to_string(n) +
        " samples; expected more than 3 * (filter length - 1) = " + std::to_string(nfact));
  }
  if (nfact == 0) {  // A pure gain: both passes multiply by b0.
    std::vector<double> y = x;
    for (double& v : y) v *= bn[0] * bn[0];
    return y;
  }
  // Odd reflection of nfact samples at each end.
  std::vector<double> ext;
  ext.reserve(n + 2 * nfact);
  for (std::size_t i = nfact; i >= 1; --i) ext.push_back(2.0 * x[0] - x[i]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= nfact; ++i) ext.push_back(2.0 * x[n - 1] - x[n - 1 - i]);

  const std::vector<double> zi = FilterSteadyStateState(bn, an);
  std::vector<double> z(zi.size());
  for (std::size_t i = 0; i < zi.size(); ++i) z[i] = zi[i] * ext.front();
  FilterInPlace(bn, an, &z, &ext);
  std::reverse(ext.begin(), ext.end());
  for (std::size_t i = 0; i < zi.size(); ++i) z[i] = zi[i] * ext.front();
  FilterInPlace(bn, an, &z, &ext);
  std::reverse(ext.begin(), ext.end());
  return std::vector<double>(ext.begin() + static_cast<std::ptrdiff_t>(nfact),
                             ext.begin() + static_cast<std::ptrdiff_t>(nfact + n));
}

std::vector<double> Gradient(const std::vector<double>& x, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("Gradient: dt = " + Str(dt) + "; expected finite and > 0");
  }
  const std::size_t n = x.size();
  std::vector<double> g(n, 0.0);
  if (n < 2) return g;
  g[0] = (x[1] - x[0]) / dt;
  for (std::size_t k = 1; k + 1 < n; ++k) g[k] = (x[k + 1] - x[k - 1]) / (2.0 * dt);
  g[n - 1] = (x[n - 1] - x[n - 2]) / dt;
  return g;
}

std::vector<double> Decimate(const std::vector<double>& x, int r) {
  if (r < 1) {
    throw std::invalid_argument("Decimate: r = " + std::to_string(r) + "; expected >= 1");
  }
  if (r == 1) return x;
  const double cutoff = 0.8 / r;
  int order = 8;
  TransferFunction tf = Cheby1LowPass(order, 0.05, cutoff);
  // MATLAB lowers the order while the design is numerically broken at this cut-off.
  auto broken = [&](const TransferFunction& f) {
    const bool all_zero = std::all_of(f.b.begin(), f.b.end(), [](double v) { return v == 0.0; });
    const double db = MagnitudeDb(f, cutoff);
    return all_zero || !std::isfinite(db) || std::abs(db + 0.05) > 1e-6;
  };
  while (order > 1 && broken(tf)) tf = Cheby1LowPass(--order, 0.05, cutoff);

  const std::vector<double> y = FiltFilt(tf.b, tf.a, x);
  const std::size_t n = x.size();
  const std::size_t rr = static_cast<std::size_t>(r);
  const std::size_t nout = (n + rr - 1) / rr;
  const std::size_t first = rr - (rr * nout - n) - 1;  // MATLAB's nbeg - 1 (0-based)
  std::vector<double> out;
  out.reserve(nout);
  for (std::size_t k = first; k < n; k += rr) out.push_back(y[k]);
  return out;
}

}  // namespace adaptune
