// Tests of identify/filters.h against reference values written by
// scripts/gen_filter_reference.py (scipy, MATLAB conventions) and closed-form answers.
#include "identify/filters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace adaptune {
namespace {

constexpr double kCoefficientRelTol = 1e-12;
constexpr double kOutputAbsTol = 1e-10;
// Outputs of cheby1(8, 0.05, 0.08) in b/a form (MATLAB decimate(x, 10)'s filter) are far more
// ill-conditioned than 1e-10: in scipy itself, perturbing the coefficients by 1e-16 relative
// moves filtfilt outputs of this signal by 2e-8..8e-8, and its b/a and second-order-section
// results differ by 3.3e-8. Our coefficients agree with scipy's to 4.4e-16 relative and the
// outputs to ~1e-8, so those comparisons use this bound instead.
constexpr double kIllConditionedAbsTol = 1e-7;

// Records `name count values...` of tests/identify/reference/filters.txt.
const std::map<std::string, std::vector<double>>& Reference() {
  static const std::map<std::string, std::vector<double>> records = [] {
    std::map<std::string, std::vector<double>> out;
    const std::string path =
        std::string(ADAPTUNE_SOURCE_DIR) + "/tests/identify/reference/filters.txt";
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ss(line);
      std::string name;
      std::size_t count = 0;
      ss >> name >> count;
      std::vector<double> values(count);
      for (double& v : values) ss >> v;
      if (!ss) throw std::runtime_error("malformed record " + name + " in " + path);
      out[name] = std::move(values);
    }
    return out;
  }();
  return records;
}

const std::vector<double>& Ref(const std::string& name) {
  const auto it = Reference().find(name);
  if (it == Reference().end()) throw std::runtime_error("no reference record " + name);
  return it->second;
}

void ExpectCoefficientsNear(const std::vector<double>& expected, const std::vector<double>& actual,
                            const std::string& what) {
  ASSERT_EQ(expected.size(), actual.size()) << what;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(actual[i], expected[i], kCoefficientRelTol * std::abs(expected[i]))
        << what << "[" << i << "]";
  }
}

void ExpectOutputsNear(const std::vector<double>& expected, const std::vector<double>& actual,
                       const std::string& what, double tol = kOutputAbsTol) {
  ASSERT_EQ(expected.size(), actual.size()) << what;
  double max_err = 0.0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(actual[i], expected[i], tol) << what << "[" << i << "]";
    max_err = std::max(max_err, std::abs(actual[i] - expected[i]));
  }
  std::printf("%s: max abs error vs reference %.3g (tolerance %.0e)\n", what.c_str(), max_err, tol);
}

TEST(FiltersTest, ButterworthCoefficientsMatchReference) {
  const TransferFunction tf = ButterLowPass(4, 0.2);
  ExpectCoefficientsNear(Ref("butter_4_0.2_b"), tf.b, "butter(4,0.2).b");
  ExpectCoefficientsNear(Ref("butter_4_0.2_a"), tf.a, "butter(4,0.2).a");
  const TransferFunction odd = ButterLowPass(3, 0.45);
  ExpectCoefficientsNear(Ref("butter_3_0.45_b"), odd.b, "butter(3,0.45).b");
  ExpectCoefficientsNear(Ref("butter_3_0.45_a"), odd.a, "butter(3,0.45).a");
}

TEST(FiltersTest, Chebyshev1CoefficientsMatchReference) {
  const TransferFunction tf = Cheby1LowPass(8, 0.05, 0.08);
  ExpectCoefficientsNear(Ref("cheby1_8_0.05_0.08_b"), tf.b, "cheby1(8,0.05,0.08).b");
  ExpectCoefficientsNear(Ref("cheby1_8_0.05_0.08_a"), tf.a, "cheby1(8,0.05,0.08).a");
  double max_rel = 0.0;
  for (std::size_t i = 0; i < tf.a.size(); ++i) {
    max_rel = std::max(max_rel, std::abs(tf.a[i] / Ref("cheby1_8_0.05_0.08_a")[i] - 1.0));
    max_rel = std::max(max_rel, std::abs(tf.b[i] / Ref("cheby1_8_0.05_0.08_b")[i] - 1.0));
  }
  std::printf("cheby1(8, 0.05, 0.08): max relative coefficient difference vs scipy %.3g\n",
              max_rel);
  const TransferFunction odd = Cheby1LowPass(5, 0.5, 0.3);
  ExpectCoefficientsNear(Ref("cheby1_5_0.5_0.3_b"), odd.b, "cheby1(5,0.5,0.3).b");
  ExpectCoefficientsNear(Ref("cheby1_5_0.5_0.3_a"), odd.a, "cheby1(5,0.5,0.3).a");
}

TEST(FiltersTest, ButterworthHasUnitDcGain) {
  const TransferFunction tf = ButterLowPass(6, 0.37);
  double sb = 0.0, sa = 0.0;
  for (double v : tf.b) sb += v;
  for (double v : tf.a) sa += v;
  EXPECT_NEAR(sb / sa, 1.0, 1e-12);
}

TEST(FiltersTest, FilterMatchesReference) {
  const TransferFunction tf = ButterLowPass(4, 0.2);
  ExpectOutputsNear(Ref("filter_butter_4_0.2"), Filter(tf.b, tf.a, Ref("x")), "filter");
}

