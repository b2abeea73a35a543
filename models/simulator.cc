// The closed-loop run as named phases (simulator.h). Sampled mode, per control instant t_k:
//   Measure   sensors (noise, quantisation), velocity by difference, observer correction;
//   Control   desired values, feedback coordinates, the controller's step, saturation;
//   Record    metrics, divergence check, log row (SimulationRecorder);
//   Hold      observer prediction, forward Euler on the controller's continuous states;
//   Integrate the plant over [t_k, t_k+1] with the command held.
// Continuous mode integrates plant and controller continuous states as one ODE and records on
// the step grid.
#include "models/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

#include "models/control_cycle.h"
#include "models/integrators.h"
#include "models/loop_observer.h"
#include "models/plant_registry.h"
#include "models/sim_recorder.h"

namespace adaptune {
namespace {

[[noreturn]] void Fail(const std::string& field, double value, const std::string& rule) {
  std::ostringstream os;
  os << field << " = " << value << "; expected " << rule;
  throw std::invalid_argument(os.str());
}

// t_k = ControlInstantTime(k, T_s) with the period's constants computed once.
class ControlClock {
 public:
  explicit ControlClock(double sample_period_s)
      : period_(sample_period_s),
        rate_(std::round(1.0 / sample_period_s)),
        integral_rate_(std::abs(1.0 / sample_period_s - rate_) < 1e-9 * (1.0 / sample_period_s)) {}
  double operator()(long k) const {
    return integral_rate_ ? static_cast<double>(k) / rate_ : static_cast<double>(k) * period_;
  }

 private:
  double period_, rate_;
  bool integral_rate_;
};

// Checks that plant, controller, trajectory, parameters and options fit together; returns the
// plant parameters to simulate with.
std::vector<double> CheckProblem(const Plant& plant, const SimulationProblem& pr,
                                 const SimulationOptions& o) {
  const Controller& ctrl = *pr.controller;
  const int n = plant.NumDof(), nu = plant.NumInputs(), na = ctrl.NumAxes();
  std::vector<double> p =
      pr.plant_parameters.empty() ? plant.NominalParameters() : pr.plant_parameters;
  if (static_cast<int>(p.size()) != plant.NumParams())
    throw std::invalid_argument("plant parameters: " + std::to_string(p.size()) +
                                " values; expected " + std::to_string(plant.NumParams()) + " (" +
                                ParameterNames(plant.Parameters()) + ")");
  if (na != nu)
    throw std::invalid_argument("controller.model has " + std::to_string(na) + " axes; the plant " +
                                plant.Name() + " has " + std::to_string(nu) + " inputs");
  if (pr.trajectory->NumAxes() != nu)
    throw std::invalid_argument("trajectory has " + std::to_string(pr.trajectory->NumAxes()) +
                                " axes; the plant " + plant.Name() + " has " + std::to_string(nu) +
                                " controlled axes");
  if (!o.sensors.empty() && static_cast<int>(o.sensors.size()) != n)
    throw std::invalid_argument("sensors: " + std::to_string(o.sensors.size()) +
                                " entries; expected one per plant DOF (" + std::to_string(n) + ")");
  if (o.mode == ControlMode::kContinuous && ctrl.IsDiscreteTime())
    throw std::invalid_argument("sampling.mode = continuous; the controller " + ctrl.Family() +
                                " is a discrete-time law; expected sampling.mode = sampled");
  if (static_cast<int>(ctrl.InitialContinuousState().size()) != ctrl.NumContinuousStates() ||
      static_cast<int>(ctrl.InitialDiscreteState().size()) != ctrl.NumDiscreteStates())
    throw std::logic_error("controller " + ctrl.Family() +
                           ": initial states do not match the declared states");
  if (!o.observer.axes.empty()) ValidateObserver(o.observer, plant, o.mode);
  for (std::size_t i = 0; i < o.disturbances.size(); ++i) {
    const int in = o.disturbances[i].input;
    if (in < 0 || in >= nu)
      Fail("disturbances[" + std::to_string(i) + "].input", in,
           "an input index in [0, " + std::to_string(nu) + ")");
  }
  return p;
}

// One closed-loop run of the concrete plant type PlantT (MechanicalPlant<Model>), so the plant's
// derivatives inline into the integrator.
template <class PlantT>
class ClosedLoop {
 public:
  ClosedLoop(const PlantT& plant, const SimulationProblem& pr, const SimulationOptions& o)
      : plant_(plant),
        ctrl_(*pr.controller),
        traj_(*pr.trajectory),
        o_(o),
        p_(CheckProblem(plant, pr, o)),
        n_(plant.NumDof()),
        nx_(plant.NumStates()),
        nu_(plant.NumInputs()),
        na_(ctrl_.NumAxes()),
        qd_task_(na_),
        qdd_task_(na_),
        qddd_task_(na_),
        between_q_(na_),
        between_qd_(na_),
        between_qdd_(na_),
        q_des_(na_),
        qd_des_(na_),
        qdd_des_(na_),
        scale_(na_),
        xc_(ctrl_.InitialContinuousState()),
        xd_(ctrl_.InitialDiscreteState()),
        xc_dot_(xc_.size(), 0.0),
        diagnostics_(ctrl_.NumDiagnostics(), 0.0),
        tau_(nu_, 0.0),
        qc_(na_),
        qcd_(na_),
        qm_(n_),
        qdm_(n_),
        qm_prev_(n_),
        qf_(n_),
        qdf_(n_),
        dist_(nu_, 0.0),
        has_dist_(!o.disturbances.empty()),
        limit_(nu_),
        observer_(o.observer),
        rng_(o.seed),
        normal_(0.0, 1.0) {
    for (int i = 0; i < na_; ++i) scale_[i] = plant.TaskScale(i);
    for (int i = 0; i < nu_; ++i) limit_[i] = plant.Actuators()[i].saturation;
    if (!o.initial_state.empty()) {
      if (static_cast<int>(o.initial_state.size()) != nx_)
        throw std::invalid_argument("initial_state: " + std::to_string(o.initial_state.size()) +
                                    " values; expected " + std::to_string(nx_));
      x_ = o.initial_state;
    } else {
      Desired(0.0);
      x_ = plant.RestState(qd_task_);
    }
    sum_.peak_command.assign(nu_, 0.0);
  }

