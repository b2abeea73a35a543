#include "data/sim_config.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "data/chain_plant_config.h"
#include "data/config_values.h"
#include "data/logged_run.h"
#include "data/rfpt_config.h"
#include "data/sim_config_schema.h"
#include "models/serial_chain_plant.h"

namespace adaptune {
namespace {

FrictionSpec ParseFriction(const Field& f, FrictionSpec spec) {
  schema::CheckKeys(f, SimulateConfigSchema().friction);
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
    if (s == "exponential")
      spec.shape = StribeckShape::kExponential;
    else if (s == "gaussian")
      spec.shape = StribeckShape::kGaussian;
    else
      f["shape"].Fail("exponential (exp(-|v|/vs)) or gaussian (exp(-(v/vs)^2))");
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
  const bool had_offset = spec.offset;
  spec.offset = f.Bool("offset", spec.offset);
  if (spec.offset != had_offset) spec.names.clear();
  spec.Fo = f.Double("Fo", spec.Fo);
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

// The channels a table trajectory uses, checked in the table's own terms: a bad sample is
// reported at its file, line and channel ("run.csv: channel `t` at sample 12 (line 13): ..."),
// followed by the config field that names the file.
void ValidateTableChannels(const LoggedRun& run, const std::string& time, const Field& f) {
  LoggedRun used;
  used.source = run.source;
  used.source_lines = run.source_lines;
  const Channel* tc = run.Find(time);
  used.Add(tc->name, tc->unit, tc->values);
  for (const char* key : {"axes", "velocities", "accelerations"}) {
    if (!f[key].IsDefined()) continue;
    for (const auto& name : f[key].AsStrings()) {
      const Channel* c = run.Find(name);
      if (c && !used.Find(name)) used.Add(c->name, c->unit, c->values);
    }
  }
  try {
    used.Validate(time);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string(e.what()) + " (the table of " + f["file"].Path() + ", " +
                      f["file"].Where() + ")");
  }
}

// A file named by a trajectory field: absolute, or relative to the config's folder, then to the
// current folder (shared data sets are given relative to the project root).
std::string TrajectoryFile(const Field& f, const std::string& base_dir) {
  namespace fs = std::filesystem;
  const std::string file = f.AsString();
  if (fs::path(file).is_absolute()) {
    if (!fs::exists(file)) f.FailMessage("cannot read " + file + ": no such file");
    return file;
  }
  std::string tried;
  if (!base_dir.empty()) {
    const fs::path p = (fs::path(base_dir) / file).lexically_normal();
    if (fs::exists(p)) return p.string();
    tried = p.string() + ", ";
  }
  if (fs::exists(file)) return file;
  f.FailMessage("cannot read " + file + ": no such file (tried " + tried +
                (fs::current_path() / file).lexically_normal().string() + ")");
}

// The rows of a whitespace-separated text table of numbers (blank lines and text after `#`
// ignored). A token that is no number fails with the file, line and token.
std::vector<std::vector<double>> ReadNumberRows(const Field& f, const std::string& file) {
  std::ifstream in(file);
  if (!in) f.FailMessage("cannot read " + file);
  std::vector<std::vector<double>> rows;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::vector<double> row;
    for (std::string w; words >> w;) {
      double v = 0.0;
      const auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
      if (ec != std::errc() || ptr != w.data() + w.size() || !std::isfinite(v))
        f.FailMessage(file + ":" + std::to_string(line_no) + ": '" + w +
                      "' is not a finite number");
      row.push_back(v);
    }
    if (!row.empty()) rows.push_back(std::move(row));
  }
  return rows;
}

// A list of equal-length lists of numbers (a matrix field of a `fourier` trajectory).
std::vector<std::vector<double>> MatrixField(const Field& f, const std::string& rule) {
  if (!f.IsSequence() || f.Size() == 0) f.Fail(rule);
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < f.Size(); ++i) {
    if (!f.At(i).IsSequence()) f.At(i).Fail(rule);
    rows.push_back(f.At(i).AsDoubles());
  }
  return rows;
}

