// Tests of the IDIM identification (identify/idim.h, identify/regression.h,
// identify/identify_spec.h, data/sha256.h): SHA-256 test vectors; Ceres against the closed-form
// weighted least squares; rank deficiency, fixed parameters, bounds, robust loss;
// synthesise-then-recover from the project's simulator (RT-robot, actual XY-table); the EMPS
// benchmark through the spec against identify/emps_ols.h; bad input with its messages.
#include "identify/idim.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/atomic_write.h"
#include "data/logged_run.h"
#include "data/sha256.h"
#include "data/sim_config.h"
#include "identify/emps_ols.h"
#include "identify/identify_spec.h"
#include "identify/regression.h"
#include "models/simulator.h"
#include "tests/identify/identify_test_util.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

const std::string kDataDir = ADAPTUNE_SHARED_DATA_DIR;
const std::string kSourceDir = ADAPTUNE_SOURCE_DIR;
const std::string kEmps = kDataDir + "/emps/DATA_EMPS.mat";
const std::string kPulses = kDataDir + "/emps/DATA_EMPS_PULSES.mat";

#define SKIP_IF_NO_EMPS()                                                     \
  if (!std::filesystem::exists(kEmps) || !std::filesystem::exists(kPulses)) { \
    GTEST_SKIP() << "EMPS data not found under " << kDataDir;                 \
  }

std::string TempPath(const std::string& name) {
  return ::adaptune::test_cleanup::RemoveWhenTestEnds(std::filesystem::temp_directory_path() /
                                                      ("adaptune_idim_test_" + name))
      .string();
}

using identify_testing::ExpectInvalid;

// Weighted least squares by column-pivoting QR (the closed form the Ceres solve must match).
Eigen::VectorXd ClosedForm(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                           const Eigen::VectorXd& w) {
  const Eigen::VectorXd sw = w.cwiseSqrt();
  return (sw.asDiagonal() * X).colPivHouseholderQr().solve(sw.cwiseProduct(y));
}

Regression RandomRegression(int rows, const Eigen::VectorXd& theta, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Regression r;
  r.X.resize(rows, theta.size());
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < theta.size(); ++j) r.X(i, j) = n01(rng) * std::pow(10.0, j - 1);
  r.y = r.X * theta;
  for (int i = 0; i < rows; ++i) r.y(i) += noise * n01(rng);
  r.weight = Eigen::VectorXd::Ones(rows);
  for (int i = rows / 2; i < rows; ++i) r.weight(i) = 4.0;
  r.row_run.assign(static_cast<std::size_t>(rows), 0);
  r.row_axis.assign(static_cast<std::size_t>(rows), 0);
  return r;
}

ParameterList Names(int p) {
  ParameterList l = {{"a0", "u", 0.0, -1e9, 1e9, ""},
                     {"a1", "u", 0.0, -1e9, 1e9, ""},
                     {"a2", "u", 0.0, -1e9, 1e9, ""},
                     {"a3", "u", 0.0, -1e9, 1e9, ""}};
  l.resize(static_cast<std::size_t>(p));
  return l;
}

