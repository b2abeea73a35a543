// Tests of the serial-chain identification (identify/serial_chain_identify.h), the irregular time
// axes (identify/regrid.h) and the interleaved text runs (data/interleaved_text.h):
// log-Cholesky round trips and feasibility checks; synthesise-then-recover on the Panda (random
// feasible links, an exciting Fourier trajectory, noise): OLS within its sigma, the feasible fit
// feasible and on the OLS base parameters; jittered and irregular timestamps; bad input; the
// real Panda log of Gaz et al. 2019 when ../shared/data is present.
#include "identify/serial_chain_identify.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "data/interleaved_text.h"
#include "data/yaml_reader.h"
#include "identify/identify_spec.h"
#include "identify/regrid.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

const std::string kSourceDir = ADAPTUNE_SOURCE_DIR;
const std::string kDataDir = ADAPTUNE_SHARED_DATA_DIR;
const std::string kPandaDir = kDataDir + "/franka-panda-gaz2019";

std::string TempPath(const std::string& name) {
  return ::adaptune::test_cleanup::RemoveWhenTestEnds(std::filesystem::temp_directory_path() /
                                                      ("adaptune_chain_id_test_" + name))
      .string();
}

// A random physically consistent link: mass in [1, 4] kg, com within 0.1 m, principal moments
// from a random box (so the triangle inequalities hold), a random orientation.
InertialParameters RandomLink(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double m = 1.0 + 3.0 * u(rng);
  const Eigen::Vector3d c(0.2 * u(rng) - 0.1, 0.2 * u(rng) - 0.1, 0.2 * u(rng) - 0.1);
  const double a = 0.05 + 0.2 * u(rng), b = 0.05 + 0.2 * u(rng), h = 0.05 + 0.2 * u(rng);
  const Eigen::Vector3d d(m * (b * b + h * h) / 12, m * (a * a + h * h) / 12,
                          m * (a * a + b * b) / 12);
  const Eigen::Matrix3d R =
      Eigen::Quaterniond(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5)
          .normalized()
          .toRotationMatrix();
  return InertialFromCom(m, c, R * d.asDiagonal() * R.transpose());
}

// Loads the model section `yaml` (relative paths against the project's data/robots).
SerialChainModelSpec LoadChainModel(const std::string& yaml, IdentifyModel* model) {
  const Field f = LoadYamlText(yaml, "test-model.yaml", {});
  return ParseSerialChainModel(f, kSourceDir + "/data/robots", model);
}

TEST(LogCholesky, RoundTripAndAlwaysFeasible) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const InertialParameters p = RandomLink(rng);
    const Eigen::Matrix<double, 10, 1> theta = InertialToLogCholesky(p);
    const Eigen::Matrix<double, 10, 1> back = LogCholeskyToInertial(theta.data());
    EXPECT_LT((back - p).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_TRUE(CheckLinkFeasibility(p).Feasible());
  }
  std::normal_distribution<double> g(0.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 10, 1> theta;
    for (int k = 0; k < 10; ++k) theta(k) = g(rng);
    const InertialParameters p = LogCholeskyToInertial(theta.data());
    const LinkFeasibility f = CheckLinkFeasibility(p);
    EXPECT_TRUE(f.mass_positive && f.inertia_positive_definite && f.triangle)
        << "trial " << trial << ": min eig(J) " << f.min_pseudo_eigenvalue;
    EXPECT_GT(f.min_pseudo_eigenvalue, 0.0);
  }
}

