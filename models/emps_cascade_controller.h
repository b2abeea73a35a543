// The EMPS axis's discrete cascaded P (position) / P (velocity) controller
// (../shared/data/emps/README.md), templated on the scalar so that automatic derivatives pass
// through a closed-loop simulation of the logged run:
//     qf(k) = (qm(k) + qm(k-1)) / 2,   dq_hat(k) = (qf(k) - qf(k-1)) / dt,
//     v(k) = sat_{±v_max}(kp kv (qr(k) - qm(k)) - kv dq_hat(k)),   tau(k) = gtau v(k).
#pragma once

#include <cmath>
#include <sstream>
#include <string>

namespace adaptune {

// Gains, saturation and period of the EMPS cascade controller. Defaults: the benchmark's values.
struct EmpsCascadeOptions {
  double kp = 160.18;               // position-loop gain [1/s], > 0
  double kv = 243.45;               // velocity-loop gain [V/(m/s)], > 0
  double gtau = 35.15065188248547;  // drive gain [N/V], > 0
  double saturation_V = 10.0;       // |v| <= saturation_V [V]; 0 = no saturation
  double sample_period_s = 1e-3;    // controller period dt [s], > 0

  // True if every field is in its domain; otherwise false with e.g.
  // "cascade.kp = -1; expected > 0" in *why (if non-null).
  bool IsValid(std::string* why) const {
    auto fail = [&](const char* field, double value, const char* rule) {
      if (why) {
        std::ostringstream os;
        os << "cascade." << field << " = " << value << "; expected " << rule;
        *why = os.str();
      }
      return false;
    };
    if (!(kp > 0) || !std::isfinite(kp)) return fail("kp", kp, "> 0 and finite");
    if (!(kv > 0) || !std::isfinite(kv)) return fail("kv", kv, "> 0 and finite");
    if (!(gtau > 0) || !std::isfinite(gtau)) return fail("gtau", gtau, "> 0 and finite");
    if (!(saturation_V >= 0) || !std::isfinite(saturation_V))
      return fail("saturation_V", saturation_V, ">= 0 and finite (0 = none)");
    if (!(sample_period_s > 0) || !std::isfinite(sample_period_s))
      return fail("sample_period_s", sample_period_s, "> 0 and finite");
    return true;
  }
};

// One instance per simulated run: holds the two previous position samples of the half-sum
// filtered difference. T: double, ceres::Jet, ...
template <typename T>
class EmpsCascadeController {
 public:
  // q0: the position before the first sample [m] (qm(-1) = qm(-2) = q0, so dq_hat(0) = 0 when
  // the first sample equals q0).
  EmpsCascadeController(const EmpsCascadeOptions& options, const T& q0)
      : o_(options), q1_(q0), q2_(q0) {}

  // The drive force tau(k) [N] for the reference qr(k) [m] and the measured position qm(k) [m];
  // advances the filter. dq_hat(k) = (qm(k) - qm(k-2)) / (2 dt) is the half-sum filter's
  // difference written out.
  T Update(const T& qr, const T& qm) {
    const T dq_hat = (qm - q2_) / (2.0 * o_.sample_period_s);
    T v = o_.kp * o_.kv * (qr - qm) - o_.kv * dq_hat;
    if (o_.saturation_V > 0) {
      if (v > T(o_.saturation_V)) v = T(o_.saturation_V);
      if (v < T(-o_.saturation_V)) v = T(-o_.saturation_V);
    }
    q2_ = q1_;
    q1_ = qm;
    v_ = v;
    return o_.gtau * v;
  }

  // The controller output v(k) of the last Update [V].
  const T& Voltage() const { return v_; }

 private:
  EmpsCascadeOptions o_;
  T q1_, q2_;  // qm(k-1), qm(k-2) [m]
  T v_ = T(0);
};

}  // namespace adaptune