// `type: fourier` (docs/config.md): the coefficients as matrices in the file or from a
// gen_params-style table (2n rows x L: rows 1..n hold a_{1..L,j}, rows n+1..2n b_{1..L,j}), q0 as
// a list or from a file of n numbers.
FourierOptions ParseFourier(const Field& f, const std::string& base_dir) {
  schema::CheckKeys(f, SimulateConfigSchema().trajectory);
  FourierOptions o;
  if (!f["omega_f_rad_s"].IsDefined()) f["omega_f_rad_s"].Fail("the fundamental in rad/s, > 0");
  o.omega_f_rad_s = f["omega_f_rad_s"].AsDouble();
  o.duration_s = f.Double("duration_s", 0.0);
  const std::string q0_is = f.String("q0_is", "mean");
  if (q0_is == "mean")
    o.offset = FourierOffset::kMean;
  else if (q0_is == "start")
    o.offset = FourierOffset::kStart;
  else
    f["q0_is"].Fail("mean (q0 is the constant term) or start (q(0) = q0)");
  // q0
  if (f["q0_rad"].IsDefined() == f["q0_file"].IsDefined())
    f.FailMessage("give exactly one of q0_rad (a list, one per joint) and q0_file");
  if (f["q0_rad"].IsDefined()) {
    o.q0 = f["q0_rad"].AsDoubles();
  } else {
    const std::string file = TrajectoryFile(f["q0_file"], base_dir);
    for (const auto& row : ReadNumberRows(f["q0_file"], file))
      o.q0.insert(o.q0.end(), row.begin(), row.end());
  }
  // a, b
  const bool matrices = f["a_rad_s"].IsDefined() || f["b_rad_s"].IsDefined();
  if (matrices == f["coefficients_file"].IsDefined())
    f.FailMessage("give either a_rad_s and b_rad_s (n x L lists) or coefficients_file");
  if (matrices) {
    const std::string rule = "a list of n rows (one per joint) of L numbers [rad/s]";
    o.a = MatrixField(f["a_rad_s"], rule);
    o.b = MatrixField(f["b_rad_s"], rule);
  } else {
    const Field cf = f["coefficients_file"];
    const std::string file = TrajectoryFile(cf, base_dir);
    auto rows = ReadNumberRows(cf, file);
    const std::size_t n = o.q0.size();
    if (rows.size() != 2 * n)
      cf.FailMessage(file + " has " + std::to_string(rows.size()) + " rows; expected 2 x " +
                     std::to_string(n) + " (a then b, one row per joint of q0)");
    o.a.assign(rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(n));
    o.b.assign(rows.begin() + static_cast<std::ptrdiff_t>(n), rows.end());
  }
  return o;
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
    schema::CheckKeys(f, SimulateConfigSchema().trajectory);
    return wrap([&] { return RtRobotTrajectory(f.Double("duration_s", 1.4)); });
  }
  if (type == "xy_table_4_8") {
    schema::CheckKeys(f, SimulateConfigSchema().trajectory);
    return wrap([&] { return XyTable48Trajectory(f.Double("duration_s", 1.0)); });
  }
  if (type == "xy_table_5_18") {
    schema::CheckKeys(f, SimulateConfigSchema().trajectory);
    // One 4 s cycle; ParseTrajectory repeats it `cycles` times.
    return wrap([&] { return SineTrajectory(XyTable518SineOptions()); });
  }
  if (type == "circle" || type == "xy_table_4_12") {
    schema::CheckKeys(f, SimulateConfigSchema().trajectory);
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
    schema::CheckKeys(f, SimulateConfigSchema().trajectory);
    SineOptions o;
    const Field axes = f["axes"];
    if (!axes.IsSequence() || axes.Size() == 0) axes.Fail("a list with one entry per axis");
    for (std::size_t i = 0; i < axes.Size(); ++i) {
      const Field a = axes.At(i);
      schema::CheckKeys(a, SimulateConfigSchema().sine_axis);
      SineAxis s;
      s.offset = a.Double("offset", s.offset);
      s.amplitude = a.Double("amplitude", s.amplitude);
      s.frequency_hz = a.Double("frequency_hz", s.frequency_hz);
      s.phase_rad = a.Double("phase_rad", s.phase_rad);
      const std::string w = a.String("waveform", "sin");
      if (w == "sin")
        s.waveform = Waveform::kSine;
      else if (w == "cos")
        s.waveform = Waveform::kCosine;
      else
        a["waveform"].Fail("sin or cos");
      o.axes.push_back(s);
    }
    o.duration_s = f.Double("duration_s", 0.0);
    return wrap([&] { return SineTrajectory(o); });
  }
  if (type == "quintic") {
    schema::CheckKeys(f, SimulateConfigSchema().trajectory);
    QuinticOptions o;
    o.q0 = f["q0"].AsDoubles();
    o.q1 = f["q1"].AsDoubles();
    o.duration_s = f.Double("duration_s", o.duration_s);
    return wrap([&] { return QuinticTrajectory(o); });
  }
  if (type == "constant") {
    schema::CheckKeys(f, SimulateConfigSchema().trajectory);
    return wrap(
        [&] { return ConstantTrajectory(f["q"].AsDoubles(), f.Double("duration_s", 1.0)); });
  }
  if (type == "piecewise") {
    schema::CheckKeys(f, SimulateConfigSchema().trajectory);
    const Field segs = f["segments"];
    if (!segs.IsSequence() || segs.Size() == 0) segs.Fail("a non-empty list of trajectories");
    std::vector<std::unique_ptr<Trajectory>> parts;
    for (std::size_t i = 0; i < segs.Size(); ++i)
      parts.push_back(ParseTrajectory(segs.At(i), base_dir));
    return wrap([&] { return PiecewiseTrajectory(std::move(parts)); });
  }
  if (type == "csv" || type == "table") {
    schema::CheckKeys(f, SimulateConfigSchema().trajectory);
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
    ValidateTableChannels(run, tname, f);
    return wrap([&] {
      return TableTrajectory(tc->values, std::move(q), get(f["velocities"]),
                             get(f["accelerations"]));
    });
  }
  if (type == "fourier") {
    const FourierOptions o = ParseFourier(f, base_dir);
    return wrap([&] { return std::make_unique<FourierTrajectory>(o); });
  }
  f["type"].Fail(
      "one of rt_robot_3_10, xy_table_4_8, circle (xy_table_4_12), xy_table_5_18, sine, "
      "quintic, constant, piecewise, csv, fourier");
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

