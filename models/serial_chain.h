// Serial kinematic chains (arms): revolute and prismatic joints, ten standard inertial parameters
// per link, recursive Newton–Euler inverse dynamics, the mass matrix, a Coriolis matrix with
// M' - 2C skew-symmetric, forward dynamics and the regressor that is linear in the parameters
// (../shared/spec/serial-robots.md, "Dynamics"; docs/serial_chain.md for the conventions).
//
// Everything that takes joint values is templated on the scalar T (double, ceres::Jet, ...);
// the geometry stays double. Parameter vectors per link (Atkeson, An, Hollerbach 1986), in the
// link frame:
//   pi_i = [m, mcx, mcy, mcz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz]   (kg, kg m (3), kg m^2 (6)),
// I about the link frame's origin (not the centre of mass). The rigid-body vector is
//   pi = [pi_1, ..., pi_n]   (10 n entries),
// and the full identification vector appends per-joint friction
//   p = [pi, fv_1, fc_1, fo_1, ..., fv_n, fc_n, fo_n]   (13 n entries),
//   tau_f,j = fv_j qd_j + fc_j sign(qd_j) + fo_j.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "models/parameters.h"
#include "models/scalar.h"

namespace adaptune {

enum class JointType { kRevolute, kPrismatic };

// "revolute" / "prismatic".
const char* JointTypeName(JointType type);

// Ten standard inertial parameters of one link in its frame, order as in the file comment.
using InertialParameters = Eigen::Matrix<double, 10, 1>;

// Standard parameters from mass [kg], centre of mass `com` [m] and the inertia tensor about the
// centre of mass `inertia_com` [kg m^2], both in link-frame axes (parallel-axis theorem).
InertialParameters InertialFromCom(double mass, const Eigen::Vector3d& com,
                                   const Eigen::Matrix3d& inertia_com);

// The inertial parameters of a body given in a frame B, expressed in a frame A where B's origin
// is at `translation` [m] and B's axes are the columns of `rotation` (in A's axes).
InertialParameters TransformInertial(const InertialParameters& in_b,
                                     const Eigen::Matrix3d& rotation,
                                     const Eigen::Vector3d& translation);

// Limits of one joint, in SI units of the joint (rad or m). Infinity when not given.
struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();        // q_min [rad or m]
  double upper = std::numeric_limits<double>::infinity();         // q_max [rad or m]
  double velocity = std::numeric_limits<double>::infinity();      // |qd| max [rad/s or m/s]
  double acceleration = std::numeric_limits<double>::infinity();  // |qdd| max [rad/s^2 or m/s^2]
  double effort = std::numeric_limits<double>::infinity();        // |tau| max [N m or N]
};

// One movable joint and the link it moves (fixed joints are folded into their parent link).
// At joint value q, the link frame is, in the parent link frame (the base for the first joint),
//   T_parent_link(q) = [rotation, translation] * Motion(q),
// Motion(q) = rotation by q about `axis` (revolute) or translation by q along `axis` (prismatic),
// `axis` given in the link frame (URDF <joint> semantics; modified DH gives axis = z).
struct SerialJoint {
  std::string name;       // joint name, e.g. "panda_joint1"
  std::string link_name;  // the child link's name, e.g. "panda_link1"
  JointType type = JointType::kRevolute;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // link axes at q = 0, in parent axes
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // link origin in parent frame [m]
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();         // unit joint axis, link frame
  JointLimits limits;
  // Prior of the link's inertial parameters (often a placeholder; identification finds them).
  InertialParameters inertial = InertialParameters::Zero();
  // Priors of the friction parameters (URDF <dynamics damping friction>): fv [N m s/rad or
  // N s/m], fc [N m or N].
  double viscous = 0.0;
  double coulomb = 0.0;
};

// Plain description of a chain, as produced by the URDF and DH loaders (data/).
struct SerialChainDescription {
  std::string name;                 // robot name, e.g. "panda"
  std::string source;               // where it came from (file name), for messages
  std::string base_link;            // name of the fixed base link
  std::vector<SerialJoint> joints;  // base to tip
  // Tip (flange or tool) frame in the last link's frame: the fixed joints after the last movable
  // joint, folded. Identity when there are none.
  Eigen::Matrix3d tip_rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d tip_translation = Eigen::Vector3d::Zero();   // [m]
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  // [m/s^2], base frame
};

