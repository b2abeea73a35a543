#include "design/linearise.h"

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "design/gain_dual.h"
#include "models/plant_registry.h"
#include "models/regressor_registry.h"
#include "models/serial_chain_controller.h"

namespace adaptune {
namespace {

// Jet dimension: the state directions seeded in one pass of the Jacobian. A loop with more
// states (the adaptive Panda: 14 + 64) takes several passes (JetJacobian).
constexpr int kMaxStates = 32;
using Jet = ceres::Jet<double, kMaxStates>;

[[noreturn]] void Fail(const std::string& msg) { throw std::invalid_argument(msg); }

// The Jacobian J = df/dz (rows: f's size, columns: z's) and the value f(z) by forward-mode Jets,
// in column blocks: pass b seeds the directions z_k, k in [b block, (b + 1) block), the other
// entries are constants. A Jet's derivative parts do not mix (every operation acts on each part
// alone, with branches on the value), so each column is the same to the last bit whatever the
// block; a loop of at most `block` states takes the single pass it always took.
// f(const Jet* z, Jet* out) evaluates the function.
template <class F>
void JetJacobian(const std::vector<double>& z, int rows, int block, const F& f,
                 Eigen::VectorXd* value, Eigen::MatrixXd* J) {
  const int nz = static_cast<int>(z.size());
  std::vector<Jet> zj(nz), fj(rows);
  J->resize(rows, nz);
  int offset = 0;
  do {
    const int end = std::min(nz, offset + block);
    for (int k = 0; k < nz; ++k) zj[k] = k >= offset && k < end ? Jet(z[k], k - offset) : Jet(z[k]);
    f(zj.data(), fj.data());
    if (offset == 0 && value) {
      value->resize(rows);
      for (int r = 0; r < rows; ++r) (*value)[r] = fj[r].a;
    }
    for (int r = 0; r < rows; ++r)
      for (int k = offset; k < end; ++k) (*J)(r, k) = fj[r].v[k - offset];
    offset = end;
  } while (offset < nz);
}

// Everything the closed-loop function needs, resolved from config + options.
struct Setup {
  std::shared_ptr<const Plant> plant;  // the (possibly reduced) plant; null for the design model
  std::vector<double> p;               // its parameters
  SlotineLiOptions law;                // gains, Gamma^-1, a_hat (frozen value or z*), adapt
  bool estimate_states = false;        // a_hat are states of z
  FeedbackOptions feedback;
  std::vector<double> q_des, qd_des, qdd_des;  // desired values in controller coordinates
  std::vector<double> design_inertia;          // design_model_plant only
  double t = 0.0;
};

// The law's parameters as scalars G: double (Setup::law), or GainDual for the derivatives along
// directions of the gains (LineariseWithGainDerivatives).
template <typename G>
struct LawParameters {
  const G* Kd = nullptr;
  const G* Lambda = nullptr;
  const G* gamma_inv = nullptr;
  const G* a_hat0 = nullptr;  // the frozen estimates (no a_hat states) or z*'s (kAdaptive)
};
LawParameters<double> Parameters(const Setup& s) {
  return {s.law.gains.Kd.data(), s.law.gains.Lambda.data(), s.law.gamma_inv.data(),
          s.law.a_hat0.data()};
}

// The control law the linearisation differentiates, for a static regressor R (models/
// regressors.h) or a serial chain's run-time model (models/serial_chain_controller.h):
//   Axes(), Params(), Name(), Friction(), Info(), DesignInertia(a, working point),
//   Apply<T, G>(law parameters, adapt, q, q', q_d, q_d', q_d'', a_hat, tau, a_hat'),
//   MakeController(options); kStaticAxes: the axes when known at compile time, else -1.
template <class R>
struct RegressorLaw {
  static constexpr int kStaticAxes = R::kAxes;
  int Axes() const { return R::kAxes; }
  int Params() const { return R::kParams; }
  std::string Name() const { return R::Name(); }
  std::vector<bool> Friction() const {
    const auto f = R::IsFriction();
    return std::vector<bool>(f.begin(), f.end());
  }
  ParameterList Info() const { return RegressorParameters(R::Name(), "controller.model"); }
  std::vector<double> DesignInertia(const std::vector<double>& a,
                                    const std::vector<double>& wp) const {
    return adaptune::DesignInertia(R::Name(), a, wp);
  }
  template <typename T, typename G>
  void Apply(const LawParameters<G>& g, bool adapt, const T* q, const T* qd, const T* qdes,
             const T* qddes, const T* qdddes, const T* a_hat, T* tau, T* adot) const {
    SlotineLiLaw<R, T, G>(q, qd, qdes, qddes, qdddes, a_hat, g.Kd, g.Lambda, g.gamma_inv, adapt,
                          tau, adot);
  }
  std::unique_ptr<Controller> MakeController(const SlotineLiOptions& law) const {
    return MakeSlotineLi(law, "controller");
  }
};

struct SerialChainLaw {
  static constexpr int kStaticAxes = -1;
  std::shared_ptr<const SerialChainControllerModel> model;
  int Axes() const { return model->NumAxes(); }
  int Params() const { return model->NumParams(); }
  std::string Name() const { return "serial_chain"; }
  std::vector<bool> Friction() const { return model->friction; }
  ParameterList Info() const { return model->parameters; }
  std::vector<double> DesignInertia(const std::vector<double>& a,
                                    const std::vector<double>& wp) const {
    return model->DesignInertia(a, wp);
  }
  // Gains as doubles only (the chain's law is not templated on them).
  template <typename T, typename G>
  void Apply(const LawParameters<G>& g, bool adapt, const T* q, const T* qd, const T* qdes,
             const T* qddes, const T* qdddes, const T* a_hat, T* tau, T* adot) const {
    static_assert(std::is_same_v<G, double>, "the serial chain's law takes double gains");
    SerialChainSlotineLiLaw<T>(*model, q, qd, qdes, qddes, qdddes, a_hat, g.Kd, g.Lambda,
                               g.gamma_inv, adapt, tau, adot);
  }
  std::unique_ptr<Controller> MakeController(const SlotineLiOptions& law) const {
    return MakeSerialChainSlotineLi(law, model, "controller");
  }
};

// The closed loop z' = f(z) for the concrete plant type P and the law, any scalar T, the law's
// parameters g as G.
template <class P, class Law, typename T, typename G>
void PlantLoop(const P& plant, const Law& law, const Setup& s, const LawParameters<G>& g,
               const T* z, T* zdot, T* tau_out) {
  constexpr int n = P::kDof;
  const int na = law.Axes(), m = law.Params();
  if (P::kInputs != na)
    Fail("controller.model " + law.Name() + " has " + std::to_string(na) + " axes; the plant " +
         plant.Name() + " has " + std::to_string(P::kInputs));
  const int nx = plant.NumStates();
  std::vector<T> qc(na), qcd(na), qdes(na), qddes(na), qdddes(na), tau(na), adot(m), a_fixed(m);
  plant.model().Feedback(z, z + n, s.feedback, qc.data(), qcd.data());
  for (int i = 0; i < na; ++i) {
    qdes[i] = T(s.q_des[i]);
    qddes[i] = T(s.qd_des[i]);
    qdddes[i] = T(s.qdd_des[i]);
  }
  for (int j = 0; j < m; ++j) a_fixed[j] = T(g.a_hat0[j]);
  const T* a_hat = s.estimate_states ? z + nx : a_fixed.data();
  law.Apply(g, s.law.adapt, qc.data(), qcd.data(), qdes.data(), qddes.data(), qdddes.data(), a_hat,
            tau.data(), adot.data());
  std::vector<T> p(s.p.begin(), s.p.end());
  plant.DerivativesT(T(s.t), z, tau.data(), p.data(), zdot);
  if (s.estimate_states)
    for (int j = 0; j < m; ++j) zdot[nx + j] = adot[j];
  if (tau_out)
    for (int i = 0; i < na; ++i) tau_out[i] = tau[i];
}

// The design model  I_i qc_i'' = tau_i  per axis under the law; z = [qc, qc', a_hat].
template <class Law, typename T, typename G>
void DesignLoop(const Law& law, const Setup& s, const LawParameters<G>& g, const T* z, T* zdot,
                T* tau_out) {
  const int na = law.Axes(), m = law.Params();
  std::vector<T> qdes(na), qddes(na), qdddes(na), tau(na), adot(m), a_fixed(m);
  for (int i = 0; i < na; ++i) {
    qdes[i] = T(s.q_des[i]);
    qddes[i] = T(s.qd_des[i]);
    qdddes[i] = T(s.qdd_des[i]);
  }
  for (int j = 0; j < m; ++j) a_fixed[j] = T(g.a_hat0[j]);
  const T* a_hat = s.estimate_states ? z + 2 * na : a_fixed.data();
  law.Apply(g, s.law.adapt, z, z + na, qdes.data(), qddes.data(), qdddes.data(), a_hat, tau.data(),
            adot.data());
  for (int i = 0; i < na; ++i) {
    zdot[i] = z[na + i];
    zdot[na + i] = tau[i] / T(s.design_inertia[i]);
  }
  if (s.estimate_states)
    for (int j = 0; j < m; ++j) zdot[2 * na + j] = adot[j];
  if (tau_out)
    for (int i = 0; i < na; ++i) tau_out[i] = tau[i];
}

// The linearisation point's lag and LuGre states and the command tau* there, for any scalar T
// (double; GainDual for their motion with the gains). On entry z holds the positions, rates and
// estimates, the lag and LuGre states zero.
template <class P, class Law, typename T>
void PlantEquilibrium(const P& plant, const Law& law, const Setup& s, const LawParameters<T>& g,
                      std::vector<T>* z_io, T* tau_star) {
  std::vector<T>& z = *z_io;
  const int n = plant.NumDof();
  std::vector<T> zdot(z.size());
  PlantLoop<P, Law, T, T>(plant, law, s, g, z.data(), zdot.data(), tau_star);
  // Lags at their equilibrium y = tau(z*), y' = 0 (tau does not depend on lag states).
  for (int i = 0; i < plant.NumInputs(); ++i) {
    const int so = plant.LagStateOffset(i);
    if (so < 0) continue;
    z[so] = tau_star[i];
    z[so + 1] = T(0.0);
  }
  // LuGre z_j at dz_j/dt = 0; dz_j/dt is affine in z_j and independent of the other z.
  std::vector<T> z1 = z, zdot1(z.size());
  for (int j = 0; j < n; ++j)
    if (plant.LuGreStateOffset(j) >= 0) z1[plant.LuGreStateOffset(j)] = T(1.0);
  PlantLoop<P, Law, T, T>(plant, law, s, g, z.data(), zdot.data(), nullptr);
  PlantLoop<P, Law, T, T>(plant, law, s, g, z1.data(), zdot1.data(), nullptr);
  for (int j = 0; j < n; ++j) {
    const int zo = plant.LuGreStateOffset(j);
    if (zo < 0) continue;
    const T slope = zdot1[zo] - zdot[zo];
    z[zo] = slope != T(0.0) ? T(-zdot[zo] / slope) : T(0.0);
  }
}

// The plant the linearisation uses: the config's, or a copy without friction and/or lags.
void ResolvePlant(const SimulationConfig& c, const LinearisationOptions& o, Setup* s) {
  std::vector<double> p0 = c.plant_parameters;
  if (p0.empty()) p0 = c.plant->NominalParameters();
  if (!o.plant_without_coulomb && o.include_actuator_states) {
    s->plant = std::shared_ptr<const Plant>(c.plant.get(), [](const Plant*) {});
    s->p = p0;
    return;
  }
  PlantOptions po{c.plant->Friction(), c.plant->Actuators()};
  if (o.plant_without_coulomb)
    for (auto& f : po.friction) f = FrictionSpec{};
  if (!o.include_actuator_states)
    for (auto& a : po.actuators) a.lag = false;
  std::shared_ptr<const Plant> reduced = c.plant->Rebuild(po);
  const ParameterList& old_info = c.plant->Parameters();
  for (const auto& info : reduced->Parameters()) {
    const int k = FindParameter(old_info, info.name);
    if (k < 0) Fail("plant parameter " + info.name + " not found in the config's plant");
    s->p.push_back(p0[k]);
  }
  s->plant = reduced;
}

}  // namespace

const char* StateKindName(StateKind kind) {
  switch (kind) {
    case StateKind::kControl:
      return "control";
    case StateKind::kAdaptation:
      return "adaptation";
    case StateKind::kUnmodelled:
      return "unmodelled";
  }
  return "?";
}

const char* ModeName(LinearisationOptions::Mode mode) {
  switch (mode) {
    case LinearisationOptions::kPd:
      return "pd";
    case LinearisationOptions::kAdaptationOff:
      return "adaptation-off";
    case LinearisationOptions::kAdaptive:
      return "adaptive";
  }
  return "?";
}

LinearisationOptions::Mode ParseMode(const std::string& text, const std::string& field) {
  if (text == "pd") return LinearisationOptions::kPd;
  if (text == "adaptation-off" || text == "adaptation_off")
    return LinearisationOptions::kAdaptationOff;
  if (text == "adaptive") return LinearisationOptions::kAdaptive;
  Fail(field + " = '" + text + "'; expected pd, adaptation-off or adaptive");
}

bool LinearisationOptions::IsValid(std::string* why) const {
  auto bad = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (!std::isfinite(t_s)) return bad("t_s = " + std::to_string(t_s) + "; expected finite");
  if (mode != kPd && mode != kAdaptationOff && mode != kAdaptive)
    return bad("mode = " + std::to_string(static_cast<int>(mode)) +
               "; expected kPd, "
               "kAdaptationOff or kAdaptive");
  for (double a : a_star)
    if (!std::isfinite(a))
      return bad("a_star = " + FormatValues(a_star) + "; expected finite entries");
  if (jacobian_block < 0 || jacobian_block > kMaxStates)
    return bad("jacobian_block = " + std::to_string(jacobian_block) + "; expected 0 (= " +
               std::to_string(kMaxStates) + ") to " + std::to_string(kMaxStates));
  if (!std::isfinite(pd_friction_compensation))
    return bad("pd_friction_compensation = " + std::to_string(pd_friction_compensation) +
               "; expected finite (< 0: from the config, >= 0: fraction of a*)");
  return true;
}

namespace {

using DualJet = ceres::Jet<GainDual, kMaxStates>;

// d A / d directions of theta (LineariseWithGainDerivatives), kGainDualDirections at a time: the
// law's parameters as GainDuals seeded with d_theta, the linearisation point z* (from z_start, as
// LineariseWith builds it) moving with them, and the closed loop on Jet<GainDual> seeded with the
// states; fj[r].v[k].v[w] = d A(r, k) / d direction w. Empty for a law without templated gains.
template <class Law>
std::vector<Eigen::MatrixXd> GainDerivatives(const SimulationConfig& c,
                                             const LinearisationOptions& o, const Law& law,
                                             const Setup& s, const std::vector<double>& z_start,
                                             const std::vector<double>& d_theta, int count) {
  if constexpr (Law::kStaticAxes < 0) {
    return {};
  } else {
    const int na = law.Axes(), m = law.Params(), nz = static_cast<int>(z_start.size());
    const SlotineLiOptions& so = c.controller_options;
    const int theta_size = static_cast<int>(so.gains.Kd.size() + so.gains.Lambda.size() +
                                            so.gamma_inv.size() + so.a_hat0.size());
    if (static_cast<int>(so.gains.Kd.size()) != na || static_cast<int>(so.a_hat0.size()) != m ||
        count < 0 || static_cast<int>(d_theta.size()) != theta_size * count)
      Fail("gain derivatives: d_theta has " + std::to_string(d_theta.size()) +
           " entries; expected " + std::to_string(theta_size) + " x " + std::to_string(count));
    // Which of theta the linearised law sees (LineariseWith's estimates): Kd and Lambda always,
    // Gamma^-1 when it has an entry per estimate, a_hat(0) only in pd mode from a pd config.
    const bool gamma_from_theta = static_cast<int>(so.gamma_inv.size()) == m;
    const bool a_hat_from_theta = o.mode == LinearisationOptions::kPd &&
                                  o.pd_friction_compensation < 0 && c.controller_type == "pd";
    std::vector<Eigen::MatrixXd> dA(static_cast<std::size_t>(count), Eigen::MatrixXd::Zero(nz, nz));
    for (int first = 0; first < count; first += kGainDualDirections) {
      const int width = std::min(kGainDualDirections, count - first);
      auto dual = [&](double value, int row) {
        GainDual d(value);
        if (row >= 0)
          for (int w = 0; w < width; ++w) d.v[w] = d_theta[row * count + first + w];
        return d;
      };
      std::vector<GainDual> Kd, Lambda, gamma, a_hat0;
      for (int i = 0; i < na; ++i) {
        Kd.push_back(dual(s.law.gains.Kd[i], i));
        Lambda.push_back(dual(s.law.gains.Lambda[i], na + i));
      }
      for (int j = 0; j < m; ++j) {
        gamma.push_back(dual(s.law.gamma_inv[j], gamma_from_theta ? 2 * na + j : -1));
        a_hat0.push_back(dual(s.law.a_hat0[j], a_hat_from_theta ? 2 * na + m + j : -1));
      }
      const LawParameters<GainDual> g{Kd.data(), Lambda.data(), gamma.data(), a_hat0.data()};
      std::vector<GainDual> z(z_start.begin(), z_start.end());
      std::vector<DualJet> zj(nz), fj(nz);
      auto seed = [&] {
        for (int k = 0; k < nz; ++k) zj[k] = DualJet(z[k], k);
      };
      if (o.design_model_plant) {
        seed();
        DesignLoop<Law, DualJet, GainDual>(law, s, g, zj.data(), fj.data(), nullptr);
      } else {
        VisitPlant(*s.plant, [&](const auto& concrete) {
          using P = std::decay_t<decltype(concrete)>;
          // Only the plants the law can drive (LineariseWith has checked the sizes).
          if constexpr (P::kInputs == Law::kStaticAxes) {
            std::vector<GainDual> tau(static_cast<std::size_t>(na));
            PlantEquilibrium<P, Law, GainDual>(concrete, law, s, g, &z, tau.data());
            seed();
            PlantLoop<P, Law, DualJet, GainDual>(concrete, law, s, g, zj.data(), fj.data(),
                                                 nullptr);
          }
        });
      }
      for (int w = 0; w < width; ++w)
        for (int r = 0; r < nz; ++r)
          for (int k = 0; k < nz; ++k) dA[first + w](r, k) = fj[r].v[k].v[w];
    }
    return dA;
  }
}

// The linearisation for one control law (RegressorLaw or SerialChainLaw); with d_theta also the
// derivatives of A along `count` directions of the law's parameters.
template <class Law>
Linearisation LineariseWith(const SimulationConfig& c, const LinearisationOptions& o,
                            const Law& law, const std::vector<double>* d_theta = nullptr,
                            int count = 0) {
  const int na = law.Axes(), m = law.Params();
  Setup s;
  s.t = o.t_s;
  s.feedback = c.options.feedback;
  s.law = c.controller_options;
  // --- estimates ----------------------------------------------------------------------
  std::vector<double> a_star = o.a_star.empty() ? c.controller_model_parameters : o.a_star;
  if (static_cast<int>(a_star.size()) != m)
    Fail("a_star = " + FormatValues(a_star) + " has " + std::to_string(a_star.size()) +
         " entries; expected " + std::to_string(m) + " for model " + law.Name());
  const std::vector<bool> friction = law.Friction();
  if (o.mode == LinearisationOptions::kPd) {
    if (o.pd_friction_compensation >= 0) {
      s.law.a_hat0.assign(m, 0.0);
      for (int j = 0; j < m; ++j)
        if (friction[j]) s.law.a_hat0[j] = o.pd_friction_compensation * a_star[j];
    } else if (c.controller_type != "pd") {
      s.law.a_hat0.assign(m, 0.0);
    }  // else: the config's PD estimates (friction_compensation) as loaded
  } else {
    s.law.a_hat0 = a_star;
  }
  s.law.adapt = o.mode == LinearisationOptions::kAdaptive;
  s.estimate_states = s.law.adapt;
  if (static_cast<int>(s.law.gamma_inv.size()) != m) s.law.gamma_inv.assign(m, 0.0);

  // --- desired values -----------------------------------------------------------------
  std::vector<double> qt(na), qdt(na), qddt(na);
  if (c.trajectory->NumAxes() != na)
    Fail("trajectory has " + std::to_string(c.trajectory->NumAxes()) + " axes; controller " +
         "model " + law.Name() + " has " + std::to_string(na));
  c.trajectory->Evaluate(o.t_s, qt.data(), qdt.data(), qddt.data());
  for (int i = 0; i < na; ++i) {
    const double scale = c.plant->TaskScale(i);
    s.q_des.push_back(qt[i] / scale);
    s.qd_des.push_back(qdt[i] / scale);
    s.qdd_des.push_back(qddt[i] / scale);
  }

  Linearisation lin;
  lin.t_s = o.t_s;
  lin.mode = o.mode;
  lin.controller_model = law.Name();
  const ParameterList a_info = law.Info();
  std::vector<double> z, z_start;  // z*, and z* before the lag and LuGre equilibria
  lin.tau_star.assign(na, 0.0);

  if (o.design_model_plant) {
    s.design_inertia = law.DesignInertia(a_star, qt);
    for (int i = 0; i < na; ++i)
      if (!(s.design_inertia[i] > 0))
        Fail("design model inertia of axis " + std::to_string(i) + " = " +
             std::to_string(s.design_inertia[i]) + " at a* = " + FormatValues(a_star) +
             "; expected > 0");
    lin.plant = "design_model";
    lin.num_plant_states = 2 * na;
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < na; ++i) {
        const auto& in = c.plant->Inputs()[i];
        const auto& coord = c.plant->Coordinates()[in.dof];
        lin.state_names.push_back("qc" + std::to_string(i) + (k ? "_dot" : ""));
        lin.state_units.push_back(k ? coord.velocity_unit : coord.unit);
        lin.state_kinds.push_back(StateKind::kControl);
      }
    z = s.q_des;
    z.insert(z.end(), s.qd_des.begin(), s.qd_des.end());
    if (s.estimate_states) z.insert(z.end(), s.law.a_hat0.begin(), s.law.a_hat0.end());
    z_start = z;
    DesignLoop<Law, double>(law, s, Parameters(s), z.data(), std::vector<double>(z.size()).data(),
                            lin.tau_star.data());
  } else {
    ResolvePlant(c, o, &s);
    const Plant& plant = *s.plant;
    if (plant.NumAxes() != na)
      Fail("controller.model " + law.Name() + " has " + std::to_string(na) + " axes; the plant " +
           plant.Name() + " has " + std::to_string(plant.NumAxes()));
    lin.plant = plant.Name();
    const int n = plant.NumDof(), nx = plant.NumStates();
    lin.num_plant_states = nx;
    lin.state_names = plant.StateNames();
    lin.state_units = plant.StateUnits();
    std::vector<bool> driven(n, false);
    for (const auto& in : plant.Inputs()) driven[in.dof] = true;
    for (int j = 0; j < nx; ++j)
      lin.state_kinds.push_back(j < 2 * n && driven[j % n] ? StateKind::kControl
                                                           : StateKind::kUnmodelled);
    // z*: positions and rates from the task values through the (linear) rest-position map.
    const std::vector<double> xq = plant.RestState(qt);
    const std::vector<double> xv = plant.RestState(qdt);
    z.assign(nx, 0.0);
    for (int j = 0; j < n; ++j) {
      z[j] = xq[j];
      z[n + j] = xv[j];
    }
    if (s.estimate_states) z.insert(z.end(), s.law.a_hat0.begin(), s.law.a_hat0.end());
    z_start = z;
    VisitPlant(plant, [&](const auto& concrete) {
      using P = std::decay_t<decltype(concrete)>;
      PlantEquilibrium<P, Law, double>(concrete, law, s, Parameters(s), &z, lin.tau_star.data());
    });
  }
  if (s.estimate_states) {
    lin.num_estimates = m;
    for (const auto& a : a_info) {
      lin.state_names.push_back("a_hat_" + a.name);
      lin.state_units.push_back(a.unit);
      lin.state_kinds.push_back(StateKind::kAdaptation);
    }
  }
  const int nz = static_cast<int>(z.size());
  const int block = o.jacobian_block > 0 ? o.jacobian_block : kMaxStates;