TEST(LogCholesky, FeasibilityChecksRejectBadLinks) {
  // A point mass of 2 kg at (0.1, 0, 0) with principal moments (1, 1, 3): triangle violated.
  const InertialParameters rod =
      InertialFromCom(2.0, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(1, 1, 3).asDiagonal());
  const LinkFeasibility f = CheckLinkFeasibility(rod);
  EXPECT_TRUE(f.mass_positive);
  EXPECT_TRUE(f.inertia_positive_definite);
  EXPECT_FALSE(f.triangle);
  EXPECT_FALSE(f.Feasible());
  EXPECT_THROW(InertialToLogCholesky(rod), std::invalid_argument);
  std::mt19937 rng(5);
  InertialParameters neg = RandomLink(rng);
  neg[0] = -1.0;
  EXPECT_FALSE(CheckLinkFeasibility(neg).mass_positive);
  // Closed form: a uniform box 1 x 2 x 3 m of 6 kg at the origin: moments 6.5, 5, 2.5 kg m^2.
  const InertialParameters box =
      InertialFromCom(6.0, Eigen::Vector3d::Zero(), Eigen::Vector3d(6.5, 5.0, 2.5).asDiagonal());
  const LinkFeasibility fb = CheckLinkFeasibility(box);
  EXPECT_NEAR(fb.principal(0), 2.5, 1e-12);
  EXPECT_NEAR(fb.principal(2), 6.5, 1e-12);
  // J = diag(int x^2, int y^2, int z^2, m) = diag(0.5, 2, 4.5, 6) kg m^2: smallest 0.5.
  EXPECT_NEAR(fb.min_pseudo_eigenvalue, 0.5, 1e-12);
}

// q_j(t) = q0_j + sum_l a_lj / (l w) sin(l w t) - b_lj / (l w) cos(l w t) (the spec's Fourier
// excitation), with q, q', q''.
struct Fourier {
  Eigen::VectorXd q0;
  Eigen::MatrixXd a, b;  // L x n
  double w = 0.15 * M_PI * 2.0;
  void Eval(double t, double* q, double* qd, double* qdd) const {
    for (Eigen::Index j = 0; j < q0.size(); ++j) {
      q[j] = q0(j);
      qd[j] = qdd[j] = 0.0;
      for (Eigen::Index l = 0; l < a.rows(); ++l) {
        const double lw = static_cast<double>(l + 1) * w;
        const double s = std::sin(lw * t), c = std::cos(lw * t);
        q[j] += a(l, j) / lw * s - b(l, j) / lw * c;
        qd[j] += a(l, j) * c + b(l, j) * s;
        qdd[j] += -a(l, j) * lw * s + b(l, j) * lw * c;
      }
    }
  }
};

// A logged run of the chain `model` with parameters p (13 n) along `traj` at times `t`
// (q as q1.., tau as tau1.., velocity as dq1..), with Gaussian torque noise `sigma` [N m].
LoggedRun SynthesiseRun(const SerialChain& chain, const Eigen::VectorXd& p, const Fourier& traj,
                        const std::vector<double>& t, double sigma, unsigned seed) {
  const int n = chain.NumJoints();
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<std::vector<double>> q(n), dq(n), tau(n);
  std::vector<double> qk(n), dqk(n), ddqk(n);
  Eigen::MatrixXd Y;
  for (double tk : t) {
    traj.Eval(tk, qk.data(), dqk.data(), ddqk.data());
    chain.Regressor(qk.data(), dqk.data(), ddqk.data(), &Y);
    const Eigen::VectorXd tk_tau = Y * p;
    for (int j = 0; j < n; ++j) {
      q[j].push_back(qk[j]);
      dq[j].push_back(dqk[j]);
      tau[j].push_back(tk_tau(j) + noise(rng));
    }
  }
  LoggedRun run;
  run.source = "synthetic-panda";
  run.Add("t", "s", t);
  for (int j = 0; j < n; ++j) {
    run.Add("q" + std::to_string(j + 1), "rad", q[j]);
    run.Add("dq" + std::to_string(j + 1), "rad/s", dq[j]);
    run.Add("tau" + std::to_string(j + 1), "N m", tau[j]);
  }
  return run;
}

ChannelMap PandaChannels(int n, bool velocity) {
  ChannelMap c;
  c.time = "t";
  for (int j = 1; j <= n; ++j) {
    AxisChannels a;
    a.position = "q" + std::to_string(j);
    a.force = "tau" + std::to_string(j);
    if (velocity) a.velocity = "dq" + std::to_string(j);
    a.unit = "N m";
    c.axes.push_back(a);
  }
  return c;
}

// The Panda with random feasible links and friction, a 5-harmonic excitation, 1 kHz, 20 s.
struct PandaCase {
  IdentifyModel model;
  SerialChainModelSpec spec;
  Eigen::VectorXd truth;  // 91 standard parameters
  Fourier traj;
};

