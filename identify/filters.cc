#include "identify/filters.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdio>
#include <cstring>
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

// Rows per block of the multi-signal filters: the block buffer (rows x columns doubles) stays in
// the L1 cache, and the kept forward states are 1/kBlockRows of the padded record.
constexpr std::size_t kBlockRows = 256;
// Signals whose recursions run interleaved in one kernel call.
constexpr int kMaxGroup = 8;

// Vectors of 2 or 4 doubles, operated on lane by lane (SSE2, or AVX2 in the functions compiled
// for it): IEEE operations per lane, so the same results as the scalar code. Neither instruction
// set has fused multiply-adds, so nothing can be contracted.
using Double2 = double __attribute__((vector_size(16)));
using Double4 = double __attribute__((vector_size(32)));
template <int kL>
struct DoubleVec;
template <>
struct DoubleVec<2> {
  using type = Double2;
};
template <>
struct DoubleVec<4> {
  using type = Double4;
};

// FilterInPlace's recursion for kW interleaved signals over `rows` rows of a row-major buffer:
// p points at the first row's first signal of the group, successive rows are `stride` doubles
// apart (negative to run backward). z is the group's state, z[j * kW + w] = state j of signal w.
// The filter order kN is fixed at compile time so that the state lives in registers: kL signals
// per vector, then a pair (when kL == 4) and a single signal for the rest. Same operations in the
// same order as FilterInPlace.
template <int kN, int kW, int kL>
[[gnu::always_inline]] inline void Df2tFixed(const double* b, const double* a, double* z, double* p,
                                             std::size_t rows, std::ptrdiff_t stride) {
  using Vec = typename DoubleVec<kL>::type;
  constexpr int kV = kW / kL;                          // full vectors
  constexpr int kP = kL == 4 && kW % kL >= 2 ? 1 : 0;  // a pair after them
  constexpr int kS = kW % 2;                           // a single signal last
  constexpr int kPo = kV * kL, kSo = kPo + 2 * kP;     // their offsets in a row
  constexpr int kVs = kV > 0 ? kV : 1;                 // array extent
  static_assert(kSo + kS == kW);
  Vec bv[kN + 1], av[kN + 1], s[kN][kVs];
  Double2 bp[kN + 1], ap[kN + 1], sp[kN];
  double sd[kN];
  for (int j = 0; j <= kN; ++j) {
    for (int l = 0; l < kL; ++l) {
      bv[j][l] = b[j];
      av[j][l] = a[j];
    }
    bp[j] = Double2{b[j], b[j]};
    ap[j] = Double2{a[j], a[j]};
  }
  for (int j = 0; j < kN; ++j) {
    for (int v = 0; v < kV; ++v) std::memcpy(&s[j][v], z + j * kW + kL * v, sizeof(Vec));
    if constexpr (kP) std::memcpy(&sp[j], z + j * kW + kPo, sizeof(Double2));
    if constexpr (kS) sd[j] = z[j * kW + kSo];
  }
  for (std::size_t r = 0; r < rows; ++r, p += stride) {
    Vec x[kVs], y[kVs];
    Double2 xp, yp;
    double xd = 0.0, yd = 0.0;
    for (int v = 0; v < kV; ++v) {
      std::memcpy(&x[v], p + kL * v, sizeof(Vec));
      y[v] = s[0][v] + bv[0] * x[v];
    }
    if constexpr (kP) {
      std::memcpy(&xp, p + kPo, sizeof(Double2));
      yp = sp[0] + bp[0] * xp;
    }
    if constexpr (kS) {
      xd = p[kSo];
      yd = sd[0] + b[0] * xd;
    }
    for (int j = 0; j + 1 < kN; ++j) {
      for (int v = 0; v < kV; ++v) s[j][v] = s[j + 1][v] + bv[j + 1] * x[v] - av[j + 1] * y[v];
      if constexpr (kP) sp[j] = sp[j + 1] + bp[j + 1] * xp - ap[j + 1] * yp;
      if constexpr (kS) sd[j] = sd[j + 1] + b[j + 1] * xd - a[j + 1] * yd;
    }
    for (int v = 0; v < kV; ++v) {
      s[kN - 1][v] = bv[kN] * x[v] - av[kN] * y[v];
      std::memcpy(p + kL * v, &y[v], sizeof(Vec));
    }
    if constexpr (kP) {
      sp[kN - 1] = bp[kN] * xp - ap[kN] * yp;
      std::memcpy(p + kPo, &yp, sizeof(Double2));
    }
    if constexpr (kS) {
      sd[kN - 1] = b[kN] * xd - a[kN] * yd;
      p[kSo] = yd;
    }
  }
  for (int j = 0; j < kN; ++j) {
    for (int v = 0; v < kV; ++v) std::memcpy(z + j * kW + kL * v, &s[j][v], sizeof(Vec));
    if constexpr (kP) std::memcpy(z + j * kW + kPo, &sp[j], sizeof(Double2));
    if constexpr (kS) z[j * kW + kSo] = sd[j];
  }
}

