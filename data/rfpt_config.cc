#include "data/rfpt_config.h"

#include <cmath>
#include <set>

#include "data/config_values.h"
#include "data/sim_config_schema.h"
#include "models/controller_model.h"

namespace adaptune {
namespace {

// The required per-axis values f[key] (a list or one value for all axes), each > 0 (`strict`) or
// >= 0; `unit` (may be empty) is named in the rule; `type` in the message for a missing key.
std::vector<double> RequiredPerAxis(const Field& f, const char* key, int axes, bool strict,
                                    const std::string& unit, const std::string& type) {
  const Field v = f[key];
  if (!v.IsDefined()) f.FailMessage(std::string("missing `") + key + "` for type " + type);
  std::vector<double> out = PerAxis(v, axes);
  const std::string rule =
      std::string(strict ? "> 0" : ">= 0") + (unit.empty() ? "" : " [" + unit + "]");
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i]) || (strict ? !(out[i] > 0) : !(out[i] >= 0)))
      (v.IsSequence() ? v.At(i) : v).Fail(rule);
  return out;
}

// The transformation's squash, K, B and A (rfpt.md §2.1) shared by the SISO law and the novel
// MRAC; `unit` is K's ("acceleration unit", "force unit"), `model_note` the sign rule's premise.
void ParseTransformation(const Field& cf, const std::string& unit, const std::string& model_note,
                         RfptOptions::Squash* squash, double* K, double* B, double* A) {
  const std::string name = cf.String("squash", "tanh");
  if (name == "tanh")
    *squash = RfptOptions::Squash::kTanh;
  else if (name == "sigmoid")
    *squash = RfptOptions::Squash::kSigmoid;
  else
    cf["squash"].Fail("tanh or sigmoid (x / (1 + |x|))");
  *K = cf.Double("K", *K);
  if (!std::isfinite(*K) || *K == 0.0) cf["K"].Fail("finite and != 0 [" + unit + "]");
  *B = cf.Double("B", *B);
  if (*B != 1.0 && *B != -1.0) cf["B"].Fail("+1 or -1");
  if (*B * *K > 0)
    cf["B"].Fail("the sign rule sign(B K) = -1 (" + model_note +
                 "): B = " + std::string(*K < 0 ? "+1" : "-1") + " for this K");
  *A = cf.Double("A", *A);
  if (!(*A > 0) || !std::isfinite(*A)) cf["A"].Fail("> 0 [1 / " + unit + "]");
}

KinematicBlockOptions ParseKinematicBlock(const Field& f, int axes) {
  KinematicBlockOptions k;
  if (!f.IsMap()) f.Fail("a map {type: third_order_pid, Lambda} or {type: pid, P, D, I}");
  const std::string type = f.String("type", "third_order_pid");
  auto per_axis = [&](const char* key, bool strict) {
    return RequiredPerAxis(f, key, axes, strict, "", type);
  };
  if (type == "third_order_pid") {
    schema::CheckKeys(f, SimulateConfigSchema().kinematic);
    k.kind = KinematicBlockOptions::Kind::kThirdOrderPid;
    k.Lambda = per_axis("Lambda", true);
  } else if (type == "pid") {
    schema::CheckKeys(f, SimulateConfigSchema().kinematic);
    k.kind = KinematicBlockOptions::Kind::kPid;
    k.P = per_axis("P", false);
    k.D = per_axis("D", false);
    k.I = per_axis("I", false);
  } else {
    f["type"].Fail("third_order_pid or pid");
  }
  return k;
}

// What both RFPT types share: the model and its parameters, the axes, the kinematic block.
struct CommonPart {
  std::string model;
  std::vector<double> model_parameters;
  int axes = 0;
  std::vector<std::string> axis_names, axis_units, axis_force_units;
  KinematicBlockOptions kinematic;
};

CommonPart ParseCommon(const Field& cf, const Plant& plant, const std::string& base_dir) {
  CommonPart c;
  c.model = cf["model"].AsString();
  ParameterList a_info;
  try {
    a_info = RegressorParameters(c.model, cf["model"].Path());
    c.axes = RegressorAxes(c.model, cf["model"].Path());
  } catch (const std::invalid_argument& e) {
    throw ConfigError(cf["model"].Where() + ": " + e.what());
  }
  if (c.axes != plant.NumAxes())
    cf["model"].Fail("a model with " + std::to_string(plant.NumAxes()) + " axes for plant " +
                     plant.Name() + " (" + c.model + " has " + std::to_string(c.axes) + ")");
  c.model_parameters = NominalValues(a_info);
  if (cf["model_parameters_file"].IsDefined())
    c.model_parameters =
        ParametersFromFile(cf["model_parameters_file"], base_dir, a_info, c.model_parameters, true);
  c.model_parameters = NamedValues(cf["model_parameters"], a_info, c.model_parameters);
  for (int i = 0; i < c.axes; ++i) {
    std::string name = "axis" + std::to_string(i), unit;
    for (const auto& out : plant.Outputs())
      if (out.axis == i) {
        name = out.name;
        unit = out.unit;
        break;
      }
    c.axis_names.push_back(name);
    c.axis_units.push_back(unit);
    c.axis_force_units.push_back(plant.Coordinates()[plant.Inputs()[i].dof].force_unit);
  }
  c.kinematic = ParseKinematicBlock(cf["kinematic"], c.axes);
  return c;
}

