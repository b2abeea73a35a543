#include "cli/emit.h"

#include <cctype>
#include <sstream>
#include <stdexcept>

#include "cli/app.h"
#include "data/atomic_write.h"
#include "data/sim_config.h"

namespace adaptune::cli {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  const std::string s = os.str();
  // Keep every number a floating-point literal (C and ROS parameter types).
  return s.find_first_of(".eEn") == std::string::npos ? s + ".0" : s;
}

std::string List(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Num(v[i]);
  return s + "]";
}

std::string Names(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s + "]";
}

// What every format needs, in the config's (SI) units.
struct Resolved {
  std::vector<std::string> joints, position_units, force_units, parameter_names, parameter_units;
  const SlotineLiOptions* so = nullptr;
  const SimulationConfig* c = nullptr;
};

Resolved Resolve(const SimulationConfig& c) {
  Resolved r;
  r.c = &c;
  r.so = &c.controller_options;
  for (const auto& in : c.plant->Inputs()) {
    const auto& q = c.plant->Coordinates()[in.dof];
    r.joints.push_back(q.name);
    r.position_units.push_back(q.unit);
    r.force_units.push_back(q.force_unit);
  }
  const ControllerSignalList& a = c.controller->ContinuousStates();
  for (const auto& p : a) {
    r.parameter_names.push_back(p.name);
    r.parameter_units.push_back(p.unit);
  }
  return r;
}

std::string Yaml(const Resolved& r, const std::string& source) {
  const Gains& g = r.so->gains;
  std::ostringstream o;
  o << "# controller gains of " << source << " (SI units)\n"
    << "type: " << r.c->controller_type << "\n"
    << "model: " << r.so->model << "\n"
    << "axes: " << Names(r.joints) << "            # position units " << Names(r.position_units)
    << "\n"
    << "Kp: " << List(g.Kp) << "      # [force unit / position unit]\n"
    << "Kd: " << List(g.Kd) << "      # [force unit s / position unit]\n"
    << "Lambda: " << List(g.Lambda) << "  # [1/s]\n";
  if (r.c->controller_type == "slotine_li") {
    o << "parameters: " << Names(r.parameter_names) << "  # units " << Names(r.parameter_units)
      << "\n"
      << "gamma_inv: " << List(r.so->gamma_inv) << "\n"
      << "initial_estimates: " << List(r.so->a_hat0) << "\n";
  } else {
    o << "frozen_estimates: " << List(r.so->a_hat0) << "   # friction feed-forward terms\n";
  }
  o << "model_parameters: " << List(r.c->controller_model_parameters) << "\n"
    << "motor_weight: " << Num(r.c->options.feedback.motor_weight) << "\n"
    << "end_effector_weight: " << Num(r.c->options.feedback.end_effector_weight) << "\n";
  if (r.c->options.mode == ControlMode::kSampled)
    o << "sample_period_s: " << Num(r.c->options.sample_period_s) << "\n";
  return o.str();
}

// ros2_control: PD gains per joint in the `gains.<joint>.{p, d, i}` layout of the PID-based
// controllers; the adaptive law's extra data as plain parameters under `adaptune`.
std::string Ros2Control(const Resolved& r, const std::string& name, const std::string& source) {
  const Gains& g = r.so->gains;
  std::ostringstream o;
  o << "# ros2_control parameters from " << source << " (SI units)\n"
    << name << ":\n  ros__parameters:\n"
    << "    joints: " << Names(r.joints) << "\n";
  if (r.c->options.mode == ControlMode::kSampled)
    o << "    update_rate: " << Num(1.0 / r.c->options.sample_period_s) << "   # [Hz]\n";
  o << "    gains:\n";
  for (std::size_t i = 0; i < r.joints.size(); ++i)
    o << "      " << r.joints[i] << ": {p: " << Num(g.Kp[i]) << ", d: " << Num(g.Kd[i])
      << ", i: 0.0}   # [" << r.force_units[i] << "/" << r.position_units[i] << "], ["
      << r.force_units[i] << " s/" << r.position_units[i] << "]\n";
  o << "    adaptune:\n"
    << "      controller_type: " << r.c->controller_type << "\n"
    << "      model: " << r.so->model << "\n"
    << "      lambda: " << List(g.Lambda) << "   # [1/s]\n"
    << "      parameter_names: " << Names(r.parameter_names) << "\n"
    << "      model_parameters: " << List(r.c->controller_model_parameters) << "\n"
    << "      initial_estimates: " << List(r.so->a_hat0) << "\n";
  if (r.c->controller_type == "slotine_li")
    o << "      gamma_inv: " << List(r.so->gamma_inv) << "\n";
  return o.str();
}