// The same for any order (state in memory).
template <int kW>
void Df2tAnyOrder(const double* b, const double* a, int order, double* z, double* p,
                  std::size_t rows, std::ptrdiff_t stride) {
  const int n = order;
  for (std::size_t r = 0; r < rows; ++r, p += stride) {
    double x[kW], y[kW];
    for (int w = 0; w < kW; ++w) {
      x[w] = p[w];
      y[w] = z[w] + b[0] * x[w];
    }
    for (int j = 0; j + 1 < n; ++j)
      for (int w = 0; w < kW; ++w)
        z[j * kW + w] = z[(j + 1) * kW + w] + b[j + 1] * x[w] - a[j + 1] * y[w];
    for (int w = 0; w < kW; ++w) {
      z[(n - 1) * kW + w] = b[n] * x[w] - a[n] * y[w];
      p[w] = y[w];
    }
  }
}

template <int kN, int kW>
void Df2tSse2(const double* b, const double* a, int, double* z, double* p, std::size_t rows,
              std::ptrdiff_t stride) {
  Df2tFixed<kN, kW, 2>(b, a, z, p, rows, stride);
}

#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define ADAPTUNE_FILTERS_AVX2 1
template <int kN, int kW>
__attribute__((target("avx2"))) void Df2tAvx2(const double* b, const double* a, int, double* z,
                                              double* p, std::size_t rows, std::ptrdiff_t stride) {
  Df2tFixed<kN, kW, 4>(b, a, z, p, rows, stride);
}
#endif

using Df2tFn = void (*)(const double*, const double*, int, double*, double*, std::size_t,
                        std::ptrdiff_t);

// Kernels for groups of 1..kMaxGroup signals: kIsa 0 = any order, 1 = SSE2, 2 = AVX2.
template <int kIsa, int kN, std::size_t... kWs>
constexpr std::array<Df2tFn, sizeof...(kWs)> Df2tTable(std::index_sequence<kWs...>) {
  if constexpr (kIsa == 0) {
    return {&Df2tAnyOrder<static_cast<int>(kWs + 1)>...};
  } else if constexpr (kIsa == 1) {
    return {&Df2tSse2<kN, static_cast<int>(kWs + 1)>...};
  } else {
#ifdef ADAPTUNE_FILTERS_AVX2
    return {&Df2tAvx2<kN, static_cast<int>(kWs + 1)>...};
#else
    return {&Df2tSse2<kN, static_cast<int>(kWs + 1)>...};
#endif
  }
}

bool HaveAvx2() {
#ifdef ADAPTUNE_FILTERS_AVX2
  static const bool have = __builtin_cpu_supports("avx2");
  return have;
#else
  return false;
#endif
}

std::atomic<FilterKernels> forced_kernels{FilterKernels::kBest};

