// Closed loops of the serial-chain plant under the chain's Slotine–Li / PD controller
// (docs/serial_chain.md, "The chain as a plant"): the Lyapunov function of Slotine & Li decreases
// along a continuous-time loop, the adaptive law tracks better than PD from wrong estimates on
// the two-link arm and on the Panda, the linearisation's Jacobian agrees with finite differences
// of its closed loop, the identified Panda (when the shared log is present) loads as plant
// parameters with the identified base parameters and goes through simulate and poles, and bad
// chain configs are named.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data/chain_plant_config.h"
#include "data/sim_config.h"
#include "design/linearise.h"
#include "models/plant_registry.h"
#include "models/serial_chain_controller.h"
#include "models/serial_chain_plant.h"
#include "tests/run_binary.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

namespace fs = std::filesystem;
using adaptune::test::RunBinary;

const std::string kSource = ADAPTUNE_SOURCE_DIR;

class SerialChainLoopTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("adaptune_chain_loop_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    test_cleanup::RemoveWhenTestEnds(dir_);
  }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // A two-link config: `controller` is the controller section's body.
  std::string TwoLink(const std::string& controller, const std::string& extra = "") {
    return Write("two_link.yaml",
                 "plant:\n  model: serial_chain\n  chain: " + kSource +
                     "/data/robots/two_link_dh.yaml\n" + extra + "controller:\n" + controller +
                     "trajectory:\n  type: sine\n  axes:\n"
                     "    - {offset: 0.2, amplitude: 0.5, frequency_hz: 0.5, waveform: cos}\n"
                     "    - {offset: 0.3, amplitude: 0.4, frequency_hz: 0.7, waveform: cos}\n"
                     "sampling: {mode: sampled, period_s: 0.001}\n"
                     "duration_s: 8\nmetrics: {window_s: [6, 8]}\n");
  }
  fs::path dir_;
};

double WindowRms(const SimulationSummary& s) {
  double sum = 0.0;
  for (const auto& m : s.metrics) sum += m.window.rms * m.window.rms;
  return std::sqrt(sum);
}

SimulationSummary RunConfig(const std::string& path) {
  const SimulationConfig c = LoadSimulationConfig(path);
  SimulationSummary s = Simulate(c.Problem(), c.options);
  EXPECT_TRUE(s.IsUsable()) << s.message;
  return s;
}