namespace {

// The `observer:` section (docs/config.md "observer"). `inertia`: the controller model's design
// inertia per input (the default model mass).
ObserverConfig ParseObserver(const Field& f, const Plant& plant, const std::vector<double>& inertia,
                             const SimulationOptions& o) {
  if (!f.IsMap()) f.Fail("a map {type, estimate, axes}");
  schema::CheckKeys(f, SimulateConfigSchema().observer);
  ObserverConfig oc;
  const std::string type = f["type"].AsString();
  if (type == "kalman_one_step")
    oc.type = ObserverConfig::Type::kKalmanOneStep;
  else if (type == "gains")
    oc.type = ObserverConfig::Type::kGains;
  else
    f["type"].Fail("kalman_one_step (gains from Q, R) or gains (K or L given)");
  const std::string est = f.String("estimate", "predicted");
  if (est == "predicted")
    oc.estimate = ObserverSpec::Estimate::kPredicted;
  else if (est == "filtered")
    oc.estimate = ObserverSpec::Estimate::kFiltered;
  else
    f["estimate"].Fail("predicted (x(k|k-1)) or filtered (x(k|k))");
  if (o.mode != ControlMode::kSampled)
    f.FailMessage("the observer runs at the control instants; set sampling.mode: sampled");
  const Field af = f["axes"];
  const auto& coords = plant.Coordinates();
  if (!af.IsMap() || af.Size() == 0)
    af.Fail("a non-empty map from coordinate name (" + NameList(coords) + ")");
  for (const auto& key : af.Keys()) {
    const int j = IndexByName(coords, key);
    if (j < 0) af[key].FailMessage("unknown coordinate; known: " + NameList(coords));
    const Field a = af[key];
    if (!a.IsMap()) a.Fail("a map (docs/config.md, observer)");
    const bool rotary = coords[j].unit == "rad";
    const std::string mass_key = rotary ? "inertia_kg_m2" : "mass_kg";
    const std::string coulomb_key = rotary ? "coulomb_N_m" : "coulomb_N";
    const std::string other_mass = rotary ? "mass_kg" : "inertia_kg_m2";
    const std::string other_coulomb = rotary ? "coulomb_N" : "coulomb_N_m";
    if (a[other_mass].IsDefined())
      a[other_mass].FailMessage("coordinate " + key + " is in " + coords[j].unit + "; use " +
                                mass_key);
    if (a[other_coulomb].IsDefined())
      a[other_coulomb].FailMessage("coordinate " + key + " is in " + coords[j].unit + "; use " +
                                   coulomb_key);
    a.CheckKeys({"input", mass_key, coulomb_key, "Q", "R", "encoder_resolution", "K", "L",
                 "initial_estimate"});
    ObserverAxisConfig ax;
    ax.dof = j;
    ax.input = -1;
    const auto& inputs = plant.Inputs();
    if (a["input"].IsDefined()) {
      ax.input = IndexByName(inputs, a["input"].AsString());
      if (ax.input < 0) a["input"].Fail("an input name (" + NameList(inputs) + ")");
    } else {
      for (std::size_t i = 0; i < inputs.size(); ++i)
        if (inputs[i].dof == j) ax.input = static_cast<int>(i);
      if (ax.input < 0)
        a.FailMessage("no input drives coordinate " + key + "; give `input` (" + NameList(inputs) +
                      ")");
    }
    ax.mass = a.Double(mass_key, inertia.at(ax.input));
    if (!(ax.mass > 0) || !std::isfinite(ax.mass)) a[mass_key].Fail("> 0");
    ax.coulomb = a.Double(coulomb_key, 0.0);
    if (!(ax.coulomb >= 0) || !std::isfinite(ax.coulomb)) a[coulomb_key].Fail(">= 0");
    auto pair = [&](const std::string& k) {
      std::vector<double> v = a[k].AsDoubles();
      if (v.size() != 2) a[k].Fail("[position, velocity] (2 values)");
      for (std::size_t i = 0; i < 2; ++i)
        if (!std::isfinite(v[i])) a[k].At(i).Fail("a finite number");
      return v;
    };
    if (a["initial_estimate"].IsDefined()) ax.initial_estimate = pair("initial_estimate");
    const std::string unit2 = rotary ? "rad^2" : "m^2";
    if (oc.type == ObserverConfig::Type::kKalmanOneStep) {
      for (const char* k : {"K", "L"})
        if (a[k].IsDefined()) a[k].FailMessage("belongs to type gains, not kalman_one_step");
      if (!a["Q"].IsDefined())
        a.FailMessage("missing Q (process noise variance, " + coords[j].force_unit + "^2)");
      ax.Q = a["Q"].AsDouble();
      if (!(ax.Q >= 0) || !std::isfinite(ax.Q)) a["Q"].Fail(">= 0 " + coords[j].force_unit + "^2");
      if (a["R"].IsDefined() && a["encoder_resolution"].IsDefined())
        a["encoder_resolution"].FailMessage("give R or encoder_resolution, not both");
      if (a["R"].IsDefined()) {
        ax.R = a["R"].AsDouble();
        if (!(ax.R > 0) || !std::isfinite(ax.R)) a["R"].Fail("> 0 " + unit2);
      } else {
        // R = 2 q^2 / 12 (MeasurementNoiseFromResolution): q given, else the plant's encoder.
        double q = 0.0;
        if (a["encoder_resolution"].IsDefined()) {
          q = a["encoder_resolution"].AsDouble();
          if (!(q > 0) || !std::isfinite(q)) a["encoder_resolution"].Fail("> 0 " + coords[j].unit);
        } else if (!o.sensors.empty() && o.sensors[j].resolution > 0) {
          q = o.sensors[j].resolution;
        } else {
          a.FailMessage("missing R or encoder_resolution (plant.sensors." + key +
                        ".resolution is not set either)");
        }
        ax.R = 2.0 * q * q / 12.0;
      }
    } else {
      for (const char* k : {"Q", "R", "encoder_resolution"})
        if (a[k].IsDefined()) a[k].FailMessage("belongs to type kalman_one_step, not gains");
      const bool want_l = oc.estimate == ObserverSpec::Estimate::kFiltered;
      const char* need = want_l ? "L" : "K";
      const char* other = want_l ? "K" : "L";
      if (a[other].IsDefined())
        a[other].FailMessage(std::string("belongs to estimate ") +
                             (want_l ? "predicted" : "filtered") + "; give " + need);
      if (!a[need].IsDefined())
        a.FailMessage(std::string("missing ") + need + " (gain [1, 1/s] for estimate " + est + ")");
      (want_l ? ax.L : ax.K) = pair(need);
    }
    oc.axes.push_back(ax);
  }
  return oc;
}

// The `disturbances:` list (docs/config.md "disturbances"). Values are SI (the unit is in the
// key: force_N for a linear input, torque_N_m for a rotary one).
std::vector<DisturbanceSpec> ParseDisturbances(const Field& f, const Plant& plant, bool si_units) {
  std::vector<DisturbanceSpec> out;
  if (!f.IsDefined()) return out;
  if (!si_units)
    f.FailMessage(
        "disturbance values are SI (force_N, torque_N_m); not available with units: mm/mN");
  if (!f.IsSequence()) f.Fail("a list of {input, shape, ...} entries");
  const auto& inputs = plant.Inputs();
  for (std::size_t k = 0; k < f.Size(); ++k) {
    const Field e = f.At(k);
    if (!e.IsMap()) e.Fail("a map {input, shape, ...}");
    DisturbanceSpec d;
    const Field inf = e["input"];
    if (!inf.IsDefined()) e.FailMessage("missing input (one of: " + NameList(inputs) + ")");
    d.input = IndexByName(inputs, inf.AsString());
    if (d.input < 0) inf.Fail("one of the plant inputs: " + NameList(inputs));
    const bool rotary = inputs[d.input].unit == "N m";
    const std::string sfx = rotary ? "_N_m" : "_N";
    const std::string other = rotary ? "_N" : "_N_m";
    const std::string level = rotary ? "torque_N_m" : "force_N";
    const std::string wrong_level = rotary ? "force_N" : "torque_N_m";
    if (e[wrong_level].IsDefined())
      e[wrong_level].FailMessage(
          "input " + inputs[d.input].name + " is " +
          (rotary ? "rotary (N m); give torque_N_m" : "linear (N); give force_N"));
    for (const char* base : {"amplitude", "offset"})
      if (e[std::string(base) + other].IsDefined())
        e[std::string(base) + other].FailMessage("input " + inputs[d.input].name + " is in " +
                                                 inputs[d.input].unit + "; give " + base + sfx);
    const Field sh = e["shape"];
    const std::string shape = sh.IsDefined() ? sh.AsString() : "";
    auto need = [&](const std::string& key) {
      if (!e[key].IsDefined())
        e.FailMessage("missing " + key + " (shape " + shape + ", input " + inputs[d.input].name +
                      ")");
      return e[key].AsDouble();
    };
    d.start_s = e.Double("start_s", 0.0);
    if (shape == "constant") {
      d.shape = DisturbanceSpec::Shape::kConstant;
      e.CheckKeys({"input", "shape", level, "start_s"});
      d.value = need(level);
    } else if (shape == "step") {
      d.shape = DisturbanceSpec::Shape::kStep;
      e.CheckKeys({"input", "shape", level, "start_s", "end_s"});
      d.value = need(level);
      d.end_s = need("end_s");
      if (!(d.end_s > d.start_s)) e["end_s"].Fail("> start_s (" + e["start_s"].ValueText() + ")");
    } else if (shape == "sine") {
      d.shape = DisturbanceSpec::Shape::kSine;
      e.CheckKeys({"input", "shape", "amplitude" + sfx, "frequency_hz", "phase_rad", "offset" + sfx,
                   "start_s"});
      d.amplitude = need("amplitude" + sfx);
      d.frequency_hz = need("frequency_hz");
      d.phase_rad = e.Double("phase_rad", 0.0);
      d.offset = e.Double("offset" + sfx, 0.0);
      if (!(d.frequency_hz >= 0)) e["frequency_hz"].Fail(">= 0");
    } else if (shape == "pulse_train") {
      d.shape = DisturbanceSpec::Shape::kPulseTrain;
      e.CheckKeys({"input", "shape", level, "period_s", "duty", "start_s"});
      d.value = need(level);
      d.period_s = need("period_s");
      d.duty = e.Double("duty", 0.5);
      if (!(d.period_s > 0)) e["period_s"].Fail("> 0");
      if (!(d.duty > 0 && d.duty <= 1)) e["duty"].Fail("in (0, 1]");
    } else if (sh.IsDefined()) {
      sh.Fail("one of constant, step, sine, pulse_train");
    } else {
      e.FailMessage("missing shape (one of constant, step, sine, pulse_train)");
    }
    if (!(d.start_s >= 0)) e["start_s"].Fail(">= 0");
    try {
      d.Validate(f.Path() + "[" + std::to_string(k) + "]");
    } catch (const std::invalid_argument& ex) {
      throw ConfigError(e.Where() + ": " + ex.what());
    }
    out.push_back(d);
  }
  return out;
}

// --- units: {length: mm, force: mN} -------------------------------------------------------
// The config's numbers are converted to SI in the YAML document before the strict reader sees
// them ("convert at the boundary"). Every numeric field is in the config's length/force units
// except those whose key names a unit (mass_kg, coulomb_N, omega_rad_s, period_s, ...), which are
// always in that unit.
struct LengthUnits {
  double length = 1.0;  // m per config length unit (1e-3 for mm)
  double force = 1.0;   // N per config force unit (1e-3 for mN)
  bool IsSi() const { return length == 1.0 && force == 1.0; }
  // SI per config unit for a unit string such as "N s/m", "kg m^2", "rad/s", "N m".
  double Factor(const std::string& unit, const std::string& where) const {
    double f = 1.0;
    bool denominator = false;
    std::string token;
    auto flush = [&] {
      if (token.empty()) return;
      int power = 1;
      std::string base = token;
      if (const auto hat = token.find('^'); hat != std::string::npos) {
        base = token.substr(0, hat);
        power = std::stoi(token.substr(hat + 1));
      }
      double b = 1.0;
      if (base == "m")
        b = length;
      else if (base == "N")
        b = force;
      else if (base != "kg" && base != "s" && base != "rad" && base != "1" && base != "-")
        throw ConfigError(where + ": cannot convert unit '" + unit + "' from units.length/force");
      const double bp = std::pow(b, power);
      f = denominator ? f / bp : f * bp;
      token.clear();
    };
    for (char ch : unit) {
      if (ch == ' ')
        flush();
      else if (ch == '/') {
        flush();
        denominator = true;
      } else {
        token += ch;
      }
    }
    flush();
    return f;
  }
};

// Multiplies a numeric scalar (or every entry of a list, or every value of a map except `skip`)
// by `factor`, in place. Non-numeric values are left for the reader to reject.
void ScaleNode(YAML::Node n, double factor, const std::string& skip = "") {
  if (!n || factor == 1.0) return;
  if (n.IsScalar()) {
    const std::string& text = n.Scalar();
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(text, &used);
    } catch (...) {
      return;
    }
    if (used != text.size() || !std::isfinite(v)) return;
    // Dividing by the exact power of 1000 rounds correctly (800 mm -> 0.8 m exactly as "0.8").
    const double inv = 1.0 / factor;
    const double si =
        std::abs(inv - std::round(inv)) < 1e-9 * inv ? v / std::round(inv) : v * factor;
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.17g", si);
    n = std::string(buf);
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) ScaleNode(n[i], factor);
  } else if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it)
      if (it->first.as<std::string>() != skip) ScaleNode(it->second, factor);
  }
}

