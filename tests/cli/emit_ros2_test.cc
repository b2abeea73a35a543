// `adaptune emit --format ros2_control` against the parameter rules of the stock controllers
// (../shared/spec/ros2_control.md, from ros2_controllers 6.9): a rule checker written from the
// spec's tables checks the emitted pid_controller and joint_trajectory_controller files; what a
// stock controller cannot hold is a warning and a comment, the C header carries it; URDF and
// MuJoCo joint friction from fitted parameters, with warnings for what they cannot hold.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <initializer_list>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

// ---- The rule checker (spec tables) ---------------------------------------------------------

// Walks down a path of map keys; an undefined node when any step is missing (yaml-cpp's
// missing-key "zombie" nodes throw on every type query).
YAML::Node At(const YAML::Node& start, std::initializer_list<std::string> keys) {
  YAML::Node n;
  n.reset(start);
  for (const auto& k : keys) {
    if (!n.IsMap() || !n[k]) return YAML::Node(YAML::NodeType::Undefined);
    n.reset(n[k]);  // (operator= would assign through to the document)
  }
  return n;
}

// A double parameter: a scalar that is a floating-point literal (ROS rejects an integer for a
// double parameter), or absent.
bool IsDouble(const YAML::Node& n) {
  if (!n.IsScalar()) return false;
  static const std::regex kFloat(R"([-+]?(\d+\.\d*|\.\d+|\d+(\.\d*)?[eE][-+]?\d+)|[-+]?\.inf)");
  return std::regex_match(n.Scalar(), kFloat);
}

bool IsStringArray(const YAML::Node& n, bool non_empty, bool unique) {
  if (!n.IsSequence() || (non_empty && n.size() == 0)) return false;
  std::set<std::string> seen;
  for (const auto& e : n) {
    if (!e.IsScalar() || e.Scalar().empty()) return false;
    if (unique && !seen.insert(e.Scalar()).second) return false;
  }
  return true;
}

std::vector<std::string> Strings(const YAML::Node& n) { return n.as<std::vector<std::string>>(); }

// Checks one joint's `gains.<dof>` map; `extra` are the controller's own fields.
void CheckGains(const YAML::Node& gains, const std::string& dof, const std::set<std::string>& extra,
                std::vector<std::string>* errors) {
  static const std::set<std::string> kDoubles = {"p",
                                                 "i",
                                                 "d",
                                                 "u_clamp_max",
                                                 "u_clamp_min",
                                                 "i_clamp_max",
                                                 "i_clamp_min",
                                                 "error_deadband",
                                                 "tracking_time_constant"};
  const YAML::Node g = At(gains, {dof});
  if (!g.IsMap()) {
    errors->push_back("gains." + dof + " missing or not a map");
    return;
  }
  for (const auto& kv : g) {
    const std::string key = kv.first.Scalar();
    const std::string where = "gains." + dof + "." + key;
    if (kDoubles.count(key) || (extra.count(key) && key != "angle_wraparound")) {
      if (!IsDouble(kv.second))
        errors->push_back(where + " = " + kv.second.Scalar() + ": not a double");
    } else if (key == "antiwindup_strategy") {
      static const std::set<std::string> kStrategies = {"back_calculation",
                                                        "conditional_integration", "none"};
      if (!kStrategies.count(kv.second.Scalar())) errors->push_back(where + ": unknown strategy");
    } else if (key == "angle_wraparound" && extra.count(key)) {
      if (kv.second.Scalar() != "true" && kv.second.Scalar() != "false")
        errors->push_back(where + ": not a bool");
    } else {
      errors->push_back(where + ": not a parameter of the controller");
    }
  }
}

