#include "models/simulator.h"

#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "models/plant_registry.h"

namespace adaptune {
namespace {

[[noreturn]] void Fail(const std::string& field, double value, const std::string& rule) {
  std::ostringstream os;
  os << field << " = " << value << "; expected " << rule;
  throw std::invalid_argument(os.str());
}

// Accumulates |e| statistics.
struct Accumulator {
  double max_abs = 0, sum_abs = 0, sum_sq = 0;
  int n = 0;
  void Add(double e) {
    const double a = std::abs(e);
    if (a > max_abs) max_abs = a;
    sum_abs += a;
    sum_sq += e * e;
    ++n;
  }
  ErrorMetrics Get() const {
    ErrorMetrics m;
    m.samples = n;
    if (n == 0) return m;
    m.max_abs = max_abs;
    m.mean_abs = sum_abs / n;
    m.rms = std::sqrt(sum_sq / n);
    return m;
  }
};

// Classic RK4 on a fixed-size work area; no allocation per step.
class Rk4 {
 public:
  explicit Rk4(int n) : k1_(n), k2_(n), k3_(n), k4_(n), tmp_(n) {}
  template <class F>
  void Step(F& f, double t, double h, std::vector<double>& xv) {
    const int n = static_cast<int>(xv.size());
    double* __restrict x = xv.data();
    double* __restrict k1 = k1_.data();
    double* __restrict k2 = k2_.data();
    double* __restrict k3 = k3_.data();
    double* __restrict k4 = k4_.data();
    double* __restrict tmp = tmp_.data();
    const double h2 = 0.5 * h;
    f(t, x, k1);
    for (int i = 0; i < n; ++i) tmp[i] = x[i] + h2 * k1[i];
    f(t + h2, tmp, k2);
    for (int i = 0; i < n; ++i) tmp[i] = x[i] + h2 * k2[i];
    f(t + h2, tmp, k3);
    for (int i = 0; i < n; ++i) tmp[i] = x[i] + h * k3[i];
    f(t + h, tmp, k4);
    const double h6 = h / 6.0;
    for (int i = 0; i < n; ++i) x[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }

 private:
  std::vector<double> k1_, k2_, k3_, k4_, tmp_;
};

// `steps` RK4 steps of size h from t, with the state size N known at compile time (unrolled,
// register-resident stages); the common plant sizes take this path.
template <int N, class F>
void Rk4StepsFixed(F& f, double t, double h, int steps, double* __restrict x) {
  double k1[N], k2[N], k3[N], k4[N], tmp[N];
  const double h2 = 0.5 * h, h6 = h / 6.0;
  for (int s = 0; s < steps; ++s) {
    const double ts = t + s * h;
    f(ts, x, k1);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + h2 * k1[i];
    f(ts + h2, tmp, k2);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + h2 * k2[i];
    f(ts + h2, tmp, k3);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + h * k3[i];
    f(ts + h, tmp, k4);
    for (int i = 0; i < N; ++i) x[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
}

template <class F>
void Rk4Steps(F& f, double t, double h, int steps, std::vector<double>& x, Rk4& generic) {
  switch (x.size()) {
    case 2:
      return Rk4StepsFixed<2>(f, t, h, steps, x.data());
    case 3:
      return Rk4StepsFixed<3>(f, t, h, steps, x.data());
    case 4:
      return Rk4StepsFixed<4>(f, t, h, steps, x.data());
    case 5:
      return Rk4StepsFixed<5>(f, t, h, steps, x.data());
    case 6:
      return Rk4StepsFixed<6>(f, t, h, steps, x.data());
    case 7:
      return Rk4StepsFixed<7>(f, t, h, steps, x.data());
    case 8:
      return Rk4StepsFixed<8>(f, t, h, steps, x.data());
    case 9:
      return Rk4StepsFixed<9>(f, t, h, steps, x.data());
    case 10:
      return Rk4StepsFixed<10>(f, t, h, steps, x.data());
    case 12:
      return Rk4StepsFixed<12>(f, t, h, steps, x.data());
    default:
      for (int s = 0; s < steps; ++s) generic.Step(f, t + s * h, h, x);
  }
}

// Integrates x over [t0, t1] with the Dormand-Prince 5(4) controlled stepper.
template <class F>
void IntegrateAdaptive(F& f, double t0, double t1, double max_step, double abs_tol, double rel_tol,
                       std::vector<double>& x) {
  namespace ode = boost::numeric::odeint;
  using State = std::vector<double>;
  auto sys = [&](const State& xx, State& dx, double t) {
    dx.resize(xx.size());
    f(t, xx.data(), dx.data());
  };
  auto stepper = ode::make_controlled(abs_tol, rel_tol, ode::runge_kutta_dopri5<State>());
  double t = t0;
  double dt = std::min(max_step, t1 - t0);
  int rejects = 0;
  while (t < t1 - 1e-15 * std::max(1.0, std::abs(t1))) {
    dt = std::min({dt, max_step, t1 - t});
    if (stepper.try_step(sys, x, t, dt) == ode::success) {
      rejects = 0;
    } else if (++rejects > 500 || dt < 1e-14) {
      // The step size collapsed (a non-finite state or an extremely stiff point): stop, the
      // caller's divergence check reports it.
      for (double& v : x) v = std::numeric_limits<double>::quiet_NaN();
      return;
    }
  }
}

// Checks the observer against the plant; throws std::invalid_argument naming the field.
void ValidateObserver(const ObserverSpec& obs, const Plant& plant, ControlMode mode) {
  if (mode != ControlMode::kSampled)
    throw std::invalid_argument(
        "observer: runs at the control instants; expected sampling.mode = sampled");
  std::vector<bool> seen(plant.NumDof(), false);
  for (std::size_t i = 0; i < obs.axes.size(); ++i) {
    const AxisObserverSpec& ax = obs.axes[i];
    const std::string f = "observer.axes[" + std::to_string(i) + "]";
    if (ax.dof < 0 || ax.dof >= plant.NumDof())
      Fail(f + ".dof", ax.dof, "a coordinate index in [0, " + std::to_string(plant.NumDof()) + ")");
    if (seen[ax.dof]) Fail(f + ".dof", ax.dof, "each coordinate observed once");
    seen[ax.dof] = true;
    if (ax.input < 0 || ax.input >= plant.NumInputs())
      Fail(f + ".input", ax.input,
           "an input index in [0, " + std::to_string(plant.NumInputs()) + ")");
    const Eigen::Index ns = ax.A.rows();
    auto size_rule = [&](const std::string& what, Eigen::Index got, const std::string& want) {
      throw std::invalid_argument(f + "." + what + ": size " + std::to_string(got) + "; expected " +
                                  want);
    };
    if (ns < 2 || ax.A.cols() != ns) size_rule("A", ax.A.cols(), "square, at least 2 x 2");
    if (ax.B.size() != ns) size_rule("B", ax.B.size(), std::to_string(ns) + " (rows of A)");
    if (ax.C.size() != ns) size_rule("C", ax.C.size(), std::to_string(ns) + " (rows of A)");
    const bool filtered = obs.estimate == ObserverSpec::Estimate::kFiltered;
    const Eigen::VectorXd& gain = filtered ? ax.L : ax.K;
    if (gain.size() != ns)
      size_rule(filtered ? "L" : "K", gain.size(), std::to_string(ns) + " (rows of A)");
    if (!ax.A.allFinite() || !ax.B.allFinite() || !ax.C.allFinite() || !gain.allFinite())
      throw std::invalid_argument(f + ": A, B, C and the gain must be finite");
    if (!(ax.coulomb >= 0) || !std::isfinite(ax.coulomb)) Fail(f + ".coulomb", ax.coulomb, ">= 0");
    if (!ax.initial_estimate.empty() && static_cast<Eigen::Index>(ax.initial_estimate.size()) != ns)
      size_rule("initial_estimate", static_cast<Eigen::Index>(ax.initial_estimate.size()),
                std::to_string(ns) + " values or none");
  }
}

template <class PlantT>
SimulationSummary Run(const PlantT& plant, const SimulationProblem& pr,
                      const SimulationOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const Controller& ctrl = *pr.controller;
  const Trajectory& traj = *pr.trajectory;
  const int n = plant.NumDof(), nx = plant.NumStates(), nu = plant.NumInputs();
  const int na = ctrl.NumAxes(), ns = ctrl.NumStates(), ny = plant.NumOutputs();
  const std::vector<double> p =
      pr.plant_parameters.empty() ? plant.NominalParameters() : pr.plant_parameters;
  if (static_cast<int>(p.size()) != plant.NumParams())
    throw std::invalid_argument("plant parameters: " + std::to_string(p.size()) +
                                " values; expected " + std::to_string(plant.NumParams()) + " (" +
                                ParameterNames(plant.Parameters()) + ")");
  if (na != nu)
    throw std::invalid_argument("controller.model has " + std::to_string(na) + " axes; the plant " +
                                plant.Name() + " has " + std::to_string(nu) + " inputs");
  if (traj.NumAxes() != nu)
    throw std::invalid_argument("trajectory has " + std::to_string(traj.NumAxes()) +
                                " axes; the plant " + plant.Name() + " has " + std::to_string(nu) +
                                " controlled axes");
  if (!o.sensors.empty() && static_cast<int>(o.sensors.size()) != n)
    throw std::invalid_argument("sensors: " + std::to_string(o.sensors.size()) +
                                " entries; expected one per plant DOF (" + std::to_string(n) + ")");

  // Trajectory buffers (task units) and controller-coordinate desired values.
  std::vector<double> qd_task(na), qdd_task(na), qddd_task(na);
  std::vector<double> q_des(na), qd_des(na), qdd_des(na), scale(na);
  for (int i = 0; i < na; ++i) scale[i] = plant.TaskScale(i);
  auto desired = [&](double t) {
    traj.Evaluate(t, qd_task.data(), qdd_task.data(), qddd_task.data());
    for (int i = 0; i < na; ++i) {
      q_des[i] = qd_task[i] / scale[i];
      qd_des[i] = qdd_task[i] / scale[i];
      qdd_des[i] = qddd_task[i] / scale[i];
    }
  };

  std::vector<double> x;
  if (!o.initial_state.empty()) {
    if (static_cast<int>(o.initial_state.size()) != nx)
      throw std::invalid_argument("initial_state: " + std::to_string(o.initial_state.size()) +
                                  " values; expected " + std::to_string(nx));
    x = o.initial_state;
  } else {
    desired(0.0);
    x = plant.RestState(qd_task);
  }
  std::vector<double> a = ctrl.InitialState();
  std::vector<double> tau(nu, 0.0), adot(ns, 0.0), y(ny), qc(na), qcd(na);
  std::vector<double> qm(n), qdm(n), qm_prev(n);
  // Observer (sampled mode): per observed axis the predicted state x̂(k|k−1), the estimate fed
  // back at k, and the innovation; qf, qdf are the position/velocity given to the controller.
  const ObserverSpec& obs = o.observer;
  const int n_obs = static_cast<int>(obs.axes.size());
  if (n_obs > 0) ValidateObserver(obs, plant, o.mode);
  const bool filtered = obs.estimate == ObserverSpec::Estimate::kFiltered;
  std::vector<Eigen::VectorXd> xhat(n_obs), xfed(n_obs);
  std::vector<double> innovation(n_obs, 0.0);
  for (int i = 0; i < n_obs; ++i) {
    const auto& ax = obs.axes[i];
    xhat[i].resize(ax.A.rows());
    if (!ax.initial_estimate.empty())
      xhat[i] = Eigen::Map<const Eigen::VectorXd>(ax.initial_estimate.data(), ax.A.rows());
    xfed[i].resize(ax.A.rows());
  }
  std::vector<double> qf(n), qdf(n);
  // Disturbances: d(t) per input, summed over the specs.
  const bool has_dist = !o.disturbances.empty();
  std::vector<bool> dist_on(nu, false);
  for (std::size_t i = 0; i < o.disturbances.size(); ++i) {
    const int in = o.disturbances[i].input;
    if (in < 0 || in >= nu)
      Fail("disturbances[" + std::to_string(i) + "].input", in,
           "an input index in [0, " + std::to_string(nu) + ")");
    dist_on[in] = true;
  }
  std::vector<double> dist(nu, 0.0);
  auto eval_dist = [&](double t, double* d) {
    for (int i = 0; i < nu; ++i) d[i] = 0.0;
    for (const auto& ds : o.disturbances) d[ds.input] += ds.Evaluate(t);
  };
  const std::vector<double> limit = [&] {
    std::vector<double> l;
    for (const auto& act : plant.Actuators()) l.push_back(act.saturation);
    return l;
  }();
  auto saturate = [&](double* u) {
    for (int i = 0; i < nu; ++i)
      if (limit[i] > 0) u[i] = std::clamp(u[i], -limit[i], limit[i]);
  };

  SimulationSummary sum;
  sum.peak_command.assign(nu, 0.0);
  // Log layout.
  SimulationLog& log = sum.log;
  auto add_channel = [&](std::string name, std::string unit) {
    log.names.push_back(std::move(name));
    log.units.push_back(std::move(unit));
  };
  add_channel("t", "s");
  const auto& outs = plant.Outputs();
  // Desired value per axis, in the unit of the first output compared with it.
  for (int i = 0; i < na; ++i) {
    std::string unit;
    for (const auto& out : outs)
      if (out.axis == i) {
        unit = out.unit;
        break;
      }
    add_channel("axis" + std::to_string(i) + "_desired", unit);
  }
  for (const auto& out : outs) add_channel(out.name, out.unit);
  for (const auto& out : outs) add_channel("e_" + out.name, out.unit);
  for (const auto& in : plant.Inputs()) add_channel(in.name + "_cmd", in.unit);
  for (int i = 0; i < nu; ++i)
    if (dist_on[i]) add_channel("d_" + plant.Inputs()[i].name, plant.Inputs()[i].unit);
  const bool has_sensors = !o.sensors.empty();
  if (has_sensors)
    for (const auto& c : plant.Coordinates()) add_channel(c.name + "_measured", c.unit);
  for (const auto& info : ctrl.StateInfo()) add_channel(info.name + "_hat", info.unit);
  for (const auto& ax : obs.axes) {
    const auto& c = plant.Coordinates()[ax.dof];
    add_channel(c.name + "_obs", c.unit);
    add_channel(c.name + "_dot_obs", c.velocity_unit);
  }
  log.columns.resize(log.names.size());
  {
    const double step = o.mode == ControlMode::kSampled ? o.sample_period_s : o.step_s;
    const auto expected = static_cast<std::size_t>(o.duration_s / step / o.log_every) + 2;
    for (auto& col : log.columns) col.reserve(expected);
  }

  std::vector<Accumulator> acc_whole(ny), acc_window(ny);
  const bool window = o.window_end_s > o.window_start_s;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  long evals = 0;

  auto state_ok = [&](const std::vector<double>& v) {
    for (double s : v)
      if (!std::isfinite(s) || std::abs(s) > o.state_bound) return false;
    return true;
  };
  // Records a metric sample at time t (x, a current; tau = command held from t). Returns false
  // when the run has diverged.
  int sample_index = 0;
  // The caller has evaluated the trajectory at t (qd_task holds q_d(t)).
  auto record = [&](double t) -> bool {
    plant.EvalOutputs(x.data(), p.data(), y.data());
    bool ok = state_ok(x);
    bool finite = true;
    for (int j = 0; j < ny; ++j) {
      const double e = y[j] - qd_task[outs[j].axis];
      if (!std::isfinite(e)) {
        finite = ok = false;
        continue;  // metrics and log hold finite samples only
      }
      if (std::abs(e) > o.error_bound) ok = false;
      acc_whole[j].Add(e);
      if (window && t >= o.window_start_s - 1e-12 && t <= o.window_end_s + 1e-12)
        acc_window[j].Add(e);
    }
    for (int i = 0; i < nu && finite; ++i) finite = std::isfinite(tau[i]);
    for (int j = 0; j < ns && finite; ++j) finite = std::isfinite(a[j]);
    if (finite && (sample_index++ % o.log_every == 0 || !ok)) {
      std::size_t c = 0;
      log.columns[c++].push_back(t);
      for (int i = 0; i < na; ++i) log.columns[c++].push_back(qd_task[i]);
      for (int j = 0; j < ny; ++j) log.columns[c++].push_back(y[j]);
      for (int j = 0; j < ny; ++j) log.columns[c++].push_back(y[j] - qd_task[outs[j].axis]);
      for (int i = 0; i < nu; ++i) log.columns[c++].push_back(tau[i]);
      if (has_dist) {
        std::vector<double> dt(nu);
        eval_dist(t, dt.data());
        for (int i = 0; i < nu; ++i)
          if (dist_on[i]) log.columns[c++].push_back(dt[i]);
      }
      if (has_sensors)
        for (int j = 0; j < n; ++j) log.columns[c++].push_back(qm[j]);
      for (int j = 0; j < ns; ++j) log.columns[c++].push_back(a[j]);
      for (int i = 0; i < n_obs; ++i) {
        log.columns[c++].push_back(xfed[i](0));
        log.columns[c++].push_back(xfed[i](1));
      }
    }
    if (!ok) {
      sum.status = SimulationStatus::kDiverged;
      sum.diverged_at_s = t;
      std::ostringstream os;
      os << "closed loop unstable: diverged at t = " << t << " s (";
      bool first = true;
      for (int j = 0; j < ny; ++j) {
        const double e = y[j] - qd_task[outs[j].axis];
        if (!std::isfinite(e) || std::abs(e) > o.error_bound) {
          os << (first ? "" : ", ") << "|e_" << outs[j].name << "| = " << std::abs(e) << " "
             << outs[j].unit;
          first = false;
        }
      }
      if (first) os << "state non-finite or beyond " << o.state_bound;
      os << "; bound " << o.error_bound << ")";
      sum.message = os.str();
    }
    return ok;
  };
  auto track_peak = [&] {
    for (int i = 0; i < nu; ++i)
      sum.peak_command[i] = std::max(sum.peak_command[i], std::abs(tau[i]));
  };

  if (o.mode == ControlMode::kSampled) {
    const double Ts = o.sample_period_s;
    const long N = std::lround(o.duration_s / Ts);
    // t_k = k / f_s when the rate is a whole number (no accumulated rounding), else k T_s.
    const double rate = 1.0 / Ts;
    const bool integral_rate = std::abs(rate - std::round(rate)) < 1e-9 * rate;
    auto time_at = [&](long k) {
      return integral_rate ? static_cast<double>(k) / std::round(rate)
                           : static_cast<double>(k) * Ts;
    };
    auto f = [&](double t, const double* xx, double* dx) {
      ++evals;
      if (has_dist) {
        eval_dist(t, dist.data());
        plant.template DerivativesT<double>(0.0, xx, tau.data(), p.data(), dx, dist.data());
      } else {
        plant.template DerivativesT<double>(0.0, xx, tau.data(), p.data(), dx);
      }
    };
    Rk4 rk4(nx);
    std::vector<Accumulator> fb_pos(n), fb_vel(n);
    for (long k = 0;; ++k) {
      const double t = time_at(k);
      // Measure (sensors), then record the sample with the command computed below.
      for (int j = 0; j < n; ++j) {
        double qv = x[j], qdv = x[n + j];
        if (has_sensors) {
          const SensorSpec& sn = o.sensors[j];
          if (sn.noise_std > 0) qv += sn.noise_std * normal(rng);
          if (sn.resolution > 0) qv = sn.resolution * std::round(qv / sn.resolution);
          if (sn.velocity_noise_std > 0) qdv += sn.velocity_noise_std * normal(rng);
        }
        if (o.velocity_from_difference) qdv = k == 0 ? x[n + j] : (qv - qm_prev[j]) / Ts;
        qm_prev[j] = qv;
        qm[j] = qv;
        qdm[j] = qdv;
      }
      qf = qm;
      qdf = qdm;
      for (int i = 0; i < n_obs; ++i) {
        const auto& ax = obs.axes[i];
        const double yk = qm[ax.dof];
        if (k == 0 && ax.initial_estimate.empty()) {
          xhat[i].setZero();
          xhat[i](0) = yk;
        }
        innovation[i] = yk - ax.C.dot(xhat[i]);
        if (filtered)
          xfed[i] = xhat[i] + ax.L * innovation[i];
        else
          xfed[i] = xhat[i];
        qf[ax.dof] = xfed[i](0);
        qdf[ax.dof] = xfed[i](1);
      }
      if (k < N) {
        for (int j = 0; j < n; ++j) {
          fb_pos[j].Add(qf[j] - x[j]);
          fb_vel[j].Add(qdf[j] - x[n + j]);
        }
        desired(t);
        plant.Feedback(qf.data(), qdf.data(), o.feedback, qc.data(), qcd.data());
        const ControllerSignals sig{qc.data(), qcd.data(), q_des.data(), qd_des.data(),
                                    qdd_des.data()};
        ctrl.Compute(sig, a.data(), tau.data(), adot.data());
        saturate(tau.data());
        track_peak();
      }
      if (k == N) desired(t);
      if (!record(t)) break;
      if (k == N) break;
      for (int i = 0; i < n_obs; ++i) {
        const auto& ax = obs.axes[i];
        const double v = xfed[i](1);
        const double u = tau[ax.input] - ax.coulomb * (v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0));
        if (filtered)
          xhat[i] = ax.A * xfed[i] + ax.B * u;
        else
          xhat[i] = ax.A * xhat[i] + ax.B * u + ax.K * innovation[i];
      }
      if (ctrl.Adapts())
        for (int j = 0; j < ns; ++j) a[j] += Ts * adot[j];
      const double t1 = time_at(k + 1);
      if (o.integrator == IntegratorKind::kRk4) {
        Rk4Steps(f, t, (t1 - t) / o.substeps, o.substeps, x, rk4);
      } else {
        IntegrateAdaptive(f, t, t1, std::min(o.step_s, t1 - t), o.abs_tol, o.rel_tol, x);
      }
      sum.simulated_s = t1;
    }
    const auto& coords = plant.Coordinates();
    for (int j = 0; j < n; ++j)
      sum.feedback_errors.push_back({coords[j].name, coords[j].unit, coords[j].velocity_unit,
                                     fb_pos[j].Get(), fb_vel[j].Get()});
  } else {
    // Continuous: z = [x, a]; the controller runs inside every stage on exact measurements.
    std::vector<double> z(nx + ns);
    std::copy(x.begin(), x.end(), z.begin());
    std::copy(a.begin(), a.end(), z.begin() + nx);
    std::vector<double> ltau(nu);
    auto f = [&](double t, const double* zz, double* dz) {
      ++evals;
      traj.Evaluate(t, qd_task.data(), qdd_task.data(), qddd_task.data());
      double lq[8], lqd[8], lqc[8], lqcd[8], lqdes[8], lqddes[8], lqdddes[8];
      for (int i = 0; i < na; ++i) {
        lqdes[i] = qd_task[i] / scale[i];
        lqddes[i] = qdd_task[i] / scale[i];
        lqdddes[i] = qddd_task[i] / scale[i];
      }
      for (int j = 0; j < n; ++j) {
        lq[j] = zz[j];
        lqd[j] = zz[n + j];
      }
      plant.Feedback(lq, lqd, o.feedback, lqc, lqcd);
      const ControllerSignals sig{lqc, lqcd, lqdes, lqddes, lqdddes};
      ctrl.Compute(sig, zz + nx, ltau.data(), dz + nx);
      saturate(ltau.data());
      if (has_dist) {
        eval_dist(t, dist.data());
        plant.template DerivativesT<double>(t, zz, ltau.data(), p.data(), dz, dist.data());
      } else {
        plant.template DerivativesT<double>(t, zz, ltau.data(), p.data(), dz);
      }
    };
    std::vector<double> dz_sample(nx + ns);
    auto refresh_tau = [&](double t) {
      // The command at the sample, for the log and the peak (also leaves q_d(t) in qd_task).
      f(t, z.data(), dz_sample.data());
      tau = ltau;
      track_peak();
    };
    const double h = o.step_s;
    const long N = std::lround(o.duration_s / h);
    Rk4 rk4(nx + ns);
    for (long k = 0;; ++k) {
      const double t = static_cast<double>(k) * h;
      std::copy(z.begin(), z.begin() + nx, x.begin());
      std::copy(z.begin() + nx, z.end(), a.begin());
      if (has_sensors)
        for (int j = 0; j < n; ++j) qm[j] = x[j];
      refresh_tau(t);
      if (!record(t)) break;
      if (k == N) break;
      const double t1 = static_cast<double>(k + 1) * h;
      if (o.integrator == IntegratorKind::kRk4) {
        rk4.Step(f, t, t1 - t, z);
      } else {
        IntegrateAdaptive(f, t, t1, t1 - t, o.abs_tol, o.rel_tol, z);
      }
      sum.simulated_s = t1;
    }
    std::copy(z.begin(), z.begin() + nx, x.begin());
  }

  if (sum.status == SimulationStatus::kOk && !state_ok(x)) {
    sum.status = SimulationStatus::kDiverged;
    sum.diverged_at_s = sum.simulated_s;
    sum.message = "closed loop unstable: non-finite state at the end of the run";
  }
  if (sum.status == SimulationStatus::kOk) sum.message = "ok";
  for (int j = 0; j < ny; ++j)
    sum.metrics.push_back({outs[j].name, outs[j].unit, acc_whole[j].Get(), acc_window[j].Get()});
  sum.final_estimates = a;
  sum.final_state = x;
  sum.derivative_evaluations = evals;
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sum;
}

}  // namespace

double DisturbanceSpec::Evaluate(double t) const {
  if (t < start_s) return 0.0;
  const double tau = t - start_s;
  switch (shape) {
    case Shape::kConstant:
      return value;
    case Shape::kStep:
      return t < end_s ? value : 0.0;
    case Shape::kSine:
      return offset + amplitude * std::sin(2.0 * M_PI * frequency_hz * tau + phase_rad);
    case Shape::kPulseTrain: {
      const double phase = tau - period_s * std::floor(tau / period_s);
      return phase < duty * period_s ? value : 0.0;
    }
  }
  return 0.0;
}

void DisturbanceSpec::Validate(const std::string& field) const {
  auto finite = [&](const char* name, double v) {
    if (!std::isfinite(v)) Fail(field + "." + name, v, "a finite number");
  };
  finite("value", value);
  finite("amplitude", amplitude);
  finite("phase_rad", phase_rad);
  finite("offset", offset);
  if (!(start_s >= 0) || !std::isfinite(start_s)) Fail(field + ".start_s", start_s, ">= 0");
  if (shape == Shape::kStep && !(end_s > start_s))
    Fail(field + ".end_s", end_s, "> start_s (" + std::to_string(start_s) + ")");
  if (shape == Shape::kSine && (!(frequency_hz >= 0) || !std::isfinite(frequency_hz)))
    Fail(field + ".frequency_hz", frequency_hz, ">= 0");
  if (shape == Shape::kPulseTrain) {
    if (!(period_s > 0) || !std::isfinite(period_s)) Fail(field + ".period_s", period_s, "> 0");
    if (!(duty > 0 && duty <= 1)) Fail(field + ".duty", duty, "in (0, 1]");
  }
}

void SimulationOptions::Validate() const {
  if (!(duration_s > 0) || !std::isfinite(duration_s)) Fail("duration_s", duration_s, "> 0");
  if (!(sample_period_s > 0)) Fail("sampling.period_s", sample_period_s, "> 0");
  if (substeps < 1) Fail("integrator.substeps", substeps, ">= 1");
  if (!(step_s > 0)) Fail("integrator.step_s", step_s, "> 0");
  if (!(rel_tol > 0)) Fail("integrator.rel_tol", rel_tol, "> 0");
  if (!(abs_tol > 0)) Fail("integrator.abs_tol", abs_tol, "> 0");
  if (log_every < 1) Fail("log.every", log_every, ">= 1");
  if (!(error_bound > 0)) Fail("divergence.error_bound", error_bound, "> 0");
  if (!(state_bound > 0)) Fail("divergence.state_bound", state_bound, "> 0");
  if (!(feedback.motor_weight >= 0)) Fail("controller.motor_weight", feedback.motor_weight, ">= 0");
  if (!(feedback.end_effector_weight >= 0))
    Fail("controller.end_effector_weight", feedback.end_effector_weight, ">= 0");
  if (!(feedback.motor_weight + feedback.end_effector_weight > 0))
    Fail("controller.motor_weight", feedback.motor_weight,
         "motor_weight + end_effector_weight > 0");
  for (std::size_t i = 0; i < sensors.size(); ++i)
    sensors[i].Validate("sensors[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < disturbances.size(); ++i)
    disturbances[i].Validate("disturbances[" + std::to_string(i) + "]");
}

SimulationSummary Simulate(const SimulationProblem& problem, const SimulationOptions& options) {
  if (!problem.plant || !problem.controller || !problem.trajectory)
    throw std::invalid_argument("Simulate: plant, controller and trajectory are required");
  options.Validate();
  return VisitPlant(*problem.plant,
                    [&](const auto& plant) { return Run(plant, problem, options); });
}

std::string SimulationSummary::BriefReport() const {
  std::ostringstream os;
  os << (status == SimulationStatus::kOk ? "ok" : "DIVERGED") << ": " << message << "\n";
  for (const auto& m : metrics) {
    os << "  " << m.name << " [" << m.unit << "]: max|e| = " << m.whole.max_abs
       << ", mean|e| = " << m.whole.mean_abs << ", rms = " << m.whole.rms << "\n";
  }
  return os.str();
}

}  // namespace adaptune
