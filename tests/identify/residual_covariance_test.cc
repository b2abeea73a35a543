// Tests of the residual statistics (identify/distributions.h, identify/residual_analysis.h,
// identify/covariance.h) against closed forms: normal quantiles and chi-square tails; white noise
// passing the whiteness and independence tests at the nominal rate and AR(1) noise failing; the
// HAC variance of a mean against the analytic long-run variance of AR(1) noise; the HAC sandwich
// covering where the classical one does not.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "identify/covariance.h"
#include "identify/distributions.h"
#include "identify/residual_analysis.h"
#include "tests/identify/identify_test_util.h"

namespace adaptune {
namespace {

using identify_testing::ExpectInvalid;

Eigen::VectorXd White(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = n01(rng);
  return x;
}

// x_t = rho x_{t-1} + u_t, u white with unit variance, started in its stationary distribution.
Eigen::VectorXd Ar1(int n, double rho, unsigned seed) {
  const Eigen::VectorXd u = White(n, seed);
  Eigen::VectorXd x(n);
  x(0) = u(0) / std::sqrt(1.0 - rho * rho);
  for (int i = 1; i < n; ++i) x(i) = rho * x(i - 1) + u(i);
  return x;
}

TEST(DistributionsTest, NormalQuantileMatchesKnownValues) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-13);
  EXPECT_NEAR(NormalQuantile(0.995), 2.5758293035489, 1e-12);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(NormalQuantile(1e-10), -6.361340902404056, 1e-10);
  // Round trip through Phi.
  for (double p : {0.001, 0.02, 0.3, 0.77, 0.9999})
    EXPECT_NEAR(0.5 * std::erfc(-NormalQuantile(p) / std::sqrt(2.0)), p, 1e-14 * std::max(p, 1e-3));
  ExpectInvalid([] { NormalQuantile(1.0); }, {"p = 1", "expected in (0, 1)"});
}

TEST(DistributionsTest, ChiSquareSurvivalMatchesClosedForms) {
  // dof 2: exp(-x/2); dof 1: erfc(sqrt(x/2)).
  for (double x : {0.1, 1.0, 3.0, 10.0, 40.0}) {
    EXPECT_NEAR(ChiSquareSurvival(x, 2.0), std::exp(-x / 2.0), 1e-14) << x;
    EXPECT_NEAR(ChiSquareSurvival(x, 1.0), std::erfc(std::sqrt(x / 2.0)), 1e-13) << x;
  }
  // The 99 % point of chi-square(25) is 44.3141 (tables).
  EXPECT_NEAR(ChiSquareSurvival(44.3141, 25.0), 0.01, 1e-5);
  EXPECT_EQ(ChiSquareSurvival(0.0, 3.0), 1.0);
  ExpectInvalid([] { ChiSquareSurvival(1.0, 0.0); }, {"dof = 0", "expected > 0"});
}

TEST(ResidualAnalysisTest, WhiteNoisePassesAtTheNominalRate) {
  // 400 independent white series: each test rejects with probability 1 - confidence = 1 %,
  // so about 4 rejections; binomial(400, 0.01) exceeds 12 with probability below 1e-4.
  ResidualAnalysisOptions o;
  int white_fail = 0, cross_fail = 0, outside = 0, lags = 0;
  for (unsigned seed = 1; seed <= 400; ++seed) {
    const Eigen::VectorXd e = White(1000, seed), u = White(1000, 1000 + seed);
    const CorrelationTest w = AutocorrelationTest(e, o);
    ASSERT_EQ(w.Lags(), 25);
    EXPECT_NEAR(w.band, 2.5758293035489 / std::sqrt(1000.0), 1e-12);
    white_fail += w.passes ? 0 : 1;
    outside += w.lags_outside;
    lags += w.Lags();
    cross_fail += CrossCorrelationTest(e, u, "u", o).passes ? 0 : 1;
  }
  EXPECT_LE(white_fail, 12);
  EXPECT_LE(cross_fail, 12);
  EXPECT_GE(white_fail + cross_fail, 1);  // the tests can reject at all
  // Each lag lies outside the 99 % band with probability about 1 %.
  EXPECT_NEAR(static_cast<double>(outside) / lags, 0.01, 0.004);
}