TEST(Sha256Test, KnownVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // 55, 56 and 64 bytes: the padding boundary cases.
  EXPECT_EQ(Sha256Hex(std::string(55, 'a')),
            "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(Sha256Hex(std::string(64, 'a')),
            "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}

TEST(Sha256Test, PortableImplementationAgreesWithTheLibraryOne) {
  std::string bytes;
  for (int n = 0; n < 300; ++n) {
    EXPECT_EQ(Sha256HexPortable(bytes), Sha256Hex(bytes)) << n << " bytes";
    bytes.push_back(static_cast<char>((n * 37) & 0xff));
  }
  EXPECT_EQ(Sha256HexPortable("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256HexPortable(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256Test, EmpsFileMatchesItsReadme) {
  SKIP_IF_NO_EMPS();
  EXPECT_EQ(Sha256FileHex(kEmps),
            "6cf6814ae14618795da0101aae2bb97ff0c6351b0501b5492751b02b07facf7e");
}

TEST(IdimTest, CeresMatchesClosedFormWeightedLeastSquares) {
  const Eigen::VectorXd truth = (Eigen::VectorXd(4) << 95.0, 200.0, 20.0, -3.0).finished();
  const Regression r = RandomRegression(3000, truth, 0.5, 1);
  const Eigen::VectorXd ref = ClosedForm(r.X, r.y, r.weight);
  for (const bool dense : {true, false}) {
    IdimOptions o;
    o.dense_block = dense;
    const IdimSummary s = SolveIdim(r, Names(4), {}, o);
    ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
    const Eigen::VectorXd theta = ParameterValues(s.fit);
    EXPECT_LT((theta - ref).norm() / ref.norm(), 1e-9) << (dense ? "dense" : "per sample");
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(theta(i), ref(i), 1e-9 * std::abs(ref(i)));
    // sigma^2 = ||e_w||^2 / (N - p) (A^T A)^-1, A = sqrt(W) X.
    const Eigen::MatrixXd A = r.weight.cwiseSqrt().asDiagonal() * r.X;
    const Eigen::VectorXd e = r.weight.cwiseSqrt().cwiseProduct(r.y - r.X * ref);
    const Eigen::MatrixXd cov = e.squaredNorm() / (3000 - 4) * (A.transpose() * A).inverse();
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(s.fit.parameters[i].sigma_classical, std::sqrt(cov(i, i)),
                  1e-7 * std::sqrt(cov(i, i)));
      EXPECT_NEAR(s.fit.correlation(i, i), 1.0, 1e-12);
    }
    EXPECT_EQ(s.rank, 4);
    EXPECT_TRUE(s.fit.unidentifiable.empty());
    EXPECT_TRUE(s.fit.warnings.empty());
  }
}

TEST(IdimTest, RankDeficiencyIsReportedWithNanSigma) {
  const Eigen::VectorXd truth = (Eigen::VectorXd(3) << 2.0, 3.0, 5.0).finished();
  Regression r = RandomRegression(500, truth, 0.1, 2);
  r.X.col(2) = 2.0 * r.X.col(1);  // a2 and a1 enter only as a1 + 2 a2
  r.y = r.X * truth;
  const IdimSummary s = SolveIdim(r, Names(3), {}, IdimOptions{});
  ASSERT_TRUE(s.IsSolutionUsable());
  EXPECT_EQ(s.rank, 2);
  ASSERT_EQ(s.fit.unidentifiable.size(), 1u);
  const UnidentifiableDirection& u = s.fit.unidentifiable[0];
  ASSERT_EQ(u.parameters.size(), 2u);
  EXPECT_EQ(u.parameters[0], "a1");
  EXPECT_EQ(u.parameters[1], "a2");
  // The null direction of X: (2, -1) / sqrt(5) up to sign.
  EXPECT_NEAR(std::abs(u.coefficients[0]), 2.0 / std::sqrt(5.0), 1e-6);
  EXPECT_NEAR(u.coefficients[0] * u.coefficients[1], -2.0 / 5.0, 1e-6);
  EXPECT_TRUE(std::isfinite(s.fit.parameters[0].sigma));
  EXPECT_TRUE(s.fit.parameters[0].identifiable);
  EXPECT_NEAR(s.fit.parameters[0].value, 2.0, 1e-9);
  EXPECT_TRUE(std::isnan(s.fit.parameters[1].sigma));
  EXPECT_TRUE(std::isnan(s.fit.parameters[2].sigma));
  EXPECT_FALSE(s.fit.parameters[2].identifiable);
  // The identifiable combination a1 + 2 a2 is still fitted.
  EXPECT_NEAR(s.fit.parameters[1].value + 2.0 * s.fit.parameters[2].value, 13.0, 1e-8);
  ASSERT_EQ(s.fit.warnings.size(), 1u);
  EXPECT_NE(s.fit.warnings[0].find("sigma = NaN for a1, a2"), std::string::npos)
      << s.fit.warnings[0];
}

TEST(IdimTest, FixedParametersAndBounds) {
  const Eigen::VectorXd truth = (Eigen::VectorXd(3) << 1.0, -2.0, 0.5).finished();
  const Regression r = RandomRegression(400, truth, 0.05, 3);
  std::vector<ParameterSetup> setup(3);
  setup[2].fixed = true;
  setup[2].initial = 0.7;  // held away from the truth
  const IdimSummary s = SolveIdim(r, Names(3), setup, IdimOptions{});
  // Closed form of the remaining problem y - 0.7 x2 = [x0 x1] (a0, a1).
  const Eigen::VectorXd ref = ClosedForm(r.X.leftCols(2), r.y - 0.7 * r.X.col(2), r.weight);
  EXPECT_NEAR(s.fit.parameters[0].value, ref(0), 1e-9 * std::abs(ref(0)));
  EXPECT_NEAR(s.fit.parameters[1].value, ref(1), 1e-9 * std::abs(ref(1)));
  EXPECT_EQ(s.fit.parameters[2].value, 0.7);
  EXPECT_EQ(s.fit.parameters[2].sigma, 0.0);
  EXPECT_EQ(s.fit.free_indices, (std::vector<int>{0, 1}));
  EXPECT_EQ(s.fit.covariance.rows(), 2);

  std::vector<ParameterSetup> bounded(3);
  bounded[1].lower = -1.5;  // the unconstrained optimum is about -2
  const IdimSummary b = SolveIdim(r, Names(3), bounded, IdimOptions{});
  ASSERT_TRUE(b.IsSolutionUsable()) << b.message;
  EXPECT_NEAR(b.fit.parameters[1].value, -1.5, 1e-9);
  EXPECT_TRUE(b.fit.parameters[1].at_bound);
  EXPECT_FALSE(b.fit.parameters[0].at_bound);
  bool warned = false;
  for (const auto& w : b.fit.warnings) warned = warned || w.find("a1 = -1.5") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(IdimTest, RobustLossResistsOutliers) {
  const Eigen::VectorXd truth = (Eigen::VectorXd(2) << 3.0, -1.0).finished();
  Regression r = RandomRegression(1000, truth, 0.05, 4);
  for (int i = 0; i < 1000; i += 20) r.y(i) += 50.0;  // 5 % gross outliers
  const IdimSummary plain = SolveIdim(r, Names(2), {}, IdimOptions{});
  for (const IdimLoss loss : {IdimLoss::kHuber, IdimLoss::kCauchy, IdimLoss::kSoftL1}) {
    IdimOptions o;
    o.loss = loss;
    o.loss_scale = 0.2;
    o.covariance = IdimCovariance::kClassical;  // the IRLS form of the classical covariance
    const IdimSummary s = SolveIdim(r, Names(2), {}, o);
    ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
    const double err = (ParameterValues(s.fit) - truth).norm();
    EXPECT_LT(err, 0.2 * (ParameterValues(plain.fit) - truth).norm());
    EXPECT_LT(err, 0.05);
    EXPECT_TRUE(std::isfinite(s.fit.parameters[0].sigma));
    EXPECT_NE(s.covariance_method.find("IRLS"), std::string::npos);
  }
}

TEST(IdimTest, BadInputThrows) {
  const Regression r = RandomRegression(10, Eigen::VectorXd::Ones(2), 0.1, 5);
  ExpectInvalid([&] { SolveIdim(r, Names(3), {}, IdimOptions{}); }, {"3 parameters", "2"});
  IdimOptions o;
  o.loss_scale = -1.0;
  ExpectInvalid([&] { SolveIdim(r, Names(2), {}, o); }, {"idim.loss.scale = -1", "> 0"});
  std::vector<ParameterSetup> s(2);
  s[0].lower = 2.0;
  s[0].upper = 1.0;
  ExpectInvalid([&] { SolveIdim(r, Names(2), s, IdimOptions{}); }, {"a0", "lower <= upper"});
  Regression tiny = RandomRegression(2, Eigen::VectorXd::Ones(2), 0.1, 6);
  ExpectInvalid([&] { SolveIdim(tiny, Names(2), {}, IdimOptions{}); }, {"2 rows", "at least 3"});
}

// --- regressions from logged runs ------------------------------------------------------------

// A one-axis run whose force follows the asymmetric-friction model exactly.
LoggedRun AsymmetricRun(int n) {
  const double dt = 1e-3, w = 2.0 * M_PI * 0.5;
  LoggedRun run;
  std::vector<double> t(n), q(n), f(n);
  for (int k = 0; k < n; ++k) {
    t[k] = k * dt;
    q[k] = 0.1 * std::sin(w * t[k]) + 0.03 * std::sin(2.7 * w * t[k]);
    const double dq = 0.1 * w * std::cos(w * t[k]) + 0.081 * w * std::cos(2.7 * w * t[k]);
    const double ddq =
        -0.1 * w * w * std::sin(w * t[k]) - 0.2187 * w * w * std::sin(2.7 * w * t[k]);
    f[k] = 10.0 * ddq + (dq > 0 ? 30.0 * dq + 5.0 : 50.0 * dq - 8.0);
  }
  run.Add("time", "s", t);
  run.Add("pos", "mm", q);
  run.Add("u", "V", f);
  run.scalars["gain"] = 2.0;
  for (double& v : run.Find("pos")->values) v *= 1000.0;  // logged in mm
  for (double& v : run.Find("u")->values) v /= 2.0;       // force = gain * u
  return run;
}

ChannelMap AsymmetricMap() {
  // Strings built as std::string (not assigned from literals): GCC 12 at -O3 reports a false
  // -Wrestrict on std::string::assign(const char*) here.
  ChannelMap m;
  m.time = std::string("time");
  AxisChannels a;
  a.position = std::string("pos");
  a.position_scale = 1e-3;
  a.force = std::string("u");
  a.force_scale_scalar = std::string("gain");
  m.axes.push_back(a);
  return m;
}

TEST(RegressionTest, AsymmetricFrictionRecoveredWithScalesAndWindow) {
  const LoggedRun run = AsymmetricRun(12000);
  const IdentifyModel model = FindIdentifyModel("emps_asymmetric", "model");
  PreprocessOptions pre;
  pre.lowpass_cutoff_hz = 50.0;
  pre.trim_start = 100;
  pre.trim_end = 100;
  RunSelection sel;
  sel.window_start_s = 1.0;
  sel.window_end_s = 11.0;
  const Regression reg = BuildRegression(run, model, AsymmetricMap(), pre, sel);
  EXPECT_EQ(reg.X.rows(), 10001 - 200);
  EXPECT_NEAR(reg.sample_period_s[0], 1e-3, 1e-15);
  const IdimSummary s = SolveIdim(reg, model.parameters, {}, IdimOptions{});
  const double truth[] = {10.0, 30.0, 5.0, 50.0, 8.0};
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(s.fit.parameters[i].value, truth[i], 0.01 * truth[i]) << s.fit.parameters[i].name;
}

TEST(RegressionTest, BadRunsGiveClearMessages) {
  const IdentifyModel model = FindIdentifyModel("emps_asymmetric", "model");
  const PreprocessOptions pre;
  const RunSelection sel;
  LoggedRun run = AsymmetricRun(2000);
  run.source = "run.csv";
  ChannelMap missing = AsymmetricMap();
  missing.axes[0].force = "tau";
  ExpectInvalid([&] { BuildRegression(run, model, missing, pre, sel); },
                {"run.csv", "channels.axes.0.force = 'tau'", "no such channel", "time, pos, u"});
  ChannelMap no_scalar = AsymmetricMap();
  no_scalar.axes[0].force_scale_scalar = "gtau";
  ExpectInvalid([&] { BuildRegression(run, model, no_scalar, pre, sel); },
                {"run.csv", "force_scale = 'gtau'", "no such scalar", "gain"});
  LoggedRun back = run;
  back.Find("time")->values[500] = back.Find("time")->values[499];
  ExpectInvalid([&] { BuildRegression(back, model, AsymmetricMap(), pre, sel); },
                {"run.csv", "`time`", "sample 501", "strictly increasing"});
  LoggedRun nan = run;
  nan.Find("pos")->values[42] = std::nan("");
  ExpectInvalid([&] { BuildRegression(nan, model, AsymmetricMap(), pre, sel); },
                {"run.csv", "`pos`", "sample 43", "nan"});
  const LoggedRun short_run = AsymmetricRun(10);
  ExpectInvalid([&] { BuildRegression(short_run, model, AsymmetricMap(), pre, sel); },
                {"10 samples", "expected at least 13"});
  RunSelection narrow;
  narrow.window_start_s = 1.0;
  narrow.window_end_s = 1.005;
  ExpectInvalid([&] { BuildRegression(run, model, AsymmetricMap(), pre, narrow); },
                {"samples in the window [1, 1.005] s", "expected at least 13"});
  ExpectInvalid([&] { FindIdentifyModel("empz", "model"); },
                {"model = 'empz'", "emps, emps_asymmetric, rt_robot, xy_table"});
}

// --- synthesise with the simulator, then recover ---------------------------------------------

// Simulates `config` (data/examples), writes the log as CSV and fits it with `spec`.
IdimSummary SimulateAndIdentify(const std::string& config, const std::string& spec,
                                const std::string& log_name) {
  const SimulationConfig c = LoadSimulationConfig(kSourceDir + "/data/examples/" + config);
  const SimulationSummary sim = Simulate(c.Problem(), c.options);
  EXPECT_TRUE(sim.IsUsable()) << sim.message;
  LoggedRun run;
  for (std::size_t i = 0; i < sim.log.names.size(); ++i)
    run.Add(sim.log.names[i], sim.log.units[i], sim.log.columns[i]);
  const std::string log = TempPath(log_name);
  WriteLoggedRun(run, log);
  const IdentifySpec s =
      LoadIdentifySpec(kSourceDir + "/data/examples/" + spec, {"runs.0.file=" + log});
  const IdentificationResult res = RunIdentification(s);
  std::filesystem::remove(log);
  EXPECT_TRUE(res.idim.IsSolutionUsable()) << res.idim.message;
  return res.idim;
}

TEST(SynthesisedLogTest, RtRobotParametersWithinOnePercent) {
  const IdimSummary s = SimulateAndIdentify("identify_rt_robot_sim.yaml",
                                            "identify_rt_robot_idim.yaml", "rt_robot_log.csv");
  const double truth[] = {15.0, 5.0, 25.0 / 3.0, 20.0, 5.0};
  ASSERT_EQ(s.fit.parameters.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(s.fit.parameters[i].value, truth[i], 0.01 * truth[i]) << s.fit.parameters[i].name;
    EXPECT_LT(s.fit.parameters[i].SigmaPercent(), 5.0);
  }
  EXPECT_EQ(s.rank, 5);
}

TEST(SynthesisedLogTest, XyTableParametersWithinOnePercent) {
  const IdimSummary s = SimulateAndIdentify("identify_xy_table_sim.yaml",
                                            "identify_xy_table_idim.yaml", "xy_table_log.csv");
  const double truth[] = {46.5, 4.3, 50.0, 15.0};
  ASSERT_EQ(s.fit.parameters.size(), 4u);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(s.fit.parameters[i].value, truth[i], 0.01 * truth[i]) << s.fit.parameters[i].name;
  EXPECT_EQ(s.fit.parameters[0].unit, "kg");
  EXPECT_EQ(s.fit.parameters[2].unit, "N");
}

TEST(SynthesisedLogTest, AxisThatNeverMovesIsReportedUnidentifiable) {
  // The XY-table with the y axis held at its start: its mass and Coulomb friction cannot be fitted.
  const SimulationConfig c =
      LoadSimulationConfig(kSourceDir + "/data/examples/identify_xy_table_sim.yaml");
  const SimulationSummary sim = Simulate(c.Problem(), c.options);
  LoggedRun run;
  for (std::size_t i = 0; i < sim.log.names.size(); ++i)
    run.Add(sim.log.names[i], sim.log.units[i], sim.log.columns[i]);
  auto& y = run.Find("y_measured")->values;
  y.assign(y.size(), y[0]);
  const std::string log = TempPath("xy_still.csv");
  WriteLoggedRun(run, log);
  const IdentifySpec s = LoadIdentifySpec(kSourceDir + "/data/examples/identify_xy_table_idim.yaml",
                                          {"runs.0.file=" + log});
  const IdentificationResult res = RunIdentification(s);
  std::filesystem::remove(log);
  ASSERT_TRUE(res.idim.IsSolutionUsable());
  EXPECT_EQ(res.idim.rank, 2);
  EXPECT_TRUE(std::isnan(res.idim.fit.parameters[1].sigma));  // P2, mass of y
  EXPECT_TRUE(std::isnan(res.idim.fit.parameters[3].sigma));  // P4, Coulomb of y
  EXPECT_NEAR(res.idim.fit.parameters[0].value, 46.5, 0.01 * 46.5);
  std::string all;
  for (const auto& w : res.warnings) all += w + "\n";
  EXPECT_NE(all.find("never moves"), std::string::npos) << all;
  EXPECT_NE(all.find("sigma = NaN for P2, P4"), std::string::npos) << all;
}

// The XY-table with the y axis moving at constant velocity (force = its Coulomb friction): the
// acceleration of y is round-off of the position differences only, so its mass is not
// identifiable. Column scaling used to blow the round-off column up to full size ("rank 4 of 4",
// a mass of ~1e-4 kg with a large sigma).
TEST(SynthesisedLogTest, AxisAtConstantVelocityHasNoIdentifiableMass) {
  const SimulationConfig c =
      LoadSimulationConfig(kSourceDir + "/data/examples/identify_xy_table_sim.yaml");
  const SimulationSummary sim = Simulate(c.Problem(), c.options);
  LoggedRun run;
  for (std::size_t i = 0; i < sim.log.names.size(); ++i)
    run.Add(sim.log.names[i], sim.log.units[i], sim.log.columns[i]);
  const std::vector<double>& t = run.Find("t")->values;
  auto& y = run.Find("y_measured")->values;
  auto& fy = run.Find("Fy_cmd")->values;
  for (std::size_t k = 0; k < y.size(); ++k) {
    y[k] = 0.1 + 0.05 * t[k];  // 0.05 m/s
    fy[k] = 15.0;              // P4, the Coulomb friction of y
  }
  const std::string log = TempPath("xy_constant_velocity.csv");
  WriteLoggedRun(run, log);
  const IdentifySpec s = LoadIdentifySpec(kSourceDir + "/data/examples/identify_xy_table_idim.yaml",
                                          {"runs.0.file=" + log});
  const IdentificationResult res = RunIdentification(s);
  std::filesystem::remove(log);
  ASSERT_TRUE(res.idim.IsSolutionUsable());
  EXPECT_EQ(res.idim.rank, 3);
  EXPECT_TRUE(std::isnan(res.idim.fit.parameters[1].sigma));  // P2, mass of y
  EXPECT_NEAR(res.idim.fit.parameters[3].value, 15.0, 1e-6);  // P4, Coulomb of y
  EXPECT_NEAR(res.idim.fit.parameters[0].value, 46.5, 0.01 * 46.5);
  std::string all;
  for (const auto& w : res.warnings) all += w + "\n";
  EXPECT_NE(all.find("axis 1 (channel `y_measured`) moves at constant velocity"), std::string::npos)
      << all;
  EXPECT_NE(all.find("sigma = NaN for P2"), std::string::npos) << all;
}

// --- EMPS benchmark through the spec ---------------------------------------------------------

IdentificationResult RunEmpsSpec(const std::string& spec) {
  return RunIdentification(LoadIdentifySpec(kSourceDir + "/data/examples/" + spec,
                                            {"runs.0.file=" + kEmps, "runs.1.file=" + kPulses}));
}

TEST(EmpsIdimTest, SymmetricReproducesTheBenchmarkRecipe) {
  SKIP_IF_NO_EMPS();
  const IdentificationResult res = RunEmpsSpec("identify_emps_idim.yaml");
  // The same recipe by the plain QR least squares of identify/emps_ols.h.
  EmpsIdimOptions o;
  o.decimate = true;
  const LoggedRun est = ReadLoggedRun(kEmps);
  const EmpsIdimSummary ref = RunEmpsIdim(est, o);
  ASSERT_EQ(res.idim.fit.parameters.size(), 4u);
  EXPECT_EQ(res.idim.rows, 2480);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(res.idim.fit.parameters[i].value, ref.theta(i), 1e-9 * std::abs(ref.theta(i)));
    EXPECT_NEAR(res.idim.fit.parameters[i].sigma_classical, ref.theta_std(i),
                1e-7 * ref.theta_std(i));
  }
  // The recipe's figures (the benchmark's IDIM-LS with decimation).
  const double value[] = {95.10893511, 203.5034388, 20.39345274, -3.164807284};
  const double sigma[] = {0.10848, 1.14603, 0.101228, 0.0443722};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(res.idim.fit.parameters[i].value, value[i], 1e-8 * std::abs(value[i]));
    EXPECT_NEAR(res.idim.fit.parameters[i].sigma_classical, sigma[i], 1e-5 * sigma[i]);
  }
  ASSERT_EQ(res.runs.size(), 2u);
  EXPECT_NEAR(res.runs[0].quality[0].relative_error_pct, 4.083, 0.0005);
  EXPECT_TRUE(res.runs[1].validation);
  EXPECT_NEAR(res.runs[1].quality[0].relative_error_pct, 5.982, 0.0005);
  const EmpsValidationSummary v = ValidateEmpsIdim(ReadLoggedRun(kPulses), o, ref.theta);
  EXPECT_NEAR(res.runs[1].quality[0].relative_error_pct, v.relative_error_pct, 1e-9);
  EXPECT_EQ(res.runs[0].sha256, "6cf6814ae14618795da0101aae2bb97ff0c6351b0501b5492751b02b07facf7e");
}

TEST(EmpsIdimTest, AsymmetricMatchesTheLeastSquaresRecipe) {
  SKIP_IF_NO_EMPS();
  const IdentificationResult res = RunEmpsSpec("identify_emps_idim_asymmetric.yaml");
  EmpsIdimOptions o;
  o.decimate = true;
  o.asymmetric = true;
  const EmpsIdimSummary ref = RunEmpsIdim(ReadLoggedRun(kEmps), o);
  ASSERT_EQ(res.idim.fit.parameters.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(res.idim.fit.parameters[i].value, ref.theta(i), 1e-9 * std::abs(ref.theta(i)));
    EXPECT_NEAR(res.idim.fit.parameters[i].sigma_classical, ref.theta_std(i),
                1e-7 * ref.theta_std(i));
  }
  // The paper's finding: viscous friction differs by direction, Coulomb friction hardly.
  EXPECT_GT(res.idim.fit.parameters[3].value - res.idim.fit.parameters[1].value, 50.0);
  const EmpsValidationSummary v = ValidateEmpsIdim(ReadLoggedRun(kPulses), o, ref.theta);
  EXPECT_NEAR(res.runs[1].quality[0].relative_error_pct, v.relative_error_pct, 1e-9);
  EXPECT_LT(res.runs[1].quality[0].relative_error_pct, 5.982);
}

TEST(EmpsIdimTest, JointFitOfTwoRunsEqualsTheStackedLeastSquares) {
  SKIP_IF_NO_EMPS();
  // Both files as estimation runs, the second with weight 3.
  const IdentifySpec s = LoadIdentifySpec(kSourceDir + "/data/examples/identify_emps_idim.yaml",
                                          {"runs.0.file=" + kEmps, "runs.1.file=" + kPulses,
                                           "runs.1.role=estimation", "runs.1.weight=3"});
  const IdentificationResult res = RunIdentification(s);
  EmpsIdimOptions o;
  o.decimate = true;
  const EmpsRegression a = BuildEmpsRegression(ReadLoggedRun(kEmps), o);
  const EmpsRegression b = BuildEmpsRegression(ReadLoggedRun(kPulses), o);
  Eigen::MatrixXd X(a.X.rows() + b.X.rows(), 4);
  X << a.X, b.X;
  Eigen::VectorXd y(X.rows()), w(X.rows());
  y << a.y, b.y;
  w << Eigen::VectorXd::Ones(a.y.size()), Eigen::VectorXd::Constant(b.y.size(), 3.0);
  const Eigen::VectorXd ref = ClosedForm(X, y, w);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(res.idim.fit.parameters[i].value, ref(i), 1e-9 * std::abs(ref(i)));
  EXPECT_EQ(res.idim.fit.quality.size(), 2u);  // one per run
}

// --- spec, outputs, --expect -----------------------------------------------------------------

TEST(IdentifySpecTest, BadSpecsNameFileLineAndRule) {
  const std::string dir = kSourceDir + "/data/examples/";
  ExpectInvalid([&] { LoadIdentifySpec(dir + "identify_emps_idim.yaml", {"methd=idim"}); },
                {"identify_emps_idim.yaml", "methd", "unknown"});
  ExpectInvalid([&] { LoadIdentifySpec(dir + "identify_emps_idim.yaml", {"method=ls"}); },
                {"method = ls", "expected one of idim, oe"});
  ExpectInvalid([&] { LoadIdentifySpec(dir + "identify_emps_idim.yaml", {"method=oe"}); },
                {"identify_emps_idim.yaml", "expected an `oe:` section"});
  ExpectInvalid(
      [&] {
        LoadIdentifySpec(dir + "identify_emps_idim.yaml", {"runs.0.file=/nonexistent/x.mat"});
      },
      {"runs.0.file", "/nonexistent/x.mat", "no such file"});
  ExpectInvalid(
      [&] {
        LoadIdentifySpec(
            dir + "identify_rt_robot_idim.yaml",
            {"runs.0.file=" + dir + "identify_rt_robot_sim.yaml", "preprocessing.decimate=0"});
      },
      {"preprocessing.decimate = 0", ">= 1"});
  ExpectInvalid(
      [&] {
        LoadIdentifySpec(dir + "identify_rt_robot_idim.yaml",
                         {"runs.0.file=" + dir + "identify_rt_robot_sim.yaml",
                          "parameters={P9: {fixed: true}}"});
      },
      {"parameters.P9", "unknown parameter", "P1, P2, P3, P4, P5"});
}

TEST(IdentifySpecTest, FittedYamlRoundTripsThroughExpectAndDriftIsNamed) {
  SKIP_IF_NO_EMPS();
  const IdentifySpec spec = LoadIdentifySpec(kSourceDir + "/data/examples/identify_emps_idim.yaml",
                                             {"runs.0.file=" + kEmps, "runs.1.file=" + kPulses});
  const IdentificationResult res = RunIdentification(spec);
  IdentifySpec twice = spec;
  twice.runs[1].label = twice.runs[0].label;
  ExpectInvalid([&] { RunIdentification(twice); },
                {"runs.1.label = 'DATA_EMPS' is also the label of runs.0", "unique"});
  const std::string fitted = TempPath("fitted.yaml");
  AtomicWriteText(fitted, FittedParametersYaml(spec, res));
  const auto same = LoadExpectedParameters(fitted, 1e-12);
  EXPECT_EQ(same.size(), 4u);
  EXPECT_TRUE(CheckExpected(res.idim.fit, same).empty());
  const auto shipped =
      LoadExpectedParameters(kSourceDir + "/data/examples/expected_emps_idim.yaml", -1.0);
  EXPECT_TRUE(CheckExpected(res.idim.fit, shipped).empty());
  const std::string drift = TempPath("drift.yaml");
  AtomicWriteText(drift,
                  "rtol: 1e-4\nparameters:\n  M: 95.10893511\n  Fv: {value: 210, atol: 1}\n");
  const auto messages = CheckExpected(res.idim.fit, LoadExpectedParameters(drift, -1.0));
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find("Fv = 203.5034388 N s/m; expected 210"), std::string::npos)
      << messages[0];
  EXPECT_NE(messages[0].find("rtol 0.0001, atol 1"), std::string::npos) << messages[0];
  const std::string json = ReportJson(spec, res);
  for (const char* key : {"\"covariance\"", "\"correlation\"", "\"condition_number\"",
                          "\"unidentifiable\"", "\"timings_s\"", "\"preprocessing\"", "\"sha256\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  std::filesystem::remove(fitted);
  std::filesystem::remove(drift);
}

// --- uncertainty, residual analysis, series, force filter ----------------------------------

TEST(IdimUncertaintyTest, WhiteNoiseHacAgreesWithClassicalAndIntervalsUseIt) {
  // White noise: the HAC sigma estimates the same as the classical one (within the HAC's own
  // sampling error of a few per cent at 4000 rows), the HAC one is the default `sigma`, and the
  // 95 % interval is value -+ 1.96 sigma_hac.
  const Eigen::VectorXd theta = (Eigen::VectorXd(3) << 1.0, -2.0, 0.5).finished();
  Regression r = RandomRegression(4000, theta, 0.1, 11);
  r.weight.setOnes();
  const IdimSummary h = SolveIdim(r, Names(3), {}, IdimOptions{});
  EXPECT_EQ(h.fit.sigma_method, "hac");
  for (const auto& p : h.fit.parameters) {
    EXPECT_EQ(p.sigma, p.sigma_hac) << p.name;
    EXPECT_NEAR(p.sigma_hac / p.sigma_classical, 1.0, 0.1) << p.name;
    EXPECT_NEAR(p.ci95_high - p.value, 1.959963984540054 * p.sigma_hac, 1e-12 * p.sigma_hac);
    EXPECT_NEAR(p.value - p.ci95_low, 1.959963984540054 * p.sigma_hac, 1e-12 * p.sigma_hac);
  }
  ASSERT_EQ(h.fit.quality.size(), 1u);
  EXPECT_TRUE(h.fit.quality[0].analysed);
  EXPECT_EQ(h.fit.quality[0].residuals.independence.size(), 3u);
  // idim.covariance: classical makes the classical one `sigma` and `covariance`.
  IdimOptions o;
  o.covariance = IdimCovariance::kClassical;
  const IdimSummary s = SolveIdim(r, Names(3), {}, o);
  EXPECT_EQ(s.fit.sigma_method, "classical");
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(s.fit.parameters[i].sigma, s.fit.parameters[i].sigma_classical);
    EXPECT_EQ(h.fit.parameters[i].sigma_classical, s.fit.parameters[i].sigma_classical);
    EXPECT_EQ(h.fit.parameters[i].sigma_hac, s.fit.parameters[i].sigma_hac);
  }
  o.covariance = IdimCovariance::kHac;
  EXPECT_NE(h.covariance_method.find("Newey-West"), std::string::npos) << h.covariance_method;
  // A fixed bandwidth of 0 is White's heteroscedasticity-only estimate: (A^T A)^-1 A^T diag(e^2)
  // A (A^T A)^-1 N / (N - p).
  o.hac.bandwidth = 0.0;
  const IdimSummary w = SolveIdim(r, Names(3), {}, o);
  const Eigen::VectorXd e = r.y - r.X * ParameterValues(w.fit);
  const Eigen::MatrixXd bread = (r.X.transpose() * r.X).inverse();
  const Eigen::MatrixXd white =
      bread * r.X.transpose() * e.cwiseAbs2().asDiagonal() * r.X * bread * (4000.0 / 3997.0);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(w.fit.parameters[i].sigma_hac, std::sqrt(white(i, i)),
                1e-9 * std::sqrt(white(i, i)));
  o.hac.bandwidth = -2.0;
  ExpectInvalid([&] { SolveIdim(r, Names(3), {}, o); }, {"idim.hac.bandwidth = -2"});
}

TEST(IdimUncertaintyTest, RtRobotLogHasSeriesTimesAndForceLowpassRecoversTheParameters) {
  const SimulationConfig c =
      LoadSimulationConfig(kSourceDir + "/data/examples/identify_rt_robot_sim.yaml");
  const SimulationSummary sim = Simulate(c.Problem(), c.options);
  LoggedRun run;
  for (std::size_t i = 0; i < sim.log.names.size(); ++i)
    run.Add(sim.log.names[i], sim.log.units[i], sim.log.columns[i]);
  const std::string dir = kSourceDir + "/data/examples/";
  const IdentifySpec spec = LoadIdentifySpec(dir + "identify_rt_robot_idim.yaml",
                                             {"runs.0.file=" + dir + "identify_rt_robot_sim.yaml"});
  const Regression reg =
      BuildRegression(run, spec.model, spec.channels, spec.preprocess, spec.runs[0].selection);
  // Rows per axis: 12001 samples, 300 trimmed, decimated by 10 end-aligned: 1171, the last one
  // at the last kept sample 12001 - 100 - 1 = 11900 (t = 11.9 s); both axes share the times.
  ASSERT_EQ(reg.row_time_s.size(), static_cast<std::size_t>(reg.X.rows()));
  const std::size_t per_axis = reg.row_time_s.size() / 2;
  EXPECT_EQ(per_axis, 1171u);
  EXPECT_NEAR(reg.row_time_s[per_axis - 1], 11.9, 1e-9);
  EXPECT_NEAR(reg.row_time_s[1] - reg.row_time_s[0], 0.01, 1e-9);
  EXPECT_EQ(reg.row_time_s[0], reg.row_time_s[per_axis]);
  // The force/torque low-pass (same Butterworth as the positions) still recovers P1..P5.
  IdentifySpec filtered = spec;
  filtered.preprocess.force_lowpass = true;
  filtered.preprocess.force_lowpass_cutoff_hz = 100.0;
  const Regression freg = BuildRegression(run, filtered.model, filtered.channels,
                                          filtered.preprocess, filtered.runs[0].selection);
  EXPECT_GT((freg.y - reg.y).norm(), 0.0);
  const IdimSummary s = SolveIdim(freg, spec.model.parameters, spec.parameters, spec.idim);
  const double truth[] = {15.0, 5.0, 25.0 / 3.0, 20.0, 5.0};
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(s.fit.parameters[i].value, truth[i], 0.01 * truth[i]) << s.fit.parameters[i].name;
  // Two axes at one instant are one HAC sample: the bandwidth is from 1171 samples, and every
  // estimation quality entry carries its residual analysis.
  EXPECT_TRUE(std::isfinite(s.fit.hac_bandwidth));
  EXPECT_LT(s.fit.hac_bandwidth, 1171.0);
  ASSERT_EQ(s.fit.quality.size(), 2u);
  for (const auto& q : s.fit.quality) {
    EXPECT_TRUE(q.analysed);
    EXPECT_EQ(q.residuals.whiteness.Lags(), 25);
  }
  // The series of a result: one row per regression row, residual = measured - predicted.
  const std::string log = TempPath("rt_series.csv");
  WriteLoggedRun(run, log);
  IdentifySpec from_file = spec;
  from_file.runs[0].file = log;
  const IdentificationResult res = RunIdentification(from_file);
  const LoggedRun series = PredictionSeries(res);
  ASSERT_EQ(series.NumSamples(), static_cast<std::size_t>(res.idim.rows));
  EXPECT_EQ(series.ChannelNames(), (std::vector<std::string>{"run", "validation", "axis", "t",
                                                             "measured", "predicted", "residual"}));
  const auto& m = series.Get("measured").values;
  const auto& p = series.Get("predicted").values;
  const auto& e = series.Get("residual").values;
  double ss = 0.0;
  for (std::size_t k = 0; k < per_axis; ++k) ss += e[k] * e[k];
  EXPECT_NEAR(std::sqrt(ss / static_cast<double>(per_axis)), res.runs[0].quality[0].residual_rms,
              1e-9 * res.runs[0].quality[0].residual_rms);
  EXPECT_EQ(e[5], m[5] - p[5]);
  EXPECT_EQ(series.Get("axis").values.back(), 1.0);
  EXPECT_EQ(series.Get("t").unit, "s");
  EXPECT_EQ(series.Get("measured").unit, "N; N m");
}

TEST(IdimUncertaintyTest, BadUncertaintyAndFilterKeysNameTheRule) {
  const std::string dir = kSourceDir + "/data/examples/";
  const std::string file = "runs.0.file=" + dir + "identify_rt_robot_sim.yaml";
  auto load = [&](const std::string& set) {
    LoadIdentifySpec(dir + "identify_rt_robot_idim.yaml", {file, set});
  };
  ExpectInvalid([&] { load("idim.covariance=sandwich"); },
                {"idim.covariance = sandwich", "expected one of hac, classical"});
  ExpectInvalid([&] { load("idim.hac_bandwidth_samples=-1"); },
                {"idim.hac_bandwidth_samples", "auto or a number >= 0"});
  ExpectInvalid([&] { load("idim.residual_analysis={max_lags: 0}"); }, {"max_lags", ">= 1"});
  ExpectInvalid([&] { load("idim.residual_analysis={confidence: 1}"); },
                {"confidence", "in (0, 1)"});
  ExpectInvalid([&] { load("preprocessing.force_lowpass={order: 0}"); },
                {"preprocessing.force_lowpass.order", "within [1, 20]"});
  ExpectInvalid([&] { load("preprocessing.force_lowpass={cuttoff_hz: 5}"); }, {"cuttoff_hz"});
  const IdentifySpec on = LoadIdentifySpec(dir + "identify_rt_robot_idim.yaml",
                                           {file, "preprocessing.force_lowpass={}"});
  EXPECT_TRUE(on.preprocess.force_lowpass);
  EXPECT_EQ(on.preprocess.force_lowpass_cutoff_hz, 100.0);  // the position low-pass's
  EXPECT_EQ(on.preprocess.force_lowpass_order, 4);
  const IdentifySpec off = LoadIdentifySpec(dir + "identify_rt_robot_idim.yaml", {file});
  EXPECT_FALSE(off.preprocess.force_lowpass);
  // A cut-off above the Nyquist frequency of the run names the field.
  IdentifySpec high = on;
  high.preprocess.force_lowpass_cutoff_hz = 600.0;
  LoggedRun run;
  std::vector<double> t(400), q(400), f(400);
  for (int k = 0; k < 400; ++k) {
    t[k] = 1e-3 * k;
    q[k] = std::sin(t[k] * 10.0);
    f[k] = q[k];
  }
  for (const char* name : {"r_measured", "phi_measured"}) run.Add(name, "", q);
  run.Add("t", "s", t);
  run.Add("F_cmd", "N", f);
  run.Add("M_cmd", "N m", f);
  ExpectInvalid(
      [&] { BuildRegression(run, high.model, high.channels, high.preprocess, RunSelection{}); },
      {"preprocessing.force_lowpass.cutoff_hz = 600", "expected below the Nyquist frequency"});
}

}  // namespace
}  // namespace adaptune