// Sets `joint`'s frame from one modified (Craig) DH row:
//   T_parent_link = Rot_x(alpha) Trans_x(a) Rot_z(theta) Trans_z(d) Motion(q),
// a [m], alpha [rad], d [m], theta [rad]; the joint variable adds to theta (revolute) or d
// (prismatic), so axis = z. Rotation = Rot_x(alpha) Rot_z(theta), translation =
// (a, -sin(alpha) d, cos(alpha) d).
void SetModifiedDh(double a_m, double alpha_rad, double d_m, double theta_rad, SerialJoint* joint);

// Builds a SerialChainDescription frame by frame from base to tip and folds fixed joints into the
// link they hang on (the URDF and DH loaders share it). Poses are relative to the current frame:
// the last frame added (the base at the start).
class SerialChainBuilder {
 public:
  SerialChainBuilder(std::string name, std::string source, std::string base_link);
  // A fixed joint: the next frame is at (rotation, translation [m]) in the current frame; the body
  // rigidly attached there has `inertial` in the new frame. It is added to the last movable
  // link's inertial parameters (dropped when it hangs on the fixed base).
  void AddFixed(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
                const InertialParameters& inertial);
  // A body rigidly attached to the current frame at (rotation, translation [m]), with `inertial`
  // in its own frame; the current frame stays (a fixed side branch, e.g. a sensor on a link).
  void AddBody(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
               const InertialParameters& inertial);
  // A movable joint: joint.rotation / translation relative to the current frame, its inertial in
  // its own link frame. The builder re-expresses the pose in the last movable link's frame.
  void AddJoint(SerialJoint joint);
  void SetGravity(const Eigen::Vector3d& gravity) { description_.gravity = gravity; }
  // The description; fixed frames after the last movable joint become the tip frame.
  SerialChainDescription Finish() const;

 private:
  SerialChainDescription description_;
  // Current frame in the last movable link's (or the base's) frame.
  Eigen::Matrix3d offset_rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset_translation_ = Eigen::Vector3d::Zero();
};

// A validated serial chain. Const after construction; every dynamics routine is a pure function
// of its arguments (the caller owns the state). Sizes: n = NumJoints(); q, qd, qdd, tau have n
// entries; `pi` has 10 n (NumInertialParameters()), a full parameter vector 13 n
// (NumParameters()).
class SerialChain {
 public:
  // Throws std::invalid_argument naming `description.source`, the field and the rule (no joints,
  // an axis of zero length, a rotation that is not orthonormal, lower > upper, a limit <= 0).
  explicit SerialChain(SerialChainDescription description);

  const SerialChainDescription& Description() const { return description_; }
  int NumJoints() const { return n_; }
  int NumInertialParameters() const { return 10 * n_; }
  int NumFrictionParameters() const { return 3 * n_; }
  int NumParameters() const { return 13 * n_; }
  // Column of a parameter: link/joint j in 0..n-1, k in 0..9 (order of the file comment) and
  // friction f in 0..2 (fv, fc, fo).
  static int InertialIndex(int j, int k) { return 10 * j + k; }
  int FrictionIndex(int j, int f) const { return 10 * n_ + 3 * j + f; }

  // Names, units, priors and bounds of the 13 n parameters: "m_1", "mcx_1", ..., "Izz_1", ...,
  // "fv_1", "fc_1", "fo_1", ... (joints numbered from 1).
  ParameterList Parameters() const;
  // The priors in parameter order (13 n).
  Eigen::VectorXd NominalParameters() const;

  // Pose of every link frame in the base frame: R[i] (link axes in base axes), p[i] [m].
  template <typename T>
  void LinkPoses(const T* q, std::vector<Eigen::Matrix<T, 3, 3>>* R,
                 std::vector<Eigen::Matrix<T, 3, 1>>* p) const;

  // Rigid-body inverse dynamics by recursive Newton–Euler: tau = M(q) qdd + C(q, qd) qd + g(q).
  // `pi` has 10 n entries; friction is not included.
  template <typename T>
  void InverseDynamics(const T* q, const T* qd, const T* qdd, const T* pi, T* tau) const {
    ReferenceDynamics(q, qd, qd, qdd, pi, true, tau);
  }

