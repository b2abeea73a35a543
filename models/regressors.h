// Controller models: regressors Y(q, q', q_r', q_r'') with  Y a = H q_r'' + C q_r' + g + w
// linear in the parameter vector a (slotine-li.md §0). Each is a struct with static members:
//   kAxes, kParams, Name(), Parameters() (with which entries are friction), DesignInertia(),
//   template <T> Compute(q, qd, qr_d, qr_dd, Y)   (Y row-major kAxes x kParams)
#pragma once

#include <array>
#include <cmath>
#include <string>

#include "models/parameters.h"
#include "models/scalar.h"

namespace adaptune {

// RT-robot, a = (P1..P5): (A.1)/(A.2) with Coulomb (P4) and viscous (P5) friction on r.
struct RtRobotRegressor {
  static constexpr int kAxes = 2, kParams = 5;
  static const char* Name() { return "rt_robot"; }
  static ParameterList Parameters() {
    return {{"P1", "kg", 15.0, 0, 1e9, "m + m1"},
            {"P2", "kg m", 5.0, -1e9, 1e9, "m l / 2"},
            {"P3", "kg m^2", 25.0 / 3.0, 0, 1e9, "I + m l^2 / 3"},
            {"P4", "N", 20.0, 0, 1e9, "Coulomb friction on r"},
            {"P5", "N s/m", 5.0, 0, 1e9, "viscous friction on r"}};
  }
  static std::array<bool, kParams> IsFriction() { return {false, false, false, true, true}; }
  // (3.3)-(3.7): linearised at rest at r0: P1 r'' = F, I1 phi'' = M, I1 = P3 - 2 P2 r0 + P1 r0^2.
  static void DesignInertia(const double* a, const double* working_point, double* inertia) {
    const double r0 = working_point[0];
    inertia[0] = a[0];
    inertia[1] = a[2] - 2.0 * a[1] * r0 + a[0] * r0 * r0;
  }
  template <typename T>
  static void Compute(const T* q, const T* qd, const T* qr_d, const T* qr_dd, T* Y) {
    const T& r = q[0];
    const T& rd = qd[0];
    const T& phid = qd[1];
    Y[0] = qr_dd[0] - r * phid * qr_d[1];
    Y[1] = phid * qr_d[1];
    Y[2] = T(0);
    Y[3] = Sign(rd);
    Y[4] = rd;
    Y[5] = r * r * qr_dd[1] + r * phid * qr_d[0] + r * rd * qr_d[1];
    Y[6] = T(-2) * r * qr_dd[1] - phid * qr_d[0] - rd * qr_d[1];
    Y[7] = qr_dd[1];
    Y[8] = T(0);
    Y[9] = T(0);
  }
};

// RT-robot without friction, a = (P1, P2, P3): (A.1)/(A.2) with columns 4-5 dropped.
struct RtRobotRigidRegressor {
  static constexpr int kAxes = 2, kParams = 3;
  static const char* Name() { return "rt_robot_rigid"; }
  static ParameterList Parameters() {
    auto p = RtRobotRegressor::Parameters();
    p.resize(3);
    return p;
  }
  static std::array<bool, kParams> IsFriction() { return {false, false, false}; }
  static void DesignInertia(const double* a, const double* wp, double* inertia) {
    RtRobotRegressor::DesignInertia(a, wp, inertia);
  }
  template <typename T>
  static void Compute(const T* q, const T* qd, const T* qr_d, const T* qr_dd, T* Y) {
    T full[10];
    RtRobotRegressor::Compute(q, qd, qr_d, qr_dd, full);
    for (int j = 0; j < 3; ++j) {
      Y[j] = full[j];
      Y[3 + j] = full[5 + j];
    }
  }
};

// N decoupled axes  m_i x_i'' + Fc_i sign(x_i') = F_i,  a = (m_1..m_N, Fc_1..Fc_N): the reduced
// flexible XY-table model (4.1)/(D.1) and the actual XY-table (5.1)/(F.1) for N = 2.
template <int N>
struct MassCoulombRegressor {
  static constexpr int kAxes = N, kParams = 2 * N;
  static const char* Name() {
    return N == 1 ? "mass_coulomb_1" : N == 2 ? "mass_coulomb_2" : "mass_coulomb_3";
  }
  static ParameterList Parameters() {
    ParameterList p;
    for (int i = 0; i < N; ++i)
      p.push_back({"P" + std::to_string(i + 1), "kg (or kg m^2)", 1.0, 0, 1e12,
                   "inertia of axis " + std::to_string(i + 1)});
    for (int i = 0; i < N; ++i)
      p.push_back({"P" + std::to_string(N + i + 1), "N (or N m)", 0.0, 0, 1e12,
                   "Coulomb friction of axis " + std::to_string(i + 1)});
    return p;
  }
  static std::array<bool, kParams> IsFriction() {
    std::array<bool, kParams> f{};
    for (int i = 0; i < N; ++i) f[N + i] = true;
    return f;
  }
  static void DesignInertia(const double* a, const double*, double* inertia) {
    for (int i = 0; i < N; ++i) inertia[i] = a[i];
  }
  template <typename T>
  static void Compute(const T*, const T* qd, const T*, const T* qr_dd, T* Y) {
    for (int i = 0; i < N * kParams; ++i) Y[i] = T(0);
    for (int i = 0; i < N; ++i) {
      Y[i * kParams + i] = qr_dd[i];
      Y[i * kParams + N + i] = Sign(qd[i]);
    }
  }
};

// One axis  M q'' + Fv q' + Fc sign(q') + offset = tau  (EMPS), a = (M, Fv, Fc, offset).
struct EmpsRegressor {
  static constexpr int kAxes = 1, kParams = 4;
  static const char* Name() { return "emps"; }
  static ParameterList Parameters() {
    return {{"M", "kg", 95.1, 0, 1e9, "moving mass"},
            {"Fv", "N s/m", 204.6, 0, 1e9, "viscous friction"},
            {"Fc", "N", 20.3, 0, 1e9, "Coulomb friction"},
            {"offset", "N", -3.17, -1e9, 1e9, "force offset"}};
  }
  static std::array<bool, kParams> IsFriction() { return {false, true, true, true}; }
  static void DesignInertia(const double* a, const double*, double* inertia) { inertia[0] = a[0]; }
  template <typename T>
  static void Compute(const T*, const T* qd, const T*, const T* qr_dd, T* Y) {
    Y[0] = qr_dd[0];
    Y[1] = qd[0];
    Y[2] = Sign(qd[0]);
    Y[3] = T(1);
  }
};

// One axis with direction-dependent friction (EMPS benchmark's asymmetric model)
//   tau = M q'' + (Fv_pos q' + Fc_pos) [q' > 0] + (Fv_neg q' - Fc_neg) [q' < 0],
// a = (M, Fv_pos, Fc_pos, Fv_neg, Fc_neg); columns [q'', q'(1+s)/2, s(1+s)/2, q'(1-s)/2,
// s(1-s)/2] with s = sign(q') (so Fc_neg > 0 opposes negative motion). No offset column.
struct EmpsAsymmetricRegressor {
  static constexpr int kAxes = 1, kParams = 5;
  static const char* Name() { return "emps_asymmetric"; }
  static ParameterList Parameters() {
    return {{"M", "kg", 95.1, 0, 1e9, "moving mass"},
            {"Fv_pos", "N s/m", 204.6, 0, 1e9, "viscous friction, q' > 0"},
            {"Fc_pos", "N", 20.3, 0, 1e9, "Coulomb friction, q' > 0"},
            {"Fv_neg", "N s/m", 204.6, 0, 1e9, "viscous friction, q' < 0"},
            {"Fc_neg", "N", 20.3, 0, 1e9, "Coulomb friction, q' < 0"}};
  }
  static std::array<bool, kParams> IsFriction() { return {false, true, true, true, true}; }
  static void DesignInertia(const double* a, const double*, double* inertia) { inertia[0] = a[0]; }
  template <typename T>
  static void Compute(const T*, const T* qd, const T*, const T* qr_dd, T* Y) {
    const T s = Sign(qd[0]);
    const T pos = (T(1) + s) / T(2);
    const T neg = (T(1) - s) / T(2);
    Y[0] = qr_dd[0];
    Y[1] = qd[0] * pos;
    Y[2] = s * pos;
    Y[3] = qd[0] * neg;
    Y[4] = s * neg;
  }
};

// Cart + two pendulums (rfpt.md §5.3), a = (m1 L1^2, m1 L1, m1 g L1, m2 L2^2, m2 L2, m2 g L2,
// Mc + m1 + m2), with C chosen so that H' - 2C is skew (C31 = -m1 L1 cos q1 q1').
struct CartTwoPendulumsRegressor {
  static constexpr int kAxes = 3, kParams = 7;
  static const char* Name() { return "cart_two_pendulums"; }
  static ParameterList Parameters() {
    return {{"m1L1sq", "kg m^2", 32.0, 0, 1e9, "m1 L1^2"},
            {"m1L1", "kg m", 16.0, 0, 1e9, "m1 L1"},
            {"m1gL1", "N m", 156.96, -1e9, 1e9, "m1 g L1"},
            {"m2L2sq", "kg m^2", 32.0, 0, 1e9, "m2 L2^2"},
            {"m2L2", "kg m", 16.0, 0, 1e9, "m2 L2"},
            {"m2gL2", "N m", 156.96, -1e9, 1e9, "m2 g L2"},
            {"Mtot", "kg", 36.0, 0, 1e9, "Mc + m1 + m2"}};
  }
  static std::array<bool, kParams> IsFriction() { return {}; }
  static void DesignInertia(const double* a, const double*, double* inertia) {
    inertia[0] = a[0];
    inertia[1] = a[3];
    inertia[2] = a[6];
  }
  template <typename T>
  static void Compute(const T* q, const T* qd, const T* qr_d, const T* qr_dd, T* Y) {
    using std::cos;
    using std::sin;
    const T s1 = sin(q[0]), c1 = cos(q[0]), s2 = sin(q[1]), c2 = cos(q[1]);
    for (int i = 0; i < 21; ++i) Y[i] = T(0);
    Y[0] = qr_dd[0];
    Y[1] = -s1 * qr_dd[2];
    Y[2] = c1;
    Y[7 + 3] = qr_dd[1];
    Y[7 + 4] = -s2 * qr_dd[2];
    Y[7 + 5] = c2;
    Y[14 + 1] = -s1 * qr_dd[0] - c1 * qd[0] * qr_d[0];
    Y[14 + 4] = -s2 * qr_dd[1] - c2 * qd[1] * qr_d[1];
    Y[14 + 6] = qr_dd[2];
  }
};

// Cart-beam-hamper (rfpt.md §5.2, the placeholder model of CartBeamHamperModel), linear in
// a = (I1, mhLbLh, mhLh2, aLb, mhLh, gaLb, gmhLh, Mtot) with I1 = m_b L_b^2 / 3 + m_h (L_b^2 +
// L_h^2), aLb = (m_b / 2 + m_h) L_b, gaLb = g aLb, gmhLh = g m_h L_h, Mtot = m_c + m_b + m_h, and
// the Christoffel C (H' - 2C skew): the planar two-link block C11 = -mhLbLh s2 q2', C12 = -mhLbLh
// s2 (q1' + q2'), C21 = mhLbLh s2 q1', and the cart row C31 = -aLb c1 q1' - mhLh c12 (q1' + q2'),
// C32 = -mhLh c12 (q1' + q2'). Defaults: the placeholder parameters (m_c 30, m_b 10, m_h 20 kg,
// L_b 2, L_h 1 m).
struct CartBeamHamperRegressor {
  static constexpr int kAxes = 3, kParams = 8;
  static const char* Name() { return "cart_beam_hamper"; }
  static ParameterList Parameters() {
    return {{"I1", "kg m^2", 340.0 / 3.0, 0, 1e9, "m_b L_b^2 / 3 + m_h (L_b^2 + L_h^2)"},
            {"mhLbLh", "kg m^2", 40.0, -1e9, 1e9, "m_h L_b L_h"},
            {"mhLh2", "kg m^2", 20.0, 0, 1e9, "m_h L_h^2"},
            {"aLb", "kg m", 50.0, -1e9, 1e9, "(m_b / 2 + m_h) L_b"},
            {"mhLh", "kg m", 20.0, -1e9, 1e9, "m_h L_h"},
            {"gaLb", "N m", 490.5, -1e9, 1e9, "g (m_b / 2 + m_h) L_b"},
            {"gmhLh", "N m", 196.2, -1e9, 1e9, "g m_h L_h"},
            {"Mtot", "kg", 60.0, 0, 1e9, "m_c + m_b + m_h"}};
  }
  static std::array<bool, kParams> IsFriction() { return {}; }
  // The diagonal of M at the stretched-out pose q2 = 0.
  static void DesignInertia(const double* a, const double*, double* inertia) {
    inertia[0] = a[0] + 2.0 * a[1];
    inertia[1] = a[2];
    inertia[2] = a[7];
  }
  template <typename T>
  static void Compute(const T* q, const T* qd, const T* qr_d, const T* qr_dd, T* Y) {
    using std::cos;
    using std::sin;
    const T s1 = sin(q[0]), c1 = cos(q[0]), s2 = sin(q[1]), c2 = cos(q[1]);
    const T s12 = sin(q[0] + q[1]), c12 = cos(q[0] + q[1]), w = qd[0] + qd[1];
    for (int i = 0; i < 3 * kParams; ++i) Y[i] = T(0);
    T* y1 = Y;
    T* y2 = Y + kParams;
    T* y3 = Y + 2 * kParams;
    y1[0] = qr_dd[0];
    y1[1] = c2 * (T(2) * qr_dd[0] + qr_dd[1]) - s2 * (qd[1] * qr_d[0] + w * qr_d[1]);
    y1[2] = qr_dd[1];
    y1[3] = -s1 * qr_dd[2];
    y1[4] = -s12 * qr_dd[2];
    y1[5] = c1;
    y1[6] = c12;
    y2[1] = c2 * qr_dd[0] + s2 * qd[0] * qr_d[0];
    y2[2] = qr_dd[0] + qr_dd[1];
    y2[4] = -s12 * qr_dd[2];
    y2[6] = c12;
    y3[3] = -s1 * qr_dd[0] - c1 * qd[0] * qr_d[0];
    y3[4] = -s12 * (qr_dd[0] + qr_dd[1]) - c12 * w * (qr_d[0] + qr_d[1]);
    y3[7] = qr_dd[2];
  }
};

// Omni-wheel AGV inverse model (rfpt.md §5.1, (A.6.2.1) with F_e = 0), a = (m_hat, Theta_hat):
// the wheel forces F_i = (2/3) m_hat f_i^T S'' + Theta_hat q3'' / (3 R) of a symmetric model
// (mass centre at G, no Coriolis terms), with theta_i = q3 + 2 pi i / 3 and R = 2/sqrt(3) m.
// Default: wheel masses 0.8 M = 24 kg, centre mass 1.6 M = 48 kg at the centre.
struct AgvOmniRegressor {
  static constexpr int kAxes = 3, kParams = 2;
  static const char* Name() { return "agv_omni"; }
  static ParameterList Parameters() {
    return {{"m_hat", "kg", 120.0, 0, 1e9, "model mass"},
            {"Theta_hat", "kg m^2", 96.0, 0, 1e9, "model yaw inertia"}};
  }
  static std::array<bool, kParams> IsFriction() { return {false, false}; }
  static void DesignInertia(const double* a, const double*, double* inertia) {
    inertia[0] = a[0];
    inertia[1] = a[0];
    inertia[2] = a[1];
  }
  template <typename T>
  static void Compute(const T* q, const T*, const T*, const T* qr_dd, T* Y) {
    using std::cos;
    using std::sin;
    const double R = 1.1547005383792515;
    for (int i = 0; i < 3; ++i) {
      const T th = q[2] + T(2.0 * M_PI / 3.0 * i);
      Y[i * 2 + 0] = T(2.0 / 3.0) * (-sin(th) * qr_dd[0] + cos(th) * qr_dd[1]);
      Y[i * 2 + 1] = qr_dd[2] / T(3.0 * R);
    }
  }
};

// Rigid pendulum (rfpt.md §5.4, the MRAC's reference / approximate model), a = (J, mgl, Fv):
//   Q1 = J q1'' + mgl sin q1 + Fv q1',  q1 from the downward vertical.
// Default: the sliding-mass pendulum with the slider frozen at L0, scaled by 0.8 (rfpt.md §5.4
// [A]): J = 0.8 (I_p + m_p L_p^2 + m_s L0^2) = 10.6 kg m^2, mgl = 0.8 (m_p L_p + m_s L0) g = 98.1 N
// m.
struct PendulumRigidRegressor {
  static constexpr int kAxes = 1, kParams = 3;
  static const char* Name() { return "pendulum_rigid"; }
  static ParameterList Parameters() {
    return {{"J", "kg m^2", 10.6, 0, 1e9, "inertia about the pivot"},
            {"mgl", "N m", 98.1, -1e9, 1e9, "gravity moment m g l"},
            {"Fv", "N m s/rad", 0.0, 0, 1e9, "viscous friction at the pivot"}};
  }
  static std::array<bool, kParams> IsFriction() { return {false, false, true}; }
  static void DesignInertia(const double* a, const double*, double* inertia) { inertia[0] = a[0]; }
  template <typename T>
  static void Compute(const T* q, const T* qd, const T*, const T* qr_dd, T* Y) {
    using std::sin;
    Y[0] = qr_dd[0];
    Y[1] = sin(q[0]);
    Y[2] = qd[0];
  }
};

}  // namespace adaptune
