#include "models/friction.h"

#include <sstream>

namespace adaptune {

int FrictionSpec::NumParams() const {
  int n = 0;
  switch (kind) {
    case FrictionKind::kNone:
      n = 0;
      break;
    case FrictionKind::kCoulomb:
      n = 1;
      break;
    case FrictionKind::kCoulombViscous:
      n = 2;
      break;
    case FrictionKind::kAsymmetric:
      n = 4;
      break;
    case FrictionKind::kStribeck:
      n = 4;
      break;
    case FrictionKind::kLuGre:
      n = 6;
      break;
  }
  return n + (harmonic ? 1 : 0) + (offset ? 1 : 0);
}

ParameterList FrictionSpec::Parameters(const std::string& dof, const std::string& fu,
                                       const std::string& vu) const {
  const double inf = std::numeric_limits<double>::infinity();
  const std::string visc = fu + " s/" + vu.substr(0, vu.find('/'));
  const std::string stiff = fu + "/" + vu.substr(0, vu.find('/'));
  ParameterList list;
  auto add = [&](const std::string& base, const std::string& unit, double nominal, double lo,
                 const std::string& what) {
    list.push_back({base + "_" + dof, unit, nominal, signed_coefficients ? -inf : lo, inf,
                    what + " on " + dof});
  };
  switch (kind) {
    case FrictionKind::kNone:
      break;
    case FrictionKind::kCoulomb:
      add("Fc", fu, Fc, 0.0, "Coulomb friction");
      break;
    case FrictionKind::kCoulombViscous:
      add("Fc", fu, Fc, 0.0, "Coulomb friction");
      add("Fv", visc, Fv, 0.0, "viscous friction");
      break;
    case FrictionKind::kAsymmetric:
      add("Fcp", fu, Fc, 0.0, "Coulomb friction, positive velocity");
      add("Fvp", visc, Fv, 0.0, "viscous friction, positive velocity");
      add("Fcn", fu, Fc_neg, 0.0, "Coulomb friction, negative velocity");
      add("Fvn", visc, Fv_neg, 0.0, "viscous friction, negative velocity");
      break;
    case FrictionKind::kStribeck:
      add("Fc", fu, Fc, 0.0, "Coulomb friction");
      add("Fs", fu, Fs, 0.0, "static excess (Stribeck)");
      add("vs", vu, vs, 1e-12, "Stribeck velocity");
      add("Fv", visc, Fv, 0.0, "viscous friction");
      break;
    case FrictionKind::kLuGre:
      add("sigma0", stiff, sigma0, 1e-12, "LuGre bristle stiffness");
      add("sigma1", visc, sigma1, 0.0, "LuGre bristle damping");
      add("Fv", visc, Fv, 0.0, "viscous friction (LuGre mu)");
      add("Fc", fu, Fc, 1e-12, "Coulomb friction");
      add("Fs", fu, Fs, 0.0, "static excess (Stribeck)");
      add("vs", vu, vs, 1e-12, "Stribeck velocity");
      break;
  }
  if (harmonic) add("Fh", fu, Fh, 0.0, "position-harmonic friction ripple");
  if (offset) add("Fo", fu, Fo, -inf, "constant friction offset");
  if (!names.empty()) {
    if (names.size() != list.size()) {
      throw std::invalid_argument("friction on " + dof + ": " + std::to_string(names.size()) +
                                  " parameter names given, expected " +
                                  std::to_string(list.size()));
    }
    for (std::size_t i = 0; i < list.size(); ++i) list[i].name = names[i];
  }
  return list;
}

void FrictionSpec::Validate(const std::string& prefix) const {
  auto fail = [&](const std::string& field, double value, const std::string& rule) {
    std::ostringstream os;
    os << prefix << "." << field << " = " << value << "; expected " << rule;
    throw std::invalid_argument(os.str());
  };
  if (smooth_sign_width < 0) fail("smooth_sign_width", smooth_sign_width, ">= 0 (0 = exact sign)");
  if ((kind == FrictionKind::kStribeck || kind == FrictionKind::kLuGre) && !(vs > 0))
    fail("vs", vs, "> 0");
  if (kind == FrictionKind::kLuGre && !(sigma0 > 0)) fail("sigma0", sigma0, "> 0");
  if (kind == FrictionKind::kLuGre && !(Fc + Fs > 0)) fail("Fc", Fc, "Fc + Fs > 0");
  if (harmonic && !(harmonic_period > 0)) fail("harmonic_period", harmonic_period, "> 0");
}

const char* FrictionKindName(FrictionKind kind) {
  switch (kind) {
    case FrictionKind::kNone:
      return "none";
    case FrictionKind::kCoulomb:
      return "coulomb";
    case FrictionKind::kCoulombViscous:
      return "coulomb_viscous";
    case FrictionKind::kAsymmetric:
      return "asymmetric";
    case FrictionKind::kStribeck:
      return "stribeck";
    case FrictionKind::kLuGre:
      return "lugre";
  }
  return "?";
}

FrictionKind ParseFrictionKind(const std::string& text, const std::string& field) {
  for (FrictionKind k :
       {FrictionKind::kNone, FrictionKind::kCoulomb, FrictionKind::kCoulombViscous,
        FrictionKind::kAsymmetric, FrictionKind::kStribeck, FrictionKind::kLuGre}) {
    if (text == FrictionKindName(k)) return k;
  }
  throw std::invalid_argument(
      field + " = '" + text +
      "'; expected one of none, coulomb, coulomb_viscous, asymmetric, stribeck, "
      "lugre");
}

}  // namespace adaptune