// The child `key` of a map node, or an invalid node (never creates the key).
YAML::Node Child(const YAML::Node& n, const std::string& key) {
  if (n && n.IsMap())
    for (auto it = n.begin(); it != n.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  return YAML::Node(YAML::NodeType::Undefined);
}

// Named values (list in `names` order, or map NAME -> value): each scaled by its unit's factor.
void ScaleNamed(YAML::Node n, const std::vector<double>& factors,
                const std::vector<std::string>& names) {
  if (!n) return;
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size() && i < factors.size(); ++i) ScaleNode(n[i], factors[i]);
  } else if (n.IsMap()) {
    for (std::size_t i = 0; i < names.size(); ++i) ScaleNode(Child(n, names[i]), factors[i]);
  } else if (factors.size() == 1) {
    ScaleNode(n, factors[0]);
  }
}

// Reads `units:`; throws ConfigError for bad values.
LengthUnits ParseUnits(const Field& f) {
  LengthUnits u;
  if (!f.IsDefined()) return u;
  if (!f.IsMap()) f.Fail("a map {length: m | mm, force: N | mN}");
  schema::CheckKeys(f, SimulateConfigSchema().units);
  const std::string length = f.String("length", "m");
  if (length == "mm")
    u.length = 1e-3;
  else if (length != "m")
    f["length"].Fail("m or mm");
  // mm with kg and s is coherent with mN (kg mm/s^2): the thesis's App. F units.
  const std::string force = f.String("force", length == "mm" ? "mN" : "N");
  if (force == "mN")
    u.force = 1e-3;
  else if (force != "N")
    f["force"].Fail("N or mN");
  return u;
}

