// Frozen-time linearisation and poles (design/linearise.h, design/poles.h): closed forms (double
// integrator, App. F), the thesis tables of App. B and App. F (slotine-li.md, "(open)" numbers),
// App. D (printed; max PD pole), autodiff vs central differences, and the decay rate of a
// simulated perturbation vs the slowest pole.
#include "design/poles.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "design/gains.h"
#include "design/linearise.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

constexpr double kTableTolRadS = 0.01;  // thesis tables print two decimals [rad/s]
constexpr double kClosedFormTolRadS = 1e-6;
constexpr double kTwoPi = 2.0 * M_PI;

std::string Example(const std::string& name) {
  return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/" + name;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("adaptune_design_" + name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  ::adaptune::test_cleanup::RemoveWhenTestEnds(path);
  return path.string();
}

using Complex = std::complex<double>;

std::vector<Complex> Values(const PoleAnalysis& a) {
  std::vector<Complex> v;
  for (const auto& p : a.poles) v.emplace_back(p.re, p.im);
  return v;
}

// Each expected pole matched (greedily, nearest first) to a distinct computed pole within tol.
void ExpectSamePoles(const std::vector<Complex>& got, std::vector<Complex> want, double tol,
                     const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  std::vector<bool> used(got.size(), false);
  for (const Complex& w : want) {
    int best = -1;
    for (std::size_t k = 0; k < got.size(); ++k)
      if (!used[k] && (best < 0 || std::abs(got[k] - w) < std::abs(got[best] - w)))
        best = static_cast<int>(k);
    ASSERT_GE(best, 0);
    used[best] = true;
    EXPECT_LT(std::abs(got[best] - w), tol)
        << what << ": expected " << w << ", nearest " << got[best];
  }
}

std::string Format(const PoleAnalysis& a) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(4);
  for (const auto& p : a.poles) {
    os << "    " << std::setw(10) << p.re << (p.im < 0 ? " - " : " + ") << std::setw(9)
       << std::abs(p.im) << "j  " << std::setw(8) << p.natural_frequency_hz << " Hz  zeta "
       << std::setw(7) << p.damping_ratio << "  " << StateKindName(p.kind) << " ("
       << p.dominant_coordinate << ")" << (p.structural_zero ? "  [structural zero]" : "") << "\n";
  }
  os << "    max response frequency " << a.max_response_frequency_hz << " Hz\n";
  return os.str();
}

PoleAnalysis Poles(const SimulationConfig& c, LinearisationOptions o) {
  return AnalysePoles(Linearise(c, o));
}

// ---------------------------------------------------------------------------------------------
// Double integrator: xy_table without friction under PD: -omega0 (beta +- sqrt(beta^2 - 1)).

std::string DoubleIntegratorYaml(double omega0, double beta) {
  std::ostringstream os;
  os << std::setprecision(17) << "plant:\n  model: xy_table\n  parameters: {P1: 46.5, P2: 4.3}\n"
     << "  friction: {x: {kind: none}, y: {kind: none}}\n"
     << "controller:\n  type: pd\n  model: mass_coulomb_2\n"
     << "  model_parameters: {P1: 46.5, P2: 4.3, P3: 0, P4: 0}\n"
     << "  gains: {omega0_rad_s: " << omega0 << ", beta: " << beta << "}\n"
     << "trajectory: {type: constant, q: [0.5, 0.5], duration_s: 5}\n"
     << "sampling: {mode: continuous}\nintegrator: {method: rk4, step_s: 1.0e-4}\n";
  return os.str();
}

TEST(Poles, DoubleIntegratorPdMatchesClosedForm) {
  const double omega0 = 10.0;
  for (double beta : {1.0, 0.7, 2.0}) {
    const auto c =
        LoadSimulationConfig(WriteTemp("double_integrator", DoubleIntegratorYaml(omega0, beta)));
    LinearisationOptions o;
    o.t_s = 0.3;
    o.mode = LinearisationOptions::kPd;
    const auto a = Poles(c, o);
    std::vector<Complex> want;
    for (int axis = 0; axis < 2; ++axis)
      for (const Complex& p : DesignModelPdPoles(omega0, beta)) want.push_back(p);
    // A repeated (defective) pole at beta = 1 is only sqrt(eps) accurate.
    ExpectSamePoles(Values(a), want, 1e-5 * omega0, "beta " + std::to_string(beta));
    EXPECT_TRUE(a.stable);
    for (const auto& p : a.poles) EXPECT_EQ(p.kind, StateKind::kControl);
    EXPECT_NEAR(a.max_response_frequency_hz,
                omega0 / kTwoPi * (beta >= 1 ? beta + std::sqrt(beta * beta - 1) : 1.0), 1e-4);
    // The gain helper inverts Gains::FromBandwidth.
    const auto bd = BandwidthFromGains(c.controller_options.gains, {46.5, 4.3});
    EXPECT_NEAR(bd.omega0_rad_s[0], omega0, 1e-12);
    EXPECT_NEAR(bd.beta[1], beta, 1e-12);
  }
}

