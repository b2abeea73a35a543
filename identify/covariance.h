// A parameter covariance that stays honest when the residuals are coloured (filtered, decimated,
// model error): the heteroscedasticity-and-autocorrelation-consistent (HAC) sandwich of Newey and
// West with the Bartlett kernel and Andrews' (1991) AR(1) plug-in bandwidth, and the 95 %
// confidence interval of an estimate.
//
// For least squares theta = (A^T A)^-1 A^T b with residual e, the estimate's error is
// (A^T A)^-1 sum_t h_t with the scores h_t = a_t e_t (a_t the row(s) of A at sample t). The
// classical covariance s^2 (A^T A)^-1 assumes the e_t white; the HAC covariance is
//   (A^T A)^-1 Omega (A^T A)^-1,  Omega = Gamma_0 + sum_{l >= 1} k(l / S) (Gamma_l + Gamma_l^T),
// Gamma_l = sum_t h_t h_{t-l}^T within each independent segment (run), k(x) = 1 - |x| for
// |x| < 1 (Bartlett, which keeps Omega positive semi-definite), times N / (N - p).
#ifndef ADAPTUNE_IDENTIFY_COVARIANCE_H_
#define ADAPTUNE_IDENTIFY_COVARIANCE_H_

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace adaptune {

// Which covariance a fit reports as `sigma`; both are always computed.
enum class SigmaCovariance {
  kClassical,  // s^2 (J^T J)^-1: assumes white residuals (the EMPS benchmark script's figure)
  kHac,        // the Newey-West HAC sandwich below: honest under coloured ones (default)
};

struct HacOptions {
  // Bartlett bandwidth S [samples]: lags l < S enter with weight 1 - l / S. NaN (default) =
  // Andrews' AR(1) plug-in AndrewsBandwidth(). 0 or 1 gives the heteroscedasticity-only (White)
  // estimate.
  double bandwidth = std::numeric_limits<double>::quiet_NaN();
  // Multiply by N / (N - parameters) (the HAC counterpart of the N - p of s^2); default true.
  bool small_sample_correction = true;

  bool IsValid(std::string* why) const;
};

// Rows of a score series that form one independent segment: [begin, end).
struct Segment {
  Eigen::Index begin = 0;
  Eigen::Index end = 0;
};

// Andrews' (1991) automatic Bartlett bandwidth S = 1.1447 (alpha N)^(1/3) from AR(1) fits
// h_{t,a} = rho_a h_{t-1,a} + u_t of every score column a (each scaled to unit variance first, so
// that the columns' units do not weigh them), alpha = sum 4 rho^2 sigma^4 / ((1 - rho)^6
// (1 + rho)^2) / sum sigma^4 / (1 - rho)^4, rho clipped to [-0.97, 0.97], S at most the
// shortest segment's length - 1. N = all rows of the segments.
double AndrewsBandwidth(const Eigen::MatrixXd& scores, const std::vector<Segment>& segments);

// The long-run covariance Omega of the scores (rows = samples, columns = parameters) summed over
// the segments, with bandwidth S (no small-sample factor). Throws std::invalid_argument for a
// segment outside the rows.
Eigen::MatrixXd LongRunCovariance(const Eigen::MatrixXd& scores,
                                  const std::vector<Segment>& segments, double bandwidth);

struct HacCovariance {
  Eigen::MatrixXd covariance;  // bread Omega bread (times N / (N - p) when asked)
  double bandwidth = 0.0;      // S used [samples]
};

// bread Omega bread with Omega from the scores and the bandwidth of `options`. `bread` is
// (A^T A)^-1 (p x p, p = scores.cols()). Throws std::invalid_argument for invalid options or
// mismatched sizes.
HacCovariance HacSandwich(const Eigen::MatrixXd& bread, const Eigen::MatrixXd& scores,
                          const std::vector<Segment>& segments, const HacOptions& options);

// Half-width of the two-sided `level` confidence interval of a normal estimate with standard
// deviation sigma: NormalQuantile((1 + level) / 2) sigma (1.959964 sigma at 95 %).
double ConfidenceHalfWidth(double sigma, double level = 0.95);

}  // namespace adaptune

#endif  // ADAPTUNE_IDENTIFY_COVARIANCE_H_
