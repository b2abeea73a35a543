// Tests of identify/output_error.h: a closed-form linear case (estimate, σ against the
// least-squares formula), an unidentifiable pair, the Jet simulation against models/simulator
// and against central differences, synthesise-then-recover of the flexible XY-table's spring
// stiffness from quantised noisy encoders, and bad input.
#include "identify/output_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "models/plant.h"
#include "models/simulator.h"

namespace adaptune {
namespace {

#define EXPECT_THROWS_MESSAGE(statement, substring)                                    \
  do {                                                                                 \
    try {                                                                              \
      statement;                                                                       \
      ADD_FAILURE() << "expected std::invalid_argument";                               \
    } catch (const std::invalid_argument& e) {                                         \
      EXPECT_NE(std::string(e.what()).find(substring), std::string::npos) << e.what(); \
    }                                                                                  \
  } while (0)

const FittedParameter& Param(const ParameterFit& fit, const std::string& name) {
  for (const auto& p : fit.parameters)
    if (p.name == name) return p;
  throw std::runtime_error("no parameter " + name);
}

// EMPS axis without friction, no input: M q'' = -offset, so q(t) = q0 - offset t^2 / (2 M) is
// linear in the offset (and RK4 integrates the quadratic exactly).
OutputErrorProblem FreeFallProblem(double offset, double noise_std, int n) {
  OutputErrorProblem pr;
  pr.plant_model = "emps";
  pr.plant_options.friction = {FrictionSpec{}};
  pr.plant_options.actuators = {ActuatorSpec{}};
  pr.parameter_values = {{"M", 90.0}};
  pr.estimate = {{"offset", 0.0}};
  pr.outputs = {"q"};
  OutputErrorRun run;
  run.name = "free";
  run.sample_period_s = 1e-3;
  run.inputs = {std::vector<double>(n, 0.0)};
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, noise_std);
  std::vector<double> q(n);
  for (int k = 0; k < n; ++k) {
    const double t = k * 1e-3;
    q[k] = 0.1 - offset * t * t / (2.0 * 90.0) + (noise_std > 0 ? normal(rng) : 0.0);
  }
  run.measured = {q};
  run.initial_state = {0.1, 0.0};
  pr.runs = {run};
  return pr;
}

TEST(OutputError, LinearInOneParameterClosedForm) {
  const int n = 2000;
  const double noise = 1e-5;
  const OutputErrorProblem pr = FreeFallProblem(-4.0, noise, n);
  const OutputErrorSummary s = FitOutputError(pr, OutputErrorOptions{});
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  // Closed form: q - q0 = a theta with a_k = -t_k^2 / (2 M); theta = sum a (q - q0) / sum a^2,
  // sigma = s / sqrt(sum a^2) with s^2 = sum e^2 / (n - 1).
  double saa = 0, say = 0;
  for (int k = 0; k < n; ++k) {
    const double t = k * 1e-3, a = -t * t / 180.0;
    saa += a * a;
    say += a * (pr.runs[0].measured[0][k] - 0.1);
  }
  const double theta = say / saa;
  double see = 0;
  for (int k = 0; k < n; ++k) {
    const double t = k * 1e-3, e = pr.runs[0].measured[0][k] - 0.1 + theta * t * t / 180.0;
    see += e * e;
  }
  const double sigma = std::sqrt(see / (n - 1) / saa);
  const FittedParameter& off = Param(s.fit, "offset");
  EXPECT_NEAR(off.value, theta, 1e-9 * std::abs(theta));
  EXPECT_NEAR(off.sigma_classical, sigma, 1e-6 * sigma);
  EXPECT_EQ(s.fit.sigma_method, "hac");
  EXPECT_EQ(off.sigma, off.sigma_hac);
  EXPECT_NEAR(off.sigma_hac / off.sigma_classical, 1.0, 0.15) << "white noise: HAC ~ classical";
  EXPECT_NEAR(off.value, -4.0, 4 * sigma);
  EXPECT_FALSE(Param(s.fit, "M").sigma != 0.0) << "fixed parameters have sigma 0";
  EXPECT_TRUE(Param(s.fit, "M").fixed);
  ASSERT_EQ(s.fit.quality.size(), 1u);
  EXPECT_NEAR(s.fit.quality[0].residual_rms, std::sqrt(see / n), 1e-9);
  EXPECT_NE(s.BriefReport().find("offset"), std::string::npos);
}

TEST(OutputError, HacSigmaMatchesTheClosedFormSandwichUnderColouredNoise) {
  // AR(1) noise (rho = 0.95) on the free fall: the estimate is linear least squares in the
  // offset, so the HAC sigma is the closed-form sandwich with scores h_k = a_k e_k, Bartlett
  // weights 1 - l / S (S = 20 fixed) and the factor n / (n - 1).
  const int n = 2000;
  OutputErrorProblem pr = FreeFallProblem(-4.0, 0.0, n);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1e-5);
  double ar = 0.0;
  for (double& q : pr.runs[0].measured[0]) q += (ar = 0.95 * ar + normal(rng));
  OutputErrorOptions o;
  o.hac.bandwidth = 20.0;
  const OutputErrorSummary s = FitOutputError(pr, o);
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  std::vector<double> a(n), e(n);
  double saa = 0, say = 0;
  for (int k = 0; k < n; ++k) {
    const double t = k * 1e-3;
    a[k] = -t * t / 180.0;
    saa += a[k] * a[k];
    say += a[k] * (pr.runs[0].measured[0][k] - 0.1);
  }
  const double theta = say / saa;
  for (int k = 0; k < n; ++k) e[k] = pr.runs[0].measured[0][k] - 0.1 - a[k] * theta;
  double omega = 0;
  for (int l = 0; l < 20; ++l) {
    double g = 0;
    for (int k = l; k < n; ++k) g += a[k] * e[k] * a[k - l] * e[k - l];
    omega += (l == 0 ? 1.0 : 2.0 * (1.0 - l / 20.0)) * g;
  }
  const double sigma_hac = std::sqrt(omega / (saa * saa) * n / (n - 1.0));
  // The solver stops at its tolerances (a few 1e-9 relative here), so the sandwich built on the
  // closed-form estimate agrees to about 1e-6.
  const FittedParameter& off = Param(s.fit, "offset");
  EXPECT_NEAR(off.value, theta, 1e-8 * std::abs(theta));
  EXPECT_NEAR(off.sigma_hac, sigma_hac, 1e-5 * sigma_hac);
  EXPECT_EQ(off.sigma, off.sigma_hac);
  EXPECT_DOUBLE_EQ(s.fit.hac_bandwidth, 20.0);
  EXPECT_GT(off.sigma_hac, 3.0 * off.sigma_classical) << "coloured noise: classical too small";
  EXPECT_NEAR(off.ci95_high - off.value, 1.959963984540054 * off.sigma_hac, 1e-12 * sigma_hac);
  // covariance: classical keeps the classical one as `sigma`; the HAC one is still reported.
  o.covariance = SigmaCovariance::kClassical;
  const OutputErrorSummary c = FitOutputError(pr, o);
  EXPECT_EQ(c.fit.sigma_method, "classical");
  EXPECT_EQ(Param(c.fit, "offset").sigma, Param(c.fit, "offset").sigma_classical);
  EXPECT_NEAR(Param(c.fit, "offset").sigma_hac, sigma_hac, 1e-5 * sigma_hac);
}

