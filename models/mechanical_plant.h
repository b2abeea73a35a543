// MechanicalPlant<Model>: a rigid/flexible multibody model  M(q) q'' + h(q, q') = B u_a - F_f
// assembled with per-DOF friction, per-input second-order actuator lags and LuGre states.
//
// State  x = [q (n), q' (n), (y_i, y_i') per lagged input, z_j per LuGre DOF].
// Params p = [model parameters, friction block per DOF (DOF order), (omega_i, zeta_i) per lagged
//             input].
//
// A Model provides (static or, for models that carry data such as SerialChainModel<N>, const
// members; the plant holds one Model instance and calls them through it):
//   kDof, kInputs, kOutputs, kDiagonalMass (M(q) always diagonal); Name(); Describe();
//   Coordinates(); Inputs(); Outputs(); Parameters(); DefaultOptions();
//   template <T> Dynamics(q, qd, p, Matrix<T,n,n>* M, Matrix<T,n,1>* h);
//   template <T> EvalOutputs(q, qd, p, y);
//   template <T> Feedback(q, qd, const FeedbackOptions&, qc, qcd);
//   TaskScale(axis); RestPositions(task_q0, q0);
// and optionally kInputMap + InputMap (below) when the inputs do not each drive one DOF.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "models/plant.h"

namespace adaptune {

template <class Model>
class MechanicalPlant final : public Plant {
 public:
  static constexpr int kDof = Model::kDof;
  static constexpr int kInputs = Model::kInputs;
  // Models whose inputs act through a configuration-dependent map declare kInputMap = true and
  //   template <T> InputMap(const T* q, const T* p, Matrix<T, kDof, kInputs>* B)
  // (generalised force B(q) u); the others drive the DOF InputInfo::dof of each input.
  static constexpr bool kHasInputMap = requires { Model::kInputMap; };
  // Models whose mass matrix is blockdiag(coupled block, diagonal) declare kCoupledDof (<= 4),
  // the size of the coupled block of the first coordinates (e.g. a cart with a hidden point
  // mass); the solve then needs no general factorisation.
  static constexpr int kCoupledDof = [] {
    if constexpr (requires { Model::kCoupledDof; })
      return Model::kCoupledDof;
    else
      return kDof;
  }();
  static_assert(kCoupledDof == kDof || kCoupledDof <= 4, "kCoupledDof: at most 4");
  using ModelType = Model;

