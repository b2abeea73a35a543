// Tests of the multi-signal filters of identify/filters.h (FiltFiltPick, FiltFiltColumns,
// DecimateColumns) against the single-signal FiltFilt and Decimate on random data.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "identify/filters.h"

namespace adaptune {
namespace {

// The multi-signal path runs the same operations in the same order, so it agrees to rounding;
// in practice the outputs are identical.
constexpr double kRelTol = 1e-13;

Eigen::MatrixXd RandomSignals(std::size_t n, int cols, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Eigen::MatrixXd x(static_cast<Eigen::Index>(n), cols);
  for (int c = 0; c < cols; ++c) {
    // A random walk plus noise, offset and scaled per column, like positions and forces.
    double level = 10.0 * noise(gen);
    const double scale = std::pow(10.0, c % 5 - 2);
    for (Eigen::Index k = 0; k < x.rows(); ++k) {
      level += 0.1 * noise(gen);
      x(k, c) = scale * (level + noise(gen));
    }
  }
  return x;
}

std::vector<double> Column(const Eigen::MatrixXd& x, int c) {
  return std::vector<double>(x.col(c).data(), x.col(c).data() + x.rows());
}

// Expects every sample within kRelTol of the reference, relative to its magnitude (at least 1e-3
// of the column's largest).
void ExpectColumnNear(const std::vector<double>& expected, const Eigen::MatrixXd& actual, int c,
                      const std::string& what) {
  ASSERT_EQ(static_cast<Eigen::Index>(expected.size()), actual.rows()) << what;
  double scale = 0.0;
  for (double v : expected) scale = std::max(scale, std::abs(v));
  double worst = 0.0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const double ref = std::max(std::abs(expected[k]), 1e-3 * scale);
    const double err = std::abs(actual(static_cast<Eigen::Index>(k), c) - expected[k]) / ref;
    worst = std::max(worst, err);
    ASSERT_LE(err, kRelTol) << what << " column " << c << " sample " << k << ": "
                            << actual(static_cast<Eigen::Index>(k), c) << " vs " << expected[k];
  }
  EXPECT_LE(worst, kRelTol) << what << " column " << c;
}

TEST(FiltersColumnsTest, FiltFiltColumnsMatchesFiltFiltPerColumn) {
  // Lengths around the block size of the multi-signal pass and short ones just above the padding.
  const std::vector<std::size_t> lengths = {13, 25, 100, 255, 256, 257, 511, 512, 513, 1000, 5003};
  unsigned seed = 1;
  for (int order : {1, 2, 3, 4, 5, 8, 10}) {
    const TransferFunction butter = ButterLowPass(order, 0.2);
    const TransferFunction cheby = Cheby1LowPass(order, 0.05, 0.08);
    for (const TransferFunction* tf : {&butter, &cheby}) {
      for (std::size_t n : lengths) {
        if (n <= 3 * static_cast<std::size_t>(order)) continue;
        for (int cols : {1, 2, 3, 5, 8, 9, 13}) {
          const Eigen::MatrixXd x = RandomSignals(n, cols, seed++);
          const Eigen::MatrixXd y = FiltFiltColumns(tf->b, tf->a, x);
          for (int c = 0; c < cols; ++c) {
            ExpectColumnNear(FiltFilt(tf->b, tf->a, Column(x, c)), y, c,
                             std::string(tf == &butter ? "butter" : "cheby1") + " order " +
                                 std::to_string(order) + " n " + std::to_string(n));
          }
        }
      }
    }
  }
}

TEST(FiltersColumnsTest, DecimateColumnsMatchesDecimatePerColumn) {
  unsigned seed = 100;
  for (int r : {1, 2, 3, 7, 10, 13, 25}) {
    for (std::size_t n : {25, 26, 49, 100, 257, 1000, 2561, 24841}) {
      for (int cols : {1, 4, 5, 11}) {
        if (n > 5000 && cols > 5) continue;
        const Eigen::MatrixXd x = RandomSignals(n, cols, seed++);
        const Eigen::MatrixXd y = DecimateColumns(x, r);
        for (int c = 0; c < cols; ++c) {
          ExpectColumnNear(Decimate(Column(x, c), r), y, c,
                           "decimate r " + std::to_string(r) + " n " + std::to_string(n));
        }
      }
    }
  }
}

// Every kernel set (the CPU's best, SSE2, the generic one) gives the single-signal results.
TEST(FiltersColumnsTest, EveryKernelSetMatchesFiltFilt) {
  // The best kernels again however the test ends (a fatal failure returns early).
  struct Restore {
    ~Restore() { SetFilterKernels(FilterKernels::kBest); }
  } restore;
  unsigned seed = 500;
  for (FilterKernels kernels :
       {FilterKernels::kSse2, FilterKernels::kGeneric, FilterKernels::kBest}) {
    SetFilterKernels(kernels);
    for (int order : {4, 8}) {
      const TransferFunction tf = Cheby1LowPass(order, 0.05, 0.08);
      for (std::size_t n : {257, 2561}) {
        for (int cols : {1, 2, 3, 5, 8}) {
          const Eigen::MatrixXd x = RandomSignals(n, cols, seed++);
          const Eigen::MatrixXd y = FiltFiltColumns(tf.b, tf.a, x);
          const Eigen::MatrixXd d = DecimateColumns(x, 10);
          for (int c = 0; c < cols; ++c) {
            const std::string what = "kernels " + std::to_string(static_cast<int>(kernels)) +
                                     " order " + std::to_string(order);
            ExpectColumnNear(FiltFilt(tf.b, tf.a, Column(x, c)), y, c, what);
            ExpectColumnNear(Decimate(Column(x, c), 10), d, c, what + " decimate");
          }
        }
      }
    }
  }
}

TEST(FiltersColumnsTest, FiltFiltPickKeepsTheRequestedSamples) {
  const std::size_t n = 1500;
  const Eigen::MatrixXd x = RandomSignals(n, 3, 7);
  const TransferFunction tf = ButterLowPass(4, 0.3);
  const Eigen::MatrixXd full = FiltFiltColumns(tf.b, tf.a, x);
  for (std::size_t first : {0, 1, 5, 700, 1499}) {
    for (std::size_t step : {1, 2, 9, 300}) {
      const std::size_t count = (n - 1 - first) / step + 1;
      Eigen::MatrixXd picked(static_cast<Eigen::Index>(count), 3);
      std::vector<double*> out = {picked.col(0).data(), picked.col(1).data(), picked.col(2).data()};
      std::size_t calls = 0;
      FiltFiltPick(
          tf.b, tf.a, n, 3,
          [&](std::size_t s, std::size_t e, double* d) {
            ++calls;
            for (std::size_t k = s; k < e; ++k)
              for (int c = 0; c < 3; ++c) *d++ = x(static_cast<Eigen::Index>(k), c);
          },
          first, step, out.data());
      EXPECT_GT(calls, 0u);
      for (std::size_t t = 0; t < count; ++t)
        for (int c = 0; c < 3; ++c)
          EXPECT_EQ(picked(static_cast<Eigen::Index>(t), c),
                    full(static_cast<Eigen::Index>(first + t * step), c))
              << "first " << first << " step " << step << " t " << t;
    }
  }
}

TEST(FiltersColumnsTest, DecimationHelpersMatchDecimate) {
  EXPECT_EQ(DecimationFirst(24792, 10), 1u);  // MATLAB nbeg = 2 for n = 24792, r = 10
  EXPECT_EQ(DecimationFirst(100, 10), 9u);
  EXPECT_EQ(DecimationFirst(101, 10), 0u);
  const TransferFunction tf = DecimationFilter(10);
  const TransferFunction ref = Cheby1LowPass(8, 0.05, 0.08);
  EXPECT_EQ(tf.b, ref.b);
  EXPECT_EQ(tf.a, ref.a);
  EXPECT_THROW(DecimationFilter(1), std::invalid_argument);
}

TEST(FiltersColumnsTest, BadInputThrows) {
  const TransferFunction tf = ButterLowPass(4, 0.2);
  const Eigen::MatrixXd short_x = RandomSignals(12, 2, 3);  // padding is 12 for order 4
  EXPECT_THROW(FiltFiltColumns(tf.b, tf.a, short_x), std::invalid_argument);
  EXPECT_THROW(DecimateColumns(RandomSignals(24, 2, 4), 10), std::invalid_argument);
  EXPECT_THROW(DecimateColumns(RandomSignals(100, 2, 4), 0), std::invalid_argument);
  double* out[1] = {nullptr};
  auto none = [](std::size_t, std::size_t, double*) {};
  EXPECT_THROW(FiltFiltPick(tf.b, tf.a, 100, 0, none, 0, 1, out), std::invalid_argument);
  EXPECT_THROW(FiltFiltPick(tf.b, tf.a, 100, 1, none, 0, 0, out), std::invalid_argument);
}

}  // namespace
}  // namespace adaptune