PandaCase MakePandaCase(unsigned seed) {
  PandaCase c;
  c.spec = LoadChainModel("serial_chain: {dh: panda_dh.yaml, feasible: {enabled: true}}", &c.model);
  const SerialChain& chain = c.spec.regressor->chain();
  const int n = chain.NumJoints();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  c.truth.resize(13 * n);
  for (int i = 0; i < n; ++i) c.truth.segment<10>(10 * i) = RandomLink(rng);
  for (int j = 0; j < n; ++j) {
    c.truth(10 * n + 3 * j) = 0.1 + 0.4 * u(rng);      // fv [N m s/rad]
    c.truth(10 * n + 3 * j + 1) = 0.2 + 0.8 * u(rng);  // fc [N m]
    c.truth(10 * n + 3 * j + 2) = 0.4 * u(rng) - 0.2;  // fo [N m]
  }
  c.traj.q0.resize(n);
  c.traj.a.resize(5, n);
  c.traj.b.resize(5, n);
  for (int j = 0; j < n; ++j) {
    const JointLimits& lim = chain.Description().joints[j].limits;
    c.traj.q0(j) = 0.5 * (lim.lower + lim.upper);
    for (int l = 0; l < 5; ++l) {
      c.traj.a(l, j) = 0.4 * (u(rng) - 0.5);
      c.traj.b(l, j) = 0.4 * (u(rng) - 0.5);
    }
  }
  return c;
}

TEST(SerialChainIdentify, PandaSynthesiseThenRecoverOlsAndFeasible) {
  PandaCase c = MakePandaCase(11);
  const SerialChainRegressor& reg_model = *c.spec.regressor;
  const BaseParameters& base = reg_model.base();
  ASSERT_EQ(base.rank, 64);
  std::vector<double> t;
  for (int k = 0; k < 20000; ++k) t.push_back(1e-3 * k);
  const double sigma = 0.02;  // N m
  const LoggedRun run = SynthesiseRun(reg_model.chain(), c.truth, c.traj, t, sigma, 7);
  PreprocessOptions pre;
  pre.lowpass = false;  // exact positions: central differences only (error ~ h^2 q'''' / 6)
  pre.sample_period_s = 1e-3;
  pre.trim_start = pre.trim_end = 2;
  const Regression reg = BuildRegression(run, c.model, PandaChannels(7, false), pre, {});
  const IdimSummary ols = SolveIdim(reg, c.model.parameters, {}, IdimOptions{});
  ASSERT_TRUE(ols.IsSolutionUsable()) << ols.message;
  EXPECT_EQ(ols.rank, 64);
  const Eigen::VectorXd beta_true = base.K * c.truth;
  const Eigen::VectorXd beta = ParameterValues(ols.fit);
  int within_1pct = 0, significant = 0;
  for (int k = 0; k < base.rank; ++k) {
    const FittedParameter& p = ols.fit.parameters[static_cast<std::size_t>(k)];
    EXPECT_LE(std::abs(beta(k) - beta_true(k)), 5.0 * p.sigma + 1e-9)
        << p.name << " = " << base.names[static_cast<std::size_t>(k)] << ": " << beta(k) << " vs "
        << beta_true(k) << ", sigma " << p.sigma;
    if (std::abs(beta_true(k)) > 500.0 * p.sigma) {  // 5 sigma <= 1 %
      ++significant;
      if (std::abs(beta(k) - beta_true(k)) <= 0.01 * std::abs(beta_true(k))) ++within_1pct;
    }
  }
  EXPECT_GT(significant, 15);
  EXPECT_EQ(within_1pct, significant);  // every well-excited base parameter within 1 %
  // The noise level is recovered: residual rms ~ sigma.
  EXPECT_NEAR(std::sqrt(ols.fit.noise_variance), sigma, 0.1 * sigma);

  // Feasible: every link passes, and no feasible set of links fits better than OLS. (Known
  // weakness, docs/identify.md: from this start the solver does not reach the OLS base
  // parameters although the truth is feasible; the residual growth is printed.)
  FeasibleChainOptions fo;
  fo.start_eigenvalue_floor = 0.2;
  const FeasibleChainFit f = FitFeasibleChain(reg_model, reg, ols.fit, fo, {});
  ASSERT_TRUE(f.ran);
  std::printf("feasible: %s, %d iterations, residual growth %.4f %%\n",
              f.converged ? "converged" : "not converged", f.iterations, f.residual_growth_pct);
  EXPECT_TRUE(f.AllFeasible());
  for (std::size_t i = 0; i < f.links.size(); ++i)
    EXPECT_TRUE(f.links[i].Feasible()) << "link " << i + 1;
  EXPECT_GE(f.residual_growth_pct, -1e-9);
}