// ---------------------------------------------------------------------------------------------
// App. F: actual XY-table at t = 0.01 s, SI units with Gamma converted from mm units.

struct AppFRow {
  const char* name;
  std::vector<double> gamma_inv_si;  // (Gamma11, Gamma22, Gamma33, Gamma44) in SI
  std::vector<Complex> axis_poles;   // the thesis row (one axis)
  int axis;                          // 0 = x, 1 = y
};

TEST(Poles, AppFTableAndClosedForm) {
  const std::vector<AppFRow> rows = {
      {"X Gamma11 = 1e-3", {1e3, 0, 0, 0}, {-17.95, -33.79, -1.39, 0}, 0},
      {"X Gamma11 = 1e-2", {1e4, 0, 0, 0}, {-17.95, {-17.59, 12.70}, {-17.59, -12.70}, 0}, 0},
      {"X Gamma33 = 1e3", {0, 0, 1e3, 0}, {-17.95, -34.56, -0.62, 0}, 0},
      {"X Gamma11 = 1e-3, Gamma33 = 1e3", {1e3, 0, 1e3, 0}, {-17.95, -33.11, -2.07, 0}, 0},
      {"Y Gamma22 = 1e-4", {0, 1e2, 0, 0}, {-17.95, -33.67, -1.51, 0}, 1},
      {"Y Gamma44 = 1e2", {0, 0, 0, 1e2}, {-17.95, -34.51, -0.67, 0}, 1},
      {"Y Gamma22 = 1e-4, Gamma44 = 1e2", {0, 1e2, 0, 1e2}, {-17.95, -32.93, -2.25, 0}, 1},
  };
  const std::vector<Complex> off = {-17.95, -35.19, 0, 0};  // an axis with Gamma = 0
  LinearisationOptions o;
  o.t_s = 0.01;
  {
    const auto c = LoadSimulationConfig(Example("poles_app_f_x.yaml"));
    // Trajectory values of the table (thesis in mm).
    double q[2], qd[2], qdd[2];
    c.trajectory->Evaluate(0.01, q, qd, qdd);
    EXPECT_NEAR(q[0] * 1e3, 650.0740, 1e-4);
    EXPECT_NEAR(qd[0] * 1e3, 14.8020, 1e-4);
    EXPECT_NEAR(qdd[0] * 1e3, 1479.7102, 1e-4);
    o.mode = LinearisationOptions::kPd;
    const auto pd = Poles(c, o);
    std::cout << "  App. F PD:\n" << Format(pd);
    ExpectSamePoles(Values(pd),
                    {{-17.59, 17.95}, {-17.59, -17.95}, {-17.59, 17.95}, {-17.59, -17.95}},
                    kTableTolRadS, "App. F PD");
    o.mode = LinearisationOptions::kAdaptationOff;
    const auto ao = Poles(c, o);
    std::cout << "  App. F adaptation off:\n" << Format(ao);
    ExpectSamePoles(Values(ao), {-17.95, -35.19, -17.95, -35.19}, kTableTolRadS,
                    "App. F adaptation off");
  }
  o.mode = LinearisationOptions::kAdaptive;
  for (const auto& row : rows) {
    std::ostringstream g;
    g << std::setprecision(17) << "controller.gamma_inv=[" << row.gamma_inv_si[0] << ", "
      << row.gamma_inv_si[1] << ", " << row.gamma_inv_si[2] << ", " << row.gamma_inv_si[3] << "]";
    const auto c = LoadSimulationConfig(Example("poles_app_f_x.yaml"), {g.str()});
    const auto lin = Linearise(c, o);
    const auto a = AnalysePoles(lin);
    std::cout << "  App. F " << row.name << ":\n" << Format(a);
    std::vector<Complex> want = row.axis_poles;
    want.insert(want.end(), off.begin(), off.end());
    ExpectSamePoles(Values(a), want, kTableTolRadS, row.name);

    // Closed form {-Lambda, 0, roots of l^2 + 2 beta omega0 l + (g_m x_d''^2 + g_f) / P_m}.
    double q[2], qd[2], qdd[2];
    c.trajectory->Evaluate(0.01, q, qd, qdd);
    const int i = row.axis;
    const double Pm = c.controller_model_parameters[i];
    const double w0 = 4 * kTwoPi, beta = 0.7;
    const double k0 = (row.gamma_inv_si[i] * qdd[i] * qdd[i] + row.gamma_inv_si[2 + i]) / Pm;
    const Complex disc = std::sqrt(Complex(beta * beta * w0 * w0 - k0, 0));
    std::vector<Complex> closed = {-w0 / (2 * beta), 0.0, -beta * w0 + disc, -beta * w0 - disc};
    const double k_off = 0.0;
    const Complex disc_off = std::sqrt(Complex(beta * beta * w0 * w0 - k_off, 0));
    for (const Complex& p :
         {Complex(-w0 / (2 * beta)), Complex(0.0), -beta * w0 + disc_off, -beta * w0 - disc_off})
      closed.push_back(p);
    ExpectSamePoles(Values(a), closed, kClosedFormTolRadS * 100,
                    std::string(row.name) + " closed form");
    EXPECT_EQ(a.num_structural_zeros, 3) << row.name;
  }
}