  // --- Jacobian by automatic differentiation ------------------------------------------
  // Captures a copy of the setup: the std::function outlives this call.
  auto shared = std::make_shared<Setup>(s);
  if (o.design_model_plant) {
    const LawParameters<double> g = Parameters(s);
    JetJacobian(
        z, nz, block,
        [&](const Jet* zj, Jet* fj) { DesignLoop<Law, Jet>(law, s, g, zj, fj, nullptr); },
        &lin.zdot_star, &lin.A);
    lin.f = [shared, law](const double* zz, double* dz) {
      DesignLoop<Law, double>(law, *shared, Parameters(*shared), zz, dz, nullptr);
    };
  } else {
    VisitPlant(*s.plant, [&](const auto& concrete) {
      using P = std::decay_t<decltype(concrete)>;
      const LawParameters<double> g = Parameters(s);
      JetJacobian(
          z, nz, block,
          [&](const Jet* zj, Jet* fj) {
            PlantLoop<P, Law, Jet>(concrete, law, s, g, zj, fj, nullptr);
          },
          &lin.zdot_star, &lin.A);
    });
    // The double closed loop from the runtime interfaces (virtual Plant, Controller).
    SlotineLiOptions law_options = s.law;
    auto controller = std::shared_ptr<const Controller>(law.MakeController(law_options));
    lin.f = [shared, controller](const double* zz, double* dz) {
      const Setup& st = *shared;
      const Plant& pl = *st.plant;
      const int n = pl.NumDof(), nx = pl.NumStates(), na2 = pl.NumAxes();
      std::vector<double> qc(na2), qcd(na2), tau(na2), adot(controller->NumContinuousStates());
      pl.Feedback(zz, zz + n, st.feedback, qc.data(), qcd.data());
      const ControllerSignals sig{qc.data(), qcd.data(), st.q_des.data(), st.qd_des.data(),
                                  st.qdd_des.data()};
      const double* a_hat = st.estimate_states ? zz + nx : st.law.a_hat0.data();
      controller->Compute(sig, a_hat, tau.data(), adot.data());
      pl.Derivatives(st.t, zz, tau.data(), st.p.data(), dz);
      if (st.estimate_states)
        for (int j = 0; j < controller->NumContinuousStates(); ++j) dz[nx + j] = adot[j];
    };
  }
  // --- the plant alone with the command held at tau* (for the sampled loop) ---------------
  const int nxp = lin.num_plant_states;
  lin.plant_A = Eigen::MatrixXd::Zero(nxp, nxp);
  if (o.design_model_plant) {
    for (int i = 0; i < nxp / 2; ++i) lin.plant_A(i, nxp / 2 + i) = 1.0;  // qc' integrates
  } else {
    VisitPlant(*s.plant, [&](const auto& concrete) {
      std::vector<Jet> uj, pj;
      for (double u : lin.tau_star) uj.push_back(Jet(u));
      for (double v : s.p) pj.push_back(Jet(v));
      const std::vector<double> x(z.begin(), z.begin() + nxp);
      JetJacobian(
          x, nxp, block,
          [&](const Jet* xj, Jet* dxj) {
            concrete.DerivativesT(Jet(s.t), xj, uj.data(), pj.data(), dxj);
          },
          nullptr, &lin.plant_A);
    });
  }
  lin.z_star = Eigen::Map<const Eigen::VectorXd>(z.data(), nz);