  SimulationSummary Run() {
    const auto start = std::chrono::steady_clock::now();
    RecordedSignals signals{
        &x_,  &qd_task_, &tau_,         &qm_,
        &xc_, &xd_,      &diagnostics_, observer_.NumAxes() > 0 ? &observer_ : nullptr};
    SimulationRecorder recorder(plant_, p_, ctrl_, o_, signals, &sum_);
    if (o_.mode == ControlMode::kSampled)
      RunSampled(recorder);
    else
      RunContinuous(recorder);
    if (sum_.status == SimulationStatus::kOk && !recorder.StateOk(x_)) {
      sum_.status = SimulationStatus::kDiverged;
      sum_.diverged_at_s = sum_.simulated_s;
      sum_.message = "closed loop unstable: non-finite state at the end of the run";
    }
    if (sum_.status == SimulationStatus::kOk) sum_.message = "ok";
    recorder.Finish();
    sum_.final_estimates = xc_;
    sum_.final_discrete_state = xd_;
    sum_.final_state = x_;
    sum_.derivative_evaluations = evals_;
    sum_.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return std::move(sum_);
  }

 private:
  // q_d(t) and its derivatives in task units (qd_task_, ...) and controller coordinates.
  void Desired(double t) {
    traj_.Evaluate(t, qd_task_.data(), qdd_task_.data(), qddd_task_.data());
    for (int i = 0; i < na_; ++i) {
      q_des_[i] = qd_task_[i] / scale_[i];
      qd_des_[i] = qdd_task_[i] / scale_[i];
      qdd_des_[i] = qddd_task_[i] / scale_[i];
    }
  }
  void Saturate(double* u) const {
    for (int i = 0; i < nu_; ++i)
      if (limit_[i] > 0) u[i] = std::clamp(u[i], -limit_[i], limit_[i]);
  }
  void TrackPeak() {
    for (int i = 0; i < nu_; ++i)
      sum_.peak_command[i] = std::max(sum_.peak_command[i], std::abs(tau_[i]));
  }