  explicit MechanicalPlant(const PlantOptions& options, Model model = Model())
      : model_(std::move(model)) {
    PlantOptions opt = options;
    const PlantOptions defaults = model_.DefaultOptions();
    if (opt.friction.empty()) opt.friction = defaults.friction;
    if (opt.actuators.empty()) opt.actuators = defaults.actuators;
    if (static_cast<int>(opt.friction.size()) != kDof) {
      throw std::invalid_argument("plant.friction: " + std::to_string(opt.friction.size()) +
                                  " entries for " + model_.Name() + ", expected one per DOF (" +
                                  std::to_string(kDof) + ")");
    }
    if (static_cast<int>(opt.actuators.size()) != kInputs) {
      throw std::invalid_argument("plant.actuators: " + std::to_string(opt.actuators.size()) +
                                  " entries for " + model_.Name() + ", expected one per input (" +
                                  std::to_string(kInputs) + ")");
    }
    for (const auto& c : model_.Coordinates()) coordinates_.push_back(c);
    for (const auto& i : model_.Inputs()) inputs_.push_back(i);
    for (const auto& o : model_.Outputs()) outputs_.push_back(o);
    friction_ = opt.friction;
    actuators_ = opt.actuators;

    parameters_ = model_.Parameters();
    num_model_params_ = static_cast<int>(parameters_.size());
    for (int j = 0; j < kDof; ++j) {
      const auto& c = coordinates_[j];
      friction_[j].Validate("plant.friction." + c.name);
      friction_offset_[j] = static_cast<int>(parameters_.size());
      for (auto& p : friction_[j].Parameters(c.name, c.force_unit, c.velocity_unit))
        parameters_.push_back(p);
    }
    for (int i = 0; i < kInputs; ++i) {
      const auto& in = inputs_[i];
      actuators_[i].Validate("plant.actuators." + in.name);
      lag_param_offset_[i] = -1;
      if (actuators_[i].lag) {
        lag_param_offset_[i] = static_cast<int>(parameters_.size());
        parameters_.push_back({"omega_" + in.name, "rad/s", actuators_[i].omega_rad_s, 1e-9,
                               std::numeric_limits<double>::infinity(),
                               "actuator lag natural frequency on " + in.name});
        parameters_.push_back({"zeta_" + in.name, "1", actuators_[i].zeta, 1e-9,
                               std::numeric_limits<double>::infinity(),
                               "actuator lag damping ratio on " + in.name});
      }
    }

    for (int i = 0; i < kInputs; ++i) input_dof_[i] = inputs_[i].dof;
    for (int j = 0; j < kDof; ++j) {
      const FrictionSpec& f = friction_[j];
      if (f.kind == FrictionKind::kNone && !f.harmonic) continue;
      const bool plain = !f.harmonic && !f.offset && f.smooth_sign_width <= 0.0;
      simple_friction_[num_active_friction_] = plain && f.kind == FrictionKind::kCoulomb ? 1
                                               : plain && f.kind == FrictionKind::kCoulombViscous
                                                   ? 2
                                                   : 0;
      active_friction_[num_active_friction_++] = j;
    }
    for (const auto& c : coordinates_) {
      state_names_.push_back(c.name);
      state_units_.push_back(c.unit);
    }
    for (const auto& c : coordinates_) {
      state_names_.push_back(c.name + "_dot");
      state_units_.push_back(c.velocity_unit);
    }
    for (int i = 0; i < kInputs; ++i) {
      lag_state_offset_[i] = -1;
      if (!actuators_[i].lag) continue;
      lag_state_offset_[i] = static_cast<int>(state_names_.size());
      state_names_.push_back(inputs_[i].name + "_applied");
      state_units_.push_back(inputs_[i].unit);
      state_names_.push_back(inputs_[i].name + "_applied_dot");
      state_units_.push_back(inputs_[i].unit + "/s");
    }
    for (int j = 0; j < kDof; ++j) {
      lugre_state_offset_[j] = -1;
      if (!friction_[j].HasState()) continue;
      lugre_state_offset_[j] = static_cast<int>(state_names_.size());
      state_names_.push_back("z_" + coordinates_[j].name);
      state_units_.push_back(coordinates_[j].unit);
    }
  }

  std::string Name() const override { return model_.Name(); }
  std::unique_ptr<Plant> Rebuild(const PlantOptions& options) const override {
    return std::make_unique<MechanicalPlant<Model>>(options, model_);
  }
  // The model instance (its data, e.g. a serial chain, and its templated functions).
  const Model& model() const { return model_; }
  std::string Describe() const override { return model_.Describe(); }

  // Offsets into p and x (for identification and linearisation code).
  int NumModelParams() const { return num_model_params_; }
  int FrictionParamOffset(int dof) const { return friction_offset_[dof]; }
  int LagStateOffset(int input) const { return lag_state_offset_[input]; }
  int LuGreStateOffset(int dof) const { return lugre_state_offset_[dof]; }