double Positive(const Field& f, double fallback, const std::string& unit) {
  const double v = f.IsDefined() ? f.AsDouble() : fallback;
  if (!(v > 0) || !std::isfinite(v)) f.Fail("> 0" + (unit.empty() ? "" : " [" + unit + "]"));
  return v;
}

}  // namespace

RfptOptions ParseRfptOptions(const Field& cf, const Plant& plant, const std::string& base_dir) {
  schema::CheckKeys(cf, SimulateConfigSchema().controller);
  RfptOptions o;
  const CommonPart common = ParseCommon(cf, plant, base_dir);
  const int axes = common.axes;
  o.model = common.model;
  o.model_parameters = common.model_parameters;
  o.axis_names = common.axis_names;
  o.axis_units = common.axis_units;
  o.kinematic = common.kinematic;

  const std::string deformation = cf.String("deformation", "siso");
  if (deformation == "siso")
    o.deformation = RfptOptions::Deformation::kSiso;
  else if (deformation == "none")
    o.deformation = RfptOptions::Deformation::kOff;
  else
    cf["deformation"].Fail("siso (component-wise RFPT) or none (the non-adaptive baseline)");
  ParseTransformation(cf, "acceleration unit", "for a model with the plant's sign, f' > 0",
                      &o.squash, &o.K, &o.B, &o.A);
  o.warmup_cycles = cf.Int("warmup_cycles", o.warmup_cycles);
  if (o.warmup_cycles < 1) cf["warmup_cycles"].Fail(">= 1");
  if (cf["deform_axes"].IsDefined()) {
    const Field d = cf["deform_axes"];
    if (!d.IsSequence() || static_cast<int>(d.Size()) != axes)
      d.Fail(std::to_string(axes) + " booleans, one per axis");
    for (int i = 0; i < axes; ++i) o.deform_axes.push_back(d.At(i).AsBool());
  }
  const Field t = cf["tuning"];
  if (t.IsDefined()) {
    if (!t.IsMap()) t.Fail("a map {alpha_per_s, wait_cycles, eps_goal}");
    schema::CheckKeys(t, SimulateConfigSchema().tuning);
    o.tune_A = true;
    o.alpha_per_s = t.Double("alpha_per_s", o.alpha_per_s);
    if (!(o.alpha_per_s > 0) || !std::isfinite(o.alpha_per_s)) t["alpha_per_s"].Fail("> 0 [1/s]");
    o.tune_wait_cycles = t.Int("wait_cycles", o.tune_wait_cycles);
    if (o.tune_wait_cycles < 3) t["wait_cycles"].Fail(">= 3");
    o.eps_goal = t.Double("eps_goal", o.eps_goal);
    if (!(o.eps_goal > -1 && o.eps_goal < 0)) t["eps_goal"].Fail("in (-1, 0)");
    o.eps_denominator = t.Double("eps_denominator", o.eps_denominator);
    if (!(o.eps_denominator >= 0) || !std::isfinite(o.eps_denominator))
      t["eps_denominator"].Fail(">= 0");
    o.eps_estimator = t.String("estimator", "input_ratio") == "sensitivity"
                          ? RfptOptions::EpsEstimator::kSensitivity
                          : RfptOptions::EpsEstimator::kInputRatio;  // choices: the schema
    o.sensitivity_window_s = t.Double("sensitivity_window_s", o.sensitivity_window_s);
  }
  return o;
}

