// Steady-state Kalman design (dlqe semantics), the thesis axis model and noise estimates
// (design/observer.h), and `adaptune observer` end to end (slotine-li.md §3, App. E).
#include "design/observer.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include "data/logged_run.h"
#include "tests/run_binary.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

using Eigen::MatrixXd;

MatrixXd Scalar(double v) { return MatrixXd::Constant(1, 1, v); }

std::string ThrowMessage(const MatrixXd& A, const MatrixXd& G, const MatrixXd& C, const MatrixXd& Q,
                         const MatrixXd& R) {
  try {
    DesignSteadyStateKalman(A, G, C, Q, R);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no throw>";
}

void ExpectConsistent(const KalmanDesign& d, const MatrixXd& A, const MatrixXd& G,
                      const MatrixXd& C, const MatrixXd& Q, const MatrixXd& R) {
  const double tol = 1e-9 * std::max(1.0, d.M.norm());
  const MatrixXd S = C * d.M * C.transpose() + R;
  EXPECT_LE((d.L - d.M * C.transpose() * S.inverse()).norm(), 1e-9 * std::max(1.0, d.L.norm()));
  EXPECT_LE((d.K - A * d.L).norm(), 1e-12 * std::max(1.0, d.K.norm()));
  EXPECT_LE((d.P - (d.M - d.L * C * d.M)).norm(), tol);
  EXPECT_LE((d.M - (A * d.P * A.transpose() + G * Q * G.transpose())).norm(), tol);
  EXPECT_EQ(d.M, d.M.transpose());
  EXPECT_EQ(d.P, d.P.transpose());
  Eigen::SelfAdjointEigenSolver<MatrixXd> em(d.M), ep(d.P);
  EXPECT_GT(em.eigenvalues().minCoeff(), 0.0);
  EXPECT_GT(ep.eigenvalues().minCoeff(), 0.0);
}

TEST(Kalman, ScalarClosedForm) {
  for (auto method : {KalmanOptions::Method::kDoubling, KalmanOptions::Method::kRecursion}) {
    for (double Q : {1e-3, 1.0, 7.5, 1e4}) {
      for (double R : {1e-4, 0.3, 2.0, 1e3}) {
        KalmanOptions o;
        o.method = method;
        const KalmanDesign d =
            DesignSteadyStateKalman(Scalar(1), Scalar(1), Scalar(1), Scalar(Q), Scalar(R), o);
        const double M = (Q + std::sqrt(Q * Q + 4 * Q * R)) / 2;
        ASSERT_TRUE(d.converged) << "Q " << Q << " R " << R;
        EXPECT_NEAR(d.M(0, 0), M, 1e-10 * M);
        EXPECT_NEAR(d.L(0, 0), M / (M + R), 1e-10);
        EXPECT_NEAR(d.K(0, 0), d.L(0, 0), 1e-15);
        EXPECT_NEAR(d.P(0, 0), M * R / (M + R), 1e-10 * M);
        EXPECT_TRUE(d.stabilizing);
      }
    }
  }
}

// Brute force: the time-varying filter from P = 0 run for many steps, written out here.
MatrixXd BruteForceM(const MatrixXd& A, const MatrixXd& G, const MatrixXd& C, const MatrixXd& Q,
                     const MatrixXd& R, int steps) {
  MatrixXd P = MatrixXd::Zero(A.rows(), A.rows());
  MatrixXd M;
  for (int k = 0; k < steps; ++k) {
    M = A * P * A.transpose() + G * Q * G.transpose();
    const MatrixXd L = M * C.transpose() * (C * M * C.transpose() + R).inverse();
    P = (MatrixXd::Identity(A.rows(), A.rows()) - L * C) * M;
  }
  return M;
}

TEST(Kalman, TwoStateMatchesTimeVaryingFilter) {
  MatrixXd A(2, 2), G(2, 2), C(1, 2), Q(2, 2), R(1, 1);
  A << 1.1, 0.2, -0.3, 0.95;  // unstable, observable
  G << 1.0, 0.0, 0.5, 2.0;
  C << 1.0, 0.4;
  Q << 0.7, 0.1, 0.1, 0.2;
  R << 0.05;
  const MatrixXd Mref = BruteForceM(A, G, C, Q, R, 5000);
  for (auto method : {KalmanOptions::Method::kDoubling, KalmanOptions::Method::kRecursion}) {
    KalmanOptions o;
    o.method = method;
    const KalmanDesign d = DesignSteadyStateKalman(A, G, C, Q, R, o);
    ASSERT_TRUE(d.converged);
    EXPECT_TRUE(d.stabilizing);
    EXPECT_LE((d.M - Mref).norm(), 1e-10 * Mref.norm()) << d.M << "\n" << Mref;
    ExpectConsistent(d, A, G, C, Q, R);
  }
}

TEST(Kalman, TwoOutputsMatchTimeVaryingFilter) {
  MatrixXd A(2, 2), G(2, 1), C(2, 2), Q(1, 1), R(2, 2);
  A << 1.0, 0.01, 0.0, 1.0;
  G << 5e-5, 0.01;
  C << 1.0, 0.0, 0.0, 1.0;
  Q << 40.0;
  R << 1e-6, 0.0, 0.0, 1e-2;
  const MatrixXd Mref = BruteForceM(A, G, C, Q, R, 20000);
  const KalmanDesign d = DesignSteadyStateKalman(A, G, C, Q, R);
  ASSERT_TRUE(d.converged);
  EXPECT_LE((d.M - Mref).norm(), 1e-9 * Mref.norm());
  ExpectConsistent(d, A, G, C, Q, R);
}

TEST(Kalman, AppendixEInputsConverge) {
  const double Ts = 1.0 / 125.0;
  struct Axis {
    const char* name;
    double mass, Q, R;
  };
  for (const Axis& a : {Axis{"x", 46.5, 3.0e8, 3.5e-6}, Axis{"y", 4.3, 1.3e7, 8.4e-5}}) {
    const AxisModel m = AxisObserverModel(a.mass, Ts);
    const KalmanDesign d = DesignSteadyStateKalman(m.A, m.G, m.C, Scalar(a.Q), Scalar(a.R));
    ASSERT_TRUE(d.converged) << a.name;
    EXPECT_TRUE(d.stabilizing) << a.name;
    ExpectConsistent(d, m.A, m.G, m.C, Scalar(a.Q), Scalar(a.R));
    KalmanOptions rec;
    rec.method = KalmanOptions::Method::kRecursion;
    const KalmanDesign r = DesignSteadyStateKalman(m.A, m.G, m.C, Scalar(a.Q), Scalar(a.R), rec);
    ASSERT_TRUE(r.converged);
    EXPECT_LE((r.M - d.M).norm(), 1e-10 * d.M.norm());
    std::printf("App. E axis %s (mm/mN units):\n", a.name);
    std::printf("  L = [%.10g; %.10g]\n  K = [%.10g; %.10g]\n", d.L(0, 0), d.L(1, 0), d.K(0, 0),
                d.K(1, 0));
    std::printf("  M = [%.10g, %.10g; %.10g, %.10g]\n", d.M(0, 0), d.M(0, 1), d.M(1, 0), d.M(1, 1));
    std::printf("  P = [%.10g, %.10g; %.10g, %.10g]\n", d.P(0, 0), d.P(0, 1), d.P(1, 0), d.P(1, 1));
    for (const auto& p : ObserverPoles(m.A, m.C, d.K)) {
      std::printf("  pole %.10g %+.10gj  |z| = %.10g\n", p.real(), p.imag(), std::abs(p));
      EXPECT_LT(std::abs(p), 1.0);
    }
  }
}

TEST(Kalman, NonConvergenceIsReportedNotThrown) {
  // Unstable mode that is not observable: M grows without bound.
  MatrixXd A(2, 2), G(2, 1), C(1, 2);
  A << 2.0, 0.0, 0.0, 0.5;
  G << 1.0, 1.0;
  C << 0.0, 1.0;
  for (auto method : {KalmanOptions::Method::kDoubling, KalmanOptions::Method::kRecursion}) {
    KalmanOptions o;
    o.method = method;
    o.max_iterations = 200;
    KalmanDesign d;
    EXPECT_NO_THROW(d = DesignSteadyStateKalman(A, G, C, Scalar(1), Scalar(1), o));
    EXPECT_FALSE(d.converged);
    EXPECT_FALSE(d.stabilizing);
  }
}

TEST(Kalman, BadInputNamesTheArgument) {
  const MatrixXd A = MatrixXd::Identity(2, 2), G = MatrixXd::Ones(2, 1);
  const MatrixXd C = (MatrixXd(1, 2) << 1, 0).finished();
  EXPECT_NE(ThrowMessage(MatrixXd::Ones(2, 3), G, C, Scalar(1), Scalar(1)).find("A must be square"),
            std::string::npos);
  EXPECT_NE(
      ThrowMessage(A, MatrixXd::Ones(3, 1), C, Scalar(1), Scalar(1)).find("G must have 2 rows"),
      std::string::npos);
  EXPECT_NE(ThrowMessage(A, G, MatrixXd::Ones(1, 3), Scalar(1), Scalar(1)).find("C must have 2"),
            std::string::npos);
  EXPECT_NE(ThrowMessage(A, G, C, MatrixXd::Ones(2, 2), Scalar(1)).find("Q must be 1x1"),
            std::string::npos);
  EXPECT_NE(ThrowMessage(A, G, C, Scalar(1), MatrixXd::Ones(2, 2)).find("R must be 1x1"),
            std::string::npos);
  EXPECT_NE(ThrowMessage(A, G, C, Scalar(1), Scalar(0)).find("R must be positive definite"),
            std::string::npos);
  EXPECT_NE(ThrowMessage(A, G, C, Scalar(1), Scalar(-2)).find("R must be positive definite"),
            std::string::npos);
  EXPECT_NE(ThrowMessage(A, G, C, Scalar(-1), Scalar(1)).find("Q must be positive semidefinite"),
            std::string::npos);
  EXPECT_NE(ThrowMessage(A, G, C, Scalar(NAN), Scalar(1)).find("Q has non-finite"),
            std::string::npos);
  EXPECT_THROW(AxisObserverModel(0.0, 0.008), std::invalid_argument);
  EXPECT_THROW(AxisObserverModel(1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(MeasurementNoiseFromResolution(0.0), std::invalid_argument);
  EXPECT_THROW(EstimateProcessNoise({1, 2, 3}, {1, 2, 3}, 1.0, 0.0, 0.01), std::invalid_argument);
  EXPECT_THROW(EstimateProcessNoise({1, 2, 3, 4}, {1, 2, 3}, 1.0, 0.0, 0.01),
               std::invalid_argument);
}

TEST(AxisModel, ThesisMatrices) {
  const AxisModel m = AxisObserverModel(4.3, 0.008);
  EXPECT_EQ(m.A(0, 0), 1.0);
  EXPECT_EQ(m.A(0, 1), 0.008);
  EXPECT_EQ(m.A(1, 0), 0.0);
  EXPECT_EQ(m.A(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(m.B(0), 0.008 * 0.008 / 2 / 4.3);
  EXPECT_DOUBLE_EQ(m.B(1), 0.008 / 4.3);
  EXPECT_EQ(m.G, m.B);
  EXPECT_EQ(m.C(0), 1.0);
  EXPECT_EQ(m.C(1), 0.0);
  EXPECT_DOUBLE_EQ(MeasurementNoiseFromResolution(0.01), 2 * 1e-4 / 12);
}

// A mass with Coulomb friction under ZOH force F(k) + w(k), w white with variance q, simulated
// exactly (the model of AxisObserverModel); velocity kept positive so sign(v) is constant.
struct SimRun {
  std::vector<double> t, x, F;
};
SimRun SimulateMass(double mass, double Fc, double Ts, double sigma, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  SimRun r;
  double x = 0.2, v = 1.0;
  for (int k = 0; k < n; ++k) {
    const double F = Fc + 20.0 * std::sin(2 * M_PI * 0.5 * k * Ts);
    r.t.push_back(k * Ts);
    r.x.push_back(x);
    r.F.push_back(F);
    const double u = F - Fc * (v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0)) + noise(rng);
    x += Ts * v + Ts * Ts / 2 * u / mass;
    v += Ts * u / mass;
  }
  return r;
}

TEST(ProcessNoise, SynthesisedRunWithinTenPercent) {
  const double mass = 46.5, Fc = 50.0, Ts = 0.008, sigma = 10.0;
  const SimRun r = SimulateMass(mass, Fc, Ts, sigma, 20000, 7);
  const ProcessNoiseEstimate e = EstimateProcessNoise(r.x, r.F, mass, Fc, Ts);
  const double q = sigma * sigma;
  EXPECT_NEAR(e.Q, q, 0.10 * q);
  // The thesis's literal residual variance is half of it (e = (w(k) + w(k+1)) / 2).
  EXPECT_NEAR(e.residual_variance, q / 2, 0.05 * q);
  EXPECT_NEAR(e.residual_mean, 0.0, 0.05 * sigma);
  EXPECT_EQ(e.residual.size(), r.x.size() - 2);
  // Without friction compensation the residual carries the -Fc bias, removed from the variance.
  const ProcessNoiseEstimate nc = EstimateProcessNoise(r.x, r.F, mass, 0.0, Ts);
  EXPECT_NEAR(nc.residual_mean, -Fc, 0.05 * sigma);
  EXPECT_NEAR(nc.Q, e.Q, 1e-6 * q);
}

// ---- CLI end to end (the built binary) ----

test::ProcessResult RunBinary(const std::string& args) {
  return test::RunBinary("observer " + args, true);
}

std::filesystem::path TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() /
             ("adaptune_observer_" + std::string(info->name()) + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ::adaptune::test_cleanup::RemoveWhenTestEnds(dir);
  return dir;
}

std::string WriteFile(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

TEST(ObserverCli, AppendixEJson) {
  const auto r =
      RunBinary(std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/observer_app_e.yaml --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key : {"\"axes\"", "\"name\"", "\"L\"", "\"K\"", "\"M\"", "\"P\"", "\"poles\"",
                          "\"re\"", "\"im\"", "\"converged\"", "\"rate_re\""})
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  const auto t = RunBinary(std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/observer_app_e.yaml");
  ASSERT_EQ(t.code, 0) << t.out;
  EXPECT_NE(t.out.find("axis x"), std::string::npos);
  EXPECT_NE(t.out.find("ln(z)/Ts"), std::string::npos);
}

TEST(ObserverCli, EstimatesFromLoggedRun) {
  const auto dir = TempDir();
  const SimRun s = SimulateMass(4.3, 15.0, 0.008, 3.0, 5000, 3);
  LoggedRun run;
  run.Add("t", "s", s.t);
  run.Add("x", "m", s.x);
  run.Add("F", "N", s.F);
  WriteLoggedRun(run, (dir / "run.csv").string());
  const std::string cfg = WriteFile(dir / "c.yaml",
                                    "sample_period_s: 0.008\naxes:\n"
                                    "  - {name: y, mass_kg: 4.3, run: run.csv, position: x, "
                                    "force: F, coulomb_N: 15, encoder_resolution: 1.0e-5}\n");
  const auto r = RunBinary(cfg + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"converged\": true"), std::string::npos) << r.out;
}

TEST(ObserverCli, BadInput) {
  const auto dir = TempDir();
  struct Case {
    std::string yaml, expect;
  };
  const Case cases[] = {
      {"sample_period_s: 0\naxes: [{name: x, mass_kg: 1, Q: 1, R: 1}]\n", "sample_period_s"},
      {"sample_period_s: 0.008\naxes: [{name: x, mass_kg: -1, Q: 1, R: 1}]\n", "mass_kg"},
      {"sample_period_s: 0.008\naxes: [{name: x, mass_kg: 1, Q: 1, R: 0}]\n", "R"},
      {"sample_period_s: 0.008\naxes: [{name: x, mass_kg: 1, Q: 1, R: 1, Rr: 2}]\n", "Rr"},
      {"sample_period_s: 0.008\naxes: []\n", "axes"},
      {"sample_period_s: 0.008\naxes: [{name: x, mass_kg: 1, Q: 1, run: a.csv, position: x, "
       "force: F, coulomb_N: 0, encoder_resolution: 1}]\n",
       "either Q and R"},
      {"sample_period_s: 0.008\naxes: [{name: x, mass_kg: 1, run: missing.csv, position: x, "
       "force: F, coulomb_N: 0, encoder_resolution: 1}]\n",
       "missing.csv"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string cfg = WriteFile(dir / ("bad" + std::to_string(i++) + ".yaml"), c.yaml);
    const auto r = RunBinary(cfg);
    EXPECT_EQ(r.code, 2) << c.yaml << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.yaml << r.out;
  }
}

}  // namespace
}  // namespace adaptune