// Stage 1 (before the plant is built): friction, actuators, sensors, controller, trajectory,
// observer, divergence. `probe`: a plant with the model's coordinates and inputs.
void ConvertToSi(YAML::Node root, const Plant& probe, const LengthUnits& u,
                 const std::string& file) {
  const auto& coords = probe.Coordinates();
  auto q_factor = [&](int j) { return u.Factor(coords[j].unit, file); };
  auto v_factor = [&](int j) { return u.Factor(coords[j].velocity_unit, file); };
  auto f_factor = [&](int j) { return u.Factor(coords[j].force_unit, file); };
  YAML::Node plant = Child(root, "plant");
  for (std::size_t j = 0; j < coords.size(); ++j) {
    const int d = static_cast<int>(j);
    const double F = f_factor(d), V = v_factor(d), Q = q_factor(d);
    YAML::Node fr = Child(Child(plant, "friction"), coords[j].name);
    for (const char* k : {"Fc", "Fc_neg", "Fs", "Fh"}) ScaleNode(Child(fr, k), F);
    for (const char* k : {"Fv", "Fv_neg", "sigma1"}) ScaleNode(Child(fr, k), F / V);
    ScaleNode(Child(fr, "sigma0"), F / Q);
    for (const char* k : {"vs", "smooth_sign_width"}) ScaleNode(Child(fr, k), V);
    ScaleNode(Child(fr, "harmonic_period"), Q);
    YAML::Node sn = Child(Child(plant, "sensors"), coords[j].name);
    ScaleNode(Child(sn, "resolution"), Q);
    ScaleNode(Child(sn, "noise_std"), Q);
    ScaleNode(Child(sn, "velocity_noise_std"), V);
    YAML::Node ob = Child(Child(Child(root, "observer"), "axes"), coords[j].name);
    ScaleNode(Child(ob, "Q"), F * F);
    ScaleNode(Child(ob, "R"), Q * Q);
    ScaleNode(Child(ob, "encoder_resolution"), Q);
    YAML::Node ie = Child(ob, "initial_estimate");
    if (ie && ie.IsSequence() && ie.size() == 2) {
      ScaleNode(ie[0], Q);
      ScaleNode(ie[1], V);
    }
  }
  const auto& inputs = probe.Inputs();
  const int axes = static_cast<int>(inputs.size());
  for (int i = 0; i < axes; ++i)
    ScaleNode(Child(Child(Child(plant, "actuators"), inputs[i].name), "saturation"),
              u.Factor(inputs[i].unit, file));
  // Per axis: controller coordinate (driven coordinate) and task (trajectory) units.
  std::vector<double> qc(axes), vc(axes), fc(axes), task(axes, 1.0);
  for (int i = 0; i < axes; ++i) {
    qc[i] = q_factor(inputs[i].dof);
    vc[i] = v_factor(inputs[i].dof);
    fc[i] = f_factor(inputs[i].dof);
    for (const auto& out : probe.Outputs())
      if (out.axis == i) {
        task[i] = u.Factor(out.unit, file);
        break;
      }
  }
  auto per_axis = [&](YAML::Node n, const std::vector<double>& f) {
    if (!n) return;
    if (n.IsSequence())
      for (std::size_t i = 0; i < n.size() && i < f.size(); ++i) ScaleNode(n[i], f[i]);
    else if (std::all_of(f.begin(), f.end(), [&](double x) { return x == f[0]; }))
      ScaleNode(n, f[0]);
    else
      throw ConfigError(file + ": units: give one value per axis (the axes have different units)");
  };
  YAML::Node ctrl = Child(root, "controller");
  {
    YAML::Node g = Child(ctrl, "gains");
    std::vector<double> stiff(axes);
    for (int i = 0; i < axes; ++i) stiff[i] = fc[i] / qc[i];
    per_axis(Child(g, "Kp"), stiff);
    std::vector<double> damp(axes);
    for (int i = 0; i < axes; ++i) damp[i] = fc[i] / vc[i];
    per_axis(Child(g, "Kd"), damp);
    per_axis(Child(g, "working_point"), task);
  }
  if (YAML::Node m = Child(ctrl, "model"); m && m.IsScalar()) {
    const std::string model = m.Scalar();
    ParameterList info;
    try {
      info = RegressorParameters(model, "controller.model");
    } catch (const std::invalid_argument&) {
      info.clear();  // the reader reports the unknown model
    }
    std::vector<double> pf(info.size());
    std::vector<std::string> names;
    for (const auto& p : info) names.push_back(p.name);
    const bool generic = model.rfind("mass_coulomb_", 0) == 0;
    for (std::size_t j = 0; j < info.size(); ++j) {
      if (generic) {
        // P1..PN masses (kg or kg m^2), PN+1..P2N Coulomb levels (force unit of the axis).
        const int n = static_cast<int>(info.size()) / 2;
        const int i = static_cast<int>(j) % n;
        if (i >= axes) continue;
        const auto& coord = coords[inputs[i].dof];
        pf[j] =
            static_cast<int>(j) < n ? u.Factor(coord.unit == "rad" ? "kg m^2" : "kg", file) : fc[i];
      } else {
        pf[j] = u.Factor(info[j].unit, file + ": controller.model " + model);
      }
    }
    ScaleNamed(Child(ctrl, "model_parameters"), pf, names);
    YAML::Node ie = Child(ctrl, "initial_estimates");
    if (ie && ie.IsMap()) {
      for (std::size_t j = 0; j < names.size(); ++j) ScaleNode(Child(ie, names[j]), pf[j]);
    } else {
      ScaleNamed(ie, pf, names);
    }
    // Gamma^-1: a_hat_j' = -gamma_j Y_j s with Y_j = tau / a_j, so gamma_j is in
    // a_j^2 / (tau q' s): factor pf_j^2 / (fc_i vc_i) for the axis i of parameter j; a
    // parameter that appears on several axes (rt_robot) uses axis 0's force x velocity, which
    // is the same for every axis (power).
    YAML::Node gi = Child(ctrl, "gamma_inv");
    if (gi && gi.IsSequence()) {
      const double power = fc.empty() ? 1.0 : fc[0] * vc[0];
      for (std::size_t j = 0; j < gi.size() && j < pf.size(); ++j)
        ScaleNode(gi[j], pf[j] * pf[j] / power);
    }
  }
  // Trajectory numbers of the user-defined types (the thesis trajectories have fixed units).
  std::function<void(YAML::Node)> traj = [&](YAML::Node t) {
    const YAML::Node type = Child(t, "type");
    if (!type || !type.IsScalar()) return;
    const std::string ty = type.Scalar();
    if (ty == "circle" || ty == "xy_table_4_12") {  // given center, radius are in file units
      per_axis(Child(t, "center"), task);
      ScaleNode(Child(t, "radius"), task.empty() ? 1.0 : task[0]);
    } else if (ty == "sine") {
      YAML::Node ax = Child(t, "axes");
      if (ax && ax.IsSequence())
        for (std::size_t i = 0; i < ax.size() && i < task.size(); ++i) {
          ScaleNode(Child(ax[i], "offset"), task[i]);
          ScaleNode(Child(ax[i], "amplitude"), task[i]);
        }
    } else if (ty == "quintic") {
      per_axis(Child(t, "q0"), task);
      per_axis(Child(t, "q1"), task);
    } else if (ty == "constant") {
      per_axis(Child(t, "q"), task);
    } else if (ty == "piecewise") {
      YAML::Node segs = Child(t, "segments");
      if (segs && segs.IsSequence())
        for (std::size_t i = 0; i < segs.size(); ++i) traj(segs[i]);
    }
  };
  traj(Child(root, "trajectory"));
  // divergence.error_bound is in output units: converted when every output has the same unit.
  const auto& outs = probe.Outputs();
  bool same = !outs.empty();
  for (const auto& o : outs) same = same && o.unit == outs[0].unit;
  if (same)
    ScaleNode(Child(Child(root, "divergence"), "error_bound"), u.Factor(outs[0].unit, file));
}

