#include "cli/emit.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "cli/app.h"
#include "cli/checks.h"
#include "data/atomic_write.h"
#include "data/sim_config.h"
#include "data/yaml_reader.h"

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

// Short form for comments and warnings.
std::string Short(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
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

// A ROS node name: letters, digits and underscores, not starting with a digit
// (../shared/spec/ros2_control.md).
bool IsRosNodeName(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_') return false;
  return true;
}

// What every controller format needs, in the config's (SI) units.
struct Resolved {
  std::vector<std::string> joints, position_units, force_units, parameter_names, parameter_units;
  std::vector<bool> friction;   // per controller-model parameter: a friction term
  std::vector<double> u_clamp;  // per joint: command saturation [force unit]; 0 = none
  const SlotineLiOptions* so = nullptr;
  const SimulationConfig* c = nullptr;
};

Resolved Resolve(const SimulationConfig& c, const std::vector<std::string>& joint_names) {
  Resolved r;
  r.c = &c;
  r.so = &c.controller_options;
  const auto& inputs = c.plant->Inputs();
  const auto& actuators = c.plant->Actuators();
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const auto& q = c.plant->Coordinates()[inputs[i].dof];
    r.joints.push_back(q.name);
    r.position_units.push_back(q.unit);
    r.force_units.push_back(q.force_unit);
    // Only a limit in the generalised force's unit is a clamp of the emitted effort command.
    const bool same_unit = inputs[i].unit == q.force_unit;
    r.u_clamp.push_back(i < actuators.size() && same_unit ? actuators[i].saturation : 0.0);
  }
  if (!joint_names.empty()) {
    if (joint_names.size() != r.joints.size())
      throw std::invalid_argument("--joints = " + Names(joint_names) + "; expected " +
                                  std::to_string(r.joints.size()) + " names, one per axis " +
                                  Names(r.joints) + " of " + c.source);
    r.joints = joint_names;
  }
  std::set<std::string> seen;
  for (const auto& j : r.joints) {
    if (j.empty() || !seen.insert(j).second)
      throw std::invalid_argument("joint names " + Names(r.joints) +
                                  "; expected non-empty and unique (dof_names / joints)");
  }
  const ControllerSignalList& a = c.controller->ContinuousStates();
  for (const auto& p : a) {
    r.parameter_names.push_back(p.name);
    r.parameter_units.push_back(p.unit);
  }
  r.friction = RegressorFrictionMask(r.so->model, "controller.model");
  r.friction.resize(a.size(), false);
  return r;
}

bool Adaptive(const Resolved& r) { return r.c->controller_type == "slotine_li"; }

// Non-zero frozen friction estimates "P3 = 50 N, P4 = 15 N" ("" when none).
std::string FrictionFeedForward(const Resolved& r) {
  std::string s;
  for (std::size_t j = 0; j < r.parameter_names.size() && j < r.so->a_hat0.size(); ++j)
    if (r.friction[j] && r.so->a_hat0[j] != 0.0)
      s += (s.empty() ? "" : ", ") + r.parameter_names[j] + " = " + Short(r.so->a_hat0[j]) + " " +
           r.parameter_units[j];
  return s;
}