  // --- sampled mode ------------------------------------------------------------------------
  // Measure: the sensed positions and rates (qm_, qdm_), then the values fed back (qf_, qdf_)
  // after the observer.
  void Measure(long k, double Ts) {
    const bool has_sensors = !o_.sensors.empty();
    for (int j = 0; j < n_; ++j) {
      double qv = x_[j], qdv = x_[n_ + j];
      if (has_sensors) {
        const SensorSpec& sn = o_.sensors[j];
        if (sn.noise_std > 0) qv += sn.noise_std * normal_(rng_);
        if (sn.resolution > 0) qv = sn.resolution * std::round(qv / sn.resolution);
        if (sn.velocity_noise_std > 0) qdv += sn.velocity_noise_std * normal_(rng_);
      }
      if (o_.velocity_from_difference) qdv = k == 0 ? x_[n_ + j] : (qv - qm_prev_[j]) / Ts;
      qm_prev_[j] = qv;
      qm_[j] = qv;
      qdm_[j] = qdv;
    }
    std::copy(qm_.begin(), qm_.end(), qf_.begin());
    std::copy(qdm_.begin(), qdm_.end(), qdf_.begin());
    observer_.Correct(k, qm_, qf_, qdf_);
  }
  // Control: the command tau_k (saturated) and x_c'(t_k); the discrete state advances.
  void Control(long k, double t, double Ts) {
    Desired(t);
    plant_.Feedback(qf_.data(), qdf_.data(), o_.feedback, qc_.data(), qcd_.data());
    const ControllerSignals sig{qc_.data(), qcd_.data(), q_des_.data(), qd_des_.data(),
                                qdd_des_.data()};
    ctrl_.Step(sig, ControlInstant{k, t, Ts}, xc_.data(), xd_.data(), tau_.data(), xc_dot_.data(),
               diagnostics_.data());
    Saturate(tau_.data());
    TrackPeak();
  }
  // Hold: what advances with the command held over [t_k, t_k+1] besides the plant.
  void Hold(double Ts) {
    observer_.Predict(tau_);
    for (std::size_t j = 0; j < xc_.size(); ++j)
      if (xc_dot_[j] != 0.0) xc_[j] += Ts * xc_dot_[j];
  }
  // Integrate: the plant over [t, t1] with tau_ held; with inter-sample metrics and a recorder,
  // the recorder also measures the tracking error at every integration point inside (t, t1).
  void Integrate(double t, double t1, integrate::Rk4& rk4, SimulationRecorder* recorder) {
    auto f = [&](double ts, const double* xx, double* dx) {
      ++evals_;
      if (has_dist_) {  // at the stage time; the plant itself is time-invariant
        EvaluateDisturbances(o_.disturbances, ts, nu_, dist_.data());
        plant_.template DerivativesT<double>(0.0, xx, tau_.data(), p_.data(), dx, dist_.data());
      } else {
        plant_.template DerivativesT<double>(0.0, xx, tau_.data(), p_.data(), dx);
      }
    };
    if (o_.inter_sample_metrics && recorder) {
      auto between = [&](double ts, const double* xx) {
        traj_.Evaluate(ts, between_q_.data(), between_qd_.data(), between_qdd_.data());
        recorder->RecordBetween(ts, xx, between_q_.data());
      };
      Step(f, t, t1, rk4, between);
    } else {
      Step(f, t, t1, rk4, integrate::NoStepHook{});
    }
  }
  template <class F, class Hook>
  void Step(F& f, double t, double t1, integrate::Rk4& rk4, const Hook& after) {
    if (o_.integrator == IntegratorKind::kRk4) {
      integrate::Rk4Steps(f, t, (t1 - t) / o_.substeps, o_.substeps, x_, rk4, after);
    } else if (o_.integrator == IntegratorKind::kEuler) {
      integrate::EulerSteps(f, t, (t1 - t) / o_.substeps, o_.substeps, x_, euler_dx_, after);
    } else {
      integrate::IntegrateAdaptive(f, t, t1, std::min(o_.step_s, t1 - t), o_.abs_tol, o_.rel_tol,
                                   x_, after);
    }
  }

