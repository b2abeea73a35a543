#include "design/rfpt_design.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace adaptune {
namespace {

std::string Text(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

// The types whose K obeys the sign rule sign(B K) = -1 (the MIMO law's K is a positive scale).
bool HasSignRule(const std::string& type) {
  return type == "rfpt" || type == "rfpt_underactuated" || type == "rfpt_mrac";
}

double BaseB(const YAML::Node& base) {
  const YAML::Node c = base["controller"];
  try {
    if (c && c["B"] && c["B"].IsScalar()) return c["B"].as<double>();
  } catch (const YAML::Exception&) {
  }
  return 1.0;  // the config reader's default
}

// The sign rule on a variable over controller.K (B fixed in the base).
void CheckSignRule(const DesignVariable& v, double B, const Field& f) {
  const bool negative = B > 0;  // sign(B K) = -1: K < 0 for B = +1, K > 0 for B = -1
  const bool ok = negative ? v.upper < 0 : v.lower > 0;
  if (ok) return;
  const std::string range = "[" + Text(v.lower) + ", " + Text(v.upper) + "]";
  f[negative ? "upper" : "lower"].FailMessage(
      "variable " + v.name + " on controller.K (Kctrl) ranges over " + range + ", but the sign " +
      "rule sign(B K) = -1 (rfpt.md §2.1: with a model of the plant's sign, f' > 0, the fixed " +
      "point contracts only for B K < 0) with the base's controller.B = " + Text(B) + " needs K " +
      (negative ? "< 0" : "> 0") + " over the whole range: give " +
      (negative ? "upper < 0" : "lower > 0") + " (or set controller.B = " +
      (negative ? "-1" : "+1") + " in the base and bounds of the other sign)");
}

}  // namespace

bool IsDesignableController(const std::string& type) {
  return type == "slotine_li" || type == "pd" || IsRfptFamily(type);
}

bool IsRfptFamily(const std::string& type) {
  return type == "rfpt" || type == "rfpt_underactuated" || type == "rfpt_mimo" ||
         type == "rfpt_mrac" || type == "mrac_lyapunov";
}

void CheckRfptVariables(const DesignProblem& problem, const std::string& type, const Field& vf) {
  const double B = BaseB(problem.base);
  for (std::size_t i = 0; i < problem.variables.size(); ++i) {
    const DesignVariable& v = problem.variables[i];
    const Field f = vf.At(i);
    std::vector<std::string> all = v.paths;
    all.insert(all.end(), v.complement_paths.begin(), v.complement_paths.end());
    for (const std::string& path : all) {
      if (path == "controller.B" && type != "rfpt_mimo" && type != "mrac_lyapunov")
        f["path"].FailMessage(
            "controller.B (Bctrl) is +1 or -1, fixed by the sign rule sign(B K) = -1 (rfpt.md "
            "§2.1), not a continuous decision variable: tune controller.K and controller.A, and "
            "set B in the base (base: {config: ..., set: {controller.B: -1}}) to use the other "
            "sign convention");
      if (path == "controller.K" && HasSignRule(type)) {
        if (!v.complement_paths.empty())
          f["complement_path"].FailMessage(
              "a complement path (1 - value) with a variable on controller.K mixes the sign "
              "rule's ranges; give K its own variable");
        CheckSignRule(v, B, f);
      }
    }
    // Both bounds must build (the others at x0): then, the rules being intervals, so does every
    // point in between, and no evaluation fails to build.
    for (const char* bound : {"lower", "upper"}) {
      DesignProblem probe = problem;
      std::vector<double> x = probe.BaselineValues();
      x[i] = bound[0] == 'l' ? v.lower : v.upper;
      try {
        const SimulationConfig c = BuildConfig(probe, x, nullptr);
      } catch (const std::invalid_argument& e) {
        f[bound].FailMessage("variable " + v.name + " = " + Text(x[i]) + " (its " + bound +
                             " bound) gives an invalid controller: " + e.what() +
                             "; every point of [lower, upper] must be a valid config");
      }
    }
  }
}

std::vector<std::vector<std::string>> ContractionChannels(const SimulationConfig& base,
                                                          const YAML::Node& base_node) {
  const std::string& type = base.controller_type;
  if (!IsRfptFamily(type) || type == "mrac_lyapunov")
    throw std::invalid_argument(
        "controller.type = " + type +
        " has no fixed-point iteration to contract (the contraction factor G' of rfpt.md §2.1 "
        "belongs to the RFPT laws: rfpt, rfpt_underactuated, rfpt_mimo, rfpt_mrac)");
  const YAML::Node c = base_node["controller"];
  auto text = [&](const char* key, const std::string& fallback) {
    return c && c[key] && c[key].IsScalar() ? c[key].Scalar() : fallback;
  };
  const bool mimo = type == "rfpt_mimo";
  const bool off = mimo ? text("adaptive", "true") == "false" : text("deformation", "") == "none";
  if (off)
    throw std::invalid_argument("the base's controller is the non-adaptive baseline (" +
                                std::string(mimo ? "adaptive: false" : "deformation: none") +
                                "): r = qdd_Des, no fixed-point iteration to contract");
  const std::string prefix = type == "rfpt_mrac" ? "Q_def_" : "r_";
  std::vector<std::string> names;
  for (const auto& s : base.controller->DiscreteStates())
    if (s.name.rfind(prefix, 0) == 0 && s.name.rfind("r_prev_", 0) != 0)
      names.push_back(s.LogName());
  // SISO: only the deformed axes iterate (controller.deform_axes, one boolean per axis).
  const YAML::Node deform = c ? c["deform_axes"] : YAML::Node();
  std::vector<std::vector<std::string>> groups;
  if (mimo) {
    groups.push_back(names);
    return groups;
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    bool on = true;
    if (type == "rfpt" && deform && deform.IsSequence() && i < deform.size()) {
      try {
        on = deform[i].as<bool>();
      } catch (const YAML::Exception&) {
      }
    }
    if (on) groups.push_back({names[i]});
  }
  if (groups.empty())
    throw std::invalid_argument(
        "the base's controller deforms no axis (controller.deform_axes): no fixed-point "
        "iteration to contract");
  return groups;
}

double EstimateContraction(const SimulationLog& log,
                           const std::vector<std::vector<std::string>>& channels,
                           const std::vector<double>& window_s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (log.columns.empty()) return nan;
  const std::vector<double>& t = log.columns[0];
  double worst = 0.0;
  for (const auto& group : channels) {
    std::vector<const std::vector<double>*> cols;
    for (const auto& name : group) {
      const std::vector<double>* col = nullptr;
      for (std::size_t k = 0; k < log.names.size(); ++k)
        if (log.names[k] == name) col = &log.columns[k];
      if (!col) return nan;
      cols.push_back(col);
    }
    double num = 0.0, den = 0.0;
    int rows = 0;
    for (std::size_t n = 2; n < t.size(); ++n) {
      if (!window_s.empty() && (t[n] < window_s[0] || t[n] > window_s[1])) continue;
      ++rows;
      for (const auto* col : cols) {
        const double d1 = (*col)[n] - (*col)[n - 1], d0 = (*col)[n - 1] - (*col)[n - 2];
        num += d1 * d0;
        den += d0 * d0;
      }
    }
    if (rows < 1 || !(den > 0) || !std::isfinite(num / den)) return nan;
    worst = std::max(worst, std::abs(num / den));
  }
  return worst;
}

}  // namespace adaptune