  // The Slotine–Li form  tau = M(q) qdd_r + C(q, qd) qd_r + g(q)  (g omitted when `gravity` is
  // false) with the C of CoriolisMatrix(), computed recursively without forming M or C
  // (Niemeyer & Slotine 1991 style). With qd_r = qd it equals InverseDynamics().
  template <typename T>
  void ReferenceDynamics(const T* q, const T* qd, const T* qd_r, const T* qdd_r, const T* pi,
                         bool gravity, T* tau) const;

  // Joint-space mass matrix M(q) (n x n, symmetric positive definite for physical parameters),
  // by the composite rigid body algorithm.
  template <typename T>
  void MassMatrix(const T* q, const T* pi,
                  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>* M) const;

  // Bias h(q, qd) = C(q, qd) qd + g(q) (n), i.e. inverse dynamics at qdd = 0.
  template <typename T>
  void Bias(const T* q, const T* qd, const T* pi, T* h) const;

  // A Coriolis/centripetal matrix C(q, qd) (n x n) with M'(q) - 2 C(q, qd) skew-symmetric:
  // column k is ReferenceDynamics with qd_r = e_k, qdd_r = 0 and no gravity.
  template <typename T>
  void CoriolisMatrix(const T* q, const T* qd, const T* pi,
                      Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>* C) const;

  // MechanicalPlant-style dynamics: M(q) and h(q, qd) = C qd + g.
  template <typename T>
  void Dynamics(const T* q, const T* qd, const T* pi,
                Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>* M,
                Eigen::Matrix<T, Eigen::Dynamic, 1>* h) const {
    MassMatrix(q, pi, M);
    h->resize(n_);
    Bias(q, qd, pi, h->data());
  }

  // Forward dynamics qdd = M(q)^-1 (tau - h(q, qd)) (Cholesky of M). Rigid body only.
  template <typename T>
  void ForwardDynamics(const T* q, const T* qd, const T* tau, const T* pi, T* qdd) const;

  // Friction torque per joint, p_friction = [fv_1, fc_1, fo_1, ...] (3 n).
  template <typename T>
  void FrictionTorque(const T* qd, const T* p_friction, T* tau_f) const;

  // Regressor Y (n x 13 n) with  Y p = M(q) qdd_r + C(q, qd) qd_r + g(q) + tau_f(qd)  for the full
  // parameter vector p: columns 0..10n-1 rigid body (link-major), 10n + 3j + {0, 1, 2} the
  // friction of joint j: [qd_j, sign(qd_j), 1] (friction uses the measured qd, not qd_r).
  template <typename T>
  void Regressor(const T* q, const T* qd, const T* qd_r, const T* qdd_r,
                 Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>* Y) const;
  // Identification regressor Y(q, qd, qdd): the above with qd_r = qd, qdd_r = qdd.
  template <typename T>
  void Regressor(const T* q, const T* qd, const T* qdd,
                 Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>* Y) const {
    Regressor(q, qd, qd, qdd, Y);
  }

 private:
  template <typename T>
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  template <typename T>
  using Mat3 = Eigen::Matrix<T, 3, 3>;

  // Per-joint geometry, prepared once.
  struct Geometry {
    Eigen::Matrix3d rotation_t;            // rotation^T: parent axes -> link axes at q = 0
    Eigen::Vector3d rotation_axis_parent;  // rotation * axis (prismatic displacement direction)
    Eigen::Vector3d translation;
    Eigen::Vector3d axis;
    bool prismatic = false;
    bool axis_is_z = false;  // axis == (0, 0, 1): the rotation is a plain Rz
  };

  // E: parent coordinates -> link coordinates; r: link origin in the parent frame [m].
  template <typename T>
  void JointTransform(int i, const T& q, Mat3<T>* E, Vec3<T>* r) const;