bool Weighted(const Resolved& r) { return r.c->options.feedback.end_effector_weight != 0.0; }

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
  if (Adaptive(r)) {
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

// ---------------------------------------------------------------------------------------------
// ros2_control (../shared/spec/ros2_control.md): the controller manager section names the type,
// the controller's node holds the joints, interfaces and the PD gains p = Kp, d = Kd, i = 0 per
// joint (tau = Kp (q_d - q) + Kd (q_d' - q'), the PD part of tau = Y a_hat - Kd s). What the stock
// controllers cannot hold (the adaptation law, the friction feed-forward Y a_hat, the
// motor/end-effector weighting) is said in a warning and a comment naming where it went.

struct Ros2Controller {
  const char* name;        // --ros2-controller value
  const char* type;        // controller_manager: <node>: type
  const char* joints_key;  // dof_names or joints
  bool extra_gain_fields;  // joint_trajectory_controller: ff_velocity_scale
};

const Ros2Controller* FindRos2Controller(const std::string& name) {
  static const Ros2Controller kControllers[] = {
      {"pid_controller", "pid_controller/PidController", "dof_names", false},
      {"joint_trajectory_controller", "joint_trajectory_controller/JointTrajectoryController",
       "joints", true},
  };
  for (const auto& c : kControllers)
    if (name == c.name) return &c;
  return nullptr;
}

std::string Ros2Control(const Resolved& r, const EmitOptions& eo, std::ostream& err) {
  const Ros2Controller* rc = FindRos2Controller(eo.ros2_controller);
  if (!rc)
    throw std::invalid_argument("--ros2-controller = " + eo.ros2_controller +
                                "; expected pid_controller or joint_trajectory_controller");
  if (!IsRosNodeName(eo.name))
    throw std::invalid_argument("--name = '" + eo.name +
                                "'; expected a ROS node name: letters, digits and underscores, "
                                "not starting with a digit");
  if (eo.name == "controller_manager")
    throw std::invalid_argument(
        "--name = controller_manager; expected a controller node name "
        "other than the controller manager's own");
  const Gains& g = r.so->gains;
  const std::string source = eo.config;

  // What the stock controller cannot hold: one note per item, as a warning and as a comment.
  std::vector<std::string> notes;
  if (Adaptive(r)) {
    std::string law =
        "the Slotine-Li adaptation law (tau = Y(q, q', q_r', q_r'') a_hat - Kd s, "
        "a_hat' = -Gamma^-1 Y^T s, model " +
        r.so->model + ", Gamma^-1 = " + List(r.so->gamma_inv) +
        "): emitted its PD part (p = Kp, d = Kd) without the model term Y a_hat";
    notes.push_back(law);
  }
  const std::string ff = FrictionFeedForward(r);
  if (!ff.empty())
    notes.push_back(
        "the friction feed-forward of the " + std::string(Adaptive(r) ? "initial" : "frozen") +
        " estimates (" + ff +
        ", the term Y(q, q', q_r', q_r'') a_hat of the law): not emitted; add it in the "
        "hardware interface or a custom controller");
  if (Weighted(r))
    notes.push_back("the motor/end-effector feedback weighting (W_m = " +
                    Short(r.c->options.feedback.motor_weight) +
                    ", W_e = " + Short(r.c->options.feedback.end_effector_weight) +
                    ", thesis (4.10)-(4.11)): the state interfaces must carry the weighted "
                    "position (W_m q_motor + W_e q_ee) / (W_m + W_e) and its rate");
  for (const auto& n : notes)
    err << "warning: " << eo.ros2_controller << " cannot hold " << n
        << "; the full law and weighting are in `adaptune emit " << source << " --format header`\n";

  std::ostringstream o;
  o << "# ros2_control parameters for " << rc->name << " from " << source << " (SI units)\n"
    << "# written by adaptune emit; rules: ros2_controllers 6.9 parameter definitions\n";
  if (!notes.empty()) {
    o << "# NOT HELD by " << rc->name
      << " (the C header from `adaptune emit --format header` carries the full law, Gamma^-1,\n"
      << "# the estimates and the weighting):\n";
    for (const auto& n : notes) o << "#   - " << n << "\n";
  }
  o << "controller_manager:\n  ros__parameters:\n";
  if (r.c->options.mode == ControlMode::kSampled) {
    const double rate = 1.0 / r.c->options.sample_period_s;
    const long rounded = std::lround(rate);
    if (std::abs(rate - static_cast<double>(rounded)) > 1e-9 * rate)
      err << "warning: the control rate " << Short(rate)
          << " Hz is not a whole number of Hz; update_rate (an integer) is " << rounded << "\n";
    o << "    update_rate: " << rounded << "   # [Hz], sample period "
      << Short(r.c->options.sample_period_s) << " s\n";
  }
  o << "    " << eo.name << ":\n      type: " << rc->type << "\n\n"
    << eo.name << ":\n  ros__parameters:\n"
    << "    " << rc->joints_key << ": " << Names(r.joints) << "\n";
  if (rc->extra_gain_fields)
    o << "    command_interfaces: [effort]\n    state_interfaces: [position, velocity]\n";
  else
    o << "    command_interface: effort\n"
      << "    reference_and_state_interfaces: [position, velocity]\n";
  o << "    gains:\n";
  for (std::size_t i = 0; i < r.joints.size(); ++i) {
    o << "      " << r.joints[i] << ":   # p [" << r.force_units[i] << "/" << r.position_units[i]
      << "], d [" << r.force_units[i] << " s/" << r.position_units[i] << "]\n"
      << "        p: " << Num(g.Kp[i]) << "\n"
      << "        i: 0.0\n"
      << "        d: " << Num(g.Kd[i]) << "\n"
      << "        antiwindup_strategy: none\n";
    if (r.u_clamp[i] > 0)
      o << "        u_clamp_max: " << Num(r.u_clamp[i]) << "   # [" << r.force_units[i]
        << "] actuator saturation\n"
        << "        u_clamp_min: " << Num(-r.u_clamp[i]) << "\n";
    if (rc->extra_gain_fields)
      o << "        ff_velocity_scale: 0.0   # no velocity feed-forward in the designed law\n";
  }
  return o.str();
}

// ---------------------------------------------------------------------------------------------
// C header: every constant of the law, including what ros2_control cannot hold.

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
  const std::string prefix = guard;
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
  o << ".\n *\n"
    << " * Law (" << r.c->controller_type << " on the controller model " << r.so->model
    << ", slotine-li.md (2.3)-(2.4)), per axis i:\n"
    << " *   q~ = q_w - q_d, s = q~' + Lambda q~, q_r' = q_d' - Lambda q~, q_r'' = q_d'' - Lambda "
       "q~',\n"
    << " *   tau = Y(q_w, q_w', q_r', q_r'') a_hat - Kd s,\n"
    << (Adaptive(r) ? " *   a_hat' = -Gamma^-1 Y^T s (a_hat(0) = initial_estimates),\n"
                    : " *   a_hat constant (frozen_estimates: the friction feed-forward),\n")
    << " * with Y the regressor of " << r.so->model << " and Kp = Kd Lambda.\n"
    << " * Feedback (thesis (4.10)-(4.11)): q_w = (W_m q_motor + W_e q_ee) / (W_m + W_e) on an axis"
       " with\n * a motor and an end-effector coordinate, q_w = q elsewhere.\n */\n"
    << "#ifndef " << guard << "\n#define " << guard << "\n\n"
    << "#define " << prefix << "_NUM_AXES " << r.joints.size() << "\n#define " << prefix
    << "_NUM_PARAMETERS " << r.so->a_hat0.size() << "\n#define " << prefix << "_ADAPTIVE "
    << (Adaptive(r) ? 1 : 0) << "\n\n";
  if (r.c->options.mode == ControlMode::kSampled)
    o << "/* control period [s] */\nstatic const double " << id
      << "_sample_period_s = " << Num(r.c->options.sample_period_s) << ";\n";
  std::vector<double> friction_mask;
  for (bool f : r.friction) friction_mask.push_back(f ? 1.0 : 0.0);
  o << arr("Kp", g.Kp, "position gain per axis [force unit / position unit]")
    << arr("Kd", g.Kd, "velocity gain per axis [force unit s / position unit]")
    << arr("Lambda", g.Lambda, "Kd^-1 Kp per axis [1/s]")
    << arr("model_parameters", r.c->controller_model_parameters,
           "controller model a: " + Names(r.parameter_names) + " " + Names(r.parameter_units))
    << arr("initial_estimates", r.so->a_hat0,
           Adaptive(r) ? "a_hat(0)" : "a_hat (frozen_estimates: friction feed-forward terms)")
    << arr("friction_terms", friction_mask, "1 where a_hat entry is a friction term");
  if (Adaptive(r)) o << arr("gamma_inv", r.so->gamma_inv, "Gamma^-1 diagonal (adaptation gains)");
  o << "/* feedback weighting W_m, W_e [-] */\nstatic const double " << id
    << "_motor_weight = " << Num(r.c->options.feedback.motor_weight) << ";\nstatic const double "
    << id << "_end_effector_weight = " << Num(r.c->options.feedback.end_effector_weight) << ";\n";
  if (std::any_of(r.u_clamp.begin(), r.u_clamp.end(), [](double v) { return v > 0; }))
    o << arr("u_clamp", r.u_clamp, "command saturation |tau| <= u_clamp per axis; 0 = none");
  o << "\n#endif /* " << guard << " */\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------------
// URDF <dynamics damping friction> and MuJoCo damping/frictionloss from a fitted-parameter YAML
// (`identify -o`): per joint a symmetric viscous coefficient and Coulomb level. Everything else a
// fitted model may hold (a force offset, asymmetric friction, Stribeck/LuGre terms, position
// ripple) is reported in a warning and a comment.

struct JointFriction {
  double damping = 0.0;   // viscous [force unit s / position unit]
  double friction = 0.0;  // Coulomb [force unit]
  bool has_damping = false, has_friction = false;
  std::map<std::string, double> pos, neg;  // asymmetric entries by role (damping, friction)
};

struct FittedJoints {
  std::vector<std::string> order;  // joint names in the order first seen
  std::map<std::string, JointFriction> by_joint;
  std::vector<std::string> not_held;  // "offset = -3.16 N (...)"
  std::string model;                  // model (idim) or plant (oe)
  std::string method;
};

// Joints of the regressor models whose parameters are P1..Pn (their own tables).
struct NamedParameter {
  const char* model;
  const char* parameter;
  const char* joint;
  const char* role;  // damping, friction, offset
};
constexpr NamedParameter kNamedParameters[] = {
    {"rt_robot", "P4", "r", "friction"},           {"rt_robot", "P5", "r", "damping"},
    {"xy_table", "P3", "x", "friction"},           {"xy_table", "P4", "y", "friction"},
    {"mass_coulomb_1", "P2", "axis0", "friction"}, {"mass_coulomb_2", "P3", "axis0", "friction"},
    {"mass_coulomb_2", "P4", "axis1", "friction"}, {"mass_coulomb_3", "P4", "axis0", "friction"},
    {"mass_coulomb_3", "P5", "axis1", "friction"}, {"mass_coulomb_3", "P6", "axis2", "friction"},
};

// The joint of a single-axis model's unsuffixed names (Fv, Fc, offset).
std::string DefaultJoint(const std::string& model) {
  return model.rfind("emps", 0) == 0 ? "q" : "axis0";
}

FittedJoints ReadFitted(const std::string& path, const std::vector<std::string>& overrides) {
  const Field root = LoadYamlFile(path, overrides);
  if (!root.IsMap()) root.Fail("a fitted-parameter YAML written by `adaptune identify -o`");
  FittedJoints f;
  f.method = root.String("method", "");
  f.model = root["model"].IsDefined() ? root.String("model", "") : root.String("plant", "");
  const Field params = root["parameters"];
  if (!params.IsMap())
    params.Fail("a map of fitted parameters (name: {value, unit, ...}) from `identify -o`");
  if (f.model.empty())
    root["model"].Fail("the fitted model name (`model:` for idim, `plant:` for oe)");
  auto joint = [&](const std::string& j) -> JointFriction& {
    if (!f.by_joint.count(j)) f.order.push_back(j);
    return f.by_joint[j];
  };
  static const std::set<std::string> kNotHeldPrefixes = {"Fs", "vs", "sigma0", "sigma1", "Fh"};
  for (const std::string& name : params.Keys()) {
    const Field p = params[name];
    const double value = p.IsMap() ? p["value"].AsDouble() : p.AsDouble();
    const std::string unit = p.IsMap() ? p.String("unit", "") : "";
    const std::string shown = name + " = " + Short(value) + (unit.empty() ? "" : " " + unit);
    bool handled = false;
    for (const auto& np : kNamedParameters) {
      if (f.model == np.model && name == np.parameter) {
        JointFriction& jf = joint(np.joint);
        if (std::string(np.role) == "damping") {
          jf.damping = value;
          jf.has_damping = true;
        } else {
          jf.friction = value;
          jf.has_friction = true;
        }
        handled = true;
      }
    }
    if (handled) continue;
    // Names of the friction blocks: Fc, Fv, Fc_<joint>, Fv_neg_<joint>, Fc_pos, offset, ...
    std::string base = name, dof;
    const auto us = name.find('_');
    if (us != std::string::npos) {
      base = name.substr(0, us);
      dof = name.substr(us + 1);
    }
    std::string side;
    for (const char* s : {"pos", "neg"}) {
      if (dof == s) {
        side = s;
        dof.clear();
      } else if (dof.rfind(std::string(s) + "_", 0) == 0) {
        side = s;
        dof = dof.substr(4);
      }
    }
    if (base == "Fcp" || base == "Fvp" || base == "Fcn" || base == "Fvn") {  // plant blocks
      side = base[2] == 'p' ? "pos" : "neg";
      base = base.substr(0, 2);
    }
    const std::string j = dof.empty() ? DefaultJoint(f.model) : dof;
    if (base == "Fc" || base == "Fv") {
      JointFriction& jf = joint(j);
      const std::string role = base == "Fc" ? "friction" : "damping";
      if (!side.empty()) {
        (side == "pos" ? jf.pos : jf.neg)[role] = value;
      } else if (base == "Fc") {
        jf.friction = value;
        jf.has_friction = true;
      } else {
        jf.damping = value;
        jf.has_damping = true;
      }
    } else if (base == "offset") {
      f.not_held.push_back(shown + " (a constant force offset on joint " + j +
                           "; add it as a bias of the effort)");
    } else if (kNotHeldPrefixes.count(base)) {
      f.not_held.push_back(shown + " (" +
                           (base == "Fh" ? std::string("position-dependent friction ripple")
                                         : std::string("Stribeck / LuGre friction dynamics")) +
                           " of joint " + j +
                           "; only its Coulomb level and viscous term are kept)");
    }
  }
  // Asymmetric friction: the mean of both directions, with the difference reported.
  for (const auto& j : f.order) {
    JointFriction& jf = f.by_joint[j];
    for (const char* role : {"damping", "friction"}) {
      if (!jf.pos.count(role) && !jf.neg.count(role)) continue;
      const double p = jf.pos.count(role) ? jf.pos[role] : 0.0;
      const double n = jf.neg.count(role) ? jf.neg[role] : 0.0;
      const double mean = 0.5 * (std::abs(p) + std::abs(n));
      if (std::string(role) == "damping") {
        jf.damping = mean;
        jf.has_damping = true;
      } else {
        jf.friction = mean;
        jf.has_friction = true;
      }
      f.not_held.push_back(
          "asymmetric " +
          std::string(role == std::string("damping") ? "viscous friction" : "Coulomb friction") +
          " of joint " + j + " (positive " + Short(p) + ", negative " + Short(n) +
          "; emitted the mean " + Short(mean) + ")");
    }
  }
  return f;
}

std::string JointSnippet(const std::string& format, const EmitOptions& eo, std::ostream& err) {
  FittedJoints f = ReadFitted(eo.config, eo.overrides);
  if (f.order.empty())
    throw std::invalid_argument(eo.config + ": parameters of model " + f.model +
                                " = no viscous or Coulomb friction term (Fv, Fc, Fv_<joint>, "
                                "Fc_<joint>, ...); expected a fitted model with joint friction");
  std::vector<std::string> names = f.order;
  if (!eo.joints.empty()) {
    if (eo.joints.size() != names.size())
      throw std::invalid_argument("--joints = " + Names(eo.joints) + "; expected " +
                                  std::to_string(names.size()) + " names, one per joint " +
                                  Names(names) + " of " + eo.config);
    names = eo.joints;
  }
  const std::string target = format == "urdf" ? "URDF <dynamics>" : "MuJoCo <joint>";
  for (const auto& n : f.not_held) err << "warning: " << target << " cannot hold " << n << "\n";
  std::ostringstream o;
  o << "<!-- " << target << " from " << eo.config << " (" << f.method << ", model " << f.model
    << "; SI units: damping N s/m or N m s/rad, friction N or N m)";
  if (!f.not_held.empty()) {
    o << "\n     NOT HELD:";
    for (const auto& n : f.not_held) o << "\n       - " << n;
  }
  o << " -->\n";
  for (std::size_t i = 0; i < f.order.size(); ++i) {
    const JointFriction& jf = f.by_joint.at(f.order[i]);
    if (format == "urdf")
      o << "<!-- joint " << names[i] << ": inside its <joint> element -->\n"
        << "<dynamics damping=\"" << Num(jf.damping) << "\" friction=\"" << Num(jf.friction)
        << "\"/>\n";
    else
      o << "<joint name=\"" << names[i] << "\" damping=\"" << Num(jf.damping)
        << "\" frictionloss=\"" << Num(jf.friction) << "\"/>\n";
  }
  return o.str();
}

}  // namespace