// Stage 2 (the plant is built): plant.parameters by their units, plant.initial_state by the
// state units.
void ConvertPlantVectorsToSi(YAML::Node root, const Plant& plant, const LengthUnits& u,
                             const std::string& file) {
  YAML::Node pf = Child(root, "plant");
  std::vector<double> f;
  std::vector<std::string> names;
  for (const auto& p : plant.Parameters()) {
    f.push_back(u.Factor(p.unit, file + ": plant.parameters." + p.name));
    names.push_back(p.name);
  }
  ScaleNamed(Child(pf, "parameters"), f, names);
  std::vector<double> sf;
  for (const auto& unit : plant.StateUnits())
    sf.push_back(u.Factor(unit, file + ": plant.initial_state"));
  ScaleNamed(Child(pf, "initial_state"), sf, plant.StateNames());
}

// The controller's model as the slotine_li / pd parser needs it: a static regressor by name
// (models/regressors.h) or the plant's serial chain (models/serial_chain_controller.h).
struct ControllerModelView {
  ParameterList info;
  int axes = 0;
  std::vector<bool> friction;
  std::vector<double> nominal;
  std::shared_ptr<const SerialChainControllerModel> chain;
  std::vector<double> DesignInertia(const std::string& model, const std::vector<double>& a,
                                    const std::vector<double>& wp) const {
    return chain ? chain->DesignInertia(a, wp) : adaptune::DesignInertia(model, a, wp);
  }
};

ControllerModelView ResolveControllerModel(
    const Field& cf, const std::string& plant_model,
    const std::shared_ptr<const SerialChainControllerModel>& chain_model,
    const SimulationConfig& c) {
  const std::string name = cf["model"].AsString();
  ControllerModelView v;
  if (name == "serial_chain") {
    if (!chain_model)
      cf["model"].Fail(
          "a plant of model serial_chain (controller.model serial_chain adapts the "
          "plant's chain in its base parameters); plant.model is " +
          plant_model);
    v.chain = chain_model;
    v.info = chain_model->parameters;
    v.axes = chain_model->NumAxes();
    v.friction = chain_model->friction;
    // The default model parameters: the base parameters of the plant as configured.
    v.nominal = chain_model->BaseOf(ChainFullParameters(*c.plant, c.plant_parameters));
    return v;
  }
  try {
    v.info = RegressorParameters(name, cf["model"].Path());
  } catch (const std::invalid_argument& e) {
    throw ConfigError(cf["model"].Where() + ": " + e.what());
  }
  v.axes = static_cast<int>(RegressorAxes(name, "controller.model"));
  v.friction = RegressorFrictionMask(name, "controller.model");
  v.nominal = NominalValues(v.info);
  return v;
}