  void RunSampled(SimulationRecorder& recorder) {
    const double Ts = o_.sample_period_s;
    const long N = std::lround(o_.duration_s / Ts);
    const ControlClock time_at(Ts);
    integrate::Rk4 rk4(nx_);
    std::vector<Accumulator> fb_pos(n_), fb_vel(n_);
    for (long k = 0;; ++k) {
      const double t = time_at(k);
      Measure(k, Ts);
      if (k < N) {
        for (int j = 0; j < n_; ++j) {
          fb_pos[j].Add(qf_[j] - x_[j]);
          fb_vel[j].Add(qdf_[j] - x_[n_ + j]);
        }
        Control(k, t, Ts);
      } else {
        Desired(t);  // the last sample is recorded, not controlled
      }
      if (!recorder.Record(t) || k == N) break;
      Hold(Ts);
      const double t1 = time_at(k + 1);
      Integrate(t, t1, rk4, &recorder);
      sum_.simulated_s = t1;
    }
    const auto& coords = plant_.Coordinates();
    for (int j = 0; j < n_; ++j)
      sum_.feedback_errors.push_back({coords[j].name, coords[j].unit, coords[j].velocity_unit,
                                      fb_pos[j].Get(), fb_vel[j].Get()});
  }

  // One control cycle from z without recording (ControlCycle): the phases of RunSampled.
 public:
  LoopState State(long k) const { return {k, x_, xc_, xd_}; }
  LoopState Cycle(const LoopState& z, std::vector<double>* tau, std::vector<double>* diagnostics) {
    if (z.plant.size() != x_.size() || z.continuous.size() != xc_.size() ||
        z.discrete.size() != xd_.size())
      throw std::invalid_argument(
          "control cycle: state sizes " + std::to_string(z.plant.size()) + ", " +
          std::to_string(z.continuous.size()) + ", " + std::to_string(z.discrete.size()) +
          "; expected " + std::to_string(x_.size()) + " (plant), " + std::to_string(xc_.size()) +
          " (continuous), " + std::to_string(xd_.size()) + " (discrete)");
    x_ = z.plant;
    xc_ = z.continuous;
    xd_ = z.discrete;
    const double Ts = o_.sample_period_s;
    const double t = ControlInstantTime(z.k, Ts);
    Measure(z.k, Ts);
    Control(z.k, t, Ts);
    if (tau) *tau = tau_;
    if (diagnostics) *diagnostics = diagnostics_;
    Hold(Ts);
    if (!cycle_rk4_) cycle_rk4_ = std::make_unique<integrate::Rk4>(nx_);
    Integrate(t, ControlInstantTime(z.k + 1, Ts), *cycle_rk4_, nullptr);
    return State(z.k + 1);
  }

 private:
  // --- continuous mode ---------------------------------------------------------------------
  void RunContinuous(SimulationRecorder& recorder) {
    // z = [x, x_c]; the controller runs inside every stage on exact measurements.
    const int nc = static_cast<int>(xc_.size());
    std::vector<double> z(nx_ + nc);
    std::copy(x_.begin(), x_.end(), z.begin());
    std::copy(xc_.begin(), xc_.end(), z.begin() + nx_);
    std::vector<double> ltau(nu_);
    auto f = [&](double t, const double* zz, double* dz) {
      ++evals_;
      traj_.Evaluate(t, qd_task_.data(), qdd_task_.data(), qddd_task_.data());
      double lq[8], lqd[8], lqc[8], lqcd[8], lqdes[8], lqddes[8], lqdddes[8];
      for (int i = 0; i < na_; ++i) {
        lqdes[i] = qd_task_[i] / scale_[i];
        lqddes[i] = qdd_task_[i] / scale_[i];
        lqdddes[i] = qddd_task_[i] / scale_[i];
      }
      for (int j = 0; j < n_; ++j) {
        lq[j] = zz[j];
        lqd[j] = zz[n_ + j];
      }
      plant_.Feedback(lq, lqd, o_.feedback, lqc, lqcd);
      const ControllerSignals sig{lqc, lqcd, lqdes, lqddes, lqdddes};
      ctrl_.Compute(sig, zz + nx_, ltau.data(), dz + nx_);
      Saturate(ltau.data());
      if (has_dist_) {
        EvaluateDisturbances(o_.disturbances, t, nu_, dist_.data());
        plant_.template DerivativesT<double>(t, zz, ltau.data(), p_.data(), dz, dist_.data());
      } else {
        plant_.template DerivativesT<double>(t, zz, ltau.data(), p_.data(), dz);
      }
    };
    std::vector<double> dz_sample(nx_ + nc);
    const double h = o_.step_s;
    const long N = std::lround(o_.duration_s / h);
    integrate::Rk4 rk4(nx_ + nc);
    for (long k = 0;; ++k) {
      const double t = static_cast<double>(k) * h;
      std::copy(z.begin(), z.begin() + nx_, x_.begin());
      std::copy(z.begin() + nx_, z.end(), xc_.begin());
      if (!o_.sensors.empty())
        for (int j = 0; j < n_; ++j) qm_[j] = x_[j];
      // The command at the sample, for the log and the peak (also leaves q_d(t) in qd_task_).
      f(t, z.data(), dz_sample.data());
      tau_ = ltau;
      TrackPeak();
      if (!recorder.Record(t) || k == N) break;
      const double t1 = static_cast<double>(k + 1) * h;
      if (o_.integrator == IntegratorKind::kRk4) {
        rk4.Step(f, t, t1 - t, z);
      } else if (o_.integrator == IntegratorKind::kEuler) {
        integrate::EulerSteps(f, t, t1 - t, 1, z, euler_dx_);
      } else {
        integrate::IntegrateAdaptive(f, t, t1, t1 - t, o_.abs_tol, o_.rel_tol, z);
      }
      sum_.simulated_s = t1;
    }
    std::copy(z.begin(), z.begin() + nx_, x_.begin());
  }

