#include "data/sim_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "data/logged_run.h"

namespace adaptune {
namespace {

// Values given as a list (in order) or as a map {name: value} over `names`, starting from
// `defaults`.
std::vector<double> NamedValues(const Field& f, const ParameterList& names,
                                std::vector<double> values) {
  if (!f.IsDefined()) return values;
  if (f.IsSequence() || f.IsScalar()) {
    std::vector<double> v = f.AsDoubles();
    if (v.size() != names.size())
      f.Fail(std::to_string(names.size()) + " values (" + ParameterNames(names) + ")");
    return v;
  }
  if (!f.IsMap()) f.Fail("a list or a map of " + ParameterNames(names));
  for (const auto& key : f.Keys()) {
    const int i = FindParameter(names, key);
    if (i < 0) f[key].FailMessage("unknown parameter; known: " + ParameterNames(names));
    values[i] = f[key].AsDouble();
  }
  return values;
}

// Values of a fitted-parameter file (written by `adaptune identify`, docs/identify.md):
// `parameters: {NAME: {value: V, ...}}` (or NAME: V). Entries whose NAME is in `names` replace
// `values`; with `strict`, any other name is an error. `field` is the config key naming the file.
std::vector<double> ParametersFromFile(const Field& field, const std::string& base_dir,
                                       const ParameterList& names, std::vector<double> values,
                                       bool strict) {
  std::string file = field.AsString();
  if (!std::filesystem::path(file).is_absolute() && !base_dir.empty())
    file = (std::filesystem::path(base_dir) / file).string();
  if (!std::filesystem::exists(file))
    field.FailMessage("cannot read the parameter file " + file + ": no such file");
  const Field root = LoadYamlFile(file, {});
  const Field pf = root["parameters"];
  if (!pf.IsMap()) pf.Fail("a map {NAME: {value: ...}} of fitted parameters");
  for (const auto& key : pf.Keys()) {
    const int i = FindParameter(names, key);
    if (i < 0) {
      if (strict) pf[key].FailMessage("unknown parameter; known: " + ParameterNames(names));
      continue;
    }
    const Field e = pf[key];
    values[static_cast<std::size_t>(i)] = e.IsMap() ? e["value"].AsDouble() : e.AsDouble();
  }
  return values;
}

// One value per axis: a list of NumAxes, or a scalar used for every axis.
std::vector<double> PerAxis(const Field& f, int axes) {
  std::vector<double> v = f.AsDoubles();
  if (v.size() == 1 && axes > 1) v.assign(axes, v[0]);
  if (static_cast<int>(v.size()) != axes) f.Fail(std::to_string(axes) + " values, one per axis");
  return v;
}

FrictionSpec ParseFriction(const Field& f, FrictionSpec spec) {
  f.CheckKeys({"kind", "shape", "smooth_sign_width", "Fc", "Fv", "Fc_neg", "Fv_neg", "Fs", "vs",
               "sigma0", "sigma1", "harmonic", "Fh", "harmonic_period", "harmonic_phase"});
  if (f["kind"].IsDefined()) {
    const FrictionKind kind = [&] {
      try {
        return ParseFrictionKind(f["kind"].AsString(), f["kind"].Path());
      } catch (const std::invalid_argument& e) {
        throw ConfigError(f["kind"].Where() + ": " + e.what());
      }
    }();
    if (kind != spec.kind) spec.names.clear();  // default names belong to the default kind
    spec.kind = kind;
  }
  if (f["shape"].IsDefined()) {
    const std::string s = f["shape"].AsString();
    if (s == "exponential") spec.shape = StribeckShape::kExponential;
    else if (s == "gaussian") spec.shape = StribeckShape::kGaussian;
    else f["shape"].Fail("exponential (exp(-|v|/vs)) or gaussian (exp(-(v/vs)^2))");
  }
  spec.smooth_sign_width = f.Double("smooth_sign_width", spec.smooth_sign_width);
  spec.Fc = f.Double("Fc", spec.Fc);
  spec.Fv = f.Double("Fv", spec.Fv);
  spec.Fc_neg = f.Double("Fc_neg", spec.Fc_neg);
  spec.Fv_neg = f.Double("Fv_neg", spec.Fv_neg);
  spec.Fs = f.Double("Fs", spec.Fs);
  spec.vs = f.Double("vs", spec.vs);
  spec.sigma0 = f.Double("sigma0", spec.sigma0);
  spec.sigma1 = f.Double("sigma1", spec.sigma1);
  const bool had_harmonic = spec.harmonic;
  spec.harmonic = f.Bool("harmonic", spec.harmonic);
  if (spec.harmonic != had_harmonic) spec.names.clear();
  spec.Fh = f.Double("Fh", spec.Fh);
  spec.harmonic_period = f.Double("harmonic_period", spec.harmonic_period);
  spec.harmonic_phase = f.Double("harmonic_phase", spec.harmonic_phase);
  try {
    spec.Validate(f.Path());
  } catch (const std::invalid_argument& e) {
    throw ConfigError(f.Where() + ": " + e.what());
  }
  return spec;
}

template <class Info>
int IndexByName(const std::vector<Info>& items, const std::string& name) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  return -1;
}
template <class Info>
std::string NameList(const std::vector<Info>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i.name;
  return s;
}

std::unique_ptr<Trajectory> ParseTrajectoryBody(const Field& f, const std::string& base_dir) {
  const std::string type = f["type"].IsDefined() ? f["type"].AsString() : "";
  auto wrap = [&](auto make) -> std::unique_ptr<Trajectory> {
    try {
      return make();
    } catch (const ConfigError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      throw ConfigError(f.Where() + ": " + f.Path() + ": " + e.what());
    }
  };
  if (type == "rt_robot_3_10") {
    f.CheckKeys({"type", "duration_s", "cycles"});
    return wrap([&] { return RtRobotTrajectory(f.Double("duration_s", 1.4)); });
  }
  if (type == "xy_table_4_8") {
    f.CheckKeys({"type", "duration_s", "cycles"});
    return wrap([&] { return XyTable48Trajectory(f.Double("duration_s", 1.0)); });
  }
  if (type == "xy_table_5_18") {
    f.CheckKeys({"type", "cycles"});
    // One 4 s cycle; ParseTrajectory repeats it `cycles` times.
    return wrap([&] { return SineTrajectory(XyTable518SineOptions()); });
  }
  if (type == "circle" || type == "xy_table_4_12") {
    f.CheckKeys({"type", "center", "radius", "period_s", "phase_rad", "counterclockwise",
                 "duration_s", "cycles"});
    CircleOptions o;
    if (f["center"].IsDefined()) {
      const auto c = f["center"].AsDoubles();
      if (c.size() != 2) f["center"].Fail("[x, y] in m");
      o.center_x = c[0];
      o.center_y = c[1];
    }
    o.radius = f.Double("radius", o.radius);
    o.period_s = f.Double("period_s", o.period_s);
    o.phase_rad = f.Double("phase_rad", o.phase_rad);
    o.counterclockwise = f.Bool("counterclockwise", o.counterclockwise);
    o.duration_s = f.Double("duration_s", o.duration_s);
    return wrap([&] { return CircleTrajectory(o); });
  }
  if (type == "sine") {
    f.CheckKeys({"type", "axes", "duration_s", "cycles"});
    SineOptions o;
    const Field axes = f["axes"];
    if (!axes.IsSequence() || axes.Size() == 0) axes.Fail("a list with one entry per axis");
    for (std::size_t i = 0; i < axes.Size(); ++i) {
      const Field a = axes.At(i);
      a.CheckKeys({"offset", "amplitude", "frequency_hz", "phase_rad", "waveform"});
      SineAxis s;
      s.offset = a.Double("offset", s.offset);
      s.amplitude = a.Double("amplitude", s.amplitude);
      s.frequency_hz = a.Double("frequency_hz", s.frequency_hz);
      s.phase_rad = a.Double("phase_rad", s.phase_rad);
      const std::string w = a.String("waveform", "sin");
      if (w == "sin") s.waveform = Waveform::kSine;
      else if (w == "cos") s.waveform = Waveform::kCosine;
      else a["waveform"].Fail("sin or cos");
      o.axes.push_back(s);
    }
    o.duration_s = f.Double("duration_s", 0.0);
    return wrap([&] { return SineTrajectory(o); });
  }
  if (type == "quintic") {
    f.CheckKeys({"type", "q0", "q1", "duration_s", "cycles"});
    QuinticOptions o;
    o.q0 = f["q0"].AsDoubles();
    o.q1 = f["q1"].AsDoubles();
    o.duration_s = f.Double("duration_s", o.duration_s);
    return wrap([&] { return QuinticTrajectory(o); });
  }
  if (type == "constant") {
    f.CheckKeys({"type", "q", "duration_s", "cycles"});
    return wrap([&] { return ConstantTrajectory(f["q"].AsDoubles(), f.Double("duration_s", 1.0)); });
  }
  if (type == "piecewise") {
    f.CheckKeys({"type", "segments", "cycles"});
    const Field segs = f["segments"];
    if (!segs.IsSequence() || segs.Size() == 0) segs.Fail("a non-empty list of trajectories");
    std::vector<std::unique_ptr<Trajectory>> parts;
    for (std::size_t i = 0; i < segs.Size(); ++i) parts.push_back(ParseTrajectory(segs.At(i), base_dir));
    return wrap([&] { return PiecewiseTrajectory(std::move(parts)); });
  }
  if (type == "csv" || type == "table") {
    f.CheckKeys({"type", "file", "time", "axes", "velocities", "accelerations", "cycles"});
    std::string file = f["file"].AsString();
    if (!std::filesystem::path(file).is_absolute() && !base_dir.empty())
      file = (std::filesystem::path(base_dir) / file).string();
    LoggedRun run;
    try {
      run = ReadLoggedRun(file);
    } catch (const std::exception& e) {
      throw ConfigError(f["file"].Where() + ": " + f["file"].Path() + ": " + e.what());
    }
    const std::string tname = f.String("time", "t");
    auto get = [&](const Field& names) {
      std::vector<std::vector<double>> cols;
      if (!names.IsDefined()) return cols;
      for (const auto& n : names.AsStrings()) {
        const Channel* c = run.Find(n);
        if (!c)
          names.Fail("channels of " + file + " (available: " + [&] {
            std::string s;
            for (const auto& cn : run.ChannelNames()) s += (s.empty() ? "" : ", ") + cn;
            return s;
          }() + ")");
        cols.push_back(c->values);
      }
      return cols;
    };
    const Channel* tc = run.Find(tname);
    if (!tc) f["time"].Fail("a channel of " + file);
    auto q = get(f["axes"]);
    if (q.empty()) f["axes"].Fail("a list of position channel names, one per axis");
    return wrap([&] {
      return TableTrajectory(tc->values, std::move(q), get(f["velocities"]),
                             get(f["accelerations"]));
    });
  }
  f["type"].Fail(
      "one of rt_robot_3_10, xy_table_4_8, circle (xy_table_4_12), xy_table_5_18, sine, "
      "quintic, constant, piecewise, csv");
}

}  // namespace