// The `controller:` section of types slotine_li and pd (docs/config.md): the model, its
// parameters, the gains, Gamma^-1, initial estimates and the feedback weighting.
void ParseSlotineLiController(const Field& cf, const std::string& model,
                              const std::string& base_dir,
                              const std::shared_ptr<const SerialChainControllerModel>& chain_model,
                              SimulationConfig& c) {
  schema::CheckKeys(cf, SimulateConfigSchema().controller);
  SlotineLiOptions& so = c.controller_options;
  so.model = cf["model"].AsString();
  const ControllerModelView view = ResolveControllerModel(cf, model, chain_model, c);
  const ParameterList& a_info = view.info;
  const int axes = view.axes;
  if (axes != c.plant->NumAxes())
    cf["model"].Fail("a controller model with " + std::to_string(c.plant->NumAxes()) +
                     " axes for plant " + model + " (" + so.model + " has " + std::to_string(axes) +
                     ")");
  c.controller_model_parameters = view.nominal;
  if (cf["model_parameters_file"].IsDefined())
    c.controller_model_parameters = ParametersFromFile(cf["model_parameters_file"], base_dir,
                                                       a_info, c.controller_model_parameters, true);
  c.controller_model_parameters =
      NamedValues(cf["model_parameters"], a_info, c.controller_model_parameters);
  const Field gf = cf["gains"];
  if (!gf.IsMap())
    gf.Fail("a map: {omega0_rad_s, beta, working_point} or {Kd, Lambda} or {Kp, Kd}");
  schema::CheckKeys(gf, SimulateConfigSchema().gains);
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
      std::vector<double> wp = gf.Doubles("working_point", {});
      if (view.chain && wp.empty()) {  // a chain's design point: the trajectory's start
        std::vector<double> qd(axes), qdd(axes);
        wp.resize(axes);
        c.trajectory->Evaluate(0.0, wp.data(), qd.data(), qdd.data());
      }
      const auto inertia = view.DesignInertia(so.model, c.controller_model_parameters, wp);
      // The gains scale with the model's inertia: a non-positive one is the model parameters'
      // fault, not the gains'.
      for (std::size_t i = 0; i < inertia.size(); ++i) {
        if (inertia[i] > 0) continue;
        const Field mp = cf["model_parameters"];
        const Field& at = mp.IsDefined() ? mp : gf;
        at.FailMessage("the inertia of axis " + std::to_string(i) + " of controller.model " +
                       so.model + " is " + FormatValue(inertia[i]) +
                       " with these model parameters; expected > 0 (the omega0_rad_s gains are "
                       "Kp = omega0^2 x inertia, Kd = 2 beta omega0 x inertia)");
      }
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
  const std::vector<bool>& fr = view.friction;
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
    if (view.chain && so.gamma_inv.size() == 1)  // one value for every base parameter
      so.gamma_inv.assign(m, so.gamma_inv[0]);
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
        if (j < 0)
          ie[key].FailMessage("unknown parameter; known: fraction, " + ParameterNames(a_info));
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
    if (view.chain) {
      c.chain_controller_model = view.chain;
      c.controller = MakeSerialChainSlotineLi(so, view.chain, "controller");
    } else {
      c.controller = MakeSlotineLi(so, "controller");
    }
  } catch (const std::invalid_argument& e) {
    throw ConfigError(cf.Where() + ": " + e.what());
  }
}

}  // namespace