// Every rule of the spec for `controller` ("pid_controller" or "joint_trajectory_controller");
// returns the violations (empty = the controller would configure).
std::vector<std::string> CheckRos2File(const std::string& text, const std::string& node,
                                       const std::string& controller) {
  std::vector<std::string> errors;
  const YAML::Node root = YAML::Load(text);
  static const std::regex kNodeName("[A-Za-z_][A-Za-z0-9_]*");
  if (!std::regex_match(node, kNodeName)) errors.push_back("node name " + node + " invalid");
  const std::string type = controller == "pid_controller"
                               ? "pid_controller/PidController"
                               : "joint_trajectory_controller/JointTrajectoryController";
  const YAML::Node cm = At(root, {"controller_manager", "ros__parameters"});
  if (!cm.IsMap()) errors.push_back("controller_manager: ros__parameters: missing");
  const YAML::Node rate = At(cm, {"update_rate"});
  if (rate.IsDefined() && !std::regex_match(rate.Scalar(), std::regex("\\d+")))
    errors.push_back("controller_manager update_rate not an integer");
  const YAML::Node t = At(cm, {node, "type"});
  if (!t.IsScalar() || t.Scalar() != type)
    errors.push_back("controller_manager: " + node + ": type is not " + type);
  const YAML::Node p = At(root, {node, "ros__parameters"});
  if (!p.IsMap()) {
    errors.push_back(node + ": ros__parameters: missing");
    return errors;
  }
  std::vector<std::string> dofs;
  if (controller == "pid_controller") {
    if (!IsStringArray(At(p, {"dof_names"}), true, true))
      errors.push_back("dof_names not a non-empty unique string array");
    else
      dofs = Strings(At(p, {"dof_names"}));
    if (At(p, {"reference_and_state_dof_names"}) &&
        !IsStringArray(At(p, {"reference_and_state_dof_names"}), false, true))
      errors.push_back("reference_and_state_dof_names not unique");
    if (!At(p, {"command_interface"}).IsScalar() || At(p, {"command_interface"}).Scalar().empty())
      errors.push_back("command_interface empty");
    const YAML::Node rs = At(p, {"reference_and_state_interfaces"});
    if (!IsStringArray(rs, true, true) || rs.size() > 2) {
      errors.push_back("reference_and_state_interfaces: not 1 or 2 entries");
    } else if (rs.size() == 2) {
      const std::string a = rs[0].Scalar(), b = rs[1].Scalar();
      if (!((a == "position" && b == "velocity") || (a == "velocity" && b == "acceleration")))
        errors.push_back("reference_and_state_interfaces: " + b + " is not the derivative of " + a);
    }
    for (const auto& d : dofs)
      CheckGains(At(p, {"gains"}), d, {"feedforward_gain", "angle_wraparound"}, &errors);
  } else {
    if (!IsStringArray(At(p, {"joints"}), true, true))
      errors.push_back("joints not a non-empty unique string array");
    else
      dofs = Strings(At(p, {"joints"}));
    static const std::set<std::string> kCommand = {"position", "velocity", "acceleration",
                                                   "effort"};
    static const std::set<std::string> kState = {"position", "velocity", "acceleration"};
    if (!IsStringArray(At(p, {"command_interfaces"}), true, true))
      errors.push_back("command_interfaces empty");
    else
      for (const auto& c : Strings(At(p, {"command_interfaces"})))
        if (!kCommand.count(c)) errors.push_back("command interface " + c + " unknown");
    if (!IsStringArray(At(p, {"state_interfaces"}), true, true))
      errors.push_back("state_interfaces empty");
    else
      for (const auto& s : Strings(At(p, {"state_interfaces"})))
        if (!kState.count(s)) errors.push_back("state interface " + s + " unknown");
    if (At(p, {"gains"})) {
      const auto ci = At(p, {"command_interfaces"}).IsSequence()
                          ? Strings(At(p, {"command_interfaces"}))
                          : std::vector<std::string>{};
      if (ci != std::vector<std::string>{"effort"} && ci != std::vector<std::string>{"velocity"})
        errors.push_back("gains given but the command interface is not effort or velocity");
      for (const auto& d : dofs) CheckGains(At(p, {"gains"}), d, {"ff_velocity_scale"}, &errors);
    }
  }
  if (At(p, {"gains"}).IsMap())
    for (const auto& kv : At(p, {"gains"})) {
      const std::string g = kv.first.Scalar();
      if (std::find(dofs.begin(), dofs.end(), g) == dofs.end())
        errors.push_back("gains." + g + " is not a declared joint");
    }
  return errors;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += e + "\n";
  return s;
}