TEST(OutputError, ReportsUnidentifiableDirection) {
  // q depends on offset / M only: the pair is not separately identifiable.
  OutputErrorProblem pr = FreeFallProblem(-4.0, 0.0, 500);
  pr.estimate = {{"M", 80.0}, {"offset", -3.0}};
  const OutputErrorSummary s = FitOutputError(pr, OutputErrorOptions{});
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  EXPECT_NEAR(Param(s.fit, "offset").value / Param(s.fit, "M").value, -4.0 / 90.0, 1e-8);
  ASSERT_EQ(s.fit.unidentifiable.size(), 1u);
  const auto& d = s.fit.unidentifiable[0];
  ASSERT_EQ(d.parameters.size(), 2u);
  EXPECT_NEAR(std::abs(d.coefficients[0]), std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(std::abs(d.coefficients[1]), std::sqrt(0.5), 1e-6);
  EXPECT_FALSE(Param(s.fit, "M").identifiable);
  EXPECT_TRUE(std::isnan(Param(s.fit, "M").sigma));
  EXPECT_TRUE(std::isnan(s.fit.covariance(0, 1)));
}

// The flexible XY-table under the §4.5 PD controller, sampled at 1 kHz with 10 RK4 substeps, as
// the project's simulator runs it; `sensors` adds quantised noisy encoders.
SimulationSummary SimulateXyFlex(bool sensors, SimulationConfig* cfg) {
  *cfg = LoadSimulationConfig(std::string(ADAPTUNE_SOURCE_DIR) +
                              "/data/examples/xy_flex_4_5_circle_pd.yaml");
  SimulationOptions& o = cfg->options;
  o.mode = ControlMode::kSampled;
  o.sample_period_s = 1e-3;
  o.substeps = 10;
  o.duration_s = 3.0;
  if (sensors) {
    SensorSpec enc;
    enc.resolution = 2.0 * M_PI / 4096.0;  // 1024-line encoder x4 [rad] (15 um of slide travel)
    enc.noise_std = 5e-4;                  // [rad]
    o.sensors = {enc, enc, enc};
  }
  o.seed = 3;
  return Simulate(cfg->Problem(), o);
}

const std::vector<double>& Column(const SimulationLog& log, const std::string& name) {
  for (std::size_t c = 0; c < log.names.size(); ++c)
    if (log.names[c] == name) return log.columns[c];
  throw std::runtime_error("no column " + name);
}

// An open-loop output-error problem on samples [k0, k0 + len) of the XY log, excited by the
// logged (held) commands, matching x_motor, x_slide2 and y.
OutputErrorRun XySegment(const SimulationLog& log, int k0, int len, bool measured_channels,
                         const std::vector<double>& x0) {
  OutputErrorRun run;
  run.name = "t" + std::to_string(k0);
  run.sample_period_s = 1e-3;
  auto slice = [&](const std::vector<double>& v, double scale) {
    std::vector<double> s(v.begin() + k0, v.begin() + k0 + len);
    for (double& e : s) e *= scale;
    return s;
  };
  run.inputs = {slice(Column(log, "T1_cmd"), 1.0), slice(Column(log, "T3_cmd"), 1.0)};
  if (measured_channels) {
    run.measured = {slice(Column(log, "phi1_measured"), 0.01),
                    slice(Column(log, "phi2_measured"), 0.01),
                    slice(Column(log, "phi3_measured"), 0.01)};
  } else {
    run.measured = {slice(Column(log, "x_motor"), 1.0), slice(Column(log, "x_slide2"), 1.0),
                    slice(Column(log, "y"), 1.0)};
  }
  run.initial_state = x0;
  return run;
}

OutputErrorProblem XyProblem(const SimulationConfig& cfg) {
  OutputErrorProblem pr;
  pr.plant_model = "xy_table_flexible";
  const auto& params = cfg.plant->Parameters();
  for (std::size_t i = 0; i < params.size(); ++i)
    pr.parameter_values[params[i].name] = cfg.plant_parameters[i];
  pr.outputs = {"x_motor", "x_slide2", "y"};
  pr.excitation = OeExcitation::kOpenLoop;
  return pr;
}

TEST(OutputError, JetSimulationMatchesSimulator) {
  SimulationConfig cfg;
  const SimulationSummary sim = SimulateXyFlex(false, &cfg);
  ASSERT_TRUE(sim.IsUsable()) << sim.message;
  OutputErrorProblem pr = XyProblem(cfg);
  pr.estimate = {{"k"}};
  const int n = static_cast<int>(Column(sim.log, "t").size());
  const std::vector<double> x0 = cfg.plant->RestState({0.25, 0.5});
  pr.runs = {XySegment(sim.log, 0, n, false, x0)};
  OutputErrorOptions o;
  o.substeps = 10;
  const auto runs = SimulateOutputErrorRuns(pr, o, {});
  ASSERT_EQ(runs.size(), 1u);
  ASSERT_TRUE(runs[0].ok) << runs[0].message;
  double max_diff = 0, max_abs = 0;
  for (std::size_t j = 0; j < 3; ++j)
    for (int k = 0; k < n; ++k) {
      max_diff = std::max(max_diff, std::abs(runs[0].simulated[j][k] - pr.runs[0].measured[j][k]));
      max_abs = std::max(max_abs, std::abs(pr.runs[0].measured[j][k]));
    }
  EXPECT_GT(max_abs, 0.2);
  EXPECT_LT(max_diff, 1e-12) << "the same RK4 on the same held inputs";
}

TEST(OutputError, JetDerivativesMatchCentralDifferences) {
  SimulationConfig cfg;
  const SimulationSummary sim = SimulateXyFlex(false, &cfg);
  OutputErrorProblem pr = XyProblem(cfg);
  // Smoothed Coulomb friction (tanh, 0.1 rad/s) keeps the outputs differentiable in the
  // parameters; with the exact sign a stick-slip switch moves between the perturbed runs.
  pr.plant_options = DefaultPlantOptions("xy_table_flexible");
  for (auto& f : pr.plant_options.friction) f.smooth_sign_width = 0.1;
  pr.estimate = {{"k"}, {"m2"}, {"J1"}};
  const std::vector<double> x0 = cfg.plant->RestState({0.25, 0.5});
  pr.runs = {XySegment(sim.log, 0, 600, false, x0)};
  OutputErrorOptions o;
  o.substeps = 4;
  const std::vector<double> values{0.2, 3.8, 5e-4};
  const OutputErrorJacobian jac = EvaluateOutputError(pr, o, values);
  ASSERT_TRUE(jac.ok);
  ASSERT_EQ(jac.jacobian.rows(), 600 * 3);
  ASSERT_EQ(jac.jacobian.cols(), 3);
  const std::vector<int> index{6, 1, 4};  // k, m2, J1 in the plant's parameter order
  std::vector<double> p = cfg.plant_parameters;
  for (int c = 0; c < 3; ++c) {
    const double h = 1e-5 * values[c];
    std::vector<double> pp = p, pm = p;
    pp[index[c]] += h;
    pm[index[c]] -= h;
    const auto rp = SimulateOutputErrorRuns(pr, o, pp);
    const auto rm = SimulateOutputErrorRuns(pr, o, pm);
    double max_err = 0, max_col = 0;
    for (int k = 0; k < 600; ++k)
      for (int j = 0; j < 3; ++j) {
        const double fd = (rp[0].simulated[j][k] - rm[0].simulated[j][k]) / (2 * h);
        max_err = std::max(max_err, std::abs(fd - jac.jacobian(k * 3 + j, c)));
        max_col = std::max(max_col, std::abs(jac.jacobian(k * 3 + j, c)));
      }
    EXPECT_GT(max_col, 0.0) << pr.estimate[c].name;
    EXPECT_LT(max_err, 1e-5 * max_col) << pr.estimate[c].name;
  }
}

// Synthesise then recover: simulate the closed loop with known parameters and quantised noisy
// encoders, then fit k on three open-loop segments excited by the logged commands, estimating
// each segment's initial state (the encoders give no velocities).
TEST(OutputError, RecoversXyTableSpringStiffness) {
  SimulationConfig cfg;
  const SimulationSummary sim = SimulateXyFlex(true, &cfg);
  ASSERT_TRUE(sim.IsUsable()) << sim.message;
  const double k_true = 0.2;
  for (double start_factor : {0.7, 1.3}) {
    OutputErrorProblem pr = XyProblem(cfg);
    pr.estimate = {{"k", start_factor * k_true}};
    const auto& phi1 = Column(sim.log, "phi1_measured");
    const auto& phi2 = Column(sim.log, "phi2_measured");
    const auto& phi3 = Column(sim.log, "phi3_measured");
    for (int k0 : {400, 1200, 2000}) {
      // Initial guess: measured positions, velocities from a ±10-sample difference.
      auto rate = [&](const std::vector<double>& v) { return (v[k0 + 10] - v[k0 - 10]) / 0.02; };
      const std::vector<double> x0{phi1[k0],   phi2[k0],   phi3[k0],
                                   rate(phi1), rate(phi2), rate(phi3)};
      OutputErrorRun run = XySegment(sim.log, k0, 500, true, x0);
      run.estimate_initial_state = {"phi1", "phi2", "phi3", "phi1_dot", "phi2_dot", "phi3_dot"};
      pr.runs.push_back(run);
    }
    OutputErrorOptions o;
    o.substeps = 10;
    const OutputErrorSummary s = FitOutputError(pr, o);
    std::printf("%s", s.BriefReport().c_str());
    ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
    const FittedParameter& k = Param(s.fit, "k");
    EXPECT_NEAR(k.value, k_true, 0.02 * k_true) << "start " << start_factor * k_true;
    EXPECT_TRUE(k.identifiable);
    EXPECT_GT(k.sigma, 0.0);
    EXPECT_LT(std::abs(k.value - k_true), 4.0 * k.sigma + 1e-3 * k_true);
    ASSERT_EQ(s.fit.quality.size(), 9u);
    for (const auto& q : s.fit.quality) EXPECT_LT(q.residual_rms, 2e-5) << q.signal;  // [m]
  }
}

TEST(OutputError, WindowsWeightsAndStride) {
  const OutputErrorProblem base = FreeFallProblem(-4.0, 1e-5, 2000);
  const OutputErrorSummary s1 = FitOutputError(base, OutputErrorOptions{});
  OutputErrorProblem weighted = base;
  weighted.runs[0].weight = 4.0;
  const OutputErrorSummary s4 = FitOutputError(weighted, OutputErrorOptions{});
  EXPECT_NEAR(s4.final_cost, 4.0 * s1.final_cost, 1e-9 * s4.final_cost);
  EXPECT_NEAR(Param(s4.fit, "offset").value, Param(s1.fit, "offset").value, 1e-9);
  // sigma does not depend on a common weight (it rescales the noise variance too).
  EXPECT_NEAR(Param(s4.fit, "offset").sigma, Param(s1.fit, "offset").sigma,
              1e-6 * Param(s1.fit, "offset").sigma);

  OutputErrorProblem windowed = base;
  windowed.runs[0].window_start_s = 0.5;
  windowed.runs[0].window_end_s = 1.5;
  OutputErrorOptions o;
  o.residual_stride = 4;
  const OutputErrorSummary sw = FitOutputError(windowed, o);
  EXPECT_EQ(sw.num_residuals, 251);  // samples 500, 504, ..., 1500
  ASSERT_EQ(sw.fit.quality.size(), 1u);
  EXPECT_EQ(sw.fit.quality[0].num_samples, 1001);
  EXPECT_NEAR(Param(sw.fit, "offset").value, -4.0, 4 * Param(sw.fit, "offset").sigma);
  EXPECT_GT(Param(sw.fit, "offset").sigma, Param(s1.fit, "offset").sigma);
}

TEST(OutputError, BadInput) {
  OutputErrorProblem pr = FreeFallProblem(-4.0, 0.0, 100);
  OutputErrorOptions o;
  o.substeps = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "substeps = 0; expected >= 1");
  EXPECT_THROWS_MESSAGE(FitOutputError(pr, o), "output error options: substeps = 0; expected >= 1");
  o = OutputErrorOptions{};
  o.null_space_tolerance = 2;
  EXPECT_THROWS_MESSAGE(FitOutputError(pr, o), "null_space_tolerance = 2; expected in (0, 1)");
  o = OutputErrorOptions{};

  OutputErrorProblem bad = pr;
  bad.estimate = {{"Mass"}};
  EXPECT_THROWS_MESSAGE(FitOutputError(bad, o),
                        "estimate.Mass: unknown parameter of plant emps; expected one of M, "
                        "offset");
  bad = pr;
  bad.estimate = {{"M", -5.0}};
  EXPECT_THROWS_MESSAGE(FitOutputError(bad, o),
                        "estimate.M.initial = -5; expected within the bounds [0, inf]");
  bad = pr;
  bad.estimate = {{"offset", 3.0, -1.0, 1.0}};
  EXPECT_THROWS_MESSAGE(FitOutputError(bad, o),
                        "estimate.offset.initial = 3; expected within the bounds [-1, 1]");
  bad = pr;
  bad.outputs = {"x"};
  EXPECT_THROWS_MESSAGE(FitOutputError(bad, o), "outputs: 'x' is not an output of plant emps");
  bad = pr;
  bad.runs[0].initial_state = {0.1};
  EXPECT_THROWS_MESSAGE(FitOutputError(bad, o),
                        "runs[0] (free).initial_state: 1 values; expected 2 (q, q_dot)");
  bad = pr;
  bad.runs[0].inputs[0].resize(50);
  EXPECT_THROWS_MESSAGE(FitOutputError(bad, o),
                        "runs[0] (free).inputs[0]: 50 samples; expected 100 (as measured)");
  bad = pr;
  bad.runs[0].estimate_initial_state = {"v"};
  EXPECT_THROWS_MESSAGE(FitOutputError(bad, o),
                        "runs[0] (free).estimate_initial_state: 'v' is not a state of plant emps");
  bad = pr;
  bad.runs[0].window_start_s = 5.0;
  EXPECT_THROWS_MESSAGE(FitOutputError(bad, o), "holds no sample of the run");
  bad = pr;
  bad.excitation = OeExcitation::kEmpsCascade;
  bad.cascade.kp = -1;
  EXPECT_THROWS_MESSAGE(FitOutputError(bad, o), "cascade.kp = -1; expected > 0");
  bad.cascade.kp = 160.18;
  EXPECT_THROWS_MESSAGE(FitOutputError(bad, o), "runs[0] (free).reference: 0 channels; expected 1");
  bad = pr;
  bad.plant_model = "emp";
  EXPECT_THROWS_MESSAGE(FitOutputError(bad, o), "plant_model = 'emp'; expected one of");
}

TEST(OutputError, DivergingSimulationIsAStatus) {
  // A vanishing mass sends the state to infinity in the first step: Ceres reports a failure at
  // the starting point, no throw.
  OutputErrorProblem pr = FreeFallProblem(-4.0, 0.0, 200);
  pr.parameter_values["M"] = 1e-300;
  pr.runs[0].inputs[0].assign(200, 1e10);
  const OutputErrorSummary s = FitOutputError(pr, OutputErrorOptions{});
  EXPECT_FALSE(s.IsSolutionUsable());
  EXPECT_FALSE(s.message.empty());
}

}  // namespace
}  // namespace adaptune