TEST(ResidualAnalysisTest, ColouredNoiseAndInputLeakageAreDetected) {
  ResidualAnalysisOptions o;
  const Eigen::VectorXd e = Ar1(2000, 0.5, 3);
  const CorrelationTest w = AutocorrelationTest(e, o);
  EXPECT_FALSE(w.passes);
  EXPECT_NEAR(w.values[0], 0.5, 0.06);  // r(1) = rho
  EXPECT_NEAR(w.values[1], 0.25, 0.07);
  EXPECT_GE(w.lags_outside, 2);
  // A residual that contains the input delayed by 3 samples: the cross-correlation peaks at
  // lag 3 (u leads e) and the test fails; the autocorrelation of a white e plus white u passes.
  const Eigen::VectorXd u = White(2000, 4), v = White(2000, 5);
  Eigen::VectorXd e2 = v;
  for (int t = 3; t < 2000; ++t) e2(t) += 0.3 * u(t - 3);
  Eigen::MatrixXd inputs(2000, 2);
  inputs << u, Eigen::VectorXd::Ones(2000);
  const ResidualAnalysis a = AnalyseResiduals(e2, inputs, {"u", "offset"}, o);
  ASSERT_EQ(a.independence.size(), 1u);  // the constant column is skipped
  const CorrelationTest& x = a.independence[0];
  EXPECT_EQ(x.first_lag, -25);
  int peak = 0;
  for (int k = 0; k < x.Lags(); ++k)
    if (std::abs(x.values[k]) > std::abs(x.values[peak])) peak = k;
  EXPECT_EQ(x.first_lag + peak, 3);
  EXPECT_NEAR(x.values[peak], 0.3 / std::sqrt(1.09), 0.05);
  EXPECT_FALSE(a.independent);
  EXPECT_EQ(a.worst_input, 0);
  EXPECT_TRUE(a.whiteness.passes || a.whiteness.p_value > 1e-4);
  ExpectInvalid([&] { AnalyseResiduals(e2, inputs, {"u"}, o); }, {"2 with 1 names"});
  ResidualAnalysisOptions bad;
  bad.max_lags = 0;
  ExpectInvalid([&] { AutocorrelationTest(e, bad); }, {"max_lags = 0", "expected >= 1"});
}

TEST(CovarianceTest, HacVarianceOfAMeanMatchesTheAr1LongRunVariance) {
  // The long-run variance of AR(1) with unit innovations is 1 / (1 - rho)^2, so
  // N Var(mean) -> 1 / (1 - rho)^2. The HAC estimate of N Var(mean) with h_t = x_t - mean,
  // averaged over seeds, must approach it (Bartlett with the plug-in bandwidth is biased
  // down by a few per cent at this N), while the classical (white) one, the variance 1/(1 - rho^2),
  // is 4 times too small at rho = 0.6.
  const double rho = 0.6, lrv = 1.0 / ((1.0 - rho) * (1.0 - rho));
  const int n = 20000;
  double hac_sum = 0.0, white_sum = 0.0, bw_sum = 0.0;
  const int seeds = 20;
  for (int s = 0; s < seeds; ++s) {
    const Eigen::VectorXd x = Ar1(n, rho, 100 + s);
    const Eigen::MatrixXd h = (x.array() - x.mean()).matrix();
    HacOptions o;
    o.small_sample_correction = false;
    const Eigen::MatrixXd bread = Eigen::MatrixXd::Constant(1, 1, 1.0 / n);
    const HacCovariance c = HacSandwich(bread, h, {{0, n}}, o);
    hac_sum += n * c.covariance(0, 0);
    white_sum += h.squaredNorm() / n;
    bw_sum += c.bandwidth;
  }
  EXPECT_NEAR(hac_sum / seeds, lrv, 0.08 * lrv);
  EXPECT_NEAR(white_sum / seeds, 1.0 / (1.0 - rho * rho), 0.03 / (1.0 - rho * rho));
  // Andrews' plug-in for an AR(1) score: 1.1447 (4 rho^2 / ((1 - rho)^2 (1 + rho)^2) N)^(1/3).
  const double bw =
      1.1447 * std::cbrt(4.0 * rho * rho / std::pow((1.0 - rho) * (1.0 + rho), 2) * n);
  EXPECT_NEAR(bw_sum / seeds, bw, 0.05 * bw);
}