  // --- classification basis: undriven DOFs as deflections from a driven DOF --------------
  lin.basis = Eigen::MatrixXd::Identity(nz, nz);
  lin.basis_names = lin.state_names;
  lin.basis_kinds = lin.state_kinds;
  if (!o.design_model_plant) {
    const Plant& plant = *s.plant;
    const int n = plant.NumDof();
    std::vector<bool> driven(n, false);
    for (const auto& in : plant.Inputs()) driven[in.dof] = true;
    for (int j = 0; j < n; ++j) {
      if (driven[j]) continue;
      int ref = -1;
      for (int k = j - 1; k >= 0 && ref < 0; --k)
        if (driven[k]) ref = k;
      for (int k = j + 1; k < n && ref < 0; ++k)
        if (driven[k]) ref = k;
      if (ref < 0) continue;
      for (int d = 0; d < 2; ++d) {
        lin.basis(d * n + j, d * n + ref) = -1.0;
        lin.basis_names[d * n + j] =
            lin.state_names[d * n + j] + "-" + lin.state_names[d * n + ref];
      }
    }
  }
  if (d_theta) lin.A_gain_derivatives = GainDerivatives(c, o, law, s, z_start, *d_theta, count);
  return lin;
}

// Linearise's checks, then f(law) for the config's control law.
template <class F>
Linearisation WithLaw(const SimulationConfig& c, const LinearisationOptions& o, F&& f) {
  std::string why;
  if (!o.IsValid(&why)) Fail("linearisation options: " + why);
  if (!c.plant || !c.trajectory) Fail("linearisation: config without plant or trajectory");
  RequireSlotineLiFamily(
      c, "the frozen-time linearisation (continuous poles, design pole constraints)",
      "RFPT (and either MRAC) is a discrete-time law whose command depends on the previous "
      "cycle's response or on states updated at control instants; a continuous-time Jacobian of "
      "it does not exist (`poles` analyses its sampled-loop map instead: docs/poles.md, "
      "'Discrete-time loops')");
  if (c.chain_controller_model) return f(SerialChainLaw{c.chain_controller_model});
  return VisitRegressor(c.controller_options.model, "controller.model",
                        [&](auto regressor) { return f(RegressorLaw<decltype(regressor)>{}); });
}

}  // namespace

Linearisation Linearise(const SimulationConfig& c, const LinearisationOptions& o) {
  return WithLaw(c, o, [&](const auto& law) { return LineariseWith(c, o, law); });
}

Linearisation LineariseWithGainDerivatives(const SimulationConfig& c, const LinearisationOptions& o,
                                           const std::vector<double>& d_theta, int count) {
  return WithLaw(c, o, [&](const auto& law) { return LineariseWith(c, o, law, &d_theta, count); });
}

}  // namespace adaptune
