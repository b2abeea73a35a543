// Tests of identify/emps_ols.h: a synthetic closed-form check, bad input, and the EMPS benchmark
// (W3 'emps-idim' reference numbers; the full recipe with decimation; asymmetric friction;
// cross-test validation on DATA_EMPS_PULSES). The EMPS tests skip when the data are absent.
#include "identify/emps_ols.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/logged_run.h"

namespace adaptune {
namespace {

const std::string kEmpsPath = std::string(ADAPTUNE_SHARED_DATA_DIR) + "/emps/DATA_EMPS.mat";
const std::string kPulsesPath =
    std::string(ADAPTUNE_SHARED_DATA_DIR) + "/emps/DATA_EMPS_PULSES.mat";

#define SKIP_IF_MISSING(path)                            \
  if (!std::filesystem::exists(path)) {                  \
    GTEST_SKIP() << "EMPS data not found at " << (path); \
  }

void Print(const char* title, const EmpsIdimSummary& s) {
  std::printf("[ %s ]\n%s", title, s.BriefReport().c_str());
  for (Eigen::Index i = 0; i < s.theta.size(); ++i) {
    std::printf("    %-7s %.10g  std %.6g\n",
                s.parameter_names[static_cast<std::size_t>(i)].c_str(), s.theta(i), s.theta_std(i));
  }
  std::printf("    relerr %.10g %%  rows %zu  cond %.10g  rms %.10g N  time %.4f s\n",
              s.relative_error_pct, s.rows, s.condition_number, s.residual_rms, s.time_s);
}

// A synthetic run whose force follows the model exactly (up to the filter's effect on a smooth
// position, which is negligible at this cut-off).
LoggedRun SyntheticRun(double m, double fv, double fc, double offset, double gtau) {
  // Two sines ending at a common zero crossing (so the odd reflection of filtfilt continues them
  // exactly). The recipe drops samples only at the start; filtfilt's 12-sample padding still
  // leaves a transient in the last ~30 rows whose double derivative biases M by ~0.4 % here.
  const int n = 20000;
  const double dt = 1e-3;
  const double w = 20.0 * 3.14159265358979323846 / ((n - 1) * dt);
  std::vector<double> t(n), qm(n), vir(n);
  for (int k = 0; k < n; ++k) {
    t[k] = k * dt;
    qm[k] = 0.2 * std::sin(w * t[k]) + 0.04 * std::sin(3.0 * w * t[k]);
    const double dq = 0.2 * w * std::cos(w * t[k]) + 0.12 * w * std::cos(3.0 * w * t[k]);
    const double ddq = -0.2 * w * w * std::sin(w * t[k]) - 0.36 * w * w * std::sin(3.0 * w * t[k]);
    const double s = dq > 0 ? 1.0 : (dq < 0 ? -1.0 : 0.0);
    vir[k] = (m * ddq + fv * dq + fc * s + offset) / gtau;
  }
  LoggedRun run;
  run.Add("t", "s", t);
  run.Add("qm", "m", qm);
  run.Add("vir", "V", vir);
  run.scalars["gtau"] = gtau;
  return run;
}

TEST(EmpsOlsTest, RecoversSyntheticParameters) {
  const LoggedRun run = SyntheticRun(95.0, 200.0, 20.0, -3.0, 35.0);
  const EmpsIdimSummary s = RunEmpsIdim(run, EmpsIdimOptions{});
  ASSERT_TRUE(s.IsSolutionUsable());
  EXPECT_EQ(s.rows, 20000u - 49u);
  EXPECT_NEAR(s.theta(0), 95.0, 0.01 * 95.0);
  EXPECT_NEAR(s.theta(1), 200.0, 0.005 * 200.0);
  EXPECT_NEAR(s.theta(2), 20.0, 0.01 * 20.0);
  EXPECT_NEAR(s.theta(3), -3.0, 0.1);
}

TEST(EmpsOlsTest, OlsMatchesNormalEquationsAndStdFormula) {
  Eigen::MatrixXd X(6, 2);
  X << 1, 0, 1, 1, 1, 2, 1, 3, 1, 4, 1, 5;
  Eigen::VectorXd y(6);
  y << 1.1, 2.9, 5.2, 7.1, 8.8, 11.05;
  const LeastSquaresSolution sol = SolveOrdinaryLeastSquares(X, y);
  const Eigen::MatrixXd xtx = X.transpose() * X;
  const Eigen::VectorXd theta = xtx.ldlt().solve(X.transpose() * y);
  EXPECT_NEAR((sol.theta - theta).norm(), 0.0, 1e-12);
  const Eigen::VectorXd e = y - X * theta;
  const double std_e = std::sqrt((e.array() - e.mean()).square().sum() / 5.0);
  const Eigen::MatrixXd inv = xtx.inverse();
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(sol.theta_std(i), std_e * std::sqrt(inv(i, i)), 1e-12);
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(X).singularValues();
  EXPECT_NEAR(sol.condition_number, sv(0) / sv(1), 1e-10);
  EXPECT_NEAR(sol.relative_error_pct, 100.0 * e.norm() / y.norm(), 1e-10);
  EXPECT_EQ(sol.rank, 2);
}

TEST(EmpsOlsTest, BadInputThrows) {
  const LoggedRun run = SyntheticRun(95.0, 200.0, 20.0, -3.0, 35.0);
  EmpsIdimOptions bad;
  bad.decimation = 0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_EQ(why, "decimation = 0; expected >= 1");
  EXPECT_THROW(RunEmpsIdim(run, bad), std::invalid_argument);
  LoggedRun no_gain = run;
  no_gain.scalars.clear();
  try {
    RunEmpsIdim(no_gain, EmpsIdimOptions{});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gtau"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ValidateEmpsIdim(run, EmpsIdimOptions{}, Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
}

TEST(EmpsOlsTest, W3ReferenceWithoutDecimation) {
  SKIP_IF_MISSING(kEmpsPath);
  const LoggedRun run = ReadLoggedRun(kEmpsPath);
  EmpsIdimSummary s;
  double best_s = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    s = RunEmpsIdim(run, EmpsIdimOptions{});
    best_s = std::min(best_s, s.time_s);
  }
  Print("W3 emps-idim (no decimation)", s);
  std::printf("    RunEmpsIdim time: best of 5 = %.3f ms\n", best_s * 1e3);
  ASSERT_TRUE(s.IsSolutionUsable());
  EXPECT_EQ(s.rows, 24792u);
  const double expected[] = {95.05948, 204.5847, 20.29125, -3.172731};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(s.theta(i), expected[i], 1e-6 * std::abs(expected[i])) << s.parameter_names[i];
  }
  EXPECT_NEAR(s.relative_error_pct, 4.586, 0.0005);
}

TEST(EmpsOlsTest, FullRecipeWithDecimation) {
  SKIP_IF_MISSING(kEmpsPath);
  const LoggedRun run = ReadLoggedRun(kEmpsPath);
  EmpsIdimOptions options;
  options.decimate = true;
  const EmpsIdimSummary s = RunEmpsIdim(run, options);
  Print("EMPS IDIM-LS, full recipe (decimate 10)", s);
  ASSERT_TRUE(s.IsSolutionUsable());
  EXPECT_EQ(s.rows, 2480u);
  // Published (Janot et al. 2019), approximately: M 95.1, Fv 203.5, Fc 20.4, offset -3.1.
  // Loose check: 2 % plus half a unit of the last published digit (the offset is given to two
  // digits only; we get -3.165).
  const double published[] = {95.1, 203.5, 20.4, -3.1};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(s.theta(i), published[i], 0.02 * std::abs(published[i]) + 0.05)
        << s.parameter_names[i];
  }
  if (std::filesystem::exists(kPulsesPath)) {
    const LoggedRun pulses = ReadLoggedRun(kPulsesPath);
    const EmpsValidationSummary v = ValidateEmpsIdim(pulses, options, s.theta);
    std::printf("    cross-test on DATA_EMPS_PULSES: relerr %.10g %%, rms %.10g N, rows %zu\n",
                v.relative_error_pct, v.residual_rms, v.rows);
    EXPECT_EQ(v.rows, 2480u);
    EXPECT_TRUE(std::isfinite(v.relative_error_pct));
  }
}