// The kernel for `order` and a group of w (1..kMaxGroup) signals.
Df2tFn Df2tKernel(int order, int w) {
  constexpr auto kSeq = std::make_index_sequence<kMaxGroup>();
  static constexpr auto any = Df2tTable<0, 0>(kSeq);
  static constexpr auto sse4 = Df2tTable<1, 4>(kSeq), sse8 = Df2tTable<1, 8>(kSeq);
  static constexpr auto avx4 = Df2tTable<2, 4>(kSeq), avx8 = Df2tTable<2, 8>(kSeq);
  const std::size_t i = static_cast<std::size_t>(w - 1);
  const FilterKernels kernels = forced_kernels.load(std::memory_order_relaxed);
  if (kernels == FilterKernels::kGeneric) return any[i];
  const bool avx2 = kernels == FilterKernels::kBest && HaveAvx2();
  if (order == 4) return avx2 ? avx4[i] : sse4[i];
  if (order == 8) return avx2 ? avx8[i] : sse8[i];
  return any[i];
}

}  // namespace

void SetFilterKernels(FilterKernels kernels) {
  forced_kernels.store(kernels, std::memory_order_relaxed);
}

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

TransferFunction DecimationFilter(int r) {
  if (r < 2) {
    throw std::invalid_argument("DecimationFilter: r = " + std::to_string(r) + "; expected >= 2");
  }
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
  return tf;
}

std::size_t DecimationFirst(std::size_t n, int r) {
  const std::size_t rr = static_cast<std::size_t>(r);
  const std::size_t nout = (n + rr - 1) / rr;
  return rr - (rr * nout - n) - 1;  // MATLAB's nbeg - 1 (0-based)
}

std::vector<double> Decimate(const std::vector<double>& x, int r) {
  if (r < 1) {
    throw std::invalid_argument("Decimate: r = " + std::to_string(r) + "; expected >= 1");
  }
  if (r == 1) return x;
  const TransferFunction tf = DecimationFilter(r);
  const std::vector<double> y = FiltFilt(tf.b, tf.a, x);
  const std::size_t n = x.size();
  const std::size_t rr = static_cast<std::size_t>(r);
  std::vector<double> out;
  out.reserve((n + rr - 1) / rr);
  for (std::size_t k = DecimationFirst(n, r); k < n; k += rr) out.push_back(y[k]);
  return out;
}

