// Friction models per degree of freedom, templated on the scalar: Coulomb + viscous, asymmetric
// Coulomb + viscous, Stribeck, LuGre (with its bristle state, rfpt.md §5.5, both exponent forms)
// and a position-harmonic ripple on top of any of them (bad bearings, slotine-li.md §3).
//
// Sign convention: the returned force F opposes motion; the plant applies Q_net = Q - F.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/parameters.h"
#include "models/scalar.h"

namespace adaptune {

enum class FrictionKind {
  kNone,            // no friction, no parameters
  kCoulomb,         // F = Fc sign(v);                                 params [Fc]
  kCoulombViscous,  // F = Fc sign(v) + Fv v;                        params [Fc, Fv]
  kAsymmetric,      // F = Fc+ sign(v) + Fv+ v for v > 0, Fc- sign(v) + Fv- v for v < 0
                    //                                                  params [Fcp, Fvp, Fcn, Fvn]
  kStribeck,        // F = (Fc + Fs g(v)) sign(v) + Fv v;               params [Fc, Fs, vs, Fv]
  kLuGre,           // dz/dt = v - sigma0 |v| z / (Fc + Fs g(v)), F = sigma0 z + sigma1 dz/dt + Fv v
                    //                                   params [sigma0, sigma1, Fv, Fc, Fs, vs]
};

// Stribeck curve g(v): rfpt.md §5.5 reads exp(-|v|/vs) (default); the classical Canudas de Wit
// form is exp(-(v/vs)^2).
enum class StribeckShape { kExponential, kGaussian };

// Structure and nominal values of one DOF's friction. Units: force unit of the DOF (N or N m) and
// velocity unit of the DOF (m/s or rad/s); the names below say N and m/s for brevity.
struct FrictionSpec {
  FrictionKind kind = FrictionKind::kNone;
  StribeckShape shape = StribeckShape::kExponential;
  // > 0: replace sign(v) by tanh(v / width) [m/s] (differentiable, for fitting); 0: exact sign.
  double smooth_sign_width = 0.0;
  double Fc = 0.0;      // Coulomb level [N] (positive direction for kAsymmetric)
  double Fv = 0.0;      // viscous coefficient [N s/m] (LuGre: mu)
  double Fc_neg = 0.0;  // kAsymmetric: Coulomb level for v < 0 [N]
  double Fv_neg = 0.0;  // kAsymmetric: viscous coefficient for v < 0 [N s/m]
  double Fs = 0.0;      // Stribeck/LuGre: static excess over Fc [N]
  double vs = 0.1;      // Stribeck velocity [m/s], > 0
  double sigma0 = 0.0;  // LuGre bristle stiffness [N/m], > 0 for kLuGre
  double sigma1 = 0.0;  // LuGre bristle damping [N s/m]
  // Position-harmonic ripple, added to any kind: Fh (1 + cos(2 pi q / period + phase)) / 2 sign(v),
  // i.e. a Coulomb level that varies between 0 and Fh once per `harmonic_period` of travel.
  bool harmonic = false;
  double Fh = 0.0;               // ripple amplitude [N] (a parameter when harmonic)
  double harmonic_period = 1.0;  // travel per ripple period [m or rad], > 0
  double harmonic_phase = 0.0;   // [rad]
  // Constant offset added to any kind: F += Fo (a parameter when offset; the serial chains'
  // tau_f = fv qd + fc sign(qd) + fo, ../shared/spec/serial-robots.md).
  bool offset = false;
  double Fo = 0.0;  // [N]
  // true: no lower bound on the levels and coefficients (identified values of an arm, e.g. a
  // slightly negative viscous coefficient, taken as they are); false: levels >= 0.
  bool signed_coefficients = false;
  // Optional names overriding the generated parameter names (same order as the parameter block).
  std::vector<std::string> names;

  bool HasState() const { return kind == FrictionKind::kLuGre; }
  int NumParams() const;
  // Parameter block (names suffixed with `_<dof>` unless `names` overrides), nominal from fields.
  ParameterList Parameters(const std::string& dof, const std::string& force_unit,
                           const std::string& velocity_unit) const;
  // Throws std::invalid_argument naming `field_prefix` (e.g. "plant.friction.r") on a bad value.
  void Validate(const std::string& field_prefix) const;
};

const char* FrictionKindName(FrictionKind kind);
// Parses "none", "coulomb_viscous", "asymmetric", "stribeck", "lugre"; throws naming `field`.
FrictionKind ParseFrictionKind(const std::string& text, const std::string& field);

namespace friction_detail {
template <typename T>
T StribeckLevel(const T& v, const T& Fc, const T& Fs, const T& vs, StribeckShape shape) {
  using std::exp;
  const T av = Abs(v);
  if (shape == StribeckShape::kGaussian) return Fc + Fs * exp(-(v / vs) * (v / vs));
  return Fc + Fs * exp(-av / vs);
}
}  // namespace friction_detail

// Friction force [N] for velocity v, position q, LuGre state z (ignored unless kLuGre), with the
// parameter block p (NumParams() entries). Writes dz/dt to *zdot when the kind has a state.
template <typename T>
__attribute__((always_inline)) inline T FrictionForce(const FrictionSpec& spec, const T& q,
                                                      const T& v, const T& z, const T* p, T* zdot) {
  using std::cos;
  const double w = spec.smooth_sign_width;
  T force(0);
  int k = 0;
  switch (spec.kind) {
    case FrictionKind::kNone:
      break;
    case FrictionKind::kCoulomb:
      force = p[0] * SmoothSign(v, w);
      k = 1;
      break;
    case FrictionKind::kCoulombViscous:
      force = p[0] * SmoothSign(v, w) + p[1] * v;
      k = 2;
      break;
    case FrictionKind::kAsymmetric: {
      const T sg = SmoothSign(v, w);
      const T pos = (T(1) + sg) / T(2);  // 1 for v > 0 (exact sign), 0 for v < 0
      const T neg = (T(1) - sg) / T(2);
      force = pos * (p[0] * sg + p[1] * v) + neg * (p[2] * sg + p[3] * v);
      k = 4;
      break;
    }
    case FrictionKind::kStribeck:
      force = friction_detail::StribeckLevel(v, p[0], p[1], p[2], spec.shape) * SmoothSign(v, w) +
              p[3] * v;
      k = 4;
      break;
    case FrictionKind::kLuGre: {
      const T& sigma0 = p[0];
      const T& sigma1 = p[1];
      const T& mu = p[2];
      const T g = friction_detail::StribeckLevel(v, p[3], p[4], p[5], spec.shape);
      const T dz = v - sigma0 * Abs(v) * z / g;
      if (zdot) *zdot = dz;
      force = sigma0 * z + sigma1 * dz + mu * v;
      k = 6;
      break;
    }
  }
  if (spec.harmonic) {
    const T level =
        p[k] * (T(1) + cos(T(2.0 * M_PI / spec.harmonic_period) * q + T(spec.harmonic_phase))) /
        T(2);
    force += level * SmoothSign(v, w);
    ++k;
  }
  if (spec.offset) force += p[k];
  return force;
}

}  // namespace adaptune