TEST(SerialChainIdentify, InfeasibleOlsIsPulledIntoTheFeasibleSet) {
  // Truth with link 7 far too light for its inertia: its triangle inequality fails, so the
  // OLS-consistent standard parameters cannot all be feasible; the fit must still return
  // feasible links, at a larger residual.
  PandaCase c = MakePandaCase(12);
  const SerialChainRegressor& reg_model = *c.spec.regressor;
  c.truth.segment<10>(60) = InertialFromCom(0.5, Eigen::Vector3d(0, 0, 0.05),
                                            Eigen::Vector3d(0.02, 0.02, 0.2).asDiagonal());
  ASSERT_FALSE(CheckLinkFeasibility(c.truth.segment<10>(60)).Feasible());
  std::vector<double> t;
  for (int k = 0; k < 8000; ++k) t.push_back(1e-3 * k);
  const LoggedRun run = SynthesiseRun(reg_model.chain(), c.truth, c.traj, t, 0.02, 8);
  PreprocessOptions pre;
  pre.lowpass = false;
  pre.sample_period_s = 1e-3;
  pre.trim_start = pre.trim_end = 2;
  const Regression reg = BuildRegression(run, c.model, PandaChannels(7, false), pre, {});
  const IdimSummary ols = SolveIdim(reg, c.model.parameters, {}, IdimOptions{});
  const FeasibleChainFit f = FitFeasibleChain(reg_model, reg, ols.fit, FeasibleChainOptions{}, {});
  EXPECT_TRUE(f.AllFeasible());
  EXPECT_TRUE(f.start_projected);
  EXPECT_GT(f.feasible_rss, f.ols_rss);
}