void FiltFiltPick(const std::vector<double>& b, const std::vector<double>& a, std::size_t n,
                  int columns, const RowBlockSource& source, std::size_t first, std::size_t step,
                  double* const* out) {
  std::vector<double> bn, an;
  Normalise(b, a, &bn, &an);
  if (columns < 1) {
    throw std::invalid_argument("FiltFiltPick: columns = " + std::to_string(columns) +
                                "; expected >= 1");
  }
  if (step < 1) throw std::invalid_argument("FiltFiltPick: step = 0; expected >= 1");
  const int order = static_cast<int>(bn.size()) - 1;
  const std::size_t nfact = 3 * static_cast<std::size_t>(order);
  if (n <= nfact) {
    throw std::invalid_argument(
        "FiltFiltPick: " + std::to_string(n) +
        " samples; expected more than 3 * (filter length - 1) = " + std::to_string(nfact));
  }
  if (first >= n) return;
  const std::size_t cols = static_cast<std::size_t>(columns);
  const std::ptrdiff_t stride = columns;
  std::vector<double> buf(kBlockRows * cols);
  // Copies the kept samples among buf's rows, which are rows [s, e) of a record in which sample k
  // of the signals is row k + offset, to out.
  auto keep = [&](std::size_t s, std::size_t e, std::size_t offset) {
    std::size_t k = std::max(s, offset + first) - offset;
    if (const std::size_t rem = (k - first) % step; rem != 0) k += step - rem;
    for (; k + offset < e && k < n; k += step) {
      const double* row = buf.data() + (k + offset - s) * cols;
      const std::size_t t = (k - first) / step;
      for (std::size_t c = 0; c < cols; ++c) out[c][t] = row[c];
    }
  };
  if (nfact == 0) {  // A pure gain: both passes multiply by b0, as FiltFilt.
    const double g = bn[0] * bn[0];
    for (std::size_t s = 0; s < n; s += kBlockRows) {
      const std::size_t e = std::min(n, s + kBlockRows);
      source(s, e, buf.data());
      for (std::size_t i = 0; i < (e - s) * cols; ++i) buf[i] *= g;
      keep(s, e, 0);
    }
    return;
  }

  // Rows 0..nfact and n-1-nfact..n-1 of the signals, for the odd reflections at the ends.
  std::vector<double> head((nfact + 1) * cols), tail((nfact + 1) * cols);
  source(0, nfact + 1, head.data());
  source(n - 1 - nfact, n, tail.data());
  const std::size_t len = n + 2 * nfact;  // padded record, as FiltFilt's ext
  auto fill = [&](std::size_t s, std::size_t e) {
    double* d = buf.data();
    std::size_t i = s;
    for (; i < e && i < nfact; ++i, d += cols)
      for (std::size_t c = 0; c < cols; ++c) d[c] = 2.0 * head[c] - head[(nfact - i) * cols + c];
    if (i < e && i < nfact + n) {
      const std::size_t hi = std::min(e, nfact + n);
      source(i - nfact, hi - nfact, d);
      d += (hi - i) * cols;
      i = hi;
    }
    for (; i < e; ++i, d += cols) {
      const std::size_t j = i - (nfact + n) + 1;
      for (std::size_t c = 0; c < cols; ++c)
        d[c] = 2.0 * tail[nfact * cols + c] - tail[(nfact - j) * cols + c];
    }
  };
  // Signals in groups of up to kMaxGroup, each with its own kernel and state block.
  struct Group {
    std::size_t c0;
    int w;
    Df2tFn f;
  };
  std::vector<Group> groups;
  for (std::size_t c0 = 0; c0 < cols; c0 += kMaxGroup) {
    const int w = static_cast<int>(std::min<std::size_t>(kMaxGroup, cols - c0));
    groups.push_back({c0, w, Df2tKernel(order, w)});
  }
  const std::size_t nz = static_cast<std::size_t>(order) * cols;  // state of all signals
  // State j of signal c0 + v of the group starting at signal c0 (of width w) is at
  // z[c0 * order + j * w + v].
  auto run = [&](double* z, std::size_t rows, bool backward) {
    for (const Group& g : groups) {
      double* p = buf.data() + g.c0 + (backward ? (rows - 1) * cols : 0);
      g.f(bn.data(), an.data(), order, z + g.c0 * static_cast<std::size_t>(order), p, rows,
          backward ? -stride : stride);
    }
  };
  const std::vector<double> zi = FilterSteadyStateState(bn, an);
  auto init = [&](double* z, const double* x0) {  // z = zi * x0, signal by signal
    for (const Group& g : groups)
      for (int j = 0; j < order; ++j)
        for (int w = 0; w < g.w; ++w)
          z[g.c0 * static_cast<std::size_t>(order) + static_cast<std::size_t>(j * g.w + w)] =
              zi[static_cast<std::size_t>(j)] * x0[g.c0 + static_cast<std::size_t>(w)];
  };

  // Forward pass. When every sample is kept, the forward outputs wait in `out` (and those of the
  // padding after the record in `after`) for the backward pass; otherwise the state at the start
  // of every block is kept, and the backward pass recomputes the forward outputs from it.
  const bool all = first == 0 && step == 1;
  const std::size_t blocks = (len + kBlockRows - 1) / kBlockRows;
  std::vector<double> saved(all ? 0 : blocks * nz), after(all ? nfact * cols : 0), z(nz), x0(cols);
  auto stash = [&](std::size_t s, std::size_t e, bool load) {  // buf <-> out, after
    for (std::size_t i = s; i < e; ++i) {
      double* row = buf.data() + (i - s) * cols;
      for (std::size_t c = 0; c < cols; ++c) {
        double* v = i < nfact       ? nullptr
                    : i < nfact + n ? out[c] + (i - nfact)
                                    : after.data() + (i - nfact - n) * cols + c;
        if (!load) {
          if (v != nullptr) *v = row[c];
        } else {
          // Rows of the padding before the record only feed outputs that are not kept.
          row[c] = v != nullptr ? *v : 0.0;
        }
      }
    }
  };
  fill(0, 1);
  std::copy(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(cols), x0.begin());
  init(z.data(), x0.data());
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t s = blk * kBlockRows, e = std::min(len, s + kBlockRows);
    if (!all) std::copy(z.begin(), z.end(), saved.begin() + static_cast<std::ptrdiff_t>(blk * nz));
    fill(s, e);
    run(z.data(), e - s, false);
    if (all && blk + 1 < blocks) stash(s, e, false);
  }
  // Backward pass from the last forward output, block by block from the end; buf still holds the
  // last block's forward outputs. Blocks before the first kept sample are not needed.
  std::vector<double> zb(nz);
  const std::size_t last_rows = len - (blocks - 1) * kBlockRows;
  std::copy(buf.begin() + static_cast<std::ptrdiff_t>((last_rows - 1) * cols),
            buf.begin() + static_cast<std::ptrdiff_t>(last_rows * cols), x0.begin());
  init(zb.data(), x0.data());
  for (std::size_t blk = blocks; blk-- > 0;) {
    const std::size_t s = blk * kBlockRows, e = std::min(len, s + kBlockRows);
    if (e <= nfact + first) break;
    if (blk + 1 < blocks) {
      if (all) {
        stash(s, e, true);
      } else {
        std::copy(saved.begin() + static_cast<std::ptrdiff_t>(blk * nz),
                  saved.begin() + static_cast<std::ptrdiff_t>((blk + 1) * nz), z.begin());
        fill(s, e);
        run(z.data(), e - s, false);
      }
    }
    run(zb.data(), e - s, true);
    keep(s, e, nfact);
  }
}