std::unique_ptr<Trajectory> ParseTrajectory(const Field& f, const std::string& base_dir) {
  if (!f.IsMap()) f.Fail("a map with a `type` field");
  auto t = ParseTrajectoryBody(f, base_dir);
  int cycles = f.Int("cycles", 1);
  if (f["type"].AsString() == "xy_table_5_18" || cycles != 1) {
    if (cycles < 1) f["cycles"].Fail(">= 1");
    return RepeatedTrajectory(std::move(t), cycles);
  }
  return t;
}

SimulationConfig ParseSimulationConfig(const Field& root) {
  root.CheckKeys({"description", "plant", "controller", "trajectory", "sampling", "integrator",
                  "duration_s", "seed", "divergence", "metrics", "log"});
  SimulationConfig c;
  c.source = root.File();
  c.description = root.String("description", "");
  const std::string base_dir = std::filesystem::path(c.source).parent_path().string();

  // --- plant -------------------------------------------------------------------------------
  const Field pf = root["plant"];
  if (!pf.IsMap()) pf.Fail("a map with at least `model`");
  pf.CheckKeys({"model", "parameters", "parameters_file", "friction", "actuators", "sensors",
               "initial_state"});
  const std::string model = pf["model"].AsString();
  PlantOptions popt;
  try {
    popt = DefaultPlantOptions(model);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(pf["model"].Where() + ": " + e.what());
  }
  std::unique_ptr<Plant> probe = MakePlant(model, popt);  // for coordinate and input names
  if (pf["friction"].IsDefined()) {
    const Field ff = pf["friction"];
    if (!ff.IsMap()) ff.Fail("a map from coordinate name (" + NameList(probe->Coordinates()) + ")");
    for (const auto& key : ff.Keys()) {
      const int j = IndexByName(probe->Coordinates(), key);
      if (j < 0) ff[key].FailMessage("unknown coordinate; known: " + NameList(probe->Coordinates()));
      popt.friction[j] = ParseFriction(ff[key], popt.friction[j]);
    }
  }
  if (pf["actuators"].IsDefined()) {
    const Field af = pf["actuators"];
    if (!af.IsMap()) af.Fail("a map from input name (" + NameList(probe->Inputs()) + ")");
    for (const auto& key : af.Keys()) {
      const int i = IndexByName(probe->Inputs(), key);
      if (i < 0) af[key].FailMessage("unknown input; known: " + NameList(probe->Inputs()));
      const Field a = af[key];
      a.CheckKeys({"lag", "omega_rad_s", "zeta", "saturation"});
      ActuatorSpec& s = popt.actuators[i];
      s.lag = a.Bool("lag", s.lag);
      s.omega_rad_s = a.Double("omega_rad_s", s.omega_rad_s);
      s.zeta = a.Double("zeta", s.zeta);
      s.saturation = a.Double("saturation", s.saturation);
      try {
        s.Validate(a.Path());
      } catch (const std::invalid_argument& e) {
        throw ConfigError(a.Where() + ": " + e.what());
      }
    }
  }
  c.plant = MakePlant(model, popt);
  c.plant_parameters = c.plant->NominalParameters();
  if (pf["parameters_file"].IsDefined())  // only the names the plant has are taken
    c.plant_parameters = ParametersFromFile(pf["parameters_file"], base_dir, c.plant->Parameters(),
                                            c.plant_parameters, false);
  c.plant_parameters = NamedValues(pf["parameters"], c.plant->Parameters(), c.plant_parameters);
  for (std::size_t i = 0; i < c.plant_parameters.size(); ++i) {
    const auto& info = c.plant->Parameters()[i];
    if (!std::isfinite(c.plant_parameters[i]) || c.plant_parameters[i] < info.lower ||
        c.plant_parameters[i] > info.upper) {
      const Field pv = pf["parameters"];
      const Field entry = pv.IsMap() ? pv[info.name] : pv.IsSequence() ? pv.At(i) : pv;
      std::ostringstream rule;
      rule << info.name << " within [" << info.lower << ", " << info.upper << "] " << info.unit;
      (entry.IsDefined() ? entry : pv).Fail(rule.str());
    }
  }
  if (pf["sensors"].IsDefined()) {
    const Field sf = pf["sensors"];
    if (!sf.IsMap())
      sf.Fail("a map from coordinate name (" + NameList(c.plant->Coordinates()) + ")");
    c.options.sensors.assign(c.plant->NumDof(), SensorSpec{});
    for (const auto& key : sf.Keys()) {
      const int j = IndexByName(c.plant->Coordinates(), key);
      if (j < 0) sf[key].FailMessage("unknown coordinate; known: " + NameList(c.plant->Coordinates()));
      const Field s = sf[key];
      s.CheckKeys({"resolution", "noise_std", "velocity_noise_std"});
      SensorSpec& sn = c.options.sensors[j];
      sn.resolution = s.Double("resolution", 0.0);
      sn.noise_std = s.Double("noise_std", 0.0);
      sn.velocity_noise_std = s.Double("velocity_noise_std", 0.0);
      try {
        sn.Validate(s.Path());
      } catch (const std::invalid_argument& e) {
        throw ConfigError(s.Where() + ": " + e.what());
      }
    }
  }
  if (pf["initial_state"].IsDefined()) {
    c.options.initial_state = pf["initial_state"].AsDoubles();
    if (static_cast<int>(c.options.initial_state.size()) != c.plant->NumStates()) {
      std::string names;
      for (const auto& n : c.plant->StateNames()) names += (names.empty() ? "" : ", ") + n;
      pf["initial_state"].Fail(std::to_string(c.plant->NumStates()) + " values (" + names + ")");
    }
  }

  // --- trajectory --------------------------------------------------------------------------
  c.trajectory = ParseTrajectory(root["trajectory"], base_dir);
  if (c.trajectory->NumAxes() != c.plant->NumAxes())
    root["trajectory"].Fail(std::to_string(c.plant->NumAxes()) + " axes for plant " + model +
                            " (it has " + std::to_string(c.trajectory->NumAxes()) + ")");

  // --- controller --------------------------------------------------------------------------
  const Field cf = root["controller"];
  if (!cf.IsMap()) cf.Fail("a map with `type` and `model`");
  cf.CheckKeys({"type", "model", "model_parameters", "model_parameters_file", "gains",
                "gamma_inv", "initial_estimates", "friction_compensation", "motor_weight",
                "end_effector_weight"});
  c.controller_type = cf.String("type", "slotine_li");
  if (c.controller_type != "slotine_li" && c.controller_type != "pd")
    cf["type"].Fail("slotine_li or pd");
  SlotineLiOptions& so = c.controller_options;
  so.model = cf["model"].AsString();
  ParameterList a_info;
  try {
    a_info = RegressorParameters(so.model, cf["model"].Path());
  } catch (const std::invalid_argument& e) {
    throw ConfigError(cf["model"].Where() + ": " + e.what());
  }
  const int axes = static_cast<int>(RegressorAxes(so.model, "controller.model"));
  if (axes != c.plant->NumAxes())
    cf["model"].Fail("a controller model with " + std::to_string(c.plant->NumAxes()) +
                     " axes for plant " + model + " (" + so.model + " has " +
                     std::to_string(axes) + ")");
  c.controller_model_parameters = NominalValues(a_info);
  if (cf["model_parameters_file"].IsDefined())
    c.controller_model_parameters = ParametersFromFile(cf["model_parameters_file"], base_dir,
                                                       a_info, c.controller_model_parameters, true);
  c.controller_model_parameters =
      NamedValues(cf["model_parameters"], a_info, c.controller_model_parameters);
  const Field gf = cf["gains"];
  if (!gf.IsMap()) gf.Fail("a map: {omega0_rad_s, beta, working_point} or {Kd, Lambda} or {Kp, Kd}");
  gf.CheckKeys({"omega0_rad_s", "beta", "working_point", "Kp", "Kd", "Lambda"});
  // One gains form only (a field of another form would be ignored), entries checked here so that
  // the message points at the field.
  auto form = [&](const std::set<std::string>& fields) {
    for (const auto& key : gf.Keys())
      if (!fields.count(key))
        gf[key].FailMessage(
            "does not belong to this gains form; give one of {omega0_rad_s, beta[, "
            "working_point]}, {Kd, Lambda} or {Kp, Kd}");
  };
  auto per_axis = [&](const std::string& key, bool strict) {
    const Field f = gf[key];
    const std::vector<double> v = PerAxis(f, axes);
    for (std::size_t i = 0; i < v.size(); ++i)
      if (strict ? !(v[i] > 0) : !(v[i] >= 0))
        (f.IsSequence() ? f.At(i) : f).Fail(strict ? "> 0" : ">= 0");
    return v;
  };
  try {
    if (gf["omega0_rad_s"].IsDefined()) {
      form({"omega0_rad_s", "beta", "working_point"});
      const auto w0 = per_axis("omega0_rad_s", true);
      const auto beta = per_axis("beta", true);
      const auto inertia = DesignInertia(so.model, c.controller_model_parameters,
                                         gf.Doubles("working_point", {}));
      so.gains = Gains::FromBandwidth(w0, beta, inertia);
    } else if (gf["Lambda"].IsDefined()) {
      form({"Kd", "Lambda"});
      so.gains = Gains::FromKdLambda(per_axis("Kd", true), per_axis("Lambda", false));
    } else if (gf["Kp"].IsDefined()) {
      form({"Kp", "Kd"});
      so.gains = Gains::FromKpKd(per_axis("Kp", false), per_axis("Kd", true));
    } else {
      gf.Fail("omega0_rad_s + beta, or Kd + Lambda, or Kp + Kd");
    }
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(gf.Where() + ": " + e.what());
  }
  const int m = static_cast<int>(a_info.size());
  const std::vector<bool> fr = RegressorFrictionMask(so.model, "controller.model");
  if (c.controller_type == "pd") {
    // PD: tau = -Kd e' - Kp e + f * (friction terms of the model), estimates frozen.
    const double frac = cf.Double("friction_compensation", 0.0);
    if (!(frac >= 0)) cf["friction_compensation"].Fail(">= 0 (fraction of the model's friction)");
    so.a_hat0.assign(m, 0.0);
    for (int j = 0; j < m; ++j)
      if (fr[j]) so.a_hat0[j] = frac * c.controller_model_parameters[j];
    so.gamma_inv.assign(m, 0.0);
    so.adapt = false;
    if (cf["gamma_inv"].IsDefined() || cf["initial_estimates"].IsDefined())
      cf.FailMessage("gamma_inv and initial_estimates belong to type slotine_li, not pd");
  } else {
    if (cf["friction_compensation"].IsDefined())
      cf["friction_compensation"].FailMessage(
          "belongs to type pd; for slotine_li set initial_estimates");
    so.gamma_inv = cf["gamma_inv"].AsDoubles();
    if (static_cast<int>(so.gamma_inv.size()) != m)
      cf["gamma_inv"].Fail(std::to_string(m) + " entries (" + ParameterNames(a_info) + ")");
    for (int j = 0; j < m; ++j)
      if (!(so.gamma_inv[j] >= 0))
        cf["gamma_inv"].At(j).Fail(">= 0 (the adaptation value of " + a_info[j].name + ")");
    const Field ie = cf["initial_estimates"];
    so.a_hat0 = c.controller_model_parameters;  // default: 100 %
    if (ie.IsMap()) {
      // {fraction: f, NAME: value, ...}: f times the model parameters, then named overrides.
      const double frac = ie.Double("fraction", 1.0);
      for (int j = 0; j < m; ++j) so.a_hat0[j] *= frac;
      for (const auto& key : ie.Keys()) {
        if (key == "fraction") continue;
        const int j = FindParameter(a_info, key);
        if (j < 0) ie[key].FailMessage("unknown parameter; known: fraction, " + ParameterNames(a_info));
        so.a_hat0[j] = ie[key].AsDouble();
      }
    } else if (ie.IsDefined()) {
      so.a_hat0 = NamedValues(ie, a_info, so.a_hat0);
    }
    so.adapt = true;
  }
  if (so.model.rfind("mass_coulomb_", 0) == 0) {
    // Generic per-axis models: units follow the plant's driven coordinates (kg or kg m^2;
    // N or N m).
    std::vector<std::string> force_units;
    for (const auto& in : c.plant->Inputs()) {
      const auto& coord = c.plant->Coordinates()[in.dof];
      so.parameter_units.push_back(coord.unit == "rad" ? "kg m^2" : "kg");
      force_units.push_back(coord.force_unit);
    }
    so.parameter_units.insert(so.parameter_units.end(), force_units.begin(), force_units.end());
  }
  FeedbackOptions& fb = c.options.feedback;
  fb.motor_weight = cf.Double("motor_weight", 1.0);
  fb.end_effector_weight = cf.Double("end_effector_weight", 0.0);
  if (!(fb.motor_weight >= 0)) cf["motor_weight"].Fail(">= 0");
  if (!(fb.end_effector_weight >= 0)) cf["end_effector_weight"].Fail(">= 0");
  if (!(fb.motor_weight + fb.end_effector_weight > 0))
    cf["motor_weight"].Fail("motor_weight + end_effector_weight > 0");
  try {
    c.controller = MakeSlotineLi(so, "controller");
  } catch (const std::invalid_argument& e) {
    throw ConfigError(cf.Where() + ": " + e.what());
  }

  // --- run options -------------------------------------------------------------------------
  SimulationOptions& o = c.options;
  o.duration_s = root.Double("duration_s", c.trajectory->Duration());
  if (!(o.duration_s > 0) || !std::isfinite(o.duration_s)) root["duration_s"].Fail("> 0 s, finite");
  const Field sf = root["sampling"];
  sf.CheckKeys({"mode", "period_s", "rate_hz", "velocity"});
  const std::string mode = sf.String("mode", "sampled");
  if (mode == "sampled") o.mode = ControlMode::kSampled;
  else if (mode == "continuous") o.mode = ControlMode::kContinuous;
  else sf["mode"].Fail("sampled or continuous");
  o.sample_period_s = sf.Double("period_s", o.sample_period_s);
  if (sf["rate_hz"].IsDefined()) {
    if (sf["period_s"].IsDefined()) sf["rate_hz"].FailMessage("give period_s or rate_hz, not both");
    const double r = sf["rate_hz"].AsDouble();
    if (!(r > 0)) sf["rate_hz"].Fail("> 0 Hz");
    o.sample_period_s = 1.0 / r;
  }
  if (!(o.sample_period_s > 0)) sf["period_s"].Fail("> 0 s");
  const std::string vel = sf.String("velocity", "state");
  if (vel == "difference") o.velocity_from_difference = true;
  else if (vel != "state") sf["velocity"].Fail("state (measured) or difference (of positions)");
  const Field inf = root["integrator"];
  inf.CheckKeys({"method", "substeps", "step_s", "rel_tol", "abs_tol"});
  const std::string method = inf.String("method", "rk4");
  if (method == "rk4") o.integrator = IntegratorKind::kRk4;
  else if (method == "dopri5") o.integrator = IntegratorKind::kDopri5;
  else inf["method"].Fail("rk4 or dopri5");
  o.substeps = inf.Int("substeps", o.substeps);
  if (o.substeps < 1) inf["substeps"].Fail(">= 1");
  if (o.mode == ControlMode::kSampled && o.integrator == IntegratorKind::kRk4 &&
      inf["step_s"].IsDefined()) {
    // Sampled RK4 steps `substeps` times per period: step_s asks for steps of at most step_s.
    if (inf["substeps"].IsDefined())
      inf["step_s"].FailMessage("sampled RK4 takes substeps or step_s, not both");
    const double h = inf["step_s"].AsDouble();
    if (!(h > 0)) inf["step_s"].Fail("> 0 s");
    const double n = std::ceil(o.sample_period_s / h * (1 - 1e-12));
    if (!(n <= 1e7)) inf["step_s"].Fail("> period_s / 1e7 (at most 1e7 RK4 steps per period)");
    o.substeps = std::max(1, static_cast<int>(n));
  }
  o.step_s = inf.Double("step_s", o.mode == ControlMode::kSampled
                                      ? o.sample_period_s / o.substeps
                                      : o.step_s);
  if (!(o.step_s > 0)) inf["step_s"].Fail("> 0 s");
  o.rel_tol = inf.Double("rel_tol", o.rel_tol);
  o.abs_tol = inf.Double("abs_tol", o.abs_tol);
  if (!(o.rel_tol > 0)) inf["rel_tol"].Fail("> 0");
  if (!(o.abs_tol > 0)) inf["abs_tol"].Fail("> 0");
  const int seed = root.Int("seed", 1);
  if (seed < 0) root["seed"].Fail(">= 0");
  o.seed = static_cast<std::uint64_t>(seed);
  const Field df = root["divergence"];
  df.CheckKeys({"error_bound", "state_bound"});
  o.error_bound = df.Double("error_bound", o.error_bound);
  o.state_bound = df.Double("state_bound", o.state_bound);
  if (!(o.error_bound > 0)) df["error_bound"].Fail("> 0 (output unit)");
  if (!(o.state_bound > 0)) df["state_bound"].Fail("> 0");
  const Field mf = root["metrics"];
  mf.CheckKeys({"window_s"});
  if (mf["window_s"].IsDefined()) {
    const auto w = mf["window_s"].AsDoubles();
    if (w.size() != 2 || !(w[1] > w[0])) mf["window_s"].Fail("[start_s, end_s] with end > start");
    o.window_start_s = w[0];
    o.window_end_s = w[1];
  }
  const Field lf = root["log"];
  lf.CheckKeys({"every"});
  o.log_every = lf.Int("every", 1);
  if (o.log_every < 1) lf["every"].Fail(">= 1");
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(c.source + ": " + e.what());
  }
  return c;
}

SimulationConfig LoadSimulationConfig(const std::string& path,
                                      const std::vector<std::string>& overrides) {
  SimulationConfig c = ParseSimulationConfig(LoadYamlFile(path, overrides));
  c.source = path;
  return c;
}

}  // namespace adaptune