// ---------------------------------------------------------------------------------------------
// App. B: RT-robot at t = 0.27 s.

TEST(Poles, AppBPdOnDesignModelAndAdaptationOff) {
  const auto c = LoadSimulationConfig(Example("poles_app_b.yaml"));
  LinearisationOptions o;
  o.t_s = 0.27;
  o.mode = LinearisationOptions::kPd;
  o.design_model_plant = true;
  const auto pd = Poles(c, o);
  std::cout << "  App. B PD on the design model (3.3) at r0 = r_d(0.27):\n" << Format(pd);
  ExpectSamePoles(Values(pd), {-10, -10, -10, -10}, kTableTolRadS, "App. B PD");

  o.design_model_plant = false;
  o.include_actuator_states = false;
  o.mode = LinearisationOptions::kAdaptationOff;
  const auto ao = Poles(c, o);
  std::cout << "  App. B adaptation off, 100 %, no motor lag:\n" << Format(ao);
  ExpectSamePoles(Values(ao), {-20, -5, -20, -5}, kTableTolRadS, "App. B adaptation off");
  EXPECT_TRUE(ao.stable);

  o.mode = LinearisationOptions::kAdaptive;
  const auto ad = Poles(c, o);
  std::cout << "  App. B adaptive, Gamma^-1 = diag(3,3,3,500,500), consistent model:\n"
            << Format(ad);
  EXPECT_EQ(ad.poles.size(), 9u);
  EXPECT_EQ(ad.num_structural_zeros, 3);  // m - n = 5 - 2 = 3 parameter directions unseen
  EXPECT_TRUE(ad.stable);

  // The full config plant (motor lag 25 rad/s) for information.
  o.include_actuator_states = true;
  std::cout << "  App. B adaptive with the motor lag (3.12), omega_m = 25 rad/s:\n"
            << Format(Poles(c, o));
}

// ---------------------------------------------------------------------------------------------
// App. D: flexible XY-table at t = 0.125 s; plant without Coulomb, controller friction 100 %.

TEST(Poles, AppDPrintsAllCasesAndMaxPdFrequency) {
  const auto c = LoadSimulationConfig(Example("poles_app_d.yaml"));
  LinearisationOptions o;
  o.t_s = 0.125;
  o.plant_without_coulomb = true;
  int total = 0;
  double pd_max_hz = 0;
  for (auto mode : {LinearisationOptions::kPd, LinearisationOptions::kAdaptationOff,
                    LinearisationOptions::kAdaptive}) {
    o.mode = mode;
    const auto a = Poles(c, o);
    std::cout << "  App. D " << ModeName(mode) << ":\n" << Format(a);
    total += static_cast<int>(a.poles.size());
    if (mode == LinearisationOptions::kPd) {
      for (const auto& p : a.poles) pd_max_hz = std::max(pd_max_hz, p.natural_frequency_hz);
      // The largest PD pole is the belt-spring mode (unmodelled), not a control pole.
      EXPECT_NEAR(a.max_pole_frequency_hz, pd_max_hz, 1e-12);
      EXPECT_LT(a.max_response_frequency_hz, pd_max_hz);
    }
  }
  EXPECT_EQ(total, 22);
  std::cout << "  App. D max |PD pole| / 2 pi = " << pd_max_hz << " Hz\n";
  EXPECT_NEAR(pd_max_hz, 3.4, 0.1);
  // PD with the controller's friction compensation at 100 % (for comparison).
  o.mode = LinearisationOptions::kPd;
  o.pd_friction_compensation = 1.0;
  std::cout << "  App. D PD with 100 % friction compensation:\n" << Format(Poles(c, o));
}

// ---------------------------------------------------------------------------------------------
// Autodiff Jacobian vs central differences of the double closed loop.