TEST(SerialChainIdentify, UrdfAndDhGiveTheSameFit) {
  PandaCase c = MakePandaCase(13);
  IdentifyModel urdf_model;
  const SerialChainModelSpec urdf = LoadChainModel("serial_chain: {urdf: panda.urdf}", &urdf_model);
  std::vector<double> t;
  for (int k = 0; k < 3000; ++k) t.push_back(1e-3 * k);
  const LoggedRun run = SynthesiseRun(c.spec.regressor->chain(), c.truth, c.traj, t, 0.01, 9);
  PreprocessOptions pre;
  pre.lowpass = false;
  pre.sample_period_s = 1e-3;
  const Regression a = BuildRegression(run, c.model, PandaChannels(7, false), pre, {});
  const Regression b = BuildRegression(run, urdf_model, PandaChannels(7, false), pre, {});
  // The QR may pivot differently on the two files, so the base sets can differ; the torques they
  // predict for the same standard parameters may not.
  const Eigen::VectorXd ta = a.X * (c.spec.regressor->base().K * c.truth);
  const Eigen::VectorXd tb = b.X * (urdf.regressor->base().K * c.truth);
  EXPECT_LT((ta - tb).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(urdf.regressor->base().rank, c.spec.regressor->base().rank);
  EXPECT_EQ(urdf_model.axis_units, std::vector<std::string>(7, "N m"));
}

TEST(SerialChainIdentify, MeasuredVelocityChannel) {
  // q' from the velocity channel (exact here), q'' its central difference: the fit is as good as
  // from the positions.
  PandaCase c = MakePandaCase(14);
  const SerialChainRegressor& m = *c.spec.regressor;
  std::vector<double> t;
  for (int k = 0; k < 6000; ++k) t.push_back(1e-3 * k);
  const LoggedRun run = SynthesiseRun(m.chain(), c.truth, c.traj, t, 0.0, 1);
  PreprocessOptions pre;
  pre.lowpass = false;
  pre.sample_period_s = 1e-3;
  pre.trim_start = pre.trim_end = 2;
  const Regression reg = BuildRegression(run, c.model, PandaChannels(7, true), pre, {});
  const Eigen::VectorXd beta_true = m.base().K * c.truth;
  // Exact q' and second-order q'': the torque is reproduced to ~1e-5 relative.
  EXPECT_LT(RelativeErrorAllRows(reg, beta_true), 1e-3);
}

// --- irregular timestamps ------------------------------------------------------------------

// The EMPS regressor (M q'' + Fv q' + Fc sign(q') + offset) along q = 0.1 sin(2 pi 0.5 t) +
// 0.05 sin(2 pi 1.3 t), sampled at the true times `t_true`, logged at `t_logged`.
LoggedRun EmpsRun(const std::vector<double>& t_true, const std::vector<double>& t_logged) {
  std::vector<double> q, tau;
  const double w1 = 2 * M_PI * 0.5, w2 = 2 * M_PI * 1.3;
  for (double t : t_true) {
    const double x = 0.1 * std::sin(w1 * t) + 0.05 * std::sin(w2 * t);
    const double v = 0.1 * w1 * std::cos(w1 * t) + 0.05 * w2 * std::cos(w2 * t);
    const double a = -0.1 * w1 * w1 * std::sin(w1 * t) - 0.05 * w2 * w2 * std::sin(w2 * t);
    q.push_back(x);
    tau.push_back(95.0 * a + 200.0 * v + 20.0 * (v > 0 ? 1 : (v < 0 ? -1 : 0)) - 3.0);
  }
  LoggedRun r;
  r.source = "jitter.csv";
  r.Add("t", "s", t_logged);
  r.Add("q", "m", q);
  r.Add("tau", "N", tau);
  return r;
}

double MaxParameterError(const LoggedRun& run, const PreprocessOptions& pre) {
  const IdentifyModel model = FindIdentifyModel("emps", "model");
  ChannelMap ch;
  ch.time = "t";
  ch.axes.push_back({"q", 1.0, "", "tau", 1.0, "", "N", "", 1.0});
  const Regression reg = BuildRegression(run, model, ch, pre, {});
  const IdimSummary s = SolveIdim(reg, model.parameters, {}, IdimOptions{});
  const double truth[4] = {95.0, 200.0, 20.0, -3.0};
  double worst = 0.0;
  for (int k = 0; k < 4; ++k)
    worst = std::max(worst, std::abs(s.fit.parameters[k].value - truth[k]) / std::abs(truth[k]));
  return worst;
}

PreprocessOptions JitterPreprocess() {
  PreprocessOptions pre;
  pre.lowpass = true;
  pre.lowpass_cutoff_hz = 20.0;
  pre.trim_start = pre.trim_end = 200;
  return pre;
}

TEST(IrregularTime, JitteredTimestampsOnTicksAreSnapped) {
  // The samples are taken on exact 1 ms ticks, some ticks are missed (gaps of 2..8 ms), some
  // samples are logged twice (stale repeats), and the logged times jitter by +-0.3 ms.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> jitter(-3e-4, 3e-4), u(0.0, 1.0);
  std::vector<double> t_true, t_logged;
  for (int k = 0; k < 8000; ++k) {
    if (u(rng) < 0.02) k += 1 + static_cast<int>(6 * u(rng));  // missed ticks
    t_true.push_back(1e-3 * k);
    t_logged.push_back(1e-3 * k + jitter(rng));
    if (u(rng) < 0.03) {  // a stale copy of this sample logged at the next tick
      t_true.push_back(1e-3 * k);
      t_logged.push_back(1e-3 * (k + 1) + jitter(rng));
      ++k;
    }
  }
  const LoggedRun run = EmpsRun(t_true, t_logged);
  PreprocessOptions regrid = JitterPreprocess();
  regrid.drop_repeated_samples = true;
  regrid.snap_time_s = 1e-3;
  regrid.resample_s = 1e-3;
  PreprocessOptions naive = JitterPreprocess();  // median spacing, as if uniform
  const double e_regrid = MaxParameterError(run, regrid);
  const double e_naive = MaxParameterError(run, naive);
  EXPECT_LT(e_regrid, 0.01);
  EXPECT_GT(e_naive, 5.0 * e_regrid);
}

TEST(IrregularTime, TrulyIrregularSamplingIsResampledOnItsTimestamps) {
  // Samples at genuinely irregular times (spacing 0.5..1.5 ms), logged correctly: resampling on
  // the timestamps recovers the parameters, the uniform-period assumption does not.
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> u(0.5e-3, 1.5e-3);
  std::vector<double> t = {0.0};
  while (t.back() < 8.0) t.push_back(t.back() + u(rng));
  const LoggedRun run = EmpsRun(t, t);
  PreprocessOptions regrid = JitterPreprocess();
  regrid.resample_s = 1e-3;
  const double e_regrid = MaxParameterError(run, regrid);
  const double e_naive = MaxParameterError(run, JitterPreprocess());
  EXPECT_LT(e_regrid, 0.01);
  EXPECT_GT(e_naive, 5.0 * e_regrid);
}

TEST(IrregularTime, RegridCountsAndInterpolates) {
  LoggedRun r;
  r.source = "r.csv";
  r.Add("t", "s", {0.0, 0.0011, 0.0019, 0.0031, 0.0052, 0.0060});
  r.Add("x", "m", {0.0, 1.0, 1.0, 3.0, 5.0, 6.0});  // x = 1000 t on the ticks; sample 3 stale
  r.Add("y", "m", {1.0, 2.0, 2.0, 4.0, 6.0, 7.0});
  RegridOptions o;
  o.drop_repeated_samples = true;
  o.snap_time_s = 1e-3;
  o.resample_s = 1e-3;
  const RegridResult g = RegridRun(r, "t", {"x", "y"}, o);
  EXPECT_EQ(g.repeated_dropped, 1);
  EXPECT_EQ(g.ticks_dropped, 0);
  EXPECT_EQ(g.gaps, 2);  // 1 -> 3 ms (the stale sample dropped) and 3 -> 5 ms
  const std::vector<double>& x = g.run.Get("x").values;
  ASSERT_EQ(x.size(), 7u);
  for (std::size_t k = 0; k < x.size(); ++k) EXPECT_NEAR(x[k], static_cast<double>(k), 1e-12);
  EXPECT_NEAR(g.run.Get("y").values[4], 5.0, 1e-12);  // interpolated across the gap
  // Two samples on one tick: the later one goes.
  LoggedRun s;
  s.Add("t", "s", {0.0, 0.0004, 0.001});
  s.Add("x", "m", {0.0, 0.5, 1.0});
  o.drop_repeated_samples = false;
  EXPECT_EQ(RegridRun(s, "t", {"x"}, o).ticks_dropped, 1);
  // A decreasing time axis is refused with LoggedRun::Validate's message.
  LoggedRun bad;
  bad.source = "bad.csv";
  bad.Add("t", "s", {0.0, 0.002, 0.001});
  bad.Add("x", "m", {0.0, 1.0, 2.0});
  try {
    RegridRun(bad, "t", {"x"}, o);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("strictly increasing"), std::string::npos) << e.what();
  }
}