  // xdot = f(t, x, u, p) for any scalar type T (double, ceres::Jet, ...).
  // The arrays must not overlap (xdot is written while x, u, p are read).
  // `d` (kInputs values, or nullptr = none): external forces/torques on the mechanism along each
  // input's direction, added to the force the mechanism sees (after any actuator lag, so a lag
  // does not filter them): generalised force B (u_a + d).
  template <typename T>
  void DerivativesT(const T& /*t*/, const T* __restrict x, const T* __restrict u,
                    const T* __restrict p, T* __restrict xdot,
                    const T* __restrict d = nullptr) const {
    const T* q = x;
    const T* qd = x + kDof;
    Eigen::Matrix<T, kDof, kDof> M;
    Eigen::Matrix<T, kDof, 1> rhs;
    model_.Dynamics(q, qd, p, &M, &rhs);  // rhs holds h here
    rhs = -rhs;
    if constexpr (kHasInputMap) {
      // Generalised force B(q) (u_a + d) through the model's input map.
      Eigen::Matrix<T, kDof, kInputs> Bq;
      model_.InputMap(q, p, &Bq);
      Eigen::Matrix<T, kInputs, 1> ua;
      for (int i = 0; i < kInputs; ++i) {
        const int so = lag_state_offset_[i];
        if (so >= 0) {
          const T& w = p[lag_param_offset_[i]];
          const T& zeta = p[lag_param_offset_[i] + 1];
          xdot[so] = x[so + 1];
          xdot[so + 1] = w * w * (u[i] - x[so]) - T(2.0) * zeta * w * x[so + 1];
          ua[i] = x[so];
        } else {
          ua[i] = u[i];
        }
        if (d) ua[i] += d[i];
      }
      rhs += Bq * ua;
    } else {
      for (int i = 0; i < kInputs; ++i) {
        const int so = lag_state_offset_[i];
        if (so >= 0) {
          const T& w = p[lag_param_offset_[i]];
          const T& zeta = p[lag_param_offset_[i] + 1];
          xdot[so] = x[so + 1];
          xdot[so + 1] = w * w * (u[i] - x[so]) - T(2.0) * zeta * w * x[so + 1];
          rhs[input_dof_[i]] += x[so];
        } else {
          rhs[input_dof_[i]] += u[i];
        }
        if (d) rhs[input_dof_[i]] += d[i];
      }
    }
    for (int k = 0; k < num_active_friction_; ++k) {
      const int j = active_friction_[k];
      const int zo = lugre_state_offset_[j];
      const T* fp = p + friction_offset_[j];
      if (simple_friction_[k] == 1) {  // plain Coulomb: skip the general model's dispatch
        rhs[j] -= fp[0] * Sign(qd[j]);
        continue;
      }
      if (simple_friction_[k] == 2) {  // plain Coulomb + viscous
        rhs[j] -= fp[0] * Sign(qd[j]) + fp[1] * qd[j];
        continue;
      }
      T z(0), zdot(0);
      if (zo >= 0) z = x[zo];
      rhs[j] -= FrictionForce(friction_[j], q[j], qd[j], z, fp, &zdot);
      if (zo >= 0) xdot[zo] = zdot;
    }
    Eigen::Matrix<T, kDof, 1> qdd;
    if constexpr (kDof == 1 || Model::kDiagonalMass) {
      for (int j = 0; j < kDof; ++j) qdd[j] = rhs[j] / M(j, j);
    } else if constexpr (kDof <= 4) {
      qdd = M.inverse() * rhs;  // closed-form cofactor inverse for small fixed sizes
    } else if constexpr (kCoupledDof < kDof) {
      // M = blockdiag(M_c (kCoupledDof x kCoupledDof), diagonal): the coupled block by its
      // closed-form inverse, the rest entry by entry.
      constexpr int c = kCoupledDof;
      qdd.template head<c>() = M.template topLeftCorner<c, c>().inverse() * rhs.template head<c>();
      for (int j = c; j < kDof; ++j) qdd[j] = rhs[j] / M(j, j);
    } else {
      qdd = M.llt().solve(rhs);  // M is symmetric positive definite; fixed-size Cholesky
    }
    for (int j = 0; j < kDof; ++j) {
      xdot[j] = qd[j];
      xdot[kDof + j] = qdd[j];
    }
  }

  void Derivatives(double t, const double* x, const double* u, const double* p,
                   double* xdot) const override {
    DerivativesT<double>(t, x, u, p, xdot);
  }
  void EvalOutputs(const double* x, const double* p, double* y) const override {
    model_.EvalOutputs(x, x + kDof, p, y);
  }
  void Feedback(const double* q, const double* qd, const FeedbackOptions& options, double* qc,
                double* qcd) const override {
    model_.Feedback(q, qd, options, qc, qcd);
  }
  double TaskScale(int axis) const override { return model_.TaskScale(axis); }
  std::vector<double> RestState(const std::vector<double>& task_q0) const override {
    if (static_cast<int>(task_q0.size()) != kInputs) {
      throw std::invalid_argument("initial position: " + std::to_string(task_q0.size()) +
                                  " values, expected " + std::to_string(kInputs));
    }
    std::vector<double> x(NumStates(), 0.0);
    model_.RestPositions(task_q0.data(), x.data());
    return x;
  }

 private:
  Model model_;
  int num_model_params_ = 0;
  int num_active_friction_ = 0;
  std::array<int, kDof> active_friction_{};  // DOFs with friction, in order
  std::array<int, kDof> simple_friction_{};  // per active entry: 1 Coulomb, 2 + viscous, 0 other
  std::array<int, kInputs> input_dof_{};
  std::array<int, kDof> friction_offset_{};
  std::array<int, kDof> lugre_state_offset_{};
  std::array<int, kInputs> lag_param_offset_{};
  std::array<int, kInputs> lag_state_offset_{};
};

}  // namespace adaptune