std::string Identifier(const std::string& s) {
  std::string id;
  for (char ch : s) id.push_back(std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_');
  if (id.empty() || std::isdigit(static_cast<unsigned char>(id[0]))) id = "c_" + id;
  return id;
}

std::string Header(const Resolved& r, const std::string& name, const std::string& source) {
  const std::string id = Identifier(name);
  std::string guard = id;
  for (char& ch : guard) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  guard += "_GAINS_H_";
  const Gains& g = r.so->gains;
  const auto arr = [&](const std::string& field, const std::vector<double>& v,
                       const std::string& comment) {
    std::ostringstream o;
    o << "/* " << comment << " */\nstatic const double " << id << "_" << field << "[" << v.size()
      << "] = {";
    for (std::size_t i = 0; i < v.size(); ++i) o << (i ? ", " : "") << Num(v[i]);
    o << "};\n";
    return o.str();
  };
  std::ostringstream o;
  o << "/* Controller gains from " << source << " (SI units). Axes: ";
  for (std::size_t i = 0; i < r.joints.size(); ++i)
    o << (i ? ", " : "") << r.joints[i] << " [" << r.position_units[i] << "]";
  o << ". */\n#ifndef " << guard << "\n#define " << guard << "\n\n"
    << "#define " << guard.substr(0, guard.size() - 9) << "_NUM_AXES " << r.joints.size()
    << "\n#define " << guard.substr(0, guard.size() - 9) << "_NUM_PARAMETERS "
    << r.so->a_hat0.size() << "\n\n";
  if (r.c->options.mode == ControlMode::kSampled)
    o << "/* control period [s] */\nstatic const double " << id
      << "_sample_period_s = " << Num(r.c->options.sample_period_s) << ";\n";
  o << arr("Kp", g.Kp, "position gain per axis [force unit / position unit]")
    << arr("Kd", g.Kd, "velocity gain per axis [force unit s / position unit]")
    << arr("Lambda", g.Lambda, "Kd^-1 Kp per axis [1/s]")
    << arr("model_parameters", r.c->controller_model_parameters,
           "controller model a: " + Names(r.parameter_names))
    << arr("initial_estimates", r.so->a_hat0, "a_hat(0)");
  if (r.c->controller_type == "slotine_li")
    o << arr("gamma_inv", r.so->gamma_inv, "Gamma^-1 diagonal (adaptation gains)");
  o << "\n#endif /* " << guard << " */\n";
  return o.str();
}

}  // namespace

void SetupEmit(CLI::App& app, EmitOptions& o) {
  app.add_option("config", o.config, "controller config (a simulate config, e.g. from design -o)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--format", o.format, "ros2_control, header (C) or yaml (default)")
      ->check(CLI::IsMember({"ros2_control", "header", "yaml"}));
  app.add_option("-o,--output", o.output, "write to FILE (default: stdout)");
  app.add_option("--name", o.name, "ROS node name / C identifier prefix");
  app.add_option("--set", o.overrides, "override a config field, KEY=VALUE (repeatable)");
  app.footer(
      "Example:\n  adaptune emit weighting.yaml --format header -o gains.h\n"
      "Exit codes: 0 ok, 2 bad input.");
}

int RunEmit(const EmitOptions& o, std::ostream& out, std::ostream& err) {
  (void)err;
  const SimulationConfig c = LoadSimulationConfig(o.config, o.overrides);
  RequireSlotineLiFamily(c, "emit", "no emitted format holds the RFPT law yet");
  const Resolved r = Resolve(c);
  std::string text;
  if (o.format == "yaml")
    text = Yaml(r, o.config);
  else if (o.format == "ros2_control")
    text = Ros2Control(r, o.name, o.config);
  else if (o.format == "header")
    text = Header(r, o.name, o.config);
  else
    throw std::invalid_argument("--format = " + o.format +
                                "; expected ros2_control, header or yaml");
  if (o.output.empty())
    out << text;
  else
    AtomicWriteText(o.output, text);
  return kExitOk;
}

}  // namespace adaptune::cli