RfptMimoOptions ParseRfptMimoOptions(const Field& cf, const Plant& plant,
                                     const std::string& base_dir) {
  schema::CheckKeys(cf, SimulateConfigSchema().controller);
  RfptMimoOptions o;
  const CommonPart common = ParseCommon(cf, plant, base_dir);
  o.model = common.model;
  o.model_parameters = common.model_parameters;
  o.axis_names = common.axis_names;
  o.axis_units = common.axis_units;
  o.axis_force_units = common.axis_force_units;
  o.kinematic = common.kinematic;
  if (cf["rough_inertia"].IsDefined()) {
    o.rough_inertia = PerAxis(cf["rough_inertia"], common.axes);
    for (std::size_t i = 0; i < o.rough_inertia.size(); ++i)
      if (!(o.rough_inertia[i] > 0)) cf["rough_inertia"].Fail("entries > 0 [kg or kg m^2]");
  }
  o.adaptive = cf.Bool("adaptive", true);
  const std::string step = cf.String("step", "newton");
  if (step == "newton")
    o.step = RfptMimoOptions::Step::kNewton;
  else if (step == "rotation")
    o.step = RfptMimoOptions::Step::kRotation;
  else
    cf["step"].Fail("newton (W = V Sigma_c^-1 U^T) or rotation (W = V U^T)");
  o.K = Positive(cf["K"], o.K, "acceleration unit");
  o.C_cut = Positive(cf["C_cut"], o.C_cut, "");
  o.alpha_max = Positive(cf["alpha_max"], o.alpha_max, "");
  const Field g = cf["grid"];
  if (g.IsDefined()) {
    if (!g.IsMap()) g.Fail("a map {axes, nodes, range, periodic, gamma}");
    schema::CheckKeys(g, SimulateConfigSchema().grid);
    if (g["axes"].IsDefined()) {
      const Field a = g["axes"];
      if (!a.IsSequence() || a.Size() != 2) a.Fail("two axis indices");
      o.grid_axes = {a.At(0).AsInt(), a.At(1).AsInt()};
      for (std::size_t i = 0; i < 2; ++i)
        if (o.grid_axes[i] < 0 || o.grid_axes[i] >= common.axes)
          a.At(i).Fail("an axis index in [0, " + std::to_string(common.axes) + ")");
      if (o.grid_axes[0] == o.grid_axes[1]) a.Fail("two different axes");
    }
    o.grid_nodes = g.Int("nodes", o.grid_nodes);
    if (o.grid_nodes < 2 || o.grid_nodes > 101) g["nodes"].Fail("in [2, 101]");
    if (g["range"].IsDefined()) {
      const auto r = g["range"].AsDoubles();
      if (r.size() != 2 || !(r[1] > r[0]) || !std::isfinite(r[0]) || !std::isfinite(r[1]))
        g["range"].Fail("[min, max] with max > min [coordinate unit]");
      o.grid_min = r[0];
      o.grid_max = r[1];
    }
    o.grid_periodic = g.Bool("periodic", o.grid_periodic);
    o.gamma = Positive(g["gamma"], o.gamma, "1/unit^2");
  }
  const Field red = cf["reduction"];
  if (red.IsDefined()) {
    if (!red.IsMap()) red.Fail("a map {xi_a_shape, eps1, eps2}");
    schema::CheckKeys(red, SimulateConfigSchema().reduction);
    o.xi_a_shape = red.Double("xi_a_shape", o.xi_a_shape);
    if (!(o.xi_a_shape >= 0) || !std::isfinite(o.xi_a_shape))
      red["xi_a_shape"].Fail(">= 0 (0 = off)");
    o.eps1 = Positive(red["eps1"], o.eps1, "acceleration unit");
    o.eps2 = red.Double("eps2", o.eps2);
    if (!(o.eps2 > 0 && o.eps2 <= 1)) red["eps2"].Fail("in (0, 1]");
  }
  o.beta = cf.Double("beta", o.beta);
  if (!(o.beta >= 0 && o.beta < 1)) cf["beta"].Fail("in [0, 1) (0 = no filter)");
  return o;
}

RfptUnderactuatedOptions ParseRfptUnderactuatedOptions(const Field& cf, const Plant& plant,
                                                       const std::string& base_dir) {
  RfptUnderactuatedOptions o;
  o.rfpt = ParseRfptOptions(cf, plant, base_dir);
  const Field sr = cf["safe_region"];
  if (sr.IsDefined()) {
    if (!sr.IsMap()) sr.Fail("a map {C_per_s, q1_range_rad, target_rad}");
    schema::CheckKeys(sr, SimulateConfigSchema().safe_region);
    o.C_per_s = Positive(sr["C_per_s"], o.C_per_s, "1/s");
    if (sr["q1_range_rad"].IsDefined()) {
      const auto r = sr["q1_range_rad"].AsDoubles();
      if (r.size() != 2 || !(r[1] > r[0]) || !(r[0] > 0) || !(r[1] < M_PI))
        sr["q1_range_rad"].Fail("[low, high] with 0 < low < high < pi (sin q1 > 0 there) [rad]");
      o.safe_low_rad = r[0];
      o.safe_high_rad = r[1];
    }
    o.target_rad = sr.Double("target_rad", o.target_rad);
    if (!std::isfinite(o.target_rad)) sr["target_rad"].Fail("finite [rad]");
  }
  return o;
}