void ExpectJacobianMatchesFiniteDifferences(const Linearisation& lin, const std::string& what) {
  const int nz = static_cast<int>(lin.z_star.size());
  Eigen::MatrixXd fd(nz, nz);
  std::vector<double> zp(nz), zm(nz), fp(nz), fm(nz), f0(nz);
  lin.f(lin.z_star.data(), f0.data());
  for (int r = 0; r < nz; ++r)
    EXPECT_NEAR(f0[r], lin.zdot_star[r], 1e-9 * (1 + std::abs(f0[r])))
        << what << " f(z*)[" << r << "]";
  for (int k = 0; k < nz; ++k) {
    const double h = 1e-6 * std::max(1e-3, std::abs(lin.z_star[k]));
    for (int j = 0; j < nz; ++j) zp[j] = zm[j] = lin.z_star[j];
    zp[k] += h;
    zm[k] -= h;
    lin.f(zp.data(), fp.data());
    lin.f(zm.data(), fm.data());
    for (int r = 0; r < nz; ++r) fd(r, k) = (fp[r] - fm[r]) / (2 * h);
  }
  const double scale = std::max(1.0, lin.A.cwiseAbs().maxCoeff());
  for (int r = 0; r < nz; ++r)
    for (int k = 0; k < nz; ++k)
      EXPECT_NEAR(lin.A(r, k), fd(r, k), 1e-6 * scale + 1e-5 * std::abs(fd(r, k)))
          << what << ": d f[" << lin.state_names[r] << "] / d " << lin.state_names[k];
}

TEST(Poles, AutodiffMatchesCentralDifferences) {
  LinearisationOptions o;
  o.mode = LinearisationOptions::kAdaptive;
  o.t_s = 0.27;
  ExpectJacobianMatchesFiniteDifferences(
      Linearise(LoadSimulationConfig(Example("poles_app_b.yaml")), o), "App. B with lag");
  o.t_s = 0.125;
  ExpectJacobianMatchesFiniteDifferences(
      Linearise(LoadSimulationConfig(Example("poles_app_d.yaml")), o), "App. D");
  o.plant_without_coulomb = true;
  ExpectJacobianMatchesFiniteDifferences(
      Linearise(LoadSimulationConfig(Example("poles_app_d.yaml")), o), "App. D no Coulomb");
  o.plant_without_coulomb = false;
  o.mode = LinearisationOptions::kPd;
  o.t_s = 0.7;
  ExpectJacobianMatchesFiniteDifferences(
      Linearise(LoadSimulationConfig(Example("cart_two_pendulums_lugre_pd.yaml")), o),
      "cart + pendulums with LuGre");
}

// ---------------------------------------------------------------------------------------------
// A simulated small perturbation decays at the slowest pole's rate.

TEST(Poles, SimulatedDecayMatchesSlowestPole) {
  const double omega0 = 10.0, beta = 2.0;  // real poles -2.68 and -37.3 rad/s per axis
  auto c = LoadSimulationConfig(WriteTemp("decay", DoubleIntegratorYaml(omega0, beta)));
  LinearisationOptions o;
  o.t_s = 0.0;
  o.mode = LinearisationOptions::kPd;
  const auto lin = Linearise(c, o);
  const auto a = AnalysePoles(lin);
  double slowest = -1e300;
  for (const auto& p : a.poles) slowest = std::max(slowest, p.re);

  SimulationOptions so = c.options;
  so.mode = ControlMode::kContinuous;
  so.duration_s = 3.0;
  so.step_s = 1e-3;
  so.initial_state.assign(lin.z_star.data(), lin.z_star.data() + lin.z_star.size());
  so.initial_state[0] += 1e-3;  // 1 mm on x
  const auto sum = Simulate(c.Problem(), so);
  ASSERT_TRUE(sum.IsUsable()) << sum.message;
  const auto& names = sum.log.names;
  const auto it = std::find(names.begin(), names.end(), "e_x");
  ASSERT_NE(it, names.end());
  const auto& e = sum.log.columns[it - names.begin()];
  const auto& t = sum.log.columns[0];
  auto at = [&](double ts) {
    std::size_t k = 0;
    while (k + 1 < t.size() && t[k] < ts) ++k;
    return std::abs(e[k]);
  };
  const double rate = std::log(at(1.0) / at(2.0)) / 1.0;
  std::cout << "  decay rate " << rate << " 1/s, slowest pole " << slowest << " rad/s\n";
  EXPECT_NEAR(rate, -slowest, 0.03 * std::abs(slowest));
}

TEST(Poles, BadOptionsAreRejected) {
  const auto c = LoadSimulationConfig(Example("poles_app_f_x.yaml"));
  LinearisationOptions o;
  o.t_s = std::nan("");
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("t_s"), std::string::npos);
  EXPECT_THROW(Linearise(c, o), std::invalid_argument);
  o.t_s = 0;
  o.a_star = {1, 2};
  EXPECT_THROW(Linearise(c, o), std::invalid_argument);
  EXPECT_THROW(ParseMode("adaptiv"), std::invalid_argument);
}

}  // namespace
}  // namespace adaptune