  const PlantT& plant_;
  const Controller& ctrl_;
  const Trajectory& traj_;
  const SimulationOptions& o_;
  const std::vector<double> p_;
  const int n_, nx_, nu_, na_;
  std::vector<double> qd_task_, qdd_task_, qddd_task_;        // desired, task units
  std::vector<double> between_q_, between_qd_, between_qdd_;  // desired between samples
  std::vector<double> q_des_, qd_des_, qdd_des_, scale_;      // desired, controller coordinates
  std::vector<double> x_;                                     // plant state
  std::vector<double> xc_, xd_, xc_dot_, diagnostics_;        // controller states and signals
  std::vector<double> tau_, qc_, qcd_;
  std::vector<double> qm_, qdm_, qm_prev_, qf_, qdf_;  // measured; fed back (after observer)
  std::vector<double> dist_;
  const bool has_dist_;
  std::vector<double> limit_;
  LoopObserver observer_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  long evals_ = 0;
  std::vector<double> euler_dx_;
  std::unique_ptr<integrate::Rk4> cycle_rk4_;  // Cycle's work arrays
  SimulationSummary sum_;
};

}  // namespace

double ControlInstantTime(long k, double sample_period_s) {
  return ControlClock(sample_period_s)(k);
}

struct ControlCycle::Impl {
  SimulationOptions options;  // the loop refers to these
  std::function<LoopState(const LoopState&, std::vector<double>*, std::vector<double>*)> step;
  LoopState initial;
};

ControlCycle::ControlCycle(const SimulationProblem& problem, const SimulationOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (!problem.plant || !problem.controller || !problem.trajectory)
    throw std::invalid_argument("ControlCycle: plant, controller and trajectory are required");
  if (options.mode != ControlMode::kSampled)
    throw std::invalid_argument(
        "sampling.mode = continuous; a control cycle exists in sampled mode only");
  impl_->options = options;
  impl_->options.sensors.clear();
  impl_->options.velocity_from_difference = false;
  impl_->options.observer = ObserverSpec{};
  impl_->options.Validate();
  const SimulationOptions& o = impl_->options;
  VisitPlant(*problem.plant, [&](const auto& plant) {
    using Loop = ClosedLoop<std::decay_t<decltype(plant)>>;
    auto loop = std::make_shared<Loop>(plant, problem, o);
    impl_->initial = loop->State(0);
    impl_->step = [loop](const LoopState& z, std::vector<double>* tau,
                         std::vector<double>* diagnostics) {
      return loop->Cycle(z, tau, diagnostics);
    };
    return 0;
  });
}

ControlCycle::~ControlCycle() = default;

LoopState ControlCycle::Initial() const { return impl_->initial; }

LoopState ControlCycle::Step(const LoopState& z, std::vector<double>* tau,
                             std::vector<double>* diagnostics) const {
  return impl_->step(z, tau, diagnostics);
}

SimulationSummary Simulate(const SimulationProblem& problem, const SimulationOptions& options) {
  if (!problem.plant || !problem.controller || !problem.trajectory)
    throw std::invalid_argument("Simulate: plant, controller and trajectory are required");
  options.Validate();
  return VisitPlant(*problem.plant, [&](const auto& plant) {
    return ClosedLoop<std::decay_t<decltype(plant)>>(plant, problem, options).Run();
  });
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