Eigen::MatrixXd FiltFiltColumns(const std::vector<double>& b, const std::vector<double>& a,
                                const Eigen::MatrixXd& x) {
  const std::size_t n = static_cast<std::size_t>(x.rows());
  const int cols = static_cast<int>(x.cols());
  Eigen::MatrixXd y(x.rows(), x.cols());
  if (cols == 0) return y;
  std::vector<double*> out(static_cast<std::size_t>(cols));
  for (int c = 0; c < cols; ++c) out[static_cast<std::size_t>(c)] = y.col(c).data();
  FiltFiltPick(
      b, a, n, cols,
      [&](std::size_t s, std::size_t e, double* d) {
        for (std::size_t k = s; k < e; ++k)
          for (int c = 0; c < cols; ++c) *d++ = x(static_cast<Eigen::Index>(k), c);
      },
      0, 1, out.data());
  return y;
}

Eigen::MatrixXd DecimateColumns(const Eigen::MatrixXd& x, int r) {
  if (r < 1) {
    throw std::invalid_argument("DecimateColumns: r = " + std::to_string(r) + "; expected >= 1");
  }
  if (r == 1) return x;
  const std::size_t n = static_cast<std::size_t>(x.rows());
  const std::size_t rr = static_cast<std::size_t>(r);
  const int cols = static_cast<int>(x.cols());
  Eigen::MatrixXd y(static_cast<Eigen::Index>((n + rr - 1) / rr), x.cols());
  if (cols == 0) return y;
  const TransferFunction tf = DecimationFilter(r);
  std::vector<double*> out(static_cast<std::size_t>(cols));
  for (int c = 0; c < cols; ++c) out[static_cast<std::size_t>(c)] = y.col(c).data();
  FiltFiltPick(
      tf.b, tf.a, n, cols,
      [&](std::size_t s, std::size_t e, double* d) {
        for (std::size_t k = s; k < e; ++k)
          for (int c = 0; c < cols; ++c) *d++ = x(static_cast<Eigen::Index>(k), c);
      },
      DecimationFirst(n, r), rr, out.data());
  return y;
}

}  // namespace adaptune