MracOptions ParseMracOptions(const Field& cf, const Plant& plant, const std::string& base_dir) {
  const std::string type = cf.String("type", "rfpt_mrac");
  MracOptions o;
  o.law = type == "mrac_lyapunov" ? MracOptions::Law::kLyapunov : MracOptions::Law::kRfpt;
  schema::CheckKeys(cf, SimulateConfigSchema().controller);
  const CommonPart common = ParseCommon(cf, plant, base_dir);
  o.model = common.model;
  o.model_parameters = common.model_parameters;
  o.axis_names = common.axis_names;
  o.axis_units = common.axis_units;
  o.axis_force_units = common.axis_force_units;
  o.kinematic = common.kinematic;
  o.report_after_s = cf.Double("report_after_s", o.report_after_s);
  if (!(o.report_after_s >= 0) || !std::isfinite(o.report_after_s))
    cf["report_after_s"].Fail(">= 0 [s]");
  if (o.law == MracOptions::Law::kLyapunov) {
    o.Lambda = RequiredPerAxis(cf, "Lambda", common.axes, true, "1/s", type);
    o.Gamma = RequiredPerAxis(cf, "Gamma", common.axes, false, "force unit / position unit", type);
    o.alpha = cf.Double("alpha", o.alpha);
    if (!(o.alpha > 0) || !std::isfinite(o.alpha)) cf["alpha"].Fail("> 0 (a constant factor)");
    return o;
  }
  const std::string deformation = cf.String("deformation", "rfpt");
  if (deformation == "rfpt")
    o.deformation = MracOptions::Deformation::kRfpt;
  else if (deformation == "none")
    o.deformation = MracOptions::Deformation::kOff;
  else
    cf["deformation"].Fail("rfpt (the novel MRAC) or none (the non-adaptive baseline)");
  ParseTransformation(cf, "force unit", "for a reference model with the plant's sign", &o.squash,
                      &o.K, &o.B, &o.A);
  o.warmup_cycles = cf.Int("warmup_cycles", o.warmup_cycles);
  if (o.warmup_cycles < 1) cf["warmup_cycles"].Fail(">= 1");
  const std::string output = cf.String("output", "direct");
  if (output == "direct") {
    o.output = MracOptions::Output::kDirect;
    if (cf["approximate_parameters"].IsDefined())
      cf["approximate_parameters"].FailMessage(
          "approximate_parameters needs output: approximate_model");
  } else if (output == "approximate_model") {
    o.output = MracOptions::Output::kApproximateModel;
    const ParameterList a_info = RegressorParameters(o.model, cf["model"].Path());
    if (!cf["approximate_parameters"].IsDefined())
      cf.FailMessage("missing `approximate_parameters` for output: approximate_model");
    o.approximate_parameters =
        NamedValues(cf["approximate_parameters"], a_info, o.model_parameters);
  } else {
    cf["output"].Fail(
        "direct (Q = Q_Def) or approximate_model (Q = M^ M_ref^-1 (Q_Def - h_ref) + h^)");
  }
  return o;
}

std::unique_ptr<Controller> ParseRfptController(const Field& cf, const Plant& plant,
                                                const std::string& base_dir,
                                                std::vector<double>* model_parameters) {
  const std::string type = cf.String("type", "rfpt");
  const bool mimo = type == "rfpt_mimo";
  try {
    if (type == "rfpt_underactuated") {
      const RfptUnderactuatedOptions o = ParseRfptUnderactuatedOptions(cf, plant, base_dir);
      if (model_parameters) *model_parameters = o.rfpt.model_parameters;
      return MakeRfptUnderactuated(o, "controller");
    }
    if (type == "rfpt_mrac" || type == "mrac_lyapunov") {
      const MracOptions o = ParseMracOptions(cf, plant, base_dir);
      if (model_parameters) *model_parameters = o.model_parameters;
      return MakeMrac(o, "controller");
    }
    if (mimo) {
      const RfptMimoOptions o = ParseRfptMimoOptions(cf, plant, base_dir);
      if (model_parameters) *model_parameters = o.model_parameters;
      return MakeRfptMimo(o, "controller");
    }
    const RfptOptions o = ParseRfptOptions(cf, plant, base_dir);
    if (model_parameters) *model_parameters = o.model_parameters;
    return MakeRfpt(o, "controller");
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(cf.Where() + ": " + e.what());
  }
}

}  // namespace adaptune