// V = 1/2 s^T M(q) s + 1/2 sum (a_hat - a)^2 / gamma_k has V' = -s^T Kd s along the continuous
// loop (M' - 2C skew, Y_b a exact): integrated with RK4 at 0.5 ms, V never rises by more than
// the integration error and V(T) - V(0) = -int s^T Kd s dt. Coulomb friction off in the plant
// and its estimates frozen at the true 0 (a sign switch is not smooth for RK4).
TEST_F(SerialChainLoopTest, LyapunovFunctionFollowsMinusSKdSOnTheTwoLinkArm) {
  const SimulationConfig c = LoadSimulationConfig(
      TwoLink("  type: slotine_li\n  model: serial_chain\n  gains: {Kd: [20, 10], Lambda: [5, 5]}\n"
              "  gamma_inv: 0.5\n  initial_estimates: {fraction: 0.5}\n",
              "  parameters: {fc_1: 0, fc_2: 0}\n"));
  ASSERT_TRUE(c.chain_controller_model);
  const Plant& plant = *c.plant;
  const SerialChainControllerModel& model = *c.chain_controller_model;
  const int n = 2, nx = plant.NumStates(), m = model.NumParams();
  ASSERT_EQ(nx, 4);
  const std::vector<double> a_true = c.controller_model_parameters;
  SlotineLiOptions law = c.controller_options;
  for (int k = 0; k < m; ++k)
    if (model.parameters[k].name.rfind("fc_", 0) == 0) {
      law.gamma_inv[k] = 0.0;
      law.a_hat0[k] = a_true[k];  // 0
    }
  const auto controller = MakeSerialChainSlotineLi(law, c.chain_controller_model);
  const Eigen::VectorXd p_full = ChainFullParameters(plant, c.plant_parameters);
  const std::vector<double>& Kd = law.gains.Kd;
  auto f = [&](double t, const std::vector<double>& z, std::vector<double>* dz) {
    std::vector<double> qd(n), qdd(n), qddd(n), tau(n);
    c.trajectory->Evaluate(t, qd.data(), qdd.data(), qddd.data());
    const ControllerSignals sig{z.data(), z.data() + n, qd.data(), qdd.data(), qddd.data()};
    dz->assign(z.size(), 0.0);
    controller->Compute(sig, z.data() + nx, tau.data(), dz->data() + nx);
    plant.Derivatives(t, z.data(), tau.data(), c.plant_parameters.data(), dz->data());
  };
  // V and s^T Kd s at (t, z).
  auto V = [&](double t, const std::vector<double>& z, double* dissipation) {
    std::vector<double> q_d(n), qd_d(n), qdd_d(n);
    c.trajectory->Evaluate(t, q_d.data(), qd_d.data(), qdd_d.data());
    Eigen::VectorXd s(n);
    for (int i = 0; i < n; ++i) s[i] = (z[n + i] - qd_d[i]) + law.gains.Lambda[i] * (z[i] - q_d[i]);
    *dissipation = 0.0;
    for (int i = 0; i < n; ++i) *dissipation += Kd[i] * s[i] * s[i];
    Eigen::MatrixXd M;
    model.chain->MassMatrix(z.data(), p_full.data(), &M);
    double v = 0.5 * s.dot(M * s);
    for (int k = 0; k < m; ++k) {
      if (law.gamma_inv[k] == 0.0) continue;
      const double d = z[nx + k] - a_true[k];
      v += 0.5 * d * d / law.gamma_inv[k];
    }
    return v;
  };
  std::vector<double> z = plant.RestState({0.7, 0.7});
  z[0] += 0.1;  // start off the trajectory
  for (double a : law.a_hat0) z.push_back(a);
  const double h = 5e-4;
  double d_prev = 0.0;
  const double v0 = V(0.0, z, &d_prev);
  double v_prev = v0, worst_rise = 0.0, dissipated = 0.0;
  std::vector<double> k1, k2, k3, k4, tmp(z.size());
  for (int step = 0; step < 8000; ++step) {
    const double t = step * h;
    auto axpy = [&](const std::vector<double>& k, double w) {
      for (std::size_t i = 0; i < z.size(); ++i) tmp[i] = z[i] + w * k[i];
      return tmp;
    };
    f(t, z, &k1);
    f(t + h / 2, axpy(k1, h / 2), &k2);
    f(t + h / 2, axpy(k2, h / 2), &k3);
    f(t + h, axpy(k3, h), &k4);
    for (std::size_t i = 0; i < z.size(); ++i)
      z[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    double d = 0.0;
    const double v = V(t + h, z, &d);
    dissipated += 0.5 * h * (d + d_prev);  // trapezoid
    worst_rise = std::max(worst_rise, v - v_prev);
    v_prev = v;
    d_prev = d;
  }
  EXPECT_LT(worst_rise, 1e-9 * v0);
  EXPECT_LT(v_prev, v0);
  EXPECT_NEAR(v0 - v_prev, dissipated, 1e-4 * dissipated);
  RecordProperty("V0", std::to_string(v0));
  RecordProperty("V_end", std::to_string(v_prev));
  RecordProperty("dissipated", std::to_string(dissipated));
}

// From 50 % estimates, Slotine–Li tracks the two-link arm far better than PD with the same Kd,
// Lambda (PD: the estimates frozen at zero), and its estimates stay bounded.
TEST_F(SerialChainLoopTest, AdaptiveTracksBetterThanPdOnTheTwoLinkArm) {
  const std::string gains = "  gains: {Kd: [20, 10], Lambda: [5, 5]}\n";
  const SimulationSummary pd = RunConfig(TwoLink("  type: pd\n  model: serial_chain\n" + gains));
  const SimulationSummary adaptive =
      RunConfig(TwoLink("  type: slotine_li\n  model: serial_chain\n" + gains +
                        "  gamma_inv: 2\n  initial_estimates: {fraction: 0.5}\n"));
  EXPECT_LT(WindowRms(adaptive), 0.2 * WindowRms(pd));
  for (double a : adaptive.final_estimates) EXPECT_LT(std::abs(a), 100.0);
  RecordProperty("rms_pd_rad", std::to_string(WindowRms(pd)));
  RecordProperty("rms_adaptive_rad", std::to_string(WindowRms(adaptive)));
}

// The same on the 7-joint Panda (the project's placeholder inertials as the truth).
TEST_F(SerialChainLoopTest, AdaptiveTracksBetterThanPdOnThePanda) {
  auto config = [&](const std::string& controller) {
    return Write("panda.yaml",
                 "plant:\n  model: serial_chain\n  chain: " + kSource +
                     "/data/robots/panda.urdf\ncontroller:\n  model: serial_chain\n"
                     "  gains: {Kd: 10, Lambda: 5}\n" +
                     controller +
                     "trajectory:\n  type: sine\n  axes:\n"
                     "    - {offset: 0, amplitude: 0.4, frequency_hz: 0.3, waveform: cos}\n"
                     "    - {offset: 0, amplitude: 0.3, frequency_hz: 0.25, waveform: cos}\n"
                     "    - {offset: 0, amplitude: 0.4, frequency_hz: 0.35, waveform: cos}\n"
                     "    - {offset: -1.6, amplitude: 0.4, frequency_hz: 0.3, waveform: cos}\n"
                     "    - {offset: 0, amplitude: 0.5, frequency_hz: 0.4, waveform: cos}\n"
                     "    - {offset: 1.6, amplitude: 0.4, frequency_hz: 0.3, waveform: cos}\n"
                     "    - {offset: 0.8, amplitude: 0.5, frequency_hz: 0.45, waveform: cos}\n"
                     "sampling: {mode: sampled, period_s: 0.001}\n"
                     "duration_s: 8\nmetrics: {window_s: [6, 8]}\n");
  };
  const SimulationSummary pd = RunConfig(config("  type: pd\n"));
  const SimulationSummary adaptive = RunConfig(
      config("  type: slotine_li\n  gamma_inv: 1\n  initial_estimates: {fraction: 0.5}\n"));
  EXPECT_LT(WindowRms(adaptive), 0.5 * WindowRms(pd));
  for (double a : adaptive.final_estimates) EXPECT_LT(std::abs(a), 100.0);
  RecordProperty("rms_pd_rad", std::to_string(WindowRms(pd)));
  RecordProperty("rms_adaptive_rad", std::to_string(WindowRms(adaptive)));
}

// The worst relative difference between the autodiff Jacobian lin.A and central differences
// (h = 1e-6, relative) of its double closed loop lin.f (built from the runtime plant and
// controller, independently of the Jets).
double WorstJacobianError(const Linearisation& lin) {
  const int nz = static_cast<int>(lin.z_star.size());
  double worst = 0.0;
  for (int k = 0; k < nz; ++k) {
    std::vector<double> zp(lin.z_star.data(), lin.z_star.data() + nz), zm = zp;
    const double h = 1e-6 * std::max(1.0, std::abs(zp[k]));
    zp[k] += h;
    zm[k] -= h;
    std::vector<double> fp(nz), fm(nz);
    lin.f(zp.data(), fp.data());
    lin.f(zm.data(), fm.data());
    for (int r = 0; r < nz; ++r)
      worst = std::max(worst, std::abs((fp[r] - fm[r]) / (2 * h) - lin.A(r, k)) /
                                  std::max(1.0, std::abs(lin.A(r, k))));
  }
  return worst;
}

// The Jacobian in column blocks of `block` state directions equals the one of the default
// block to the last bit (A, f(z*), the plant's own A).
void ExpectSameForBlock(const SimulationConfig& c, LinearisationOptions o, int block) {
  const Linearisation whole = Linearise(c, o);
  o.jacobian_block = block;
  const Linearisation blocked = Linearise(c, o);
  EXPECT_TRUE(blocked.A == whole.A) << "block " << block;
  EXPECT_TRUE(blocked.zdot_star == whole.zdot_star) << "block " << block;
  EXPECT_TRUE(blocked.plant_A == whole.plant_A) << "block " << block;
}

// The autodiff Jacobian of the linearised chain loop against central differences of its double
// closed loop (lin.f, built from the runtime plant and controller), PD and adaptive; the PD loop
// of the arm at rest is stable. The two-link loop (4 and 18 states) fits one Jet pass; seeding
// fewer directions per pass gives the same Jacobian to the last bit.
TEST_F(SerialChainLoopTest, LinearisationAgreesWithFiniteDifferences) {
  const SimulationConfig c = LoadSimulationConfig(
      TwoLink("  type: slotine_li\n  model: serial_chain\n  gains: {Kd: [20, 10], Lambda: [5, 5]}\n"
              "  gamma_inv: 0.5\n",
              "  friction: {q1: {kind: coulomb_viscous, offset: false, Fc: 0, Fv: 0.5}, q2: {kind: "
              "none}}\n"));
  for (auto mode : {LinearisationOptions::kPd, LinearisationOptions::kAdaptive}) {
    LinearisationOptions o;
    o.t_s = 0.3;
    o.mode = mode;
    const Linearisation lin = Linearise(c, o);
    const int nz = static_cast<int>(lin.z_star.size());
    ASSERT_EQ(nz,
              mode == LinearisationOptions::kPd ? 4 : 4 + c.chain_controller_model->NumParams());
    EXPECT_LT(WorstJacobianError(lin), 1e-6) << ModeName(mode);
    for (int block : {1, 3, 5}) ExpectSameForBlock(c, o, block);
    if (mode == LinearisationOptions::kPd) {
      const Eigen::VectorXcd ev = lin.A.eigenvalues();
      for (int k = 0; k < ev.size(); ++k) EXPECT_LT(ev[k].real(), 0.0);
    }
  }
}

// The adaptive Panda loop: 14 plant states + 64 estimates = 78, beyond one 32-direction Jet
// pass, so the Jacobian takes three passes; it agrees with central differences of the double
// loop on the moving trajectory of panda_slotine_li.yaml, and other blocks give the same bits.
// The shipped poles_panda_adaptive.yaml goes through `poles --mode adaptive`.
TEST_F(SerialChainLoopTest, AdaptivePandaLinearisationTakesSeveralJetPasses) {
  const SimulationConfig c = LoadSimulationConfig(kSource + "/data/examples/panda_slotine_li.yaml");
  LinearisationOptions o;
  o.t_s = 0.7;
  o.mode = LinearisationOptions::kAdaptive;
  const Linearisation lin = Linearise(c, o);
  ASSERT_EQ(lin.z_star.size(), 14 + 64);
  EXPECT_EQ(lin.num_estimates, 64);
  EXPECT_LT(WorstJacobianError(lin), 1e-6);
  ExpectSameForBlock(c, o, 13);
  LinearisationOptions bad = o;
  bad.jacobian_block = 33;
  EXPECT_THROW(Linearise(c, bad), std::invalid_argument);
  const auto poles = RunBinary(
      "poles " + kSource + "/data/examples/poles_panda_adaptive.yaml --at 0 --mode adaptive", true);
  EXPECT_EQ(poles.code, 0) << poles.out;
  EXPECT_NE(poles.out.find("78 poles"), std::string::npos) << poles.out;
  EXPECT_EQ(poles.out.find("UNSTABLE"), std::string::npos) << poles.out;
}

// The identified Panda: the fitted file `identify -o` writes loads as plant parameters whose
// base parameters are the identified ones, and the arm goes through simulate and poles. With the
// feasible fit enabled (as in the example) the file holds the feasible fit's base parameters
// (report JSON, serial_chain.feasible): the OLS ones give link 7 a negative Izz_7, so M(q) is
// not positive definite there.
TEST_F(SerialChainLoopTest, IdentifiedPandaLoadsSimulatesAndHasPoles) {
  const fs::path data = fs::path(ADAPTUNE_SHARED_DATA_DIR) / "franka-panda-gaz2019";
  if (!fs::exists(data / "exciting_traj_positions.txt")) GTEST_SKIP() << "no " << data;
  const std::string report = (dir_ / "panda_report.json").string();
  const auto id = RunBinary(
      "identify " + kSource + "/data/examples/identify_panda_idim.yaml" +
      " --set runs.0.text_files.0.file=" + (data / "exciting_traj_time.txt").string() +
      " --set runs.0.text_files.1.file=" + (data / "exciting_traj_positions.txt").string() +
      " --set runs.0.text_files.2.file=" + (data / "exciting_traj_torques.txt").string() + " -o " +
      (dir_ / "panda_feasible.yaml").string() + " --json > " + report);
  ASSERT_EQ(id.code, 0);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(report));
  const nlohmann::json& feasible = j.at("serial_chain").at("feasible").at("base_parameters");
  std::ifstream fitted_in(dir_ / "panda_feasible.yaml");
  const std::string fitted((std::istreambuf_iterator<char>(fitted_in)),
                           std::istreambuf_iterator<char>());
  EXPECT_NE(fitted.find("parameter_set: feasible"), std::string::npos) << fitted;
  const std::string config =
      Write("panda_identified.yaml",
            "plant:\n  model: serial_chain\n  chain: " + kSource +
                "/data/robots/panda.urdf\n  parameters_file: panda_feasible.yaml\n"
                "controller:\n  type: pd\n  model: serial_chain\n  gains: {Kd: 10, Lambda: 5}\n"
                "  friction_compensation: 1\n"
                "trajectory:\n  type: constant\n  q: [0, 0, 0, -1.6, 0, 1.6, 0.8]\n"
                "  duration_s: 1\nsampling: {mode: sampled, period_s: 0.001}\n");
  const SimulationConfig c = LoadSimulationConfig(config);
  // K p_plant = the file's base parameters.
  const auto& base = c.chain_controller_model->parameters;
  ASSERT_EQ(feasible.size(), base.size());
  const std::vector<double> beta =
      c.chain_controller_model->BaseOf(ChainFullParameters(*c.plant, c.plant_parameters));
  double worst = 0.0;
  for (std::size_t k = 0; k < base.size(); ++k) {
    const double given = feasible.at(base[k].name).get<double>();
    worst = std::max(worst, std::abs(beta[k] - given) / std::max(1.0, std::abs(given)));
  }
  EXPECT_LT(worst, 1e-10);
  const auto sim = RunBinary("simulate " + config, true);
  EXPECT_EQ(sim.code, 0) << sim.out;
  const auto poles = RunBinary("poles " + config + " --at 0.5 --mode pd", true);
  EXPECT_EQ(poles.code, 0) << poles.out;
  EXPECT_NE(poles.out.find("stable"), std::string::npos) << poles.out;
  EXPECT_EQ(poles.out.find("UNSTABLE"), std::string::npos) << poles.out;
}