// ---- Tests ----------------------------------------------------------------------------------

// The number after `prefix` in `text` (NaN when absent), e.g. Number(h, "flex_motor_weight = ").
double Number(const std::string& text, const std::string& prefix) {
  const auto pos = text.find(prefix);
  return pos == std::string::npos ? std::nan("") : std::stod(text.substr(pos + prefix.size()));
}

const char* const kControllers[] = {"pid_controller", "joint_trajectory_controller"};

TEST(EmitRos2, RuleCheckerRejectsTheOldFile) {
  // The layout emitted before (no controller manager section, no type or interfaces).
  const std::string old =
      "xy:\n  ros__parameters:\n    joints: [x, y]\n    update_rate: 125.0\n    gains:\n"
      "      x: {p: 1.0, d: 2.0, i: 0.0}\n      y: {p: 1.0, d: 2.0, i: 0.0}\n";
  for (const char* controller : kControllers)
    EXPECT_FALSE(CheckRos2File(old, "xy", controller).empty()) << controller;
  EXPECT_FALSE(CheckRos2File(old, "my-xy", "pid_controller").empty());
}

TEST(EmitRos2, AdaptiveDesignPassesTheRulesForBothControllers) {
  // The ch. 5 XY-table Slotine-Li config: adaptation law and friction estimates not held.
  const std::string config = Example("xy_table_5_18_adaptive.yaml");
  const SimulationConfig c = LoadSimulationConfig(config);
  for (const char* controller : kControllers) {
    SCOPED_TRACE(controller);
    const CliResult r = RunCli({"emit", config, "--format", "ros2_control", "--ros2-controller",
                                controller, "--name", "xy_controller"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(CheckRos2File(r.out, "xy_controller", controller), std::vector<std::string>{})
        << Join(CheckRos2File(r.out, "xy_controller", controller)) << r.out;
    const YAML::Node p = YAML::Load(r.out)["xy_controller"]["ros__parameters"];
    const std::string joints_key =
        std::string(controller) == "pid_controller" ? "dof_names" : "joints";
    EXPECT_EQ(p[joints_key].as<std::vector<std::string>>(), (std::vector<std::string>{"x", "y"}));
    EXPECT_EQ(At(p, {"gains"})["x"]["p"].as<double>(), c.controller_options.gains.Kp[0]);
    EXPECT_EQ(At(p, {"gains"})["y"]["d"].as<double>(), c.controller_options.gains.Kd[1]);
    EXPECT_EQ(YAML::Load(r.out)["controller_manager"]["ros__parameters"]["update_rate"].as<int>(),
              125);
    EXPECT_TRUE(Has(r.err, "warning: " + std::string(controller) +
                               " cannot hold the Slotine-Li adaptation law"))
        << r.err;
    EXPECT_TRUE(Has(r.err, "--format header")) << r.err;
    EXPECT_TRUE(Has(r.out, "# NOT HELD by " + std::string(controller))) << r.out;
    EXPECT_TRUE(Has(r.out, "Gamma^-1 = [")) << r.out;
  }
}

TEST(EmitRos2, WeightingAndFrictionFeedForwardAreWarnedAndCarriedByTheHeader) {
  const std::string config = Example("xy_flex_4_4_pd_weight_40_60.yaml");
  for (const char* controller : kControllers) {
    const CliResult r =
        RunCli({"emit", config, "--format", "ros2_control", "--ros2-controller", controller});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(CheckRos2File(r.out, "adaptune_controller", controller), std::vector<std::string>{})
        << r.out;
    EXPECT_TRUE(Has(r.err, "motor/end-effector feedback weighting (W_m = 0.4, W_e = 0.6")) << r.err;
    EXPECT_TRUE(Has(r.out, "#   - the motor/end-effector feedback weighting")) << r.out;
  }
  // PD with friction compensation (EMPS): the frozen friction estimates are the feed-forward.
  const CliResult f = RunCli({"emit", Example("emps_quintic_pd.yaml"), "--format", "ros2_control"});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_EQ(CheckRos2File(f.out, "adaptune_controller", "pid_controller"),
            std::vector<std::string>{})
      << f.out;
  EXPECT_TRUE(Has(f.err, "cannot hold the friction feed-forward of the frozen estimates (Fv = "))
      << f.err;
  EXPECT_TRUE(Has(f.out, "#   - the friction feed-forward")) << f.out;

  const CliResult h = RunCli({"emit", config, "--format", "header", "--name", "flex"});
  ASSERT_EQ(h.code, 0) << h.err;
  EXPECT_EQ(Number(h.out, "static const double flex_motor_weight = "), 0.4) << h.out;
  EXPECT_EQ(Number(h.out, "static const double flex_end_effector_weight = "), 0.6) << h.out;
  EXPECT_TRUE(Has(h.out, "tau = Y(q_w, q_w', q_r', q_r'') a_hat - Kd s")) << h.out;

  // The adaptive config's header: the adaptation law and its gains.
  const CliResult a =
      RunCli({"emit", Example("xy_table_5_18_adaptive.yaml"), "--format", "header"});
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_TRUE(Has(a.out, "a_hat' = -Gamma^-1 Y^T s")) << a.out;
  EXPECT_TRUE(Has(a.out, "adaptune_controller_gamma_inv[4] = {")) << a.out;
  EXPECT_TRUE(Has(a.out, "#define ADAPTUNE_CONTROLLER_ADAPTIVE 1")) << a.out;
}

TEST(EmitRos2, BadNodeNameIsRefusedNamingTheValueAndTheRule) {
  const std::string config = Example("xy_table_5_18_adaptive.yaml");
  for (const std::string name : {"my-controller", "2axis", "", "controller_manager"}) {
    const auto dir = TestDir();
    const std::string out = (dir / "c.yaml").string();
    const CliResult r =
        RunCli({"emit", config, "--format", "ros2_control", "--name", name, "-o", out});
    EXPECT_EQ(r.code, 2) << name;
    EXPECT_TRUE(Has(r.err, "--name = ")) << r.err;
    EXPECT_TRUE(Has(r.err, name)) << r.err;
    EXPECT_TRUE(Has(r.err, "expected")) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << name;
  }
  const CliResult r = RunCli({"emit", config, "--format", "ros2_control", "--name", "xy-ctrl"});
  EXPECT_TRUE(Has(r.err, "letters, digits and underscores, not starting with a digit")) << r.err;
  // Joint names replace the plant's, one per axis.
  const CliResult j =
      RunCli({"emit", config, "--format", "ros2_control", "--joints", "joint_x,joint_y"});
  ASSERT_EQ(j.code, 0) << j.err;
  EXPECT_EQ(CheckRos2File(j.out, "adaptune_controller", "pid_controller"),
            std::vector<std::string>{});
  EXPECT_TRUE(Has(j.out, "dof_names: [joint_x, joint_y]")) << j.out;
  EXPECT_EQ(RunCli({"emit", config, "--format", "ros2_control", "--joints", "a"}).code, 2);
  EXPECT_EQ(RunCli({"emit", config, "--format", "ros2_control", "--joints", "a,a"}).code, 2);
}

TEST(EmitJoints, UrdfAndMujocoFromFittedParameters) {
  const auto dir = TestDir();
  // Fitted-parameter YAMLs in the layout `identify -o` writes (docs/identify.md, "Outputs").
  const auto emps = dir / "emps.yaml";
  WriteText(emps,
            "method: idim\nmodel: emps\nregressor: emps\nstatus: ok\nparameters:\n"
            "  M: {value: 95.1, sigma: 0.1, unit: \"kg\"}\n"
            "  Fv: {value: 203.5, sigma: 1.1, unit: \"N s/m\"}\n"
            "  Fc: {value: 20.39, sigma: 0.1, unit: \"N\"}\n"
            "  offset: {value: -3.16, sigma: 0.04, unit: \"N\"}\n");
  const CliResult u = RunCli({"emit", emps.string(), "--format", "urdf", "--joints", "axis"});
  ASSERT_EQ(u.code, 0) << u.err;
  EXPECT_EQ(Number(u.out, "<dynamics damping=\""), 203.5) << u.out;
  EXPECT_EQ(Number(u.out, "\" friction=\""), 20.39) << u.out;
  EXPECT_TRUE(Has(u.out, "joint axis")) << u.out;
  EXPECT_TRUE(Has(u.err, "warning: URDF <dynamics> cannot hold offset = -3.16 N")) << u.err;
  const CliResult m = RunCli({"emit", emps.string(), "--format", "mujoco"});
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(Number(m.out, "<joint name=\"q\" damping=\""), 203.5) << m.out;
  EXPECT_EQ(Number(m.out, "frictionloss=\""), 20.39) << m.out;
  EXPECT_TRUE(Has(m.out, "NOT HELD")) << m.out;

  const auto asym = dir / "asym.yaml";
  WriteText(asym,
            "method: idim\nmodel: emps_asymmetric\nparameters:\n  M: {value: 95, unit: kg}\n"
            "  Fv_pos: {value: 200, unit: N s/m}\n  Fc_pos: {value: 20, unit: N}\n"
            "  Fv_neg: {value: 210, unit: N s/m}\n  Fc_neg: {value: 22, unit: N}\n");
  const CliResult a = RunCli({"emit", asym.string(), "--format", "mujoco"});
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_TRUE(Has(a.out, "damping=\"205.0\" frictionloss=\"21.0\"")) << a.out;
  EXPECT_TRUE(Has(a.err, "asymmetric Coulomb friction of joint q (positive 20, negative 22"))
      << a.err;

  // An output-error fit of a plant with LuGre friction (names of models/friction.cc).
  const auto lugre = dir / "lugre.yaml";
  WriteText(lugre,
            "method: oe\nplant: cart_two_pendulums\nparameters:\n"
            "  Fc_q1: {value: 2.0, unit: N}\n  Fs_q1: {value: 0.5, unit: N}\n"
            "  vs_q1: {value: 0.01, unit: m/s}\n  sigma0_q1: {value: 1e5, unit: N/m}\n"
            "  sigma1_q1: {value: 300, unit: N s/m}\n  Fv_q1: {value: 4.0, unit: N s/m}\n");
  const CliResult l = RunCli({"emit", lugre.string(), "--format", "urdf"});
  ASSERT_EQ(l.code, 0) << l.err;
  EXPECT_EQ(Number(l.out, "<dynamics damping=\""), 4.0) << l.out;
  EXPECT_EQ(Number(l.out, "\" friction=\""), 2.0) << l.out;
  EXPECT_TRUE(Has(l.err, "cannot hold sigma0_q1 = 100000 N/m (Stribeck / LuGre")) << l.err;

  // A file without friction terms, or with a wrong --joints count, is bad input.
  const auto none = dir / "none.yaml";
  WriteText(none, "method: idim\nmodel: emps\nparameters:\n  M: {value: 95, unit: kg}\n");
  const CliResult n = RunCli({"emit", none.string(), "--format", "urdf"});
  EXPECT_EQ(n.code, 2);
  EXPECT_TRUE(Has(n.err, "no viscous or Coulomb friction term")) << n.err;
  EXPECT_EQ(RunCli({"emit", emps.string(), "--format", "urdf", "--joints", "a,b"}).code, 2);
}

}  // namespace
}  // namespace adaptune::cli::testing
