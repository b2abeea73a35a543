#include "identify/covariance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "data/logged_run.h"
#include "identify/distributions.h"

namespace adaptune {
namespace {

void CheckSegments(const Eigen::MatrixXd& scores, const std::vector<Segment>& segments) {
  for (const auto& s : segments)
    if (s.begin < 0 || s.end < s.begin || s.end > scores.rows())
      throw std::invalid_argument("HAC segment [" + std::to_string(s.begin) + ", " +
                                  std::to_string(s.end) + ") outside the " +
                                  std::to_string(scores.rows()) + " score rows");
}

}  // namespace

bool HacOptions::IsValid(std::string* why) const {
  std::string r;
  if (!std::isnan(bandwidth) && !(bandwidth >= 0.0 && std::isfinite(bandwidth)))
    r = "hac.bandwidth = " + FormatShortest(bandwidth) +
        "; expected >= 0 samples (or absent for the automatic bandwidth)";
  if (why != nullptr) *why = r;
  return r.empty();
}

double AndrewsBandwidth(const Eigen::MatrixXd& scores, const std::vector<Segment>& segments) {
  CheckSegments(scores, segments);
  Eigen::Index n = 0, shortest = -1;
  for (const auto& s : segments) {
    n += s.end - s.begin;
    if (shortest < 0 || s.end - s.begin < shortest) shortest = s.end - s.begin;
  }
  if (n < 3) return 0.0;
  double num = 0.0, den = 0.0;
  for (Eigen::Index a = 0; a < scores.cols(); ++a) {
    // Unit-variance column (over all segments), then the AR(1) fit within the segments.
    double ss = 0.0;
    for (const auto& s : segments)
      ss += scores.col(a).segment(s.begin, s.end - s.begin).squaredNorm();
    if (!(ss > 0.0)) continue;
    const double scale = 1.0 / std::sqrt(ss / static_cast<double>(n));
    double sxy = 0.0, sxx = 0.0;
    for (const auto& s : segments)
      for (Eigen::Index t = s.begin + 1; t < s.end; ++t) {
        sxy += scores(t, a) * scores(t - 1, a) * scale * scale;
        sxx += scores(t - 1, a) * scores(t - 1, a) * scale * scale;
      }
    if (!(sxx > 0.0)) continue;
    const double rho = std::clamp(sxy / sxx, -0.97, 0.97);
    double su = 0.0;
    Eigen::Index m = 0;
    for (const auto& s : segments)
      for (Eigen::Index t = s.begin + 1; t < s.end; ++t, ++m) {
        const double u = (scores(t, a) - rho * scores(t - 1, a)) * scale;
        su += u * u;
      }
    const double s2 = m > 0 ? su / static_cast<double>(m) : 0.0, s4 = s2 * s2;
    num += 4.0 * rho * rho * s4 / (std::pow(1.0 - rho, 6) * std::pow(1.0 + rho, 2));
    den += s4 / std::pow(1.0 - rho, 4);
  }
  if (!(den > 0.0)) return 0.0;
  const double S = 1.1447 * std::cbrt(num / den * static_cast<double>(n));
  return std::min(S, static_cast<double>(std::max<Eigen::Index>(shortest - 1, 0)));
}

Eigen::MatrixXd LongRunCovariance(const Eigen::MatrixXd& scores,
                                  const std::vector<Segment>& segments, double bandwidth) {
  CheckSegments(scores, segments);
  const Eigen::Index p = scores.cols();
  Eigen::MatrixXd omega = Eigen::MatrixXd::Zero(p, p);
  for (const auto& s : segments) {
    const Eigen::Index len = s.end - s.begin;
    const auto h = scores.middleRows(s.begin, len);
    omega.noalias() += h.transpose() * h;
    for (Eigen::Index l = 1; l < len && static_cast<double>(l) < bandwidth; ++l) {
      const double w = 1.0 - static_cast<double>(l) / bandwidth;
      const Eigen::MatrixXd g = h.bottomRows(len - l).transpose() * h.topRows(len - l);
      omega.noalias() += w * (g + g.transpose());
    }
  }
  return omega;
}

HacCovariance HacSandwich(const Eigen::MatrixXd& bread, const Eigen::MatrixXd& scores,
                          const std::vector<Segment>& segments, const HacOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  if (bread.rows() != scores.cols() || bread.cols() != scores.cols())
    throw std::invalid_argument("HacSandwich: bread " + std::to_string(bread.rows()) + " x " +
                                std::to_string(bread.cols()) + " for " +
                                std::to_string(scores.cols()) + " score columns");
  HacCovariance out;
  out.bandwidth =
      std::isnan(options.bandwidth) ? AndrewsBandwidth(scores, segments) : options.bandwidth;
  const Eigen::MatrixXd omega = LongRunCovariance(scores, segments, out.bandwidth);
  out.covariance = bread * omega * bread.transpose();
  Eigen::Index n = 0;
  for (const auto& s : segments) n += s.end - s.begin;
  const Eigen::Index p = scores.cols();
  if (options.small_sample_correction && n > p)
    out.covariance *= static_cast<double>(n) / static_cast<double>(n - p);
  return out;
}

double ConfidenceHalfWidth(double sigma, double level) {
  return NormalQuantile(0.5 * (1.0 + level)) * sigma;
}

}  // namespace adaptune