// design on the chain plant: the two-link PD gains example runs end to end, the optimum lowers
// the objective below the baseline's and the designed config simulates.
TEST_F(SerialChainLoopTest, DesignTunesTheTwoLinkGains) {
  const std::string out = (dir_ / "designed.yaml").string();
  const auto r =
      RunBinary("design " + kSource + "/data/examples/design_two_link_pd.yaml -o " + out, true);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::size_t at = r.out.find("objective: ");
  ASSERT_NE(at, std::string::npos) << r.out;
  double baseline = 0.0, optimum = 0.0;
  ASSERT_EQ(
      std::sscanf(r.out.c_str() + at, "objective: %lf (baseline) -> %lf", &baseline, &optimum), 2)
      << r.out.substr(at, 80);
  EXPECT_LT(optimum, 0.5 * baseline);
  // The designed config names the chain relative to the examples folder.
  const auto sim = test::RunShell(
      "cd '" + kSource + "/data/examples' && '" ADAPTUNE_CLI_PATH "' simulate " + out + " 2>&1");
  EXPECT_EQ(sim.code, 0) << sim.out;
}

TEST_F(SerialChainLoopTest, BadChainConfigsAreNamed) {
  auto message = [&](const std::string& plant_extra, const std::string& controller) {
    const std::string path = Write(
        "bad.yaml", "plant:\n  model: serial_chain\n" + plant_extra + "controller:\n" + controller +
                        "trajectory: {type: constant, q: [0, 0], duration_s: 1}\n");
    try {
      LoadSimulationConfig(path);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string pd = "  type: pd\n  model: serial_chain\n  gains: {Kd: 1, Lambda: 1}\n";
  const std::string chain = "  chain: " + kSource + "/data/robots/two_link_dh.yaml\n";
  EXPECT_NE(message("", pd).find("model serial_chain needs chain: PATH"), std::string::npos);
  EXPECT_NE(message("  chain: nope.urdf\n", pd).find("cannot read the chain file"),
            std::string::npos);
  Write("fit.yaml", "parameters:\n  m_1: {value: 1}\n");
  EXPECT_NE(message(chain + "  parameters_file: fit.yaml\n", pd)
                .find("m_1: not a base parameter of the chain two_link"),
            std::string::npos);
  EXPECT_NE(message("  chain: " + kSource +
                        "/data/robots/two_link_dh.yaml\n  base_parameters: "
                        "{samples: 0}\n",
                    pd)
                .find("samples"),
            std::string::npos);
  const std::string rt =
      Write("rt.yaml", "plant: {model: rt_robot}\ncontroller:\n" + pd +
                           "trajectory: {type: constant, q: [0.3, 0], duration_s: 1}\n");
  try {
    LoadSimulationConfig(rt);
    ADD_FAILURE() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("controller.model = serial_chain; expected a plant of "
                                         "model serial_chain"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace adaptune