TEST(EmpsOlsTest, AsymmetricModelAndCrossValidation) {
  SKIP_IF_MISSING(kEmpsPath);
  const LoggedRun run = ReadLoggedRun(kEmpsPath);
  const bool have_pulses = std::filesystem::exists(kPulsesPath);
  const LoggedRun pulses = have_pulses ? ReadLoggedRun(kPulsesPath) : LoggedRun{};
  for (const bool decimate : {false, true}) {
    for (const bool asymmetric : {false, true}) {
      EmpsIdimOptions options;
      options.decimate = decimate;
      options.asymmetric = asymmetric;
      const EmpsIdimSummary s = RunEmpsIdim(run, options);
      const std::string title = std::string(asymmetric ? "asymmetric" : "symmetric") +
                                (decimate ? ", decimated" : ", not decimated");
      Print(title.c_str(), s);
      ASSERT_TRUE(s.IsSolutionUsable());
      EXPECT_EQ(s.theta.size(), asymmetric ? 5 : 4);
      if (have_pulses) {
        const EmpsValidationSummary v = ValidateEmpsIdim(pulses, options, s.theta);
        std::printf("    cross-test on DATA_EMPS_PULSES: relerr %.10g %%, rms %.10g N, rows %zu\n",
                    v.relative_error_pct, v.residual_rms, v.rows);
        EXPECT_TRUE(std::isfinite(v.relative_error_pct));
      }
    }
  }
}

}  // namespace
}  // namespace adaptune