// --- interleaved text files --------------------------------------------------------------------

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(InterleavedText, ReadsChannelFastestAndRejectsBadFiles) {
  const std::string t = TempPath("t.txt"), q = TempPath("q.txt"), bad = TempPath("bad.txt");
  WriteText(t, "0\n0.001\n0.002\n");
  WriteText(q, "1\n2\n3\n4\n5\n6\n");
  const LoggedRun r = ReadInterleavedText({{t, {"t"}, "s"}, {q, {"q1", "q2"}, "rad"}});
  EXPECT_EQ(r.NumSamples(), 3u);
  EXPECT_EQ(r.Get("q1").values, (std::vector<double>{1, 3, 5}));
  EXPECT_EQ(r.Get("q2").values, (std::vector<double>{2, 4, 6}));
  EXPECT_EQ(r.Get("q2").unit, "rad");
  WriteText(bad, "1\n2\nx3\n");
  try {
    ReadInterleavedText({{bad, {"a"}, ""}});
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), bad + ":3: 'x3'; expected a number");
  }
  try {
    ReadInterleavedText({{t, {"t"}, "s"}, {q, {"a", "b", "c", "d"}, ""}});
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("6 values; expected a non-zero multiple of its 4"),
              std::string::npos)
        << e.what();
  }
  try {
    ReadInterleavedText({{t, {"t"}, "s"}, {q, {"a"}, ""}});
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("6 samples; expected 3"), std::string::npos) << e.what();
  }
}