TEST(FiltersTest, FilterStateSplitsARecord) {
  const TransferFunction tf = Cheby1LowPass(5, 0.5, 0.3);
  const std::vector<double>& x = Ref("x");
  const std::vector<double> whole = Filter(tf.b, tf.a, x);
  std::vector<double> zf;
  const std::vector<double> first(x.begin(), x.begin() + 77);
  const std::vector<double> second(x.begin() + 77, x.end());
  std::vector<double> y = Filter(tf.b, tf.a, first, nullptr, &zf);
  const std::vector<double> y2 = Filter(tf.b, tf.a, second, &zf);
  y.insert(y.end(), y2.begin(), y2.end());
  ExpectOutputsNear(whole, y, "split");
}

TEST(FiltersTest, SteadyStateStateHoldsAConstant) {
  const TransferFunction tf = Cheby1LowPass(8, 0.05, 0.08);
  const std::vector<double> zi = FilterSteadyStateState(tf.b, tf.a);
  double dc = 0.0, sa = 0.0;
  for (double v : tf.b) dc += v;
  for (double v : tf.a) sa += v;
  dc /= sa;
  const std::vector<double> y = Filter(tf.b, tf.a, std::vector<double>(50, 1.0), &zi);
  // sum(b)/sum(a) cancels badly for this design (sum(a) ~ 1e-6 from terms ~ 50), so compare
  // loosely with it and tightly with constancy of the output.
  for (double v : y) EXPECT_NEAR(v, y[0], 1e-9);
  EXPECT_NEAR(y[0], dc, 1e-7);
}

TEST(FiltersTest, FiltFiltMatchesReference) {
  const TransferFunction butter = ButterLowPass(4, 0.2);
  ExpectOutputsNear(Ref("filtfilt_butter_4_0.2"), FiltFilt(butter.b, butter.a, Ref("x")),
                    "filtfilt butter");
  const TransferFunction cheby = Cheby1LowPass(8, 0.05, 0.08);
  ExpectOutputsNear(Ref("filtfilt_cheby1_8_0.05_0.08"), FiltFilt(cheby.b, cheby.a, Ref("x")),
                    "filtfilt cheby1", kIllConditionedAbsTol);
}

TEST(FiltersTest, FiltFiltWithReferenceCoefficientsMatchesReference) {
  ExpectOutputsNear(Ref("filtfilt_cheby1_8_0.05_0.08"),
                    FiltFilt(Ref("cheby1_8_0.05_0.08_b"), Ref("cheby1_8_0.05_0.08_a"), Ref("x")),
                    "filtfilt cheby1 (reference coefficients)", kIllConditionedAbsTol);
}

TEST(FiltersTest, FiltFiltRejectsShortSignals) {
  const TransferFunction tf = ButterLowPass(4, 0.2);
  EXPECT_THROW(FiltFilt(tf.b, tf.a, std::vector<double>(12, 1.0)), std::invalid_argument);
  EXPECT_NO_THROW(FiltFilt(tf.b, tf.a, std::vector<double>(13, 1.0)));
}

TEST(FiltersTest, GradientMatchesReference) {
  ExpectOutputsNear(Ref("gradient_dt_0.001"), Gradient(Ref("x"), 1e-3), "gradient");
}

TEST(FiltersTest, GradientOfQuadraticIsExactInsideAndOneSidedAtEnds) {
  // x = 3 t^2 - 2 t + 1, t = k dt: central differences are exact (6 t - 2) inside; the ends are
  // the forward/backward differences 6 t + 3 dt - 2 and 6 t - 3 dt - 2.
  const double dt = 0.1;
  const int n = 11;
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    x[k] = 3 * t * t - 2 * t + 1;
  }
  const std::vector<double> g = Gradient(x, dt);
  ASSERT_EQ(g.size(), x.size());
  for (int k = 1; k + 1 < n; ++k) EXPECT_NEAR(g[k], 6 * k * dt - 2, 1e-12) << k;
  EXPECT_NEAR(g[0], 3 * dt - 2, 1e-12);
  EXPECT_NEAR(g[n - 1], 6 * (n - 1) * dt - 3 * dt - 2, 1e-12);
  EXPECT_EQ(Gradient({5.0}, dt), std::vector<double>{0.0});
  EXPECT_THROW(Gradient(x, 0.0), std::invalid_argument);
}

TEST(FiltersTest, DecimateMatchesMatlabConvention) {
  const std::vector<double>& x = Ref("x");  // 203 samples: MATLAB keeps 3:10:203 (1-based)
  const std::vector<double> d10 = Decimate(x, 10);
  ExpectOutputsNear(Ref("decimate_10"), d10, "decimate 10", kIllConditionedAbsTol);
  ExpectOutputsNear(Ref("decimate_4"), Decimate(x, 4), "decimate 4");
  const std::vector<double> first200(x.begin(), x.begin() + 200);
  ExpectOutputsNear(Ref("decimate_10_first200"), Decimate(first200, 10), "decimate 10 n=200",
                    kIllConditionedAbsTol);
  // End alignment: the last output is the filtered last sample.
  const TransferFunction tf = Cheby1LowPass(8, 0.05, 0.08);
  EXPECT_NEAR(d10.back(), FiltFilt(tf.b, tf.a, x).back(), 1e-14);
  EXPECT_EQ(Decimate(x, 1), x);
}

TEST(FiltersTest, BadDesignInputThrows) {
  EXPECT_THROW(ButterLowPass(0, 0.2), std::invalid_argument);
  EXPECT_THROW(ButterLowPass(4, 1.0), std::invalid_argument);
  EXPECT_THROW(Cheby1LowPass(4, 0.0, 0.2), std::invalid_argument);
  EXPECT_THROW(Decimate(Ref("x"), 0), std::invalid_argument);
  EXPECT_THROW(Filter({1.0}, {0.0}, {1.0}), std::invalid_argument);
  try {
    ButterLowPass(4, -0.5);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wn = -0.5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adaptune