void SetupEmit(CLI::App& app, EmitOptions& o) {
  app.add_option("config", o.config,
                 "controller config (a simulate config, e.g. from design -o); for urdf/mujoco a "
                 "fitted-parameter YAML from identify -o")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--format", o.format,
                 "yaml (default), ros2_control, header (C), urdf (<dynamics>) or mujoco (joint "
                 "damping/frictionloss)")
      ->check(CLI::IsMember({"ros2_control", "header", "yaml", "urdf", "mujoco"}));
  app.add_option("--ros2-controller", o.ros2_controller,
                 "the stock controller of --format ros2_control (default pid_controller)")
      ->check(CLI::IsMember({"pid_controller", "joint_trajectory_controller"}));
  app.add_option("-o,--output", o.output, "write to FILE (default: stdout)");
  app.add_option("--name", o.name,
                 "ROS node name (letters, digits, underscores) / C identifier prefix");
  app.add_option("--joints", o.joints,
                 "joint names, one per axis, comma-separated (default: the plant's)")
      ->delimiter(',')
      ->allow_extra_args(false);
  app.add_option("--set", o.overrides,
                 "override a config field, KEY=VALUE in the field's unit (repeatable)")
      ->allow_extra_args(false);
  app.footer(
      "Examples:\n  adaptune emit weighting.yaml --format header -o gains.h\n"
      "  adaptune emit weighting.yaml --format ros2_control --ros2-controller "
      "joint_trajectory_controller --name xy_controller -o xy.yaml\n"
      "  adaptune emit fitted.yaml --format urdf\n"
      "What a target cannot hold (adaptation law, friction feed-forward, weighting, offsets,\n"
      "asymmetric or LuGre friction) is a warning on stderr and a comment in the output.\n"
      "Exit codes: 0 ok, 2 bad input.");
}

int RunEmit(const EmitOptions& o, std::ostream& out, std::ostream& err) {
  if (!o.output.empty()) CheckOutputPath("-o", o.output);
  std::string text;
  if (o.format == "urdf" || o.format == "mujoco") {
    text = JointSnippet(o.format, o, err);
  } else {
    const SimulationConfig c = LoadSimulationConfig(o.config, o.overrides);
    RequireSlotineLiFamily(c, "emit", "no emitted format holds the RFPT or MRAC laws yet");
    const Resolved r = Resolve(c, o.joints);
    if (o.format == "yaml")
      text = Yaml(r, o.config);
    else if (o.format == "ros2_control")
      text = Ros2Control(r, o, err);
    else if (o.format == "header")
      text = Header(r, o.name, o.config);
    else
      throw std::invalid_argument("--format = " + o.format +
                                  "; expected ros2_control, header, yaml, urdf or mujoco");
  }
  if (o.output.empty())
    out << text;
  else
    WriteAllOrNothing({{o.output, text}});
  return kExitOk;
}

}  // namespace adaptune::cli