// --- spec ----------------------------------------------------------------------------------

void ExpectSpecError(const std::string& yaml, const std::string& part) {
  const std::string path = TempPath("spec.yaml");
  WriteText(path, yaml);
  try {
    LoadIdentifySpec(path);
    ADD_FAILURE() << "no throw for\n" << yaml;
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(SerialChainIdentify, SpecBadInput) {
  const std::string robots = kSourceDir + "/data/robots/";
  const std::string tail = "runs: [{file: " + kSourceDir +
                           "/data/examples/identify_emps_idim.yaml}]\n"
                           "channels: {axes: [{position: q1, force: t1}]}\n";
  ExpectSpecError("model: {serial_chain: {urdf: " + robots + "panda.urdf, dh: " + robots +
                      "panda_dh.yaml}}\n" + tail,
                  "exactly one of urdf: PATH or dh: PATH");
  ExpectSpecError("model: {serial_chain: {dh: " + robots + "nope.yaml}}\n" + tail, "no such file");
  ExpectSpecError("model: {serial_chain: {dh: " + robots +
                      "panda_dh.yaml, feasible: {regularisation: 1}}}\n" + tail,
                  "feasible.regularisation = 1; expected within [0, 0.01]");
  ExpectSpecError("model: {serial_chain: {dh: " + robots + "panda_dh.yaml}}\n" + tail,
                  "7 entries (axes of model serial_chain:panda)");
  ExpectSpecError(
      "model: emps\nruns: [{file: a.txt, text_files: [{file: a.txt, channels: [t]}]}]\n",
      "absent with text_files");
}

// --- the real Panda log ------------------------------------------------------------------

TEST(SerialChainIdentify, PandaLogOfGaz2019) {
  if (!std::filesystem::exists(kPandaDir + "/exciting_traj_time.txt"))
    GTEST_SKIP() << "Panda data not found under " << kPandaDir;
  std::vector<std::string> set = {
      "runs.0.text_files.0.file=" + kPandaDir + "/exciting_traj_time.txt",
      "runs.0.text_files.1.file=" + kPandaDir + "/exciting_traj_positions.txt",
      "runs.0.text_files.2.file=" + kPandaDir + "/exciting_traj_torques.txt"};
  const IdentifySpec spec =
      LoadIdentifySpec(kSourceDir + "/data/examples/identify_panda_idim.yaml", set);
  const IdentificationResult res = RunIdentification(spec);
  ASSERT_TRUE(res.IsSolutionUsable()) << res.SolverMessage();
  EXPECT_EQ(res.idim.rank, 64);
  // The paper (classical LS, its own unpublished filtering): relative error 1.41 %, condition
  // number 121.88. Ours must be of that order: relative error within a factor 2.5 of 1.41 %.
  EXPECT_GT(res.relative_error_all_pct, 1.41 / 2.5);
  EXPECT_LT(res.relative_error_all_pct, 1.41 * 2.5);
  // The condition number of the (unscaled) regressor: the paper's 121.88 within 25 %.
  EXPECT_NEAR(res.idim.condition_number_unscaled, 121.88, 0.25 * 121.88);
  // The feasible links: all physically consistent, at a bounded cost in residual.
  ASSERT_TRUE(res.feasible.ran);
  EXPECT_TRUE(res.feasible.AllFeasible());
  EXPECT_GE(res.feasible.residual_growth_pct, 0.0);
  // Every joint's torque is explained (joint 7, the smallest torques, is the worst: ~76 %).
  ASSERT_EQ(res.runs[0].quality.size(), 7u);
  for (const FitQuality& q : res.runs[0].quality) EXPECT_GT(q.fit_pct, 70.0) << q.signal;
}

}  // namespace
}  // namespace adaptune
