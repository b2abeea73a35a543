// Digital filters and signal preprocessing for identification, following MATLAB's conventions
// exactly (butter, cheby1, filter, filtfilt, gradient, decimate), so that results can be compared
// number for number with MATLAB/Octave/scipy scripts (e.g. the EMPS IDIM-LS recipe).
//
// Conventions shared by every function here:
// - Transfer functions are b(z)/a(z) in powers of z^-1: b = {b0, b1, ...}, a = {a0, a1, ...},
//   H(z) = (b0 + b1 z^-1 + ...) / (a0 + a1 z^-1 + ...). a0 must be non-zero; coefficients are
//   normalised by a0 where used.
// - Normalised frequencies are in units of the Nyquist frequency (MATLAB's Wn): 1 = fs/2.
// - Bad caller input (empty vectors, a0 == 0, out-of-range orders/cut-offs, signals too short)
//   throws std::invalid_argument naming the argument, its value and the rule.
#ifndef ADAPTUNE_IDENTIFY_FILTERS_H_
#define ADAPTUNE_IDENTIFY_FILTERS_H_

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <vector>

namespace adaptune {

// Numerator b and denominator a of a digital IIR filter (both of length order + 1 from the
// designers below; a[0] == 1).
struct TransferFunction {
  std::vector<double> b;
  std::vector<double> a;
};

// Digital Butterworth low-pass of order `order` (1..20) with normalised cut-off `wn` in (0, 1)
// (-3 dB at wn * fs/2), like MATLAB `[b, a] = butter(order, wn)`: analog prototype poles,
// prewarped cut-off 4 tan(pi wn / 2) (fs = 2), bilinear transform of the zeros/poles/gain, then
// expansion to polynomials (zeros at z = -1; DC gain 1).
TransferFunction ButterLowPass(int order, double wn);

// Digital Chebyshev type I low-pass of order `order` (1..20), pass-band ripple `ripple_db` > 0
// (peak to peak, dB) and normalised pass-band edge `wn` in (0, 1) (the gain is -ripple_db dB at
// wn), like MATLAB `[b, a] = cheby1(order, ripple_db, wn)`. Same bilinear/prewarping construction
// as ButterLowPass; for even orders the DC gain is -ripple_db dB, for odd orders 1.
TransferFunction Cheby1LowPass(int order, double ripple_db, double wn);

// y = filter(b, a, x) as MATLAB: direct form II transposed, zero initial state unless `zi` (the
// delay-line state, length max(|a|, |b|) - 1, in MATLAB's/scipy's `zi` convention) is given.
// If `zf` is non-null it receives the final state. Returns a vector of x.size() samples.
std::vector<double> Filter(const std::vector<double>& b, const std::vector<double>& a,
                           const std::vector<double>& x, const std::vector<double>* zi = nullptr,
                           std::vector<double>* zf = nullptr);

// Initial state of Filter() for a step input of height 1 in steady state (scipy `lfilter_zi`,
// the same system MATLAB's filtfilt solves): (I - A) zi = b[1:] - a[1:] b0 with A the transposed
// companion matrix of the a0-normalised denominator. Length max(|a|, |b|) - 1.
std::vector<double> FilterSteadyStateState(const std::vector<double>& b,
                                           const std::vector<double>& a);

// Zero-phase forward-backward filtering, y = filtfilt(b, a, x) as MATLAB (and scipy
// `filtfilt(b, a, x, padtype='odd', padlen=3*(nfilt-1))`): with nfilt = max(|a|, |b|) and
// nfact = 3 (nfilt - 1), x is extended at each end by the odd reflection of nfact samples
// (2 x[0] - x[nfact..1] before, 2 x[n-1] - x[n-2..n-1-nfact] after); filtered forward from the
// steady-state state FilterSteadyStateState() scaled by the first extended sample, reversed,
// filtered again from the state scaled by its first sample, reversed, and trimmed back to
// x.size() samples. Requires x.size() > nfact (throws std::invalid_argument otherwise).
std::vector<double> FiltFilt(const std::vector<double>& b, const std::vector<double>& a,
                             const std::vector<double>& x);

// Numerical derivative like MATLAB `gradient(x, dt)`: central differences
// (x[k+1] - x[k-1]) / (2 dt) inside, one-sided (x[1] - x[0]) / dt and (x[n-1] - x[n-2]) / dt at
// the ends; a single sample gives 0. dt is the sample spacing (> 0, in the unit of time).
std::vector<double> Gradient(const std::vector<double>& x, double dt);

// y = decimate(x, r) as MATLAB with its default IIR filter: a Chebyshev type I low-pass
// Cheby1LowPass(8, 0.05, 0.8 / r) (the order lowered, as MATLAB does, while the filter's
// magnitude at 0.8 / r is not -0.05 dB within 1e-6 dB), applied with FiltFilt, then keeping every
// r-th sample aligned to the END of the record: MATLAB's x(nbeg:r:end) (1-based) with
// nbeg = r - (r ceil(n / r) - n), so the last sample is always kept and ceil(n / r) samples remain.
// r >= 1 (r == 1 returns x unchanged); x.size() must exceed FiltFilt's padding (24 for order 8).
// Note scipy.signal.decimate differs (its own filter and start-aligned samples).
std::vector<double> Decimate(const std::vector<double>& x, int r);

// The low-pass Decimate(x, r) applies for r >= 2: Cheby1LowPass(8, 0.05, 0.8 / r), its order
// lowered as MATLAB does while the design is broken at 0.8 / r.
TransferFunction DecimationFilter(int r);

// Samples Decimate keeps of an n-sample record: ceil(n / r) of them, starting at 0-based index
// DecimationFirst(n, r) = r - (r ceil(n / r) - n) - 1 in steps of r (r >= 1, n >= 1).
std::size_t DecimationFirst(std::size_t n, int r);

// Multi-signal forms of FiltFilt and Decimate: several signals of the same length filtered in one
// pass, with the recursion interleaved over the signals. Every output equals the single-signal
// function's on that signal: the same padding, initial states and operations in the same order
// (so, bar a compiler contracting into fused multiply-adds, bit for bit). Memory: instead of the
// padded record of every signal, the forward pass keeps its filter state every few hundred
// samples and recomputes the forward output block by block for the backward pass, so only a
// block of rows, the states and the kept outputs are held (when every sample is kept, the output
// arrays hold the forward output until the backward pass overwrites it).

// Writes rows [begin, end) of `columns` signals into out, row-major:
// out[(k - begin) * columns + c] = sample k of signal c. Called several times per row, in any
// order, and at least once for every row in [0, n).
using RowBlockSource = std::function<void(std::size_t begin, std::size_t end, double* out)>;

// Zero-phase filtering of the `columns` signals of n samples given by `source`, keeping samples
// first, first + step, ... < n: for each kept sample k, (out[c])[(k - first) / step] =
// FiltFilt(b, a, signal c)[k]. out holds `columns` pointers to arrays of
// (n - 1 - first) / step + 1 values (none if first >= n). Requires columns >= 1, step >= 1 and
// n > 3 * (filter length - 1) (throws std::invalid_argument naming the value otherwise).
void FiltFiltPick(const std::vector<double>& b, const std::vector<double>& a, std::size_t n,
                  int columns, const RowBlockSource& source, std::size_t first, std::size_t step,
                  double* const* out);

// FiltFilt(b, a, x.col(c)) for every column c of x (rows = samples).
Eigen::MatrixXd FiltFiltColumns(const std::vector<double>& b, const std::vector<double>& a,
                                const Eigen::MatrixXd& x);

// Decimate(x.col(c), r) for every column c of x (rows = samples); ceil(rows / r) rows.
Eigen::MatrixXd DecimateColumns(const Eigen::MatrixXd& x, int r);

// The recursion kernels the multi-signal filters use: by default the best the CPU runs (AVX2,
// else SSE2) for orders 4 and 8 and a generic one for the other orders. The others can be forced
// so that tests cover every path on one machine. Process-wide; not for use while filtering.
enum class FilterKernels { kBest, kSse2, kGeneric };
void SetFilterKernels(FilterKernels kernels);

}  // namespace adaptune

#endif  // ADAPTUNE_IDENTIFY_FILTERS_H_