  SerialChainDescription description_;
  std::vector<Geometry> geometry_;
  int n_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Implementation of the templates. Spatial vectors (Featherstone 2008) are kept as two 3-vectors
// in link coordinates: motion (w angular, v linear at the link origin), force (n moment about the
// link origin, f force). Gravity enters as a base acceleration -g.

namespace serial_detail {

template <typename T>
Eigen::Matrix<T, 3, 1> Cast(const Eigen::Vector3d& v) {
  return v.cast<T>();
}

// y = I x for a rigid body with parameters p (10) and spatial motion x = (xw, xv):
//   moment = I_O xw + h x xv,  force = m xv + xw x h  (h = m c).
template <typename T>
void InertiaTimes(const T* p, const Eigen::Matrix<T, 3, 1>& xw, const Eigen::Matrix<T, 3, 1>& xv,
                  Eigen::Matrix<T, 3, 1>* n, Eigen::Matrix<T, 3, 1>* f) {
  const Eigen::Matrix<T, 3, 1> h(p[1], p[2], p[3]);
  (*n)[0] = p[4] * xw[0] + p[5] * xw[1] + p[6] * xw[2];
  (*n)[1] = p[5] * xw[0] + p[7] * xw[1] + p[8] * xw[2];
  (*n)[2] = p[6] * xw[0] + p[8] * xw[1] + p[9] * xw[2];
  *n += h.cross(xv);
  *f = p[0] * xv + xw.cross(h);
}

// The 6 x 10 matrix K(x) with I x = K(x) p (rows 0-2 moment, 3-5 force).
template <typename T>
Eigen::Matrix<T, 6, 10> InertiaRegressor(const Eigen::Matrix<T, 3, 1>& xw,
                                         const Eigen::Matrix<T, 3, 1>& xv) {
  Eigen::Matrix<T, 6, 10> K;
  K.setZero();
  // m
  K.template block<3, 1>(3, 0) = xv;
  // h: moment h x xv = -[xv]x h; force xw x h = [xw]x h
  K(0, 2) = xv[2];
  K(0, 3) = -xv[1];
  K(1, 1) = -xv[2];
  K(1, 3) = xv[0];
  K(2, 1) = xv[1];
  K(2, 2) = -xv[0];
  K(3, 2) = -xw[2];
  K(3, 3) = xw[1];
  K(4, 1) = xw[2];
  K(4, 3) = -xw[0];
  K(5, 1) = -xw[1];
  K(5, 2) = xw[0];
  // I_O: [Ixx Ixy Ixz Iyy Iyz Izz]
  K(0, 4) = xw[0];
  K(0, 5) = xw[1];
  K(0, 6) = xw[2];
  K(1, 5) = xw[0];
  K(1, 7) = xw[1];
  K(1, 8) = xw[2];
  K(2, 6) = xw[0];
  K(2, 8) = xw[1];
  K(2, 9) = xw[2];
  return K;
}

template <typename T>
Eigen::Matrix<T, 3, 3> Skew(const Eigen::Matrix<T, 3, 1>& v) {
  Eigen::Matrix<T, 3, 3> S;
  S << T(0), -v[2], v[1], v[2], T(0), -v[0], -v[1], v[0], T(0);
  return S;
}

}  // namespace serial_detail

template <typename T>
void SerialChain::JointTransform(int i, const T& q, Mat3<T>* E, Vec3<T>* r) const {
  using std::cos;
  using std::sin;
  const Geometry& g = geometry_[i];
  const Mat3<T> Rt = g.rotation_t.cast<T>();
  if (g.prismatic) {
    *E = Rt;
    *r = g.translation.cast<T>() + g.rotation_axis_parent.cast<T>() * q;
    return;
  }
  *r = g.translation.cast<T>();
  const T c = cos(q), s = sin(q);
  if (g.axis_is_z) {
    // E = Rz(q)^T Rt: rows 0, 1 mix, row 2 unchanged.
    E->row(0) = c * Rt.row(0) + s * Rt.row(1);
    E->row(1) = -s * Rt.row(0) + c * Rt.row(1);
    E->row(2) = Rt.row(2);
    return;
  }
  // Rodrigues: R(q) = c I + s [a]x + (1 - c) a a^T;  E = R(q)^T Rt.
  const Vec3<T> a = g.axis.cast<T>();
  Mat3<T> Rq = (T(1) - c) * (a * a.transpose());
  Rq.diagonal().array() += c;
  Rq += s * serial_detail::Skew(a);
  *E = Rq.transpose() * Rt;
}

template <typename T>
void SerialChain::LinkPoses(const T* q, std::vector<Mat3<T>>* R, std::vector<Vec3<T>>* p) const {
  R->resize(n_);
  p->resize(n_);
  Mat3<T> R_parent = Mat3<T>::Identity();
  Vec3<T> p_parent = Vec3<T>::Zero();
  for (int i = 0; i < n_; ++i) {
    Mat3<T> E;
    Vec3<T> r;
    JointTransform(i, q[i], &E, &r);
    (*p)[i] = p_parent + R_parent * r;
    (*R)[i] = R_parent * E.transpose();
    R_parent = (*R)[i];
    p_parent = (*p)[i];
  }
}

template <typename T>
void SerialChain::ReferenceDynamics(const T* q, const T* qd, const T* qd_r, const T* qdd_r,
                                    const T* pi, bool gravity, T* tau) const {
  // Forward pass: velocities w, v (with qd), reference velocities wr, vr (with qd_r) and the
  // reference acceleration a_r = J qdd_r + J' qd_r (aw, av), then the link force
  //   f = I (a_r + v x v_r) + v x* (I v_r),
  // whose B(v) = (v x*) I + I (v x) is skew, so M' - 2C is skew (docs/serial_chain.md).
  std::vector<Mat3<T>> E_all(n_);
  std::vector<Vec3<T>> r_all(n_), n_all(n_), f_all(n_);
  Vec3<T> w = Vec3<T>::Zero(), v = Vec3<T>::Zero(), wr = Vec3<T>::Zero(), vr = Vec3<T>::Zero();
  Vec3<T> aw = Vec3<T>::Zero();
  Vec3<T> av = gravity ? Vec3<T>(-description_.gravity.cast<T>()) : Vec3<T>::Zero();
  // With qd_r == qd (plain inverse dynamics) v_r = v and v x v_r = 0: skip the copies.
  const bool same = qd_r == qd;
  for (int i = 0; i < n_; ++i) {
    const Geometry& g = geometry_[i];
    Mat3<T>& E = E_all[i];
    Vec3<T>& r = r_all[i];
    JointTransform(i, q[i], &E, &r);
    // X (w, v) = (E w, E (v + w x r))
    v = E * (v + w.cross(r));
    w = E * w;
    if (!same) {
      vr = E * (vr + wr.cross(r));
      wr = E * wr;
    }
    av = E * (av + aw.cross(r));
    aw = E * aw;
    const Vec3<T> a = g.axis.cast<T>();
    if (g.prismatic) {
      v += a * qd[i];
      if (same) {
        vr = v;
        wr = w;
      } else {
        vr += a * qd_r[i];
      }
      av += a * qdd_r[i] + wr.cross(a) * qd[i];
    } else {
      w += a * qd[i];
      if (same) {
        vr = v;
        wr = w;
      } else {
        wr += a * qd_r[i];
      }
      aw += a * qdd_r[i] + wr.cross(a) * qd[i];
      av += vr.cross(a) * qd[i];
    }
    const T* p = pi + 10 * i;
    Vec3<T> n_u, f_u, n_b, f_b;
    if (same) {
      serial_detail::InertiaTimes(p, aw, av, &n_u, &f_u);
    } else {
      // u = a_r + v x v_r
      const Vec3<T> uw = aw + w.cross(wr);
      const Vec3<T> uv = av + w.cross(vr) + v.cross(wr);
      serial_detail::InertiaTimes(p, uw, uv, &n_u, &f_u);
    }
    serial_detail::InertiaTimes(p, wr, vr, &n_b, &f_b);
    n_all[i] = n_u + w.cross(n_b) + v.cross(f_b);
    f_all[i] = f_u + w.cross(f_b);
  }
  // Backward pass: tau_i = S_i^T f_i; f_parent += X^T f_i.
  for (int i = n_ - 1; i >= 0; --i) {
    const Geometry& g = geometry_[i];
    const Vec3<T> a = g.axis.cast<T>();
    tau[i] = g.prismatic ? T(a.dot(f_all[i])) : T(a.dot(n_all[i]));
    if (i > 0) {
      const Vec3<T> f_p = E_all[i].transpose() * f_all[i];
      n_all[i - 1] += E_all[i].transpose() * n_all[i] + r_all[i].cross(f_p);
      f_all[i - 1] += f_p;
    }
  }
}

template <typename T>
void SerialChain::MassMatrix(const T* q, const T* pi,
                             Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>* M) const {
  // Composite rigid body algorithm with composite inertias (m, h, I_O) in link coordinates.
  M->resize(n_, n_);
  std::vector<Mat3<T>> E(n_), Ic(n_);
  std::vector<Vec3<T>> r(n_), hc(n_);
  std::vector<T> mc(n_);
  for (int i = 0; i < n_; ++i) {
    JointTransform(i, q[i], &E[i], &r[i]);
    const T* p = pi + 10 * i;
    mc[i] = p[0];
    hc[i] = Vec3<T>(p[1], p[2], p[3]);
    Ic[i] << p[4], p[5], p[6], p[5], p[7], p[8], p[6], p[8], p[9];
  }
  for (int i = n_ - 1; i > 0; --i) {
    // Child composite to parent coordinates: rotate, then shift the origin by -r:
    //   h_p = E^T h + m r,  I_p = E^T I E - [r]x [h']x - [h']x [r]x - m [r]x [r]x.
    const Mat3<T> Et = E[i].transpose();
    const Vec3<T> h_rot = Et * hc[i];
    const Mat3<T> rx = serial_detail::Skew(r[i]);
    const Mat3<T> hx = serial_detail::Skew(h_rot);
    Ic[i - 1] += Et * Ic[i] * E[i] - rx * hx - hx * rx - mc[i] * rx * rx;
    hc[i - 1] += h_rot + mc[i] * r[i];
    mc[i - 1] += mc[i];
  }
  for (int i = 0; i < n_; ++i) {
    const Geometry& g = geometry_[i];
    const Vec3<T> a = g.axis.cast<T>();
    // F = I^c_i S_i: revolute (I a, a x h), prismatic (h x a, m a).
    Vec3<T> Fn, Ff;
    if (g.prismatic) {
      Fn = hc[i].cross(a);
      Ff = mc[i] * a;
    } else {
      Fn = Ic[i] * a;
      Ff = a.cross(hc[i]);
    }
    (*M)(i, i) = g.prismatic ? T(a.dot(Ff)) : T(a.dot(Fn));
    for (int j = i; j > 0; --j) {
      const Vec3<T> f_p = E[j].transpose() * Ff;
      Fn = E[j].transpose() * Fn + r[j].cross(f_p);
      Ff = f_p;
      const Geometry& gj = geometry_[j - 1];
      const Vec3<T> aj = gj.axis.cast<T>();
      (*M)(i, j - 1) = gj.prismatic ? T(aj.dot(Ff)) : T(aj.dot(Fn));
      (*M)(j - 1, i) = (*M)(i, j - 1);
    }
  }
}

template <typename T>
void SerialChain::Bias(const T* q, const T* qd, const T* pi, T* h) const {
  std::vector<T> zero(n_, T(0));
  ReferenceDynamics(q, qd, qd, zero.data(), pi, true, h);
}

template <typename T>
void SerialChain::CoriolisMatrix(const T* q, const T* qd, const T* pi,
                                 Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>* C) const {
  C->resize(n_, n_);
  std::vector<T> zero(n_, T(0)), unit(n_, T(0)), column(n_);
  for (int k = 0; k < n_; ++k) {
    unit[k] = T(1);
    ReferenceDynamics(q, qd, unit.data(), zero.data(), pi, false, column.data());
    for (int i = 0; i < n_; ++i) (*C)(i, k) = column[i];
    unit[k] = T(0);
  }
}

template <typename T>
void SerialChain::ForwardDynamics(const T* q, const T* qd, const T* tau, const T* pi,
                                  T* qdd) const {
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> M;
  MassMatrix(q, pi, &M);
  Eigen::Matrix<T, Eigen::Dynamic, 1> rhs(n_);
  Bias(q, qd, pi, rhs.data());
  for (int i = 0; i < n_; ++i) rhs[i] = tau[i] - rhs[i];
  const Eigen::Matrix<T, Eigen::Dynamic, 1> x = M.llt().solve(rhs);
  for (int i = 0; i < n_; ++i) qdd[i] = x[i];
}

template <typename T>
void SerialChain::FrictionTorque(const T* qd, const T* p_friction, T* tau_f) const {
  for (int j = 0; j < n_; ++j) {
    const T* f = p_friction + 3 * j;
    tau_f[j] = f[0] * qd[j] + f[1] * Sign(qd[j]) + f[2];
  }
}

template <typename T>
void SerialChain::Regressor(const T* q, const T* qd, const T* qd_r, const T* qdd_r,
                            Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>* Y) const {
  // Each link's force f_i = K_i pi_i (6 x 10, link coordinates) is moved once to base
  // coordinates (moment about the base origin) and projected on the base-frame joint axes
  // S_j = (z_j, p_j x z_j) (revolute) or (0, z_j) (prismatic) of the joints j <= i.
  Y->setZero(n_, NumParameters());
  std::vector<Vec3<T>> axis_w(n_), axis_v(n_);  // S_j in base coordinates
  Mat3<T> R = Mat3<T>::Identity(), E;           // link axes in base axes
  Vec3<T> pos = Vec3<T>::Zero(), r;             // link origin in base [m]
  Vec3<T> w = Vec3<T>::Zero(), v = Vec3<T>::Zero(), wr = Vec3<T>::Zero(), vr = Vec3<T>::Zero();
  Vec3<T> aw = Vec3<T>::Zero();
  Vec3<T> av = -description_.gravity.cast<T>();
  const bool same = qd_r == qd;
  for (int i = 0; i < n_; ++i) {
    const Geometry& g = geometry_[i];
    JointTransform(i, q[i], &E, &r);
    pos += R * r;
    R = R * E.transpose();
    v = E * (v + w.cross(r));
    w = E * w;
    if (!same) {
      vr = E * (vr + wr.cross(r));
      wr = E * wr;
    }
    av = E * (av + aw.cross(r));
    aw = E * aw;
    const Vec3<T> a = g.axis.cast<T>();
    if (g.prismatic) {
      v += a * qd[i];
      vr = same ? v : Vec3<T>(vr + a * qd_r[i]);
      if (same) wr = w;
      av += a * qdd_r[i] + wr.cross(a) * qd[i];
    } else {
      w += a * qd[i];
      wr = same ? w : Vec3<T>(wr + a * qd_r[i]);
      if (same) vr = v;
      aw += a * qdd_r[i] + wr.cross(a) * qd[i];
      av += vr.cross(a) * qd[i];
    }
    const Vec3<T> z = R * a;
    axis_w[i] = g.prismatic ? Vec3<T>::Zero() : z;
    axis_v[i] = g.prismatic ? z : Vec3<T>(pos.cross(z));
    // f = K(u) p + v x* (K(v_r) p), u = a_r + v x v_r.
    const Eigen::Matrix<T, 6, 10> Ku =
        same ? serial_detail::InertiaRegressor<T>(aw, av)
             : serial_detail::InertiaRegressor<T>(aw + w.cross(wr), av + w.cross(vr) + v.cross(wr));
    const Eigen::Matrix<T, 6, 10> Kb = serial_detail::InertiaRegressor<T>(wr, vr);
    const Mat3<T> wx = serial_detail::Skew(w);
    const Mat3<T> vx = serial_detail::Skew(v);
    const Eigen::Matrix<T, 3, 10> Kn =
        Ku.template topRows<3>() + wx * Kb.template topRows<3>() + vx * Kb.template bottomRows<3>();
    const Eigen::Matrix<T, 3, 10> Kf =
        Ku.template bottomRows<3>() + wx * Kb.template bottomRows<3>();
    // To base coordinates: f0 = R f, n0 = R n + pos x f0.
    const Eigen::Matrix<T, 3, 10> Kf0 = R * Kf;
    const Eigen::Matrix<T, 3, 10> Kn0 = R * Kn + serial_detail::Skew(pos) * Kf0;
    for (int j = 0; j <= i; ++j) {
      Y->block(j, 10 * i, 1, 10) = axis_w[j].transpose() * Kn0 + axis_v[j].transpose() * Kf0;
    }
  }
  for (int j = 0; j < n_; ++j) {
    (*Y)(j, FrictionIndex(j, 0)) = qd[j];
    (*Y)(j, FrictionIndex(j, 1)) = Sign(qd[j]);
    (*Y)(j, FrictionIndex(j, 2)) = T(1);
  }
}

}  // namespace adaptune