TEST(CovarianceTest, LongRunCovarianceClosedFormsAndSegments) {
  // h = (1, 2, 3): Gamma_0 = 14, Gamma_1 = 1*2 + 2*3 = 8, Gamma_2 = 3. Bandwidth 2: weights
  // 1, 1/2 -> 14 + 2 * 0.5 * 8 = 22; bandwidth 3: 14 + 2 (2/3 * 8 + 1/3 * 3) = 26.667.
  Eigen::MatrixXd h(3, 1);
  h << 1, 2, 3;
  EXPECT_DOUBLE_EQ(LongRunCovariance(h, {{0, 3}}, 0.0)(0, 0), 14.0);
  EXPECT_DOUBLE_EQ(LongRunCovariance(h, {{0, 3}}, 2.0)(0, 0), 22.0);
  EXPECT_NEAR(LongRunCovariance(h, {{0, 3}}, 3.0)(0, 0), 14.0 + 2.0 * (16.0 / 3.0 + 1.0), 1e-12);
  // Two segments: no cross products between them.
  EXPECT_DOUBLE_EQ(LongRunCovariance(h, {{0, 1}, {1, 3}}, 3.0)(0, 0),
                   14.0 + 2.0 * (2.0 / 3.0) * 6.0);
  ExpectInvalid([&] { LongRunCovariance(h, {{0, 4}}, 1.0); }, {"[0, 4)", "3 score rows"});
  HacOptions bad;
  bad.bandwidth = -1.0;
  ExpectInvalid(
      [&] {
        HacSandwich(Eigen::MatrixXd::Identity(1, 1), h, {{0, 3}}, bad);
      },
      {"hac.bandwidth = -1"});
  EXPECT_NEAR(ConfidenceHalfWidth(2.0), 2.0 * 1.959963984540054, 1e-12);
}

TEST(CovarianceTest, HacSandwichCoversARegressionWithColouredNoiseWhereClassicalDoesNot) {
  // y = 2 + 0.5 s_t + e_t with a slowly varying regressor s and AR(1) noise (rho = 0.8): over
  // 200 seeds the classical 95 % interval of the slope covers the truth far less than 95 % and
  // the HAC interval close to 95 %.
  const int n = 2000, seeds = 200;
  int cover_classical = 0, cover_hac = 0;
  for (int s = 0; s < seeds; ++s) {
    const Eigen::VectorXd reg = Ar1(n, 0.9, 5000 + s), e = Ar1(n, 0.8, 9000 + s);
    Eigen::MatrixXd A(n, 2);
    A << Eigen::VectorXd::Ones(n), reg;
    const Eigen::VectorXd y = 2.0 + 0.5 * reg.array() + e.array();
    const Eigen::VectorXd theta = A.colPivHouseholderQr().solve(y);
    const Eigen::VectorXd res = y - A * theta;
    const Eigen::MatrixXd bread = (A.transpose() * A).inverse();
    const double s2 = res.squaredNorm() / (n - 2);
    const Eigen::MatrixXd scores = res.asDiagonal() * A;
    const HacCovariance c = HacSandwich(bread, scores, {{0, n}}, HacOptions{});
    const double err = std::abs(theta(1) - 0.5);
    cover_classical += err <= ConfidenceHalfWidth(std::sqrt(s2 * bread(1, 1))) ? 1 : 0;
    cover_hac += err <= ConfidenceHalfWidth(std::sqrt(c.covariance(1, 1))) ? 1 : 0;
  }
  EXPECT_LT(cover_classical, 0.75 * seeds);
  EXPECT_GT(cover_hac, 0.88 * seeds);
}

}  // namespace
}  // namespace adaptune