SimulationConfig ParseSimulationConfig(const Field& root) {
  // The whole document against the schema first: unknown keys, types, ranges and choices
  // (data/sim_config_schema.h); what follows reads the values and checks what depends on the plant.
  schema::Validate(root, SimulateConfigSchema().root);
  SimulationConfig c;
  c.source = root.File();
  const LengthUnits units = ParseUnits(root["units"]);
  c.length_unit = units.length == 1.0 ? "m" : "mm";
  c.force_unit = units.force == 1.0 ? "N" : "mN";
  c.description = root.String("description", "");
  const std::string base_dir = std::filesystem::path(c.source).parent_path().string();

  // --- plant -------------------------------------------------------------------------------
  const Field pf = root["plant"];
  if (!pf.IsMap()) pf.Fail("a map with at least `model`");
  const std::string model = pf["model"].AsString();
  const bool is_chain = model == "serial_chain";
  schema::CheckKeys(pf, SimulateConfigSchema().plant);
  ChainPlantConfig chain;
  PlantOptions popt;
  if (is_chain) {
    if (!units.IsSi()) root["units"].FailMessage("plant.model serial_chain takes SI configs only");
    chain = ParseChainPlant(pf, base_dir);
    popt = SerialChainPlantOptions(*chain.chain);
  } else {
    try {
      popt = DefaultPlantOptions(model);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(pf["model"].Where() + ": " + e.what() +
                        ", or serial_chain (with plant.chain: PATH)");
    }
  }
  auto make_plant = [&](const PlantOptions& o) {
    if (!is_chain) return MakePlant(model, o);
    try {
      return MakeSerialChainPlant(chain.chain, o, pf["chain"].Path());
    } catch (const std::invalid_argument& e) {
      throw ConfigError(pf["chain"].Where() + ": " + e.what());
    }
  };
  std::unique_ptr<Plant> probe = make_plant(popt);  // for coordinate and input names
  if (!units.IsSi()) ConvertToSi(root.Node(), *probe, units, c.source);
  if (pf["friction"].IsDefined()) {
    const Field ff = pf["friction"];
    if (!ff.IsMap()) ff.Fail("a map from coordinate name (" + NameList(probe->Coordinates()) + ")");
    for (const auto& key : ff.Keys()) {
      const int j = IndexByName(probe->Coordinates(), key);
      if (j < 0)
        ff[key].FailMessage("unknown coordinate; known: " + NameList(probe->Coordinates()));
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
      schema::CheckKeys(a, SimulateConfigSchema().actuator);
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
  c.plant = make_plant(popt);
  if (!units.IsSi()) {
    ConvertPlantVectorsToSi(root.Node(), *c.plant, units, c.source);
    // The document now holds SI values (the conversion works on the caller's YAML tree): say so,
    // so that parsing the same tree again (design builds every scenario from its parsed base)
    // does not convert a second time.
    YAML::Node u = root.Node()["units"];
    u["length"] = "m";
    u["force"] = "N";
  }
  c.plant_parameters = c.plant->NominalParameters();
  if (pf["parameters_file"].IsDefined() && is_chain)  // base parameters + friction
    c.plant_parameters = ChainParametersFromFile(pf["parameters_file"], base_dir, chain, *c.plant,
                                                 c.plant_parameters);
  else if (pf["parameters_file"].IsDefined())  // only the names the plant has are taken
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
      if (j < 0)
        sf[key].FailMessage("unknown coordinate; known: " + NameList(c.plant->Coordinates()));
      const Field s = sf[key];
      schema::CheckKeys(s, SimulateConfigSchema().sensor);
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
  c.controller_type = cf.String("type", "slotine_li");
  if (c.controller_type == "rfpt" || c.controller_type == "rfpt_mimo" ||
      c.controller_type == "rfpt_underactuated" || c.controller_type == "rfpt_mrac" ||
      c.controller_type == "mrac_lyapunov") {
    if (units.length != 1.0 || units.force != 1.0)
      root["units"].FailMessage("controller type " + c.controller_type +
                                " takes SI configs only (units: m, N)");
    c.controller = ParseRfptController(cf, *c.plant, base_dir, &c.controller_model_parameters);
  } else if (c.controller_type == "slotine_li" || c.controller_type == "pd") {
    ParseSlotineLiController(cf, model, base_dir, chain.model, c);
  } else {
    cf["type"].Fail(
        "slotine_li, pd, rfpt, rfpt_mimo, rfpt_underactuated, rfpt_mrac or mrac_lyapunov");
  }

  // --- run options -------------------------------------------------------------------------
  SimulationOptions& o = c.options;
  o.duration_s = root.Double("duration_s", c.trajectory->Duration());
  if (!(o.duration_s > 0) || !std::isfinite(o.duration_s)) root["duration_s"].Fail("> 0 s, finite");
  const Field sf = root["sampling"];
  schema::CheckKeys(sf, SimulateConfigSchema().sampling);
  const std::string mode = sf.String("mode", "sampled");
  if (mode == "sampled")
    o.mode = ControlMode::kSampled;
  else if (mode == "continuous")
    o.mode = ControlMode::kContinuous;
  else
    sf["mode"].Fail("sampled or continuous");
  o.sample_period_s = sf.Double("period_s", o.sample_period_s);
  if (sf["rate_hz"].IsDefined()) {
    if (sf["period_s"].IsDefined()) sf["rate_hz"].FailMessage("give period_s or rate_hz, not both");
    const double r = sf["rate_hz"].AsDouble();
    if (!(r > 0)) sf["rate_hz"].Fail("> 0 Hz");
    o.sample_period_s = 1.0 / r;
  }
  if (!(o.sample_period_s > 0)) sf["period_s"].Fail("> 0 s");
  const std::string vel = sf.String("velocity", "state");
  if (vel == "difference")
    o.velocity_from_difference = true;
  else if (vel != "state")
    sf["velocity"].Fail("state (measured) or difference (of positions)");
  const Field inf = root["integrator"];
  schema::CheckKeys(inf, SimulateConfigSchema().integrator);
  const std::string method = inf.String("method", "rk4");
  if (method == "rk4")
    o.integrator = IntegratorKind::kRk4;
  else if (method == "dopri5")
    o.integrator = IntegratorKind::kDopri5;
  else if (method == "euler")
    o.integrator = IntegratorKind::kEuler;
  else
    inf["method"].Fail("rk4, euler or dopri5");
  o.substeps = inf.Int("substeps", o.substeps);
  if (o.substeps < 1) inf["substeps"].Fail(">= 1");
  const bool fixed_step =
      o.integrator == IntegratorKind::kRk4 || o.integrator == IntegratorKind::kEuler;
  if (o.mode == ControlMode::kSampled && fixed_step && inf["step_s"].IsDefined()) {
    // Sampled RK4 / Euler steps `substeps` times per period: step_s asks for steps of at most
    // step_s.
    if (inf["substeps"].IsDefined())
      inf["step_s"].FailMessage("sampled " + std::string(method == "rk4" ? "RK4" : "Euler") +
                                " takes substeps or step_s, not both");
    const double h = inf["step_s"].AsDouble();
    if (!(h > 0)) inf["step_s"].Fail("> 0 s");
    const double n = std::ceil(o.sample_period_s / h * (1 - 1e-12));
    if (!(n <= 1e7)) inf["step_s"].Fail("> period_s / 1e7 (at most 1e7 RK4 steps per period)");
    o.substeps = std::max(1, static_cast<int>(n));
  }
  o.step_s = inf.Double(
      "step_s", o.mode == ControlMode::kSampled ? o.sample_period_s / o.substeps : o.step_s);
  if (!(o.step_s > 0)) inf["step_s"].Fail("> 0 s");
  o.rel_tol = inf.Double("rel_tol", o.rel_tol);
  o.abs_tol = inf.Double("abs_tol", o.abs_tol);
  if (!(o.rel_tol > 0)) inf["rel_tol"].Fail("> 0");
  if (!(o.abs_tol > 0)) inf["abs_tol"].Fail("> 0");
  const int seed = root.Int("seed", 1);
  if (seed < 0) root["seed"].Fail(">= 0");
  o.seed = static_cast<std::uint64_t>(seed);
  const Field df = root["divergence"];
  schema::CheckKeys(df, SimulateConfigSchema().divergence);
  o.error_bound = df.Double("error_bound", o.error_bound);
  o.state_bound = df.Double("state_bound", o.state_bound);
  if (!(o.error_bound > 0)) df["error_bound"].Fail("> 0 (output unit)");
  if (!(o.state_bound > 0)) df["state_bound"].Fail("> 0");
  const Field mf = root["metrics"];
  schema::CheckKeys(mf, SimulateConfigSchema().metrics);
  // Sampled mode: the error between the control instants too (default on).
  o.inter_sample_metrics = mf.Bool("inter_sample", o.mode == ControlMode::kSampled);
  if (o.inter_sample_metrics && o.mode != ControlMode::kSampled)
    mf["inter_sample"].Fail("false in sampling.mode = continuous (every point is a sample)");
  if (mf["window_s"].IsDefined()) {
    const auto w = mf["window_s"].AsDoubles();
    if (w.size() != 2 || !(w[1] > w[0])) mf["window_s"].Fail("[start_s, end_s] with end > start");
    o.window_start_s = w[0];
    o.window_end_s = w[1];
  }
  const Field lf = root["log"];
  schema::CheckKeys(lf, SimulateConfigSchema().log);
  o.log_every = lf.Int("every", 1);
  if (o.log_every < 1) lf["every"].Fail(">= 1");
  o.disturbances = ParseDisturbances(root["disturbances"], *c.plant, units.IsSi());
  if (root["observer"].IsDefined()) {
    // The observer's design inertia from the controller's model at the gains' working point.
    const Field gf = cf["gains"];
    std::vector<double> inertia;
    try {
      if (c.chain_controller_model)
        inertia = c.chain_controller_model->DesignInertia(c.controller_model_parameters,
                                                          gf.Doubles("working_point", {}));
      else
        inertia = DesignInertia(c.controller->Name(), c.controller_model_parameters,
                                c.controller->IsDiscreteTime() ? std::vector<double>{}
                                                               : gf.Doubles("working_point", {}));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(gf.Where() + ": " + e.what());
    }
    c.observer = ParseObserver(root["observer"], *c.plant, inertia, c.options);
  }
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(c.source + ": " + e.what());
  }
  return c;
}

void RequireSlotineLiFamily(const SimulationConfig& c, const std::string& command,
                            const std::string& why) {
  if (c.controller_type == "slotine_li" || c.controller_type == "pd") return;
  throw ConfigError(c.source + ": controller.type = " + c.controller_type + "; " + command +
                    " takes slotine_li or pd only: " + why);
}

SimulationConfig LoadSimulationConfig(const std::string& path,
                                      const std::vector<std::string>& overrides) {
  SimulationConfig c = ParseSimulationConfig(LoadYamlFile(path, overrides));
  c.source = path;
  return c;
}

}  // namespace adaptune
