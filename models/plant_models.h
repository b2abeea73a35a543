// The built-in plant models (the `Model` argument of MechanicalPlant). Equation numbers are those
// of ../shared/spec/slotine-li.md (thesis) and rfpt.md.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "models/plant.h"

namespace adaptune {

namespace model_detail {
constexpr double kInf = std::numeric_limits<double>::infinity();
inline ParameterInfo Param(const char* name, const char* unit, double nominal, const char* what,
                           double lower = 0.0) {
  return {name, unit, nominal, lower, kInf, what};
}
inline FrictionSpec Coulomb(double fc, std::vector<std::string> names) {
  FrictionSpec f;
  f.kind = FrictionKind::kCoulomb;
  f.Fc = fc;
  f.names = std::move(names);
  return f;
}
// Three axes with the per-axis LuGre friction of the rfpt.md §5.5 table (sigma0 [N/m], sigma1
// [N s/m], F_v [N s/m], F_C [N], F_S [N], v_s [m/s]; the same numbers in N m for rotary axes) and
// no actuator dynamics.
inline PlantOptions LuGreThreeAxes() {
  PlantOptions o;
  const double table[3][6] = {
      {10, 156, 1, 100, 200, 0.1}, {20, 300, 2, 200, 400, 0.2}, {30, 450, 3, 300, 300, 0.3}};
  for (const auto& row : table) {
    FrictionSpec f;
    f.kind = FrictionKind::kLuGre;
    f.sigma0 = row[0];
    f.sigma1 = row[1];
    f.Fv = row[2];
    f.Fc = row[3];
    f.Fs = row[4];
    f.vs = row[5];
    o.friction.push_back(f);
  }
  o.actuators = {ActuatorSpec{}, ActuatorSpec{}, ActuatorSpec{}};
  return o;
}
}  // namespace model_detail

// RT-robot (thesis (3.1)): radial translation r of a bar on a rotating disk (angle phi).
//   P1 r'' - (P1 r - P2) phi'^2 + [P4 sign(r') + P5 r'] = F
//   (P3 - 2 P2 r + P1 r^2) phi'' + 2 (P1 r - P2) r' phi' = M
// The bracket is the friction on r (FrictionSpec, default Coulomb + viscous named P4, P5); a
// second-order motor lag (3.12) on M is on by default (omega_m = 25 rad/s, beta_m = sqrt(2)/2).
struct RtRobotModel {
  static constexpr int kDof = 2, kInputs = 2, kOutputs = 2;
  static constexpr bool kDiagonalMass = true;
  static const char* Name() { return "rt_robot"; }
  static std::string Describe() {
    return "RT-robot (thesis 3.1): translation r [m] on a disk rotating by phi [rad]; inputs F [N] "
           "on r, M [N m] on phi; friction on r (P4 Coulomb, P5 viscous); optional motor lag "
           "(3.12) on M.";
  }
  static std::array<CoordinateInfo, 2> Coordinates() {
    return {{{"r", "m", "N", "m/s"}, {"phi", "rad", "N m", "rad/s"}}};
  }
  static std::array<InputInfo, 2> Inputs() { return {{{"F", "N", 0}, {"M", "N m", 1}}}; }
  static std::array<OutputInfo, 2> Outputs() { return {{{"r", "m", 0}, {"phi", "rad", 1}}}; }
  static ParameterList Parameters() {
    using model_detail::Param;
    return {Param("P1", "kg", 15.0, "m + m1: bar plus load mass"),
            Param("P2", "kg m", 5.0, "m l / 2: bar mass moment"),
            Param("P3", "kg m^2", 25.0 / 3.0, "I + m l^2 / 3: disk plus bar inertia")};
  }
  static PlantOptions DefaultOptions() {
    PlantOptions o;
    FrictionSpec fr;
    fr.kind = FrictionKind::kCoulombViscous;
    fr.Fc = 20.0;
    fr.Fv = 5.0;
    fr.names = {"P4", "P5"};
    o.friction = {fr, FrictionSpec{}};
    ActuatorSpec motor;
    motor.lag = true;
    o.actuators = {ActuatorSpec{}, motor};
    return o;
  }
  template <typename T>
  static void Dynamics(const T* q, const T* qd, const T* p, Eigen::Matrix<T, 2, 2>* M,
                       Eigen::Matrix<T, 2, 1>* h) {
    const T& r = q[0];
    const T c = p[0] * r - p[1];
    (*M)(0, 0) = p[0];
    (*M)(0, 1) = T(0);
    (*M)(1, 0) = T(0);
    (*M)(1, 1) = p[2] - T(2) * p[1] * r + p[0] * r * r;
    (*h)[0] = -c * qd[1] * qd[1];
    (*h)[1] = T(2) * c * qd[0] * qd[1];
  }
  template <typename T>
  static void EvalOutputs(const T* q, const T* /*qd*/, const T* /*p*/, T* y) {
    y[0] = q[0];
    y[1] = q[1];
  }
  template <typename T>
  static void Feedback(const T* q, const T* qd, const FeedbackOptions&, T* qc, T* qcd) {
    for (int i = 0; i < 2; ++i) {
      qc[i] = q[i];
      qcd[i] = qd[i];
    }
  }
  static double TaskScale(int) { return 1.0; }
  static void RestPositions(const double* task_q0, double* q0) {
    q0[0] = task_q0[0];
    q0[1] = task_q0[1];
  }
};

// Simulated flexible XY-table (thesis (C.1)): belt-wheel angles phi1 (motor, x-slide 1), phi2
// (x-slide 2, behind the torsion spring k) and phi3 (motor, y). x1 = r_x phi1, x2 = r_x phi2,
// y = r_y phi3, rho = phi3 r_y / b, lambda = l / b. Coulomb friction W1, W2, W3 per angle.
struct XyTableFlexibleModel {
  static constexpr int kDof = 3, kInputs = 2, kOutputs = 4;
  static constexpr bool kDiagonalMass = false;
  static constexpr double kB = 1.0;    // b [m]
  static constexpr double kL = 1.0;    // l [m]
  static constexpr double kRx = 0.01;  // r_x [m]
  static constexpr double kRy = 0.01;  // r_y [m]
  static const char* Name() { return "xy_table_flexible"; }
  static std::string Describe() {
    return "Flexible XY-table (thesis C.1): angles phi1 (x motor), phi2 (x slide 2 behind a "
           "torsion spring k), phi3 (y motor) [rad]; inputs T1 on phi1, T3 on phi3 [N m]; b = l = "
           "1 m, r_x = r_y = 0.01 m; Coulomb W1..W3; feedback weighting (4.10)-(4.11).";
  }
  static std::array<CoordinateInfo, 3> Coordinates() {
    return {{{"phi1", "rad", "N m", "rad/s"},
             {"phi2", "rad", "N m", "rad/s"},
             {"phi3", "rad", "N m", "rad/s"}}};
  }
  static std::array<InputInfo, 2> Inputs() { return {{{"T1", "N m", 0}, {"T3", "N m", 2}}}; }
  static std::array<OutputInfo, 4> Outputs() {
    return {{{"x_motor", "m", 0}, {"x_ee", "m", 0}, {"y", "m", 1}, {"x_slide2", "m", 0}}};
  }
  static ParameterList Parameters() {
    using model_detail::Param;
    return {Param("m1", "kg", 3.8, "x-slide 1 mass"),
            Param("m2", "kg", 3.8, "x-slide 2 mass"),
            Param("me", "kg", 2.3, "end-effector (y-slide) mass"),
            Param("my", "kg", 8.5, "y-bar mass"),
            Param("J1", "kg m^2", 5e-4, "x motor inertia"),
            Param("J3", "kg m^2", 5e-5, "y motor inertia"),
            Param("k", "N m/rad", 0.2, "torsion spring stiffness between phi1 and phi2")};
  }
  static PlantOptions DefaultOptions() {
    using model_detail::Coulomb;
    PlantOptions o;
    o.friction = {Coulomb(0.2, {"W1"}), Coulomb(0.2, {"W2"}), Coulomb(0.02, {"W3"})};
    o.actuators = {ActuatorSpec{}, ActuatorSpec{}};
    return o;
  }
  template <typename T>
  static void Dynamics(const T* q, const T* qd, const T* p, Eigen::Matrix<T, 3, 3>* M,
                       Eigen::Matrix<T, 3, 1>* h) {
    const T &m1 = p[0], &m2 = p[1], &me = p[2], &my = p[3], &J1 = p[4], &J3 = p[5], &k = p[6];
    const double rx2 = kRx * kRx, lam = kL / kB;
    const T rho = q[2] * kRy / kB;
    (*M)(0, 0) = J1 + (m1 + my * (lam * lam / 3.0) + me * rho * rho) * rx2;
    (*M)(0, 1) = (my * (lam / 2.0) - my * (lam * lam / 3.0) + me * rho - me * rho * rho) * rx2;
    (*M)(0, 2) = T(0);
    (*M)(1, 0) = (*M)(0, 1);
    (*M)(1, 1) =
        (m2 + my - my * lam + my * (lam * lam / 3.0) + me - T(2) * me * rho + me * rho * rho) * rx2;
    (*M)(1, 2) = me * (q[0] - q[1]) * (kRy / kB) * rx2;
    (*M)(2, 0) = T(0);
    (*M)(2, 1) = (*M)(1, 2);
    (*M)(2, 2) = J3 + me * (kRy * kRy);
    const double g = kRy * rx2 / (kB * kB);
    const T dphi = qd[0] - qd[1];
    const T defl = q[0] - q[1];
    (*h)[0] = T(2) * me * (q[2] * kRy) * g * dphi * qd[2] + k * defl;
    (*h)[1] = T(2) * me * (kB - q[2] * kRy) * g * dphi * qd[2] - k * defl;
    (*h)[2] = -me * (q[2] * kRy) * g * dphi * dphi;
  }
  template <typename T>
  static void EvalOutputs(const T* q, const T* /*qd*/, const T* /*p*/, T* y) {
    const T rho = q[2] * kRy / kB;
    y[0] = kRx * q[0];
    y[1] = kRx * (q[1] + rho * (q[0] - q[1]));
    y[2] = kRy * q[2];
    y[3] = kRx * q[1];
  }
  // (4.10)-(4.11): phi1w = (W_m phi1 + W_e phi1e) / (W_m + W_e), phi1e = x_e / r_x, with the full
  // time derivative phi1e' = phi2' + rho (phi1' - phi2') + rho' (phi1 - phi2); phi3w = phi3.
  template <typename T>
  static void Feedback(const T* q, const T* qd, const FeedbackOptions& o, T* qc, T* qcd) {
    const T rho = q[2] * kRy / kB;
    const T rho_dot = qd[2] * kRy / kB;
    const T phi1e = q[1] + rho * (q[0] - q[1]);
    const T phi1e_dot = qd[1] + rho * (qd[0] - qd[1]) + rho_dot * (q[0] - q[1]);
    const double wsum = o.motor_weight + o.end_effector_weight;
    qc[0] = (o.motor_weight * q[0] + o.end_effector_weight * phi1e) / wsum;
    qcd[0] = (o.motor_weight * qd[0] + o.end_effector_weight * phi1e_dot) / wsum;
    qc[1] = q[2];
    qcd[1] = qd[2];
  }
  static double TaskScale(int axis) { return axis == 0 ? kRx : kRy; }
  static void RestPositions(const double* task_q0, double* q0) {
    q0[0] = task_q0[0] / kRx;
    q0[1] = task_q0[0] / kRx;
    q0[2] = task_q0[1] / kRy;
  }
};

// Actual XY-table, rigid (thesis (5.1)): per axis P_m x'' = F - P_f sign(x'); x: (P1, P3) =
// (46.5 kg, 50 N), y: (P2, P4) = (4.3 kg, 15 N). Positions in m (the thesis prints mm).
struct XyTableModel {
  static constexpr int kDof = 2, kInputs = 2, kOutputs = 2;
  static constexpr bool kDiagonalMass = true;
  static const char* Name() { return "xy_table"; }
  static std::string Describe() {
    return "Actual XY-table, rigid (thesis 5.1): per axis P_m x'' = F - P_f sign(x'), x and y "
           "[m], inputs Fx, Fy [N]; optional position-harmonic friction per axis.";
  }
  static std::array<CoordinateInfo, 2> Coordinates() {
    return {{{"x", "m", "N", "m/s"}, {"y", "m", "N", "m/s"}}};
  }
  static std::array<InputInfo, 2> Inputs() { return {{{"Fx", "N", 0}, {"Fy", "N", 1}}}; }
  static std::array<OutputInfo, 2> Outputs() { return {{{"x", "m", 0}, {"y", "m", 1}}}; }
  static ParameterList Parameters() {
    using model_detail::Param;
    return {Param("P1", "kg", 46.5, "x-axis moving mass"),
            Param("P2", "kg", 4.3, "y-axis moving mass")};
  }
  static PlantOptions DefaultOptions() {
    using model_detail::Coulomb;
    PlantOptions o;
    o.friction = {Coulomb(50.0, {"P3"}), Coulomb(15.0, {"P4"})};
    o.actuators = {ActuatorSpec{}, ActuatorSpec{}};
    return o;
  }
  template <typename T>
  static void Dynamics(const T* /*q*/, const T* /*qd*/, const T* p, Eigen::Matrix<T, 2, 2>* M,
                       Eigen::Matrix<T, 2, 1>* h) {
    M->setZero();
    (*M)(0, 0) = p[0];
    (*M)(1, 1) = p[1];
    h->setZero();
  }
  template <typename T>
  static void EvalOutputs(const T* q, const T*, const T*, T* y) {
    y[0] = q[0];
    y[1] = q[1];
  }
  template <typename T>
  static void Feedback(const T* q, const T* qd, const FeedbackOptions&, T* qc, T* qcd) {
    for (int i = 0; i < 2; ++i) {
      qc[i] = q[i];
      qcd[i] = qd[i];
    }
  }
  static double TaskScale(int) { return 1.0; }
  static void RestPositions(const double* task_q0, double* q0) {
    q0[0] = task_q0[0];
    q0[1] = task_q0[1];
  }
};

// Actual XY-table as a realistic rig (slotine-li.md §3, §5.4 effects): per axis a motor-side
// carriage (mass m_m*, encoder) and the slide (m_s*) coupled by a belt spring (k*, c*), with
// backlash (dead zone of total width `backlash_x`) in the x drive; friction on the slides
// (default Coulomb P3, P4; add `harmonic` for bad bearings). m_m + m_s = the rigid model's P_m.
// The mass split, belt stiffness and damping are assumptions of a typical belt drive, not thesis
// values: change them to match a rig.
struct XyTableRigModel {
  static constexpr int kDof = 4, kInputs = 2, kOutputs = 4;
  static constexpr bool kDiagonalMass = true;
  static const char* Name() { return "xy_table_rig"; }
  static std::string Describe() {
    return "Actual XY-table rig: per axis motor carriage + slide coupled by a belt spring "
           "(k, c), backlash in x, friction on the slides; inputs Fx, Fy [N] on the motor side.";
  }
  static std::array<CoordinateInfo, 4> Coordinates() {
    return {{{"xm", "m", "N", "m/s"},
             {"xs", "m", "N", "m/s"},
             {"ym", "m", "N", "m/s"},
             {"ys", "m", "N", "m/s"}}};
  }
  static std::array<InputInfo, 2> Inputs() { return {{{"Fx", "N", 0}, {"Fy", "N", 2}}}; }
  static std::array<OutputInfo, 4> Outputs() {
    return {{{"x_motor", "m", 0}, {"x_slide", "m", 0}, {"y_motor", "m", 1}, {"y_slide", "m", 1}}};
  }
  static ParameterList Parameters() {
    using model_detail::Param;
    return {Param("m_mx", "kg", 25.0, "x motor-side (reflected rotor + carriage) mass"),
            Param("m_sx", "kg", 21.5, "x slide mass"),
            Param("m_my", "kg", 2.3, "y motor-side mass"),
            Param("m_sy", "kg", 2.0, "y slide mass"),
            Param("k_x", "N/m", 2e5, "x belt stiffness"),
            Param("c_x", "N s/m", 300.0, "x belt damping"),
            Param("k_y", "N/m", 5e4, "y belt stiffness"),
            Param("c_y", "N s/m", 60.0, "y belt damping"),
            Param("backlash_x", "m", 0.0, "x backlash, total dead-zone width")};
  }
  static PlantOptions DefaultOptions() {
    using model_detail::Coulomb;
    PlantOptions o;
    o.friction = {FrictionSpec{}, Coulomb(50.0, {"P3"}), FrictionSpec{}, Coulomb(15.0, {"P4"})};
    o.actuators = {ActuatorSpec{}, ActuatorSpec{}};
    return o;
  }
  template <typename T>
  static T DeadZone(const T& d, const T& half_gap) {
    if (d > half_gap) return d - half_gap;
    if (d < -half_gap) return d + half_gap;
    return T(0);
  }
  template <typename T>
  static void Dynamics(const T* q, const T* qd, const T* p, Eigen::Matrix<T, 4, 4>* M,
                       Eigen::Matrix<T, 4, 1>* h) {
    M->setZero();
    (*M)(0, 0) = p[0];
    (*M)(1, 1) = p[1];
    (*M)(2, 2) = p[2];
    (*M)(3, 3) = p[3];
    const T dx = DeadZone(T(q[0] - q[1]), T(p[8] / 2.0));
    // Belt force on the motor side (the slide gets the opposite); damping acts only in contact.
    const bool contact = dx != T(0) || p[8] == T(0);
    const T fx = p[4] * dx + (contact ? T(p[5] * (qd[0] - qd[1])) : T(0));
    const T fy = p[6] * (q[2] - q[3]) + p[7] * (qd[2] - qd[3]);
    (*h)[0] = fx;
    (*h)[1] = -fx;
    (*h)[2] = fy;
    (*h)[3] = -fy;
  }
  template <typename T>
  static void EvalOutputs(const T* q, const T*, const T*, T* y) {
    for (int i = 0; i < 4; ++i) y[i] = q[i];
  }
  // The encoders are on the motors.
  template <typename T>
  static void Feedback(const T* q, const T* qd, const FeedbackOptions&, T* qc, T* qcd) {
    qc[0] = q[0];
    qcd[0] = qd[0];
    qc[1] = q[2];
    qcd[1] = qd[2];
  }
  static double TaskScale(int) { return 1.0; }
  static void RestPositions(const double* task_q0, double* q0) {
    q0[0] = q0[1] = task_q0[0];
    q0[2] = q0[3] = task_q0[1];
  }
};

// EMPS positioning axis (shared/data/emps/README.md): M q'' = tau - Fv q' - Fc sign(q') - offset,
// tau = gtau * vir [N]. Friction default Coulomb + viscous (asymmetric: kind `asymmetric`).
// Nominal values are the benchmark's published IDIM-LS order of magnitude.
struct EmpsModel {
  static constexpr int kDof = 1, kInputs = 1, kOutputs = 1;
  static constexpr bool kDiagonalMass = true;
  static const char* Name() { return "emps"; }
  static std::string Describe() {
    return "EMPS axis: M q'' = tau - Fv q' - Fc sign(q') - offset; q [m], tau [N] (= gtau vir); "
           "friction symmetric (Fc, Fv) or asymmetric (Fcp, Fvp, Fcn, Fvn).";
  }
  static std::array<CoordinateInfo, 1> Coordinates() { return {{{"q", "m", "N", "m/s"}}}; }
  static std::array<InputInfo, 1> Inputs() { return {{{"tau", "N", 0}}}; }
  static std::array<OutputInfo, 1> Outputs() { return {{{"q", "m", 0}}}; }
  static ParameterList Parameters() {
    using model_detail::Param;
    return {Param("M", "kg", 95.1, "moving mass referred to the load"),
            Param("offset", "N", -3.17, "force measurement offset", -model_detail::kInf)};
  }
  static PlantOptions DefaultOptions() {
    PlantOptions o;
    FrictionSpec fr;
    fr.kind = FrictionKind::kCoulombViscous;
    fr.Fc = 20.3;
    fr.Fv = 204.6;
    fr.names = {"Fc", "Fv"};
    o.friction = {fr};
    o.actuators = {ActuatorSpec{}};
    return o;
  }
  template <typename T>
  static void Dynamics(const T*, const T*, const T* p, Eigen::Matrix<T, 1, 1>* M,
                       Eigen::Matrix<T, 1, 1>* h) {
    (*M)(0, 0) = p[0];
    (*h)[0] = p[1];
  }
  template <typename T>
  static void EvalOutputs(const T* q, const T*, const T*, T* y) {
    y[0] = q[0];
  }
  template <typename T>
  static void Feedback(const T* q, const T* qd, const FeedbackOptions&, T* qc, T* qcd) {
    qc[0] = q[0];
    qcd[0] = qd[0];
  }
  static double TaskScale(int) { return 1.0; }
  static void RestPositions(const double* task_q0, double* q0) { q0[0] = task_q0[0]; }
};

// Cart + two pendulums (rfpt.md §5.3, A.5.4): pendulum angles q1, q2 [rad] from the horizontal,
// hinged on a cart at q3 [m]; bob i at (q3 + L_i cos q_i, L_i sin q_i), gravity along -y. Fully
// actuated (Q1, Q2 [N m], Q3 [N]); per-axis LuGre friction (rfpt.md §5.5 table) by default.
struct CartTwoPendulumsModel {
  static constexpr int kDof = 3, kInputs = 3, kOutputs = 3;
  static constexpr bool kDiagonalMass = false;
  static const char* Name() { return "cart_two_pendulums"; }
  static std::string Describe() {
    return "Cart + two pendulums (rfpt.md 5.3): q1, q2 [rad] from the horizontal, cart q3 [m]; "
           "inputs Q1, Q2 [N m], Q3 [N]; LuGre friction per axis (rfpt.md 5.5).";
  }
  static std::array<CoordinateInfo, 3> Coordinates() {
    return {
        {{"q1", "rad", "N m", "rad/s"}, {"q2", "rad", "N m", "rad/s"}, {"q3", "m", "N", "m/s"}}};
  }
  static std::array<InputInfo, 3> Inputs() {
    return {{{"Q1", "N m", 0}, {"Q2", "N m", 1}, {"Q3", "N", 2}}};
  }
  static std::array<OutputInfo, 3> Outputs() {
    return {{{"q1", "rad", 0}, {"q2", "rad", 1}, {"q3", "m", 2}}};
  }
  static ParameterList Parameters() {
    using model_detail::Param;
    return {Param("m1", "kg", 8.0, "bob 1 mass"),       Param("m2", "kg", 8.0, "bob 2 mass"),
            Param("Mc", "kg", 20.0, "cart mass"),       Param("L1", "m", 2.0, "pendulum 1 length"),
            Param("L2", "m", 2.0, "pendulum 2 length"), Param("g", "m/s^2", 9.81, "gravity")};
  }
  static PlantOptions DefaultOptions() { return model_detail::LuGreThreeAxes(); }
  template <typename T>
  static void Dynamics(const T* q, const T* qd, const T* p, Eigen::Matrix<T, 3, 3>* M,
                       Eigen::Matrix<T, 3, 1>* h) {
    using std::cos;
    using std::sin;
    const T &m1 = p[0], &m2 = p[1], &Mc = p[2], &L1 = p[3], &L2 = p[4], &g = p[5];
    const T s1 = sin(q[0]), c1 = cos(q[0]), s2 = sin(q[1]), c2 = cos(q[1]);
    *M << m1 * L1 * L1, T(0), -m1 * L1 * s1,  //
        T(0), m2 * L2 * L2, -m2 * L2 * s2,    //
        -m1 * L1 * s1, -m2 * L2 * s2, Mc + m1 + m2;
    (*h)[0] = m1 * g * L1 * c1;
    (*h)[1] = m2 * g * L2 * c2;
    (*h)[2] = -m1 * L1 * c1 * qd[0] * qd[0] - m2 * L2 * c2 * qd[1] * qd[1];
  }
  template <typename T>
  static void EvalOutputs(const T* q, const T*, const T*, T* y) {
    for (int i = 0; i < 3; ++i) y[i] = q[i];
  }
  template <typename T>
  static void Feedback(const T* q, const T* qd, const FeedbackOptions&, T* qc, T* qcd) {
    for (int i = 0; i < 3; ++i) {
      qc[i] = q[i];
      qcd[i] = qd[i];
    }
  }
  static double TaskScale(int) { return 1.0; }
  static void RestPositions(const double* task_q0, double* q0) {
    for (int i = 0; i < 3; ++i) q0[i] = task_q0[i];
  }
};

// The underactuated cart + two pendulums (rfpt.md §5.3(a), A.6.4): the same mechanism with
// Q3 = 0; the cart moves only through the reactions of the pendulums. Input Q3 stays in the list
// (the trajectory and the controller keep three axes) but acts on nothing (B(q) column 3 = 0).
// Without friction by default (§5.3(a) names none).
struct CartTwoPendulumsUnderactuatedModel : CartTwoPendulumsModel {
  static constexpr bool kInputMap = true;
  static const char* Name() { return "cart_two_pendulums_underactuated"; }
  static std::string Describe() {
    return "Cart + two pendulums, underactuated (rfpt.md 5.3(a)): q1, q2 [rad] from the "
           "horizontal, cart q3 [m]; inputs Q1, Q2 [N m]; Q3 [N] acts on nothing (Q3 = 0).";
  }
  static PlantOptions DefaultOptions() {
    PlantOptions o;
    o.friction.assign(3, FrictionSpec{});
    o.actuators.assign(3, ActuatorSpec{});
    return o;
  }
  template <typename T>
  static void InputMap(const T*, const T*, Eigen::Matrix<T, 3, 3>* B) {
    B->setZero();
    (*B)(0, 0) = T(1);
    (*B)(1, 1) = T(1);
  }
};

// Cart-beam-hamper (rfpt.md §5.2, A.6.3, A.7.1; the spec's placeholder model [A]): a cart at q3
// [m] carries a uniform beam (m_b, L_b) hinged on it and rotating in the vertical plane, q1 [rad]
// from the horizontal; a hamper (point mass m_h) hangs on a massless link L_h from the beam tip,
// q2 [rad] relative to the beam. Beam tip at (q3 + L_b c1, L_b s1), hamper at the tip plus
// L_h (c12, s12); gravity along -y. Lagrange's equations, with a = (m_b / 2 + m_h) L_b:
//   M11 = m_b L_b^2 / 3 + m_h (L_b^2 + 2 L_b L_h c2 + L_h^2),  M12 = m_h L_h (L_b c2 + L_h),
//   M22 = m_h L_h^2,  M13 = -a s1 - m_h L_h s12,  M23 = -m_h L_h s12,  M33 = m_c + m_b + m_h,
//   h1 = -m_h L_b L_h s2 (2 q1' q2' + q2'^2) + g (a c1 + m_h L_h c12),
//   h2 = m_h L_h (L_b s2 q1'^2 + g c12),
//   h3 = -a c1 q1'^2 - m_h L_h c12 (q1' + q2')^2.
// Fully actuated (Q1, Q2 [N m], Q3 [N]); per-axis LuGre friction (rfpt.md §5.5) by default. The
// parameter values are placeholders [A] (the source's model is not available): m_c = 30 kg,
// m_b = 10 kg, L_b = 2 m, m_h = 20 kg, L_h = 1 m, g = 9.81 m/s^2.
struct CartBeamHamperModel {
  static constexpr int kDof = 3, kInputs = 3, kOutputs = 3;
  static constexpr bool kDiagonalMass = false;
  static const char* Name() { return "cart_beam_hamper"; }
  static std::string Describe() {
    return "Cart-beam-hamper (rfpt.md 5.2, placeholder model): beam q1 [rad] from the horizontal, "
           "hamper link q2 [rad] relative to the beam, cart q3 [m]; inputs Q1, Q2 [N m], Q3 [N]; "
           "LuGre friction per axis (rfpt.md 5.5).";
  }
  static std::array<CoordinateInfo, 3> Coordinates() {
    return CartTwoPendulumsModel::Coordinates();
  }
  static std::array<InputInfo, 3> Inputs() { return CartTwoPendulumsModel::Inputs(); }
  static std::array<OutputInfo, 3> Outputs() { return CartTwoPendulumsModel::Outputs(); }
  static ParameterList Parameters() {
    using model_detail::Param;
    return {Param("m_c", "kg", 30.0, "cart mass (placeholder)"),
            Param("m_b", "kg", 10.0, "beam mass, uniform rod (placeholder)"),
            Param("L_b", "m", 2.0, "beam length (placeholder)"),
            Param("m_h", "kg", 20.0, "hamper point mass (placeholder)"),
            Param("L_h", "m", 1.0, "hamper link length (placeholder)"),
            Param("g", "m/s^2", 9.81, "gravity")};
  }
  static PlantOptions DefaultOptions() { return model_detail::LuGreThreeAxes(); }
  template <typename T>
  static void Dynamics(const T* q, const T* qd, const T* p, Eigen::Matrix<T, 3, 3>* M,
                       Eigen::Matrix<T, 3, 1>* h) {
    using std::cos;
    using std::sin;
    const T &mc = p[0], &mb = p[1], &Lb = p[2], &mh = p[3], &Lh = p[4], &g = p[5];
    const T s1 = sin(q[0]), c1 = cos(q[0]), s2 = sin(q[1]), c2 = cos(q[1]);
    const T s12 = sin(q[0] + q[1]), c12 = cos(q[0] + q[1]);
    const T a = (T(0.5) * mb + mh) * Lb, mhLh = mh * Lh, w = qd[0] + qd[1];
    const T M12 = mhLh * (Lb * c2 + Lh), M13 = -a * s1 - mhLh * s12, M23 = -mhLh * s12;
    *M << mb * Lb * Lb / T(3) + mh * (Lb * Lb + T(2) * Lb * Lh * c2 + Lh * Lh), M12, M13,  //
        M12, mhLh * Lh, M23,                                                               //
        M13, M23, mc + mb + mh;
    (*h)[0] = -mhLh * Lb * s2 * (T(2) * qd[0] * qd[1] + qd[1] * qd[1]) + g * (a * c1 + mhLh * c12);
    (*h)[1] = mhLh * (Lb * s2 * qd[0] * qd[0] + g * c12);
    (*h)[2] = -a * c1 * qd[0] * qd[0] - mhLh * c12 * w * w;
  }
  template <typename T>
  static void EvalOutputs(const T* q, const T* qd, const T* p, T* y) {
    CartTwoPendulumsModel::EvalOutputs(q, qd, p, y);
  }
  template <typename T>
  static void Feedback(const T* q, const T* qd, const FeedbackOptions& o, T* qc, T* qcd) {
    CartTwoPendulumsModel::Feedback(q, qd, o, qc, qcd);
  }
  static double TaskScale(int) { return 1.0; }
  static void RestPositions(const double* task_q0, double* q0) {
    CartTwoPendulumsModel::RestPositions(task_q0, q0);
  }
};

// Omni-wheel AGV with an unmodelled spring-coupled burden (rfpt.md §5.1, A.6.2): a triangular
// cart (side 2 m, circumradius R) on three omnidirectional wheels A, B, C at the vertices, each
// driven along f_i (perpendicular to the centre-vertex direction e_i), theta_i = q3 + phi_i,
// phi = (0, 2 pi/3, 4 pi/3). Coordinates: the geometric centre G = (x, y) [m], the yaw q3 [rad] and
// the burden position (xb, yb) [m]; the actual mass centre S = G + Rot(q3) c (body-frame offset
// c). With the kinetic energy m |S'|^2 / 2 + Theta_S q3'^2 / 2:
//   m G'' + m J Rot(q3) c q3'' - m q3'^2 Rot(q3) c = sum_i F_i f_i + F_sp
//   m (J Rot(q3) c)^T G'' + (Theta_S + m |c|^2) q3'' = R sum_i F_i + (R e_C x F_sp)_z
//   m_b p'' = -F_sp - mu p',   F_sp = k (l - L0) u,  l = |p - r_C|, u = (p - r_C) / l,
// J the 90 degree rotation, r_C = G + R e_C. The controlled coordinates are (x, y, q3) of G,
// which is the model's mass centre when the model is symmetric (the default controller model).
struct AgvOmniModel {
  static constexpr int kDof = 5, kInputs = 3, kOutputs = 3;
  static constexpr bool kDiagonalMass = false;
  static constexpr bool kInputMap = true;
  static constexpr int kCoupledDof = 3;  // M = blockdiag(cart (x, y, q3), burden m_b I)
  static const char* Name() { return "agv_omni"; }
  static std::string Describe() {
    return "Omni-wheel AGV (rfpt.md 5.1): centre x, y [m], yaw q3 [rad], unmodelled burden xb, yb "
           "[m] on a spring to wheel C; inputs F_A, F_B, F_C [N] along the wheels' drive "
           "directions.";
  }
  static constexpr double kCircumradius = 1.1547005383792515;  // 2 / sqrt(3) [m]
  // cos and sin of the wheel offsets phi = 2 pi / 3, 4 pi / 3.
  static constexpr double kCos2Pi3 = -0.5, kSin2Pi3 = 0.8660254037844386;
  static constexpr double kCos4Pi3 = -0.5, kSin4Pi3 = -0.8660254037844386;
  static std::array<CoordinateInfo, 5> Coordinates() {
    return {{{"x", "m", "N", "m/s"},
             {"y", "m", "N", "m/s"},
             {"q3", "rad", "N m", "rad/s"},
             {"xb", "m", "N", "m/s"},
             {"yb", "m", "N", "m/s"}}};
  }
  // dof: the coordinate whose units the input shares; InputMap gives the generalised force.
  static std::array<InputInfo, 3> Inputs() {
    return {{{"F_A", "N", 0}, {"F_B", "N", 0}, {"F_C", "N", 0}}};
  }
  static std::array<OutputInfo, 3> Outputs() {
    return {{{"x", "m", 0}, {"y", "m", 1}, {"q3", "rad", 2}}};
  }
  static ParameterList Parameters() {
    using model_detail::Param;
    return {Param("m", "kg", 150.0, "cart mass (3 wheels of 30 kg + 60 kg centre mass)"),
            Param("Theta_S", "kg m^2", 120.9, "yaw inertia about the mass centre S"),
            Param("R", "m", kCircumradius, "circumradius (centre to wheel)"),
            Param("cx", "m", 0.06, "mass-centre offset along body x", -model_detail::kInf),
            Param("cy", "m", 0.02, "mass-centre offset along body y", -model_detail::kInf),
            Param("mb", "kg", 13.5, "burden mass (0.45 of a wheel mass)"),
            Param("kb", "N/m", 1000.0, "burden spring stiffness"),
            Param("L0", "m", 1.0, "burden spring rest length"),
            Param("mub", "N s/m", 5.0, "burden viscous friction on the plane")};
  }
  static PlantOptions DefaultOptions() {
    PlantOptions o;
    o.friction.assign(5, FrictionSpec{});
    o.actuators.assign(3, ActuatorSpec{});
    return o;
  }
  template <typename T>
  static void Dynamics(const T* q, const T* qd, const T* p, Eigen::Matrix<T, 5, 5>* M,
                       Eigen::Matrix<T, 5, 1>* h) {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const T &m = p[0], &Th = p[1], &R = p[2], &cx = p[3], &cy = p[4], &mb = p[5], &k = p[6],
            &L0 = p[7], &mu = p[8];
    const T c3 = cos(q[2]), s3 = sin(q[2]);
    const T rcx = c3 * cx - s3 * cy, rcy = s3 * cx + c3 * cy;  // Rot(q3) c
    const T jx = -rcy, jy = rcx;                               // J Rot(q3) c
    M->setZero();
    (*M)(0, 0) = m;
    (*M)(1, 1) = m;
    (*M)(0, 2) = (*M)(2, 0) = m * jx;
    (*M)(1, 2) = (*M)(2, 1) = m * jy;
    (*M)(2, 2) = Th + m * (cx * cx + cy * cy);
    (*M)(3, 3) = mb;
    (*M)(4, 4) = mb;
    // The spring from wheel C (theta_C = q3 + 4 pi / 3) to the burden; e_C = Rot(4 pi / 3) e(q3).
    const T ecx = kCos4Pi3 * c3 - kSin4Pi3 * s3, ecy = kSin4Pi3 * c3 + kCos4Pi3 * s3;
    const T dx = q[3] - (q[0] + R * ecx), dy = q[4] - (q[1] + R * ecy);
    const T l = sqrt(dx * dx + dy * dy);
    const T fs = k * (l - L0) / l;  // F_sp = fs (dx, dy), on the cart at r_C
    const T Fx = fs * dx, Fy = fs * dy;
    const T w2 = qd[2] * qd[2];
    (*h)[0] = -m * w2 * rcx - Fx;
    (*h)[1] = -m * w2 * rcy - Fy;
    (*h)[2] = -R * (ecx * Fy - ecy * Fx);
    (*h)[3] = Fx + mu * qd[3];
    (*h)[4] = Fy + mu * qd[4];
  }
  template <typename T>
  static void InputMap(const T* q, const T* p, Eigen::Matrix<T, 5, 3>* B) {
    using std::cos;
    using std::sin;
    B->setZero();
    // theta_i = q3 + phi_i: one sin/cos of q3, the fixed offsets by rotation.
    const T c3 = cos(q[2]), s3 = sin(q[2]);
    const double cphi[3] = {1.0, kCos2Pi3, kCos4Pi3}, sphi[3] = {0.0, kSin2Pi3, kSin4Pi3};
    for (int i = 0; i < 3; ++i) {
      const T c = cphi[i] * c3 - sphi[i] * s3, sn = sphi[i] * c3 + cphi[i] * s3;
      (*B)(0, i) = -sn;
      (*B)(1, i) = c;
      (*B)(2, i) = p[2];
    }
  }
  template <typename T>
  static void EvalOutputs(const T* q, const T*, const T*, T* y) {
    for (int i = 0; i < 3; ++i) y[i] = q[i];
  }
  template <typename T>
  static void Feedback(const T* q, const T* qd, const FeedbackOptions&, T* qc, T* qcd) {
    for (int i = 0; i < 3; ++i) {
      qc[i] = q[i];
      qcd[i] = qd[i];
    }
  }
  static double TaskScale(int) { return 1.0; }
  // At rest at (x, y, q3); the burden unstretched radially outside wheel C (nominal R and L0).
  static void RestPositions(const double* task_q0, double* q0) {
    for (int i = 0; i < 3; ++i) q0[i] = task_q0[i];
    const double thC = task_q0[2] + 4.0 * M_PI / 3.0, reach = kCircumradius + 1.0;
    q0[3] = task_q0[0] + reach * std::cos(thC);
    q0[4] = task_q0[1] + reach * std::sin(thC);
  }
};

// Pendulum with a sliding mass (rfpt.md §5.4, A.7.2): the rod angle q1 [rad] from the downward
// vertical, driven by Q1 [N m]; a point mass m_s slides along the rod at r [m] from the pivot
// against a spring (rest length L0) and viscous friction b. The slider is hidden: uncontrolled,
// unmeasured by the controller (output q1 only). With the rigid part's inertia I_p + m_p L_p^2:
//   Q1 = (I_p + m_p L_p^2 + m_s r^2) q1'' + 2 m_s r r' q1' + (m_p L_p + m_s r) g sin q1
//   0  = m_s r'' - m_s r q1'^2 - m_s g cos q1 + k (r - L0) + b r'
// The parameter values are the spec's placeholders [A].
struct PendulumSlidingMassModel {
  static constexpr int kDof = 2, kInputs = 1, kOutputs = 1;
  static constexpr bool kDiagonalMass = true;
  static constexpr double kMs = 5.0, kK = 500.0, kL0 = 0.5, kG = 9.81;  // nominal m_s, k, L0, g
  static const char* Name() { return "pendulum_sliding_mass"; }
  static std::string Describe() {
    return "Pendulum with a sliding mass (rfpt.md 5.4): q1 [rad] from the downward vertical, "
           "input Q1 [N m]; hidden slider r [m] on a spring (rest L0) with viscous b; output q1.";
  }
  static std::array<CoordinateInfo, 2> Coordinates() {
    return {{{"q1", "rad", "N m", "rad/s"}, {"r", "m", "N", "m/s"}}};
  }
  static std::array<InputInfo, 1> Inputs() { return {{{"Q1", "N m", 0}}}; }
  static std::array<OutputInfo, 1> Outputs() { return {{{"q1", "rad", 0}}}; }
  static ParameterList Parameters() {
    using model_detail::Param;
    return {Param("I_p", "kg m^2", 2.0, "rigid part's inertia about its mass centre"),
            Param("m_p", "kg", 10.0, "rigid part's mass"),
            Param("L_p", "m", 1.0, "pivot to the rigid part's mass centre", -model_detail::kInf),
            Param("m_s", "kg", kMs, "sliding mass"),
            Param("k", "N/m", kK, "slider spring stiffness"),
            Param("L0", "m", kL0, "slider spring rest length", -model_detail::kInf),
            Param("b", "N s/m", 5.0, "slider viscous friction"),
            Param("g", "m/s^2", kG, "gravity")};
  }
  static PlantOptions DefaultOptions() {
    PlantOptions o;
    o.friction.assign(2, FrictionSpec{});
    o.actuators.assign(1, ActuatorSpec{});
    return o;
  }
  template <typename T>
  static void Dynamics(const T* q, const T* qd, const T* p, Eigen::Matrix<T, 2, 2>* M,
                       Eigen::Matrix<T, 2, 1>* h) {
    using std::cos;
    using std::sin;
    const T &Ip = p[0], &mp = p[1], &Lp = p[2], &ms = p[3], &k = p[4], &L0 = p[5], &b = p[6],
            &g = p[7];
    const T& r = q[1];
    (*M)(0, 0) = Ip + mp * Lp * Lp + ms * r * r;
    (*M)(0, 1) = T(0);
    (*M)(1, 0) = T(0);
    (*M)(1, 1) = ms;
    (*h)[0] = T(2) * ms * r * qd[1] * qd[0] + (mp * Lp + ms * r) * g * sin(q[0]);
    (*h)[1] = -ms * r * qd[0] * qd[0] - ms * g * cos(q[0]) + k * (r - L0) + b * qd[1];
  }
  template <typename T>
  static void EvalOutputs(const T* q, const T*, const T*, T* y) {
    y[0] = q[0];
  }
  template <typename T>
  static void Feedback(const T* q, const T* qd, const FeedbackOptions&, T* qc, T* qcd) {
    qc[0] = q[0];
    qcd[0] = qd[0];
  }
  static double TaskScale(int) { return 1.0; }
  // q1 from the trajectory; the slider at its static equilibrium r = L0 + m_s g cos q1 / k for the
  // nominal m_s, k, L0, g (other values start it off equilibrium; plant.initial_state overrides).
  static void RestPositions(const double* task_q0, double* q0) {
    q0[0] = task_q0[0];
    q0[1] = kL0 + kMs * kG * std::cos(task_q0[0]) / kK;
  }
};

}  // namespace adaptune
