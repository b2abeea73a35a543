#include "identify/identify_spec.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "data/chain_plant_config.h"
#include "data/logged_run.h"
#include "data/sha256.h"
#include "data/sim_config_schema.h"
#include "identify/identify_spec_schema.h"
#include "models/plant.h"
#include "models/serial_chain_plant.h"

namespace adaptune {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

// A scale given as a number or as the name of a run scalar.
void ReadScale(const Field& f, double* value, std::string* scalar) {
  if (!f.IsDefined()) return;
  if (!f.IsScalar()) f.Fail("a number or the name of a scalar stored in the run");
  double v = 0.0;
  if (YAML::convert<double>::decode(f.Node(), v)) {
    *value = f.AsDouble();
    if (*value == 0.0) f.Fail("a non-zero number");
  } else {
    *scalar = f.AsString();
  }
}

// The YAML spelling of a double that reads back exactly (.nan / .inf for the special values).
std::string Yd(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

nlohmann::json Jd(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json MatrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(Jd(m(i, k)));
    j.push_back(row);
  }
  return j;
}

nlohmann::json CorrelationJson(const CorrelationTest& t) {
  nlohmann::json values = nlohmann::json::array();
  for (double v : t.values) values.push_back(Jd(v));
  nlohmann::json j = {{"first_lag", t.first_lag},
                      {"values", values},
                      {"band", Jd(t.band)},
                      {"lags_outside", t.lags_outside},
                      {"lags", t.Lags()},
                      {"statistic", Jd(t.statistic)},
                      {"dof", t.dof},
                      {"p_value", Jd(t.p_value)},
                      {"passes", t.passes}};
  if (!t.input.empty()) j["input"] = t.input;
  return j;
}

nlohmann::json QualityJson(const FitQuality& q) {
  nlohmann::json j = {{"signal", q.signal},
                      {"unit", q.unit},
                      {"samples", q.num_samples},
                      {"residual_rms", Jd(q.residual_rms)},
                      {"relative_error_pct", Jd(q.relative_error_pct)},
                      {"fit_pct", Jd(q.fit_pct)}};
  if (q.analysed) {
    const ResidualAnalysis& a = q.residuals;
    nlohmann::json inputs = nlohmann::json::array();
    for (const auto& t : a.independence) inputs.push_back(CorrelationJson(t));
    j["residual_analysis"] = {
        {"confidence", a.confidence},
        {"whiteness", CorrelationJson(a.whiteness)},
        {"independence",
         {{"independent", a.independent},
          {"p_value_bonferroni", Jd(a.independence_p)},
          {"worst_input",
           a.worst_input >= 0
               ? nlohmann::json(a.independence[static_cast<std::size_t>(a.worst_input)].input)
               : nlohmann::json(nullptr)},
          {"inputs", inputs}}}};
  }
  return j;
}

const char* LossName(IdimLoss l) {
  switch (l) {
    case IdimLoss::kHuber:
      return "huber";
    case IdimLoss::kCauchy:
      return "cauchy";
    case IdimLoss::kSoftL1:
      return "soft_l1";
    case IdimLoss::kSquared:
      break;
  }
  return "squared";
}

// The rows of one axis of a regression (in time order) and their times.
struct AxisRows {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  std::vector<double> t_s;
};
AxisRows RowsOfAxis(const Regression& reg, int axis) {
  std::vector<Eigen::Index> rows;
  for (Eigen::Index k = 0; k < reg.X.rows(); ++k)
    if (reg.row_axis[static_cast<std::size_t>(k)] == axis) rows.push_back(k);
  AxisRows out;
  out.X.resize(static_cast<Eigen::Index>(rows.size()), reg.X.cols());
  out.y.resize(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    out.X.row(static_cast<Eigen::Index>(k)) = reg.X.row(rows[k]);
    out.y(static_cast<Eigen::Index>(k)) = reg.y(rows[k]);
    out.t_s.push_back(static_cast<std::size_t>(rows[k]) < reg.row_time_s.size()
                          ? reg.row_time_s[static_cast<std::size_t>(rows[k])]
                          : std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

// --- the oe: section ---------------------------------------------------------------------------

template <class Info>
std::string NameList(const std::vector<Info>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i.name;
  return out;
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// `CHANNEL` or `{channel: CHANNEL, scale: NUMBER | SCALAR}`.
ScaledChannel ReadScaledChannel(const Field& f) {
  ScaledChannel c;
  if (f.IsScalar()) {
    c.channel = f.AsString();
  } else {
    if (!f.IsMap()) f.Fail("a channel name or {channel, scale}");
    f.CheckKeys({"channel", "scale"});
    c.channel = f["channel"].AsString();
    ReadScale(f["scale"], &c.scale, &c.scale_scalar);
  }
  if (c.channel.empty()) f.Fail("a channel name");
  return c;
}

// A map {NAME: CHANNEL | {channel, scale}} over `known` names (plant outputs or inputs).
std::vector<std::pair<std::string, ScaledChannel>> ReadChannelMap(
    const Field& f, const std::vector<std::string>& known, const std::string& what) {
  std::vector<std::pair<std::string, ScaledChannel>> out;
  if (!f.IsDefined()) return out;
  if (!f.IsMap() || f.Size() == 0)
    f.Fail("a map {" + what + " name: channel or {channel, scale}} (" + what +
           "s: " + JoinNames(known) + ")");
  for (const auto& key : f.Keys()) {
    if (std::find(known.begin(), known.end(), key) == known.end())
      f[key].FailMessage("unknown " + what + "; known: " + JoinNames(known));
    out.emplace_back(key, ReadScaledChannel(f[key]));
  }
  return out;
}

// A gain of the cascade: a number > 0 or the name of a run scalar.
void ReadGain(const Field& f, double* value, std::string* scalar) {
  if (!f.IsDefined()) return;
  ReadScale(f, value, scalar);
  if (scalar->empty() && !(*value > 0.0 && std::isfinite(*value)))
    f.Fail("> 0, or the name of a scalar stored in the run");
}

// `covariance: hac | classical` (default hac) and `hac_bandwidth_samples: auto | S` of the idim
// section or the oe options.
void ReadSigmaCovariance(const Field& f, SigmaCovariance* covariance, HacOptions* hac) {
  const std::string cov = f.String("covariance", "hac");
  if (cov == "classical")
    *covariance = SigmaCovariance::kClassical;
  else if (cov == "hac")
    *covariance = SigmaCovariance::kHac;
  else
    f["covariance"].Fail("classical or hac");
  const Field bw = f["hac_bandwidth_samples"];
  if (bw.IsDefined() && !(bw.IsScalar() && bw.AsString() == "auto")) {
    hac->bandwidth = bw.AsDouble();
    if (!(hac->bandwidth >= 0.0) || !std::isfinite(hac->bandwidth))
      bw.Fail("auto or a number >= 0 [samples]");
  }
}

// `residual_analysis: {max_lags, confidence}` of the idim section or the oe options.
void ReadResidualAnalysis(const Field& raf, ResidualAnalysisOptions* o) {
  schema::CheckKeys(raf, IdentifySpecSchema().residual_analysis);
  o->max_lags = raf.Int("max_lags", 25);
  if (o->max_lags < 1) raf["max_lags"].Fail(">= 1");
  o->confidence = raf.Double("confidence", 0.99);
  if (!(o->confidence > 0.0 && o->confidence < 1.0)) raf["confidence"].Fail("in (0, 1)");
}

nlohmann::json SigmaCovarianceJson(SigmaCovariance covariance, const HacOptions& hac) {
  return {{"covariance", covariance == SigmaCovariance::kHac ? "hac" : "classical"},
          {"hac_bandwidth_samples",
           std::isnan(hac.bandwidth) ? nlohmann::json("auto") : nlohmann::json(hac.bandwidth)}};
}

// A channel map sorted into the order of `names` (a plant's inputs or coordinates).
std::vector<std::pair<std::string, ScaledChannel>> InPlantOrder(
    std::vector<std::pair<std::string, ScaledChannel>> map, const std::vector<std::string>& names) {
  auto index = [&](const std::string& n) { return std::find(names.begin(), names.end(), n); };
  std::stable_sort(map.begin(), map.end(),
                   [&](const auto& a, const auto& b) { return index(a.first) < index(b.first); });
  return map;
}

// `oe.pd: {Kp, Kd}` of excitation joint_pd: one gain per input, or one for every input.
void ReadJointPd(const Field& f, bool joint_pd, int inputs, OeSpec* oe) {
  if (!joint_pd) {
    if (f.IsDefined()) f.Fail("absent unless excitation: joint_pd");
    return;
  }
  if (!f.IsDefined()) f.Fail("the PD gains {Kp, Kd} of excitation joint_pd");
  schema::CheckKeys(f, IdentifySpecSchema().oe_pd);
  for (const char* key : {"Kp", "Kd"}) {
    const Field g = f[key];
    if (!g.IsDefined()) g.Fail("one gain >= 0 per input (" + std::to_string(inputs) + "), or one");
    std::vector<double> v = g.AsDoubles();
    if (v.size() == 1) v.assign(static_cast<std::size_t>(inputs), v[0]);
    if (static_cast<int>(v.size()) != inputs)
      g.Fail(std::to_string(inputs) + " gains (one per input), or one for every input");
    for (double x : v)
      if (!(x >= 0.0) || !std::isfinite(x)) g.Fail("gains >= 0 and finite");
    (std::string(key) == "Kp" ? oe->pd_kp : oe->pd_kd) = v;
  }
}

// `oe.channels.reference` (and `reference_rate`) of excitation joint_pd: a channel per plant
// coordinate, in coordinate order.
void ReadJointReferences(const Field& cf, const Plant& plant, OeSpec* oe) {
  std::vector<std::string> coordinates;
  for (const auto& c : plant.Coordinates()) coordinates.push_back(c.name);
  const std::string rule =
      "a map {coordinate: channel or {channel, scale}} over every coordinate (" +
      JoinNames(coordinates) + ")";
  auto read = [&](const Field& f) {
    auto map = InPlantOrder(ReadChannelMap(f, coordinates, "coordinate"), coordinates);
    if (map.size() != coordinates.size()) f.Fail(rule);
    return map;
  };
  if (!cf["reference"].IsDefined()) cf["reference"].Fail(rule + " for joint_pd");
  oe->joint_reference = read(cf["reference"]);
  if (cf["reference_rate"].IsDefined()) oe->joint_reference_rate = read(cf["reference_rate"]);
}

OeSpec ParseOe(const Field& f, const IdentifySpec& spec) {
  schema::CheckKeys(f, IdentifySpecSchema().oe);
  if (!f.IsMap()) f.Fail("a map {plant, initial, excitation, channels, estimate, ...}");
  OeSpec oe;

  // --- plant -----------------------------------------------------------------------------------
  const Field pf = f["plant"];
  if (!pf.IsMap()) pf.Fail("a map {model, parameters, friction, actuators}");
  schema::CheckKeys(pf, IdentifySpecSchema().oe_plant);
  oe.plant_model = pf["model"].AsString();
  const bool is_chain = oe.plant_model == "serial_chain";
  const std::string base_dir = std::filesystem::path(spec.source).parent_path().string();
  ChainPlantConfig chain;
  if (is_chain) {
    chain = ParseChainPlant(pf, base_dir);
    oe.plant_options = SerialChainPlantOptions(*chain.chain);
    oe.chain_file = chain.chain->Description().source.empty() ? pf["chain"].AsString()
                                                              : chain.chain->Description().source;
  } else {
    try {
      oe.plant_options = DefaultPlantOptions(oe.plant_model);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(pf["model"].Where() + ": " + e.what() +
                        ", or serial_chain (with oe.plant.chain: PATH)");
    }
  }
  auto make_plant = [&]() -> std::unique_ptr<Plant> {
    if (!is_chain) return MakePlant(oe.plant_model, oe.plant_options);
    try {
      return MakeSerialChainPlant(chain.chain, oe.plant_options, pf["chain"].Path());
    } catch (const std::invalid_argument& e) {
      throw ConfigError(pf["chain"].Where() + ": " + e.what());
    }
  };
  const std::unique_ptr<Plant> probe = make_plant();
  if (pf["friction"].IsDefined()) {
    const Field ff = pf["friction"];
    if (!ff.IsMap()) ff.Fail("a map from coordinate name (" + NameList(probe->Coordinates()) + ")");
    for (const auto& key : ff.Keys()) {
      int j = -1;
      for (std::size_t i = 0; i < probe->Coordinates().size(); ++i)
        if (probe->Coordinates()[i].name == key) j = static_cast<int>(i);
      if (j < 0)
        ff[key].FailMessage("unknown coordinate; known: " + NameList(probe->Coordinates()));
      const Field e = ff[key];
      schema::CheckKeys(e, IdentifySpecSchema().oe_friction);
      FrictionSpec& fr = oe.plant_options.friction[static_cast<std::size_t>(j)];
      if (e["kind"].IsDefined()) {
        FrictionKind kind;
        try {
          kind = ParseFrictionKind(e["kind"].AsString(), e["kind"].Path());
        } catch (const std::invalid_argument& x) {
          throw ConfigError(e["kind"].Where() + ": " + x.what());
        }
        if (kind != fr.kind) fr.names.clear();  // default names belong to the default kind
        fr.kind = kind;
      }
      if (e["names"].IsDefined()) {
        fr.names = e["names"].AsStrings();
        if (static_cast<int>(fr.names.size()) != fr.NumParams())
          e["names"].Fail(std::to_string(fr.NumParams()) + " names, one per parameter of kind " +
                          FrictionKindName(fr.kind));
      }
      fr.smooth_sign_width = e.Double("smooth_sign_width", fr.smooth_sign_width);
      fr.Fc = e.Double("Fc", fr.Fc);
      fr.Fv = e.Double("Fv", fr.Fv);
      fr.Fc_neg = e.Double("Fc_neg", fr.Fc_neg);
      fr.Fv_neg = e.Double("Fv_neg", fr.Fv_neg);
      fr.Fs = e.Double("Fs", fr.Fs);
      fr.vs = e.Double("vs", fr.vs);
      fr.sigma0 = e.Double("sigma0", fr.sigma0);
      fr.sigma1 = e.Double("sigma1", fr.sigma1);
      try {
        fr.Validate(e.Path());
      } catch (const std::invalid_argument& x) {
        throw ConfigError(e.Where() + ": " + x.what());
      }
    }
  }
  if (pf["actuators"].IsDefined()) {
    const Field af = pf["actuators"];
    if (!af.IsMap()) af.Fail("a map from input name (" + NameList(probe->Inputs()) + ")");
    for (const auto& key : af.Keys()) {
      int i = -1;
      for (std::size_t k = 0; k < probe->Inputs().size(); ++k)
        if (probe->Inputs()[k].name == key) i = static_cast<int>(k);
      if (i < 0) af[key].FailMessage("unknown input; known: " + NameList(probe->Inputs()));
      const Field a = af[key];
      schema::CheckKeys(a, SimulateConfigSchema().actuator);
      ActuatorSpec& as = oe.plant_options.actuators[static_cast<std::size_t>(i)];
      as.lag = a.Bool("lag", as.lag);
      as.omega_rad_s = a.Double("omega_rad_s", as.omega_rad_s);
      as.zeta = a.Double("zeta", as.zeta);
      as.saturation = a.Double("saturation", as.saturation);
      try {
        as.Validate(a.Path());
      } catch (const std::invalid_argument& x) {
        throw ConfigError(a.Where() + ": " + x.what());
      }
    }
  }
  oe.plant = make_plant();
  const Plant* plant = oe.plant.get();
  const ParameterList& params = plant->Parameters();
  if (is_chain && pf["parameters_file"].IsDefined()) {  // base parameters + friction
    const std::vector<double> v = ChainParametersFromFile(pf["parameters_file"], base_dir, chain,
                                                          *plant, plant->NominalParameters());
    for (std::size_t i = 0; i < params.size(); ++i) oe.parameter_values[params[i].name] = v[i];
  }
  const Field vf = pf["parameters"];
  if (vf.IsDefined()) {
    if (!vf.IsMap()) vf.Fail("a map {NAME: value} over " + ParameterNames(params));
    for (const auto& key : vf.Keys()) {
      const int i = FindParameter(params, key);
      if (i < 0)
        vf[key].FailMessage("unknown parameter of plant " + oe.plant_model +
                            "; known: " + ParameterNames(params));
      const double v = vf[key].AsDouble();
      const auto& info = params[static_cast<std::size_t>(i)];
      if (!std::isfinite(v) || v < info.lower || v > info.upper) {
        std::ostringstream rule;
        rule << "within [" << info.lower << ", " << info.upper << "] " << info.unit;
        vf[key].Fail(rule.str());
      }
      oe.parameter_values[key] = v;
    }
  }

  // --- initial, excitation, cascade --------------------------------------------------------------
  const std::string initial = f.String("initial", "given");
  if (initial != "idim" && initial != "given") f["initial"].Fail("idim or given");
  oe.initial_from_idim = initial == "idim";
  if (oe.initial_from_idim && !spec.has_idim_model)
    f["initial"].Fail("given (idim needs the top-level model, channels and preprocessing)");
  const std::string ex = f.String("excitation", "open_loop");
  if (ex == "open_loop")
    oe.excitation = OeExcitation::kOpenLoop;
  else if (ex == "emps_cascade")
    oe.excitation = OeExcitation::kEmpsCascade;
  else if (ex == "joint_pd")
    oe.excitation = OeExcitation::kJointPd;
  else
    f["excitation"].Fail("open_loop, emps_cascade or joint_pd");
  const bool cascade = oe.excitation == OeExcitation::kEmpsCascade;
  const bool joint_pd = oe.excitation == OeExcitation::kJointPd;
  const bool closed = cascade || joint_pd;
  if (cascade && plant->NumInputs() != 1)
    f["excitation"].Fail("open_loop (emps_cascade drives a single-input plant; " + oe.plant_model +
                         " has " + std::to_string(plant->NumInputs()) + ")");
  if (joint_pd && plant->NumInputs() != plant->NumDof())
    f["excitation"].Fail("open_loop or emps_cascade (joint_pd needs one input per coordinate; " +
                         oe.plant_model + " has " + std::to_string(plant->NumInputs()) +
                         " inputs and " + std::to_string(plant->NumDof()) + " coordinates)");
  ReadJointPd(f["pd"], joint_pd, plant->NumInputs(), &oe);
  const Field gf = f["cascade"];
  if (gf.IsDefined() && !cascade) gf.Fail("absent unless excitation: emps_cascade");
  schema::CheckKeys(gf, IdentifySpecSchema().cascade);
  ReadGain(gf["kp"], &oe.kp, &oe.kp_scalar);
  ReadGain(gf["kv"], &oe.kv, &oe.kv_scalar);
  ReadGain(gf["gtau"], &oe.gtau, &oe.gtau_scalar);
  oe.saturation_V = gf.Double("saturation_V", 10.0);
  if (!(oe.saturation_V >= 0.0) || !std::isfinite(oe.saturation_V))
    gf["saturation_V"].Fail(">= 0 [V] (0 = no saturation)");

  // --- channels ----------------------------------------------------------------------------------
  const Field cf = f["channels"];
  if (!cf.IsMap()) cf.Fail("a map {outputs, inputs | reference, command}");
  schema::CheckKeys(cf, IdentifySpecSchema().oe_channels);
  std::vector<std::string> output_names, input_names;
  for (const auto& o : plant->Outputs()) output_names.push_back(o.name);
  for (const auto& i : plant->Inputs()) input_names.push_back(i.name);
  if (!cf["outputs"].IsDefined())
    cf["outputs"].Fail("a map {plant output: channel} (outputs: " + JoinNames(output_names) + ")");
  oe.outputs = ReadChannelMap(cf["outputs"], output_names, "output");
  if (!joint_pd && cf["reference_rate"].IsDefined())
    cf["reference_rate"].Fail("absent unless excitation: joint_pd");
  if (closed) {
    if (cf["inputs"].IsDefined())
      cf["inputs"].Fail("absent with excitation: " + ex + " (the controller makes the input)");
    if (cascade) {
      if (!cf["reference"].IsDefined())
        cf["reference"].Fail("the position reference channel (EMPS: qg) for emps_cascade");
      oe.reference = ReadScaledChannel(cf["reference"]);
    } else {
      ReadJointReferences(cf, *plant, &oe);
    }
    oe.command = InPlantOrder(ReadChannelMap(cf["command"], input_names, "input"), input_names);
  } else {
    for (const char* key : {"reference", "command"})
      if (cf[key].IsDefined()) cf[key].Fail("absent unless excitation: emps_cascade or joint_pd");
    oe.inputs = InPlantOrder(ReadChannelMap(cf["inputs"], input_names, "input"), input_names);
    if (oe.inputs.size() != input_names.size())
      cf["inputs"].Fail("a channel for every plant input (" + JoinNames(input_names) + ")");
  }
  oe.sample_period_s = f.Double("sample_period_s", 0.0);
  if (!(oe.sample_period_s >= 0.0) || !std::isfinite(oe.sample_period_s))
    f["sample_period_s"].Fail(">= 0 [s] (0 = the median spacing of the time channel)");
  if (oe.sample_period_s == 0.0 && spec.channels.time.empty())
    f["sample_period_s"].Fail("> 0 when channels.time is \"\" (no time channel)");

  // --- initial state -----------------------------------------------------------------------------
  const std::vector<std::string>& states = plant->StateNames();
  const Field sf = f["initial_state"];
  if (sf.IsDefined()) {
    if (!sf.IsMap()) sf.Fail("a map {STATE: value | channel | {channel, scale, derivative}}");
    for (const auto& key : sf.Keys()) {
      if (std::find(states.begin(), states.end(), key) == states.end())
        sf[key].FailMessage("unknown state of plant " + oe.plant_model +
                            "; known: " + JoinNames(states));
      const Field e = sf[key];
      InitialStateSource src;
      src.state = key;
      double v = 0.0;
      if (e.IsScalar() && YAML::convert<double>::decode(e.Node(), v)) {
        src.value = e.AsDouble();
        if (!std::isfinite(src.value)) e.Fail("finite");
      } else if (e.IsScalar()) {
        src.source.channel = e.AsString();
      } else {
        if (!e.IsMap()) e.Fail("a number, a channel name or {channel, scale, derivative}");
        e.CheckKeys({"channel", "scale", "derivative", "half_width_samples"});
        src.source.channel = e["channel"].AsString();
        ReadScale(e["scale"], &src.source.scale, &src.source.scale_scalar);
        src.derivative = e.Int("derivative", 0);
        if (src.derivative != 0 && src.derivative != 1)
          e["derivative"].Fail("0 (the value) or 1 (its rate)");
        src.half_width_samples = e.Int("half_width_samples", 10);
        if (src.half_width_samples < 1) e["half_width_samples"].Fail(">= 1");
      }
      oe.initial_state.push_back(src);
    }
  }
  if (f["estimate_initial_state"].IsDefined()) {
    oe.estimate_initial_state = f["estimate_initial_state"].AsStrings();
    for (const auto& n : oe.estimate_initial_state)
      if (std::find(states.begin(), states.end(), n) == states.end())
        f["estimate_initial_state"].Fail("state names of plant " + oe.plant_model + " (" +
                                         JoinNames(states) + "); '" + n + "' is not one");
  }

  // --- estimate ----------------------------------------------------------------------------------
  const Field ef = f["estimate"];
  if (!ef.IsMap() || ef.Size() == 0)
    ef.Fail("a map {NAME: {initial, lower, upper}} of the parameters to fit (" +
            ParameterNames(params) + ")");
  for (const auto& key : ef.Keys()) {
    const int i = FindParameter(params, key);
    if (i < 0)
      ef[key].FailMessage("unknown parameter of plant " + oe.plant_model +
                          "; known: " + ParameterNames(params));
    const Field e = ef[key];
    if (e.IsDefined() && !e.IsMap()) e.Fail("a map {initial, lower, upper} (or {} / null)");
    schema::CheckKeys(e, IdentifySpecSchema().oe_estimate);
    const auto& info = params[static_cast<std::size_t>(i)];
    OutputErrorParameter p;
    p.name = key;
    p.initial = e.Double("initial", p.initial);
    p.lower = e.Double("lower", info.lower);
    p.upper = e.Double("upper", info.upper);
    if (e["initial"].IsDefined() && !std::isfinite(p.initial)) e["initial"].Fail("finite");
    if (!(p.lower <= p.upper)) e.Fail("lower <= upper");
    // Where the start is known now (given, or from oe.plant.parameters / the nominal), check it.
    if (!oe.initial_from_idim || e["initial"].IsDefined()) {
      const auto it = oe.parameter_values.find(key);
      const double start = !std::isnan(p.initial)            ? p.initial
                           : it != oe.parameter_values.end() ? it->second
                                                             : info.nominal;
      if (!(start >= p.lower && start <= p.upper)) {
        std::ostringstream rule;
        rule << "an initial value within [" << p.lower << ", " << p.upper << "] " << info.unit;
        if (!e["initial"].IsDefined()) rule << " (initial " << start << ")";
        (e["initial"].IsDefined() ? e["initial"] : e).Fail(rule.str());
      }
    }
    oe.estimate.push_back(p);
  }

  // --- options -----------------------------------------------------------------------------------
  const Field of = f["options"];
  schema::CheckKeys(of, IdentifySpecSchema().oe_options);
  OutputErrorOptions& o = oe.options;
  o.substeps = of.Int("substeps", o.substeps);
  o.residual_stride = of.Int("residual_stride", o.residual_stride);
  o.command_weight = of.Double("command_weight", o.command_weight);
  o.max_iterations = of.Int("max_iterations", o.max_iterations);
  o.function_tolerance = of.Double("function_tolerance", o.function_tolerance);
  o.gradient_tolerance = of.Double("gradient_tolerance", o.gradient_tolerance);
  o.parameter_tolerance = of.Double("parameter_tolerance", o.parameter_tolerance);
  o.num_threads = of.Int("num_threads", o.num_threads);
  o.compute_covariance = of.Bool("compute_covariance", o.compute_covariance);
  o.null_space_tolerance = of.Double("null_space_tolerance", o.null_space_tolerance);
  ReadSigmaCovariance(of, &o.covariance, &o.hac);
  ReadResidualAnalysis(of["residual_analysis"], &o.residual_analysis);
  std::string why;
  if (!o.IsValid(&why)) {
    const std::string key = why.substr(0, why.find(' '));
    throw ConfigError(of[key].Where() + ": oe.options." + why);
  }
  if (o.command_weight > 0.0 && oe.command.empty())
    of["command_weight"].Fail("0 unless oe.channels.command names the logged command");
  return oe;
}
// --- method oe ---------------------------------------------------------------------------------

// Reads `file` with only the channels `map` uses (a .mat file's other vectors are skipped
// unread); if one of them is missing, reads it whole so that the error lists every channel.
// The digest of a run's file, or of its text files ("+"-joined digests, in order).
std::string RunSha256(const RunSpec& r) {
  if (r.text_files.empty()) return Sha256FileHex(r.file);
  std::string out;
  for (const auto& f : r.text_files) out += (out.empty() ? "" : "+") + Sha256FileHex(f.path);
  return out;
}

LoggedRun ReadMappedRun(const std::string& file, const ChannelMap& map) {
  std::vector<std::string> wanted;
  if (!map.time.empty()) wanted.push_back(map.time);
  for (const AxisChannels& a : map.axes) {
    wanted.push_back(a.position);
    wanted.push_back(a.force);
  }
  for (const std::string& w : wanted)
    if (w.empty()) return ReadLoggedRun(file);
  LoggedRun run = ReadLoggedRun(file, wanted);
  for (const std::string& w : wanted)
    if (run.Find(w) == nullptr) return ReadLoggedRun(file);
  return run;
}

// A run read from its file, hashed.
struct LoadedRun {
  LoggedRun run;
  std::string sha256;
  double load_s = 0.0;
};

LoadedRun LoadRun(const RunSpec& r) {
  LoadedRun l;
  const auto t = Clock::now();
  auto hash = std::async(std::launch::async, [&r] { return RunSha256(r); });
  l.run = r.text_files.empty() ? ReadLoggedRun(r.file) : ReadInterleavedText(r.text_files);
  l.sha256 = hash.get();
  l.load_s = Seconds(t);
  return l;
}

double RunScalar(const LoggedRun& run, const std::string& name, const std::string& field) {
  const auto it = run.scalars.find(name);
  if (it == run.scalars.end()) {
    std::string have;
    for (const auto& [k, v] : run.scalars) have += (have.empty() ? "" : ", ") + k;
    throw std::invalid_argument(
        run.DisplayName() + ": " + field + " = '" + name +
        "': no such scalar in the run (scalars: " + (have.empty() ? "none" : have) + ")");
  }
  return it->second;
}

// scale * channel over samples [k0, k1).
std::vector<double> Slice(const LoggedRun& run, const ScaledChannel& c, std::size_t k0,
                          std::size_t k1, const std::string& field) {
  const Channel* ch = run.Find(c.channel);
  if (ch == nullptr) {
    std::string have;
    for (const auto& n : run.ChannelNames()) have += (have.empty() ? "" : ", ") + n;
    throw std::invalid_argument(run.DisplayName() + ": " + field + " = '" + c.channel +
                                "': no such channel (channels: " + have + ")");
  }
  const double scale =
      c.scale_scalar.empty() ? c.scale : RunScalar(run, c.scale_scalar, field + ".scale");
  std::vector<double> v(ch->values.begin() + static_cast<std::ptrdiff_t>(k0),
                        ch->values.begin() + static_cast<std::ptrdiff_t>(k1));
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) {
      std::ostringstream m;
      m << run.DisplayName() << ": " << field << ": channel `" << c.channel << "` at sample "
        << k0 + k + 1 << " is " << v[k] << "; expected finite";
      throw std::invalid_argument(m.str());
    }
    v[k] *= scale;
  }
  return v;
}

// A cascade gain: given, a named run scalar, the run scalar of the gain's own name, or the
// benchmark value.
double Gain(const LoggedRun& run, double value, const std::string& scalar, const char* name,
            double fallback) {
  if (!scalar.empty()) return RunScalar(run, scalar, std::string("oe.cascade.") + name);
  if (!std::isnan(value)) return value;
  const auto it = run.scalars.find(name);
  return it == run.scalars.end() ? fallback : it->second;
}

// The oe problem of some runs (plant, parameters, estimate, excitation) without its runs.
OutputErrorProblem OeProblemSkeleton(const OeSpec& oe,
                                     const std::map<std::string, double>& values) {
  OutputErrorProblem pr;
  pr.plant_model = oe.plant_model;
  pr.plant_options = oe.plant_options;
  pr.parameter_values = values;
  pr.estimate = oe.estimate;
  for (const auto& [name, c] : oe.outputs) pr.outputs.push_back(name);
  pr.excitation = oe.excitation;
  pr.plant = oe.plant;
  pr.pd.kp = oe.pd_kp;
  pr.pd.kd = oe.pd_kd;
  return pr;
}

// One spec run as an output-error run: the samples of its window on a uniform grid.
OutputErrorRun MakeOeRun(const IdentifySpec& spec, const RunSpec& rs, const LoggedRun& run,
                         const Plant& plant, EmpsCascadeOptions* cascade) {
  const OeSpec& oe = spec.oe;
  const std::string& tname = spec.channels.time;
  if (!tname.empty()) run.Validate(tname);  // time axis and finite samples
  const std::size_t n = run.NumSamples();
  std::size_t k0 = 0, k1 = n;
  double dt = oe.sample_period_s;
  if (!tname.empty()) {
    const std::vector<double>& t = run.Get(tname).values;
    std::vector<double> dts;
    for (std::size_t k = 1; k < n; ++k) dts.push_back(t[k] - t[k - 1]);
    if (dt == 0.0 && !dts.empty()) {
      std::nth_element(dts.begin(), dts.begin() + static_cast<std::ptrdiff_t>(dts.size() / 2),
                       dts.end());
      dt = dts[dts.size() / 2];
    }
    const double tol = 1e-6 * dt;
    k0 = n;
    k1 = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (t[k] >= rs.selection.window_start_s - tol && t[k] <= rs.selection.window_end_s + tol) {
        k0 = std::min(k0, k);
        k1 = k + 1;
      }
    if (k0 >= k1) {
      std::ostringstream m;
      m << run.DisplayName() << ": window_s [" << rs.selection.window_start_s << ", "
        << rs.selection.window_end_s << "] s holds no sample (t from " << t.front() << " to "
        << t.back() << " s)";
      throw std::invalid_argument(m.str());
    }
  } else if (dt > 0.0) {  // no time channel: t_k = k dt, as the inverse model uses
    const double tol = 1e-6 * dt;
    k0 = n;
    k1 = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * dt;
      if (t >= rs.selection.window_start_s - tol && t <= rs.selection.window_end_s + tol) {
        k0 = std::min(k0, k);
        k1 = k + 1;
      }
    }
    if (k0 >= k1) {
      std::ostringstream m;
      m << run.DisplayName() << ": window_s [" << rs.selection.window_start_s << ", "
        << rs.selection.window_end_s << "] s holds no sample (t = k * " << dt << " s from 0 to "
        << static_cast<double>(n - 1) * dt << " s)";
      throw std::invalid_argument(m.str());
    }
  }
  if (k1 - k0 < 3)
    throw std::invalid_argument(run.DisplayName() + ": " + std::to_string(k1 - k0) +
                                " samples in the window; expected at least 3 for oe");
  OutputErrorRun r;
  r.name = rs.label;
  r.sample_period_s = dt;
  r.weight = rs.selection.weight;
  for (const auto& [name, c] : oe.outputs)
    r.measured.push_back(Slice(run, c, k0, k1, "oe.channels.outputs." + name));
  for (const auto& [name, c] : oe.inputs)
    r.inputs.push_back(Slice(run, c, k0, k1, "oe.channels.inputs." + name));
  if (oe.excitation == OeExcitation::kEmpsCascade) {
    r.reference.push_back(Slice(run, oe.reference, k0, k1, "oe.channels.reference"));
    for (const auto& [name, c] : oe.command)
      r.command.push_back(Slice(run, c, k0, k1, "oe.channels.command." + name));
    const EmpsCascadeOptions def;
    cascade->kp = Gain(run, oe.kp, oe.kp_scalar, "kp", def.kp);
    cascade->kv = Gain(run, oe.kv, oe.kv_scalar, "kv", def.kv);
    cascade->gtau = Gain(run, oe.gtau, oe.gtau_scalar, "gtau", def.gtau);
    cascade->saturation_V = oe.saturation_V;
    cascade->sample_period_s = dt;
  }
  if (oe.excitation == OeExcitation::kJointPd) {
    for (std::size_t i = 0; i < oe.joint_reference.size(); ++i) {
      const auto& [name, c] = oe.joint_reference[i];
      const std::string field = "oe.channels.reference." + name;
      if (!oe.joint_reference_rate.empty()) {
        r.reference.push_back(Slice(run, c, k0, k1, field));
        r.reference_rate.push_back(Slice(run, oe.joint_reference_rate[i].second, k0, k1,
                                         "oe.channels.reference_rate." + name));
        continue;
      }
      // The rate by central differences on the grid (one-sided at the ends of the file).
      const std::vector<double> all = Slice(run, c, 0, n, field);
      r.reference.emplace_back(all.begin() + static_cast<std::ptrdiff_t>(k0),
                               all.begin() + static_cast<std::ptrdiff_t>(k1));
      std::vector<double> rate;
      for (std::size_t k = k0; k < k1; ++k) {
        const std::size_t a = k > 0 ? k - 1 : 0, b = std::min(n - 1, k + 1);
        rate.push_back((all[b] - all[a]) / (static_cast<double>(b - a) * dt));
      }
      r.reference_rate.push_back(std::move(rate));
    }
    for (const auto& [name, c] : oe.command)
      r.command.push_back(Slice(run, c, k0, k1, "oe.channels.command." + name));
  }
  r.initial_state.assign(static_cast<std::size_t>(plant.NumStates()), 0.0);
  const auto& states = plant.StateNames();
  for (const auto& src : oe.initial_state) {
    const std::size_t i = static_cast<std::size_t>(
        std::find(states.begin(), states.end(), src.state) - states.begin());
    if (src.source.channel.empty()) {
      r.initial_state[i] = src.value;
      continue;
    }
    const std::string field = "oe.initial_state." + src.state;
    const std::vector<double> all = Slice(run, src.source, 0, n, field);
    if (src.derivative == 0) {
      r.initial_state[i] = all[k0];
    } else {
      const std::size_t h = static_cast<std::size_t>(src.half_width_samples);
      const std::size_t a = k0 >= h ? k0 - h : 0, b = std::min(n - 1, k0 + h);
      r.initial_state[i] = (all[b] - all[a]) / (static_cast<double>(b - a) * dt);
    }
  }
  if (!rs.validation) r.estimate_initial_state = oe.estimate_initial_state;
  return r;
}

FitQuality SimulatedQuality(const std::string& signal, const std::string& unit,
                            const std::vector<double>& y, const std::vector<double>& yhat) {
  FitQuality q;
  q.signal = signal;
  q.unit = unit;
  q.num_samples = static_cast<int>(y.size());
  if (y.empty()) return q;
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  double se = 0, sy = 0, sd = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double e = y[k] - yhat[k];
    se += e * e;
    sy += y[k] * y[k];
    sd += (y[k] - mean) * (y[k] - mean);
  }
  q.residual_rms = std::sqrt(se / static_cast<double>(y.size()));
  q.relative_error_pct = sy > 0 ? 100.0 * std::sqrt(se / sy) : std::nan("");
  q.fit_pct = sd > 0 ? 100.0 * (1.0 - std::sqrt(se / sd)) : std::nan("");
  return q;
}

// The simulated run's figures and traces; with `analysis`, each output's residual tests against
// the run's excitation (the open-loop inputs, or the closed loop's position reference: the
// command is fed back and so correlates with the residual by construction).
void FillSimulatedOutcome(const OutputErrorRunResult& rec, const OutputErrorRun& run,
                          const std::string& label, const Plant& plant,
                          const ResidualAnalysisOptions* analysis, RunOutcome* out) {
  out->state_names = plant.StateNames();
  out->initial_state = rec.initial_state;
  out->rows = static_cast<int>(rec.t.size());
  if (!rec.ok) {
    out->simulation_message = rec.message;
    return;
  }
  for (std::size_t j = 0; j < rec.outputs.size(); ++j) {
    out->quality.push_back(SimulatedQuality(label + " " + rec.outputs[j], rec.units[j],
                                            rec.measured[j], rec.simulated[j]));
    if (analysis) {
      const std::size_t n = rec.measured[j].size();
      const bool closed = !run.reference.empty();
      const auto& excitation = closed ? run.reference : run.inputs;
      Eigen::VectorXd e(static_cast<Eigen::Index>(n));
      Eigen::MatrixXd u(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(excitation.size()));
      std::vector<std::string> names;
      for (std::size_t k = 0; k < n; ++k)
        e[static_cast<Eigen::Index>(k)] = rec.measured[j][k] - rec.simulated[j][k];
      for (std::size_t c = 0; c < excitation.size(); ++c) {
        names.push_back(closed ? "reference" : plant.Inputs()[c].name);
        for (std::size_t k = 0; k < n; ++k)
          u(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(c)) =
              k < excitation[c].size() ? excitation[c][k] : 0.0;
      }
      out->quality.back().residuals = AnalyseResiduals(e, u, names, *analysis);
      out->quality.back().analysed = true;
    }
    out->traces.push_back({out->quality.back().signal, rec.units[j], rec.t, rec.measured[j],
                           rec.simulated[j], static_cast<int>(j)});
  }
}

IdentificationResult RunOutputErrorIdentification(const IdentifySpec& spec) {
  IdentificationResult res;
  res.method = "oe";
  const OeSpec& oe = spec.oe;
  std::vector<std::future<LoadedRun>> tasks;
  for (const auto& r : spec.runs) tasks.push_back(std::async(std::launch::async, LoadRun, r));
  std::vector<LoadedRun> loaded;
  for (auto& t : tasks) loaded.push_back(t.get());
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    RunOutcome o;
    o.label = spec.runs[i].label;
    o.file = spec.runs[i].file;
    o.validation = spec.runs[i].validation;
    o.sha256 = loaded[i].sha256;
    res.runs.push_back(o);
    res.load_s = std::max(res.load_s, loaded[i].load_s);
  }

  // Starting values: the plant's nominal values < the idim fit < oe.plant.parameters.
  std::map<std::string, double> values;
  const Plant* plant = oe.plant.get();
  res.oe_problem_plant = plant->Describe();
  if (oe.initial_from_idim) {
    auto t = Clock::now();
    std::vector<Regression> est;
    std::vector<std::string> labels;
    int n_est = 0;
    for (std::size_t i = 0; i < spec.runs.size(); ++i) {
      if (spec.runs[i].validation) continue;
      est.push_back(BuildRegression(loaded[i].run, spec.model, spec.channels, spec.preprocess,
                                    spec.runs[i].selection, n_est++));
      labels.push_back(spec.runs[i].label);
    }
    res.preprocess_s = Seconds(t);
    t = Clock::now();
    const Regression joint = StackRegressions(est);
    std::vector<std::string> units;
    for (const auto& a : spec.channels.axes) units.push_back(a.unit);
    res.idim = SolveIdim(joint, spec.model.parameters, spec.parameters, spec.idim, labels, units);
    res.has_idim = true;
    res.idim_s = Seconds(t);
    for (const auto& w : joint.warnings) res.warnings.push_back("idim: " + w);
    for (const auto& w : res.idim.fit.warnings) res.warnings.push_back("idim: " + w);
    if (!res.idim.IsSolutionUsable()) {
      res.oe.termination = ceres::FAILURE;
      res.oe.message = "the idim fit of oe.initial: idim failed: " + res.idim.message;
      res.oe.fit.method = "oe";
      return res;
    }
    int matched = 0;
    for (const auto& p : res.idim.fit.parameters)
      if (FindParameter(plant->Parameters(), p.name) >= 0) {
        values[p.name] = p.value;
        ++matched;
      }
    if (matched == 0)
      throw std::invalid_argument(spec.source + ": oe.initial = idim: no parameter of model " +
                                  spec.model.name + " (" + ParameterNames(spec.model.parameters) +
                                  ") is a parameter of plant " + oe.plant_model + " (" +
                                  ParameterNames(plant->Parameters()) +
                                  "); name them alike (oe.plant.friction.*.names)");
  }
  for (const auto& [k, v] : oe.parameter_values) values[k] = v;

  // The estimation problem.
  OutputErrorProblem pr = OeProblemSkeleton(oe, values);
  std::vector<std::size_t> est_index;
  bool have_cascade = false;
  std::string cascade_from;
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    if (spec.runs[i].validation) continue;
    EmpsCascadeOptions c;
    pr.runs.push_back(MakeOeRun(spec, spec.runs[i], loaded[i].run, *plant, &c));
    est_index.push_back(i);
    if (oe.excitation != OeExcitation::kEmpsCascade) continue;
    if (!have_cascade) {
      pr.cascade = c;
      have_cascade = true;
      cascade_from = spec.runs[i].file;
    } else if (c.kp != pr.cascade.kp || c.kv != pr.cascade.kv || c.gtau != pr.cascade.gtau ||
               c.sample_period_s != pr.cascade.sample_period_s) {
      throw std::invalid_argument(spec.runs[i].file + ": the cascade gains or period differ from " +
                                  cascade_from +
                                  "'s; expected one controller for all estimation runs "
                                  "(give oe.cascade explicitly)");
    }
  }
  auto t0 = Clock::now();
  try {
    res.oe = FitOutputError(pr, oe.options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(spec.source + ": oe." + e.what() +
                                (oe.initial_from_idim ? " (starting values from idim)" : ""));
  }
  res.solve_s = Seconds(t0);
  res.warnings.insert(res.warnings.end(), res.oe.fit.warnings.begin(), res.oe.fit.warnings.end());
  for (std::size_t r = 0; r < est_index.size() && r < res.oe.runs.size(); ++r) {
    RunOutcome& out = res.runs[est_index[r]];
    out.sample_period_s = pr.runs[r].sample_period_s;
    FillSimulatedOutcome(res.oe.runs[r], pr.runs[r], out.label, *plant,
                         &oe.options.residual_analysis, &out);
  }
  if (!res.oe.IsSolutionUsable()) return res;

  // Validation: every held-out run simulated with the fitted parameters from its given initial
  // state.
  t0 = Clock::now();
  std::vector<double> fitted(plant->Parameters().size());
  for (std::size_t i = 0; i < fitted.size(); ++i) {
    const std::string& name = plant->Parameters()[i].name;
    for (const auto& p : res.oe.fit.parameters)
      if (p.name == name) fitted[i] = p.value;
  }
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    if (!spec.runs[i].validation) continue;
    OutputErrorProblem vp = OeProblemSkeleton(oe, values);
    vp.cascade = pr.cascade;
    vp.runs.push_back(MakeOeRun(spec, spec.runs[i], loaded[i].run, *plant, &vp.cascade));
    const std::vector<OutputErrorRunResult> sim = SimulateOutputErrorRuns(vp, oe.options, fitted);
    res.runs[i].sample_period_s = vp.runs[0].sample_period_s;
    FillSimulatedOutcome(sim[0], vp.runs[0], spec.runs[i].label, *plant,
                         &oe.options.residual_analysis, &res.runs[i]);
    if (!sim[0].ok)
      res.warnings.push_back("validation run " + spec.runs[i].label +
                             ": the simulation failed: " + sim[0].message);
  }
  res.validate_s = Seconds(t0);
  return res;
}
nlohmann::json ParametersJson(const ParameterFit& f) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : f.parameters)
    a.push_back({{"name", p.name},
                 {"unit", p.unit},
                 {"value", Jd(p.value)},
                 {"sigma", Jd(p.sigma)},
                 {"sigma_pct", Jd(p.SigmaPercent())},
                 {"initial", Jd(p.initial)},
                 {"lower", Jd(p.lower)},
                 {"upper", Jd(p.upper)},
                 {"fixed", p.fixed},
                 {"at_bound", p.at_bound},
                 {"identifiable", p.identifiable}});
  if (f.covariance_hac.size() > 0)
    for (std::size_t i = 0; i < f.parameters.size(); ++i) {
      const FittedParameter& p = f.parameters[i];
      a[i]["sigma_classical"] = Jd(p.sigma_classical);
      a[i]["sigma_hac"] = Jd(p.sigma_hac);
      a[i]["ci95"] = {Jd(p.ci95_low), Jd(p.ci95_high)};
    }
  return a;
}

// The report keys every method shares: parameters, free_parameters, covariance, correlation,
// condition_number_scaled, noise_variance, unidentifiable, quality (docs/identify.md).
void AddFitJson(const ParameterFit& f, nlohmann::json* j) {
  (*j)["parameters"] = ParametersJson(f);
  nlohmann::json free_names = nlohmann::json::array();
  for (int i : f.free_indices) free_names.push_back(f.parameters[static_cast<std::size_t>(i)].name);
  (*j)["free_parameters"] = free_names;
  (*j)["covariance"] = MatrixJson(f.covariance);
  (*j)["correlation"] = MatrixJson(f.correlation);
  (*j)["condition_number_scaled"] = Jd(f.condition_number);
  (*j)["noise_variance"] = Jd(f.noise_variance);
  if (f.covariance_hac.size() > 0) {
    (*j)["sigma_method"] = f.sigma_method;
    (*j)["covariance_classical"] = MatrixJson(f.covariance_classical);
    (*j)["covariance_hac"] = MatrixJson(f.covariance_hac);
    (*j)["hac_bandwidth_samples"] = Jd(f.hac_bandwidth);
    (*j)["ci95_method"] = f.ci_method;
  }
  nlohmann::json unidentifiable = nlohmann::json::array();
  for (const auto& u : f.unidentifiable)
    unidentifiable.push_back({{"parameters", u.parameters},
                              {"coefficients", u.coefficients},
                              {"relative_singular_value", u.singular_value},
                              {"description", u.Describe()}});
  (*j)["unidentifiable"] = unidentifiable;
  nlohmann::json quality = nlohmann::json::array();
  for (const auto& q : f.quality) quality.push_back(QualityJson(q));
  (*j)["quality"] = quality;
}

const char* TerminationName(ceres::TerminationType t) {
  switch (t) {
    case ceres::CONVERGENCE:
      return "CONVERGENCE";
    case ceres::NO_CONVERGENCE:
      return "NO_CONVERGENCE";
    case ceres::FAILURE:
      return "FAILURE";
    case ceres::USER_SUCCESS:
      return "USER_SUCCESS";
    case ceres::USER_FAILURE:
      return "USER_FAILURE";
  }
  return "FAILURE";
}

nlohmann::json ScaledChannelJson(const ScaledChannel& c) {
  return {
      {"channel", c.channel},
      {"scale", c.scale_scalar.empty() ? nlohmann::json(c.scale) : nlohmann::json(c.scale_scalar)}};
}

// The report's `serial_chain` section (docs/identify.md, "Serial chains").
nlohmann::json SerialChainJson(const IdentifySpec& spec, const IdentificationResult& res) {
  const SerialChainRegressor& m = *spec.chain.regressor;
  const BaseParameters& b = m.base();
  const BaseParameterOptions& bo = spec.chain.base_options;
  nlohmann::json j = {{"robot", m.chain().Description().name},
                      {"file", m.source()},
                      {"format", spec.chain.format},
                      {"joints", m.chain().NumJoints()},
                      {"standard_parameters", b.num_standard},
                      {"base_parameter_count", b.rank},
                      {"base_parameter_qr",
                       {{"samples", bo.num_samples},
                        {"seed", bo.seed},
                        {"rank_tolerance", bo.rank_tolerance},
                        {"gap", Jd(b.gap)},
                        {"condition_number_random_states", Jd(b.condition_number)}}},
                      {"relative_error_pct", Jd(res.relative_error_all_pct)}};
  nlohmann::json map = nlohmann::json::array();
  const ParameterFit& fit = res.idim.fit;
  for (int k = 0; k < b.rank; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    const FittedParameter& p = fit.parameters[i];
    map.push_back({{"name", p.name},
                   {"expression", b.names[i]},
                   {"value", Jd(p.value)},
                   {"sigma", Jd(p.sigma)},
                   {"sigma_pct", Jd(p.SigmaPercent())},
                   {"unit", p.unit}});
  }
  j["base_parameters"] = map;
  const FeasibleChainFit& f = res.feasible;
  if (f.ran) {
    const ParameterList standard = m.chain().Parameters();
    nlohmann::json links = nlohmann::json::array();
    for (std::size_t i = 0; i < f.links.size(); ++i) {
      const LinkFeasibility& l = f.links[i];
      links.push_back(
          {{"link", i + 1},
           {"mass_kg", l.mass},
           {"com_m", {l.com(0), l.com(1), l.com(2)}},
           {"principal_inertia_kg_m2", {l.principal(0), l.principal(1), l.principal(2)}},
           {"min_pseudo_inertia_eigenvalue", l.min_pseudo_eigenvalue},
           {"mass_positive", l.mass_positive},
           {"inertia_positive_definite", l.inertia_positive_definite},
           {"triangle_inequalities", l.triangle},
           {"feasible", l.Feasible()}});
    }
    nlohmann::json std_values = nlohmann::json::object();
    for (std::size_t i = 0; i < standard.size(); ++i)
      std_values[standard[i].name] = Jd(f.standard(static_cast<Eigen::Index>(i)));
    nlohmann::json base_values = nlohmann::json::object();
    for (int k = 0; k < b.rank; ++k)
      base_values[fit.parameters[static_cast<std::size_t>(k)].name] = Jd(f.base(k));
    nlohmann::json quality = nlohmann::json::array();
    for (const auto& q : f.quality) quality.push_back(QualityJson(q));
    const FeasibleChainOptions& fo = spec.chain.feasible;
    j["feasible"] = {
        {"parametrisation", "log-Cholesky of the pseudo-inertia (Rucker & Wensing 2022)"},
        {"converged", f.converged},
        {"iterations", f.iterations},
        {"message", f.message},
        {"regularisation", fo.regularisation},
        {"start_eigenvalue_floor", fo.start_eigenvalue_floor},
        {"start_projected", f.start_projected},
        {"all_links_feasible", f.AllFeasible()},
        {"ols_rss", Jd(f.ols_rss)},
        {"feasible_rss", Jd(f.feasible_rss)},
        {"residual_growth_pct", Jd(f.residual_growth_pct)},
        {"relative_error_pct", Jd(f.relative_error_pct)},
        {"links", links},
        {"standard_parameters", std_values},
        {"base_parameters", base_values},
        {"quality", quality}};
  }
  return j;
}

std::string OeReportJson(const IdentifySpec& spec, const IdentificationResult& res) {
  const OutputErrorSummary& s = res.oe;
  const ParameterFit& f = s.fit;
  const OeSpec& oe = spec.oe;
  nlohmann::json j;
  j["method"] = "oe";
  j["spec"] = spec.source;
  j["description"] = spec.description;
  j["plant"] = oe.plant_model;
  if (!oe.chain_file.empty()) j["plant_chain"] = oe.chain_file;
  j["plant_description"] = res.oe_problem_plant;
  j["excitation"] = OeExcitationName(oe.excitation);
  j["initial"] = oe.initial_from_idim ? "idim" : "given";
  j["status"] = s.termination == ceres::CONVERGENCE      ? "converged"
                : s.termination == ceres::NO_CONVERGENCE ? "no_convergence"
                                                         : "failed";
  j["usable"] = s.IsSolutionUsable();
  j["solver"] = {{"ceres_termination", TerminationName(s.termination)},
                 {"message", s.message},
                 {"iterations", s.iterations},
                 {"initial_cost", Jd(s.initial_cost)},
                 {"final_cost", Jd(s.final_cost)},
                 {"residuals", s.num_residuals},
                 {"time_s", s.time_s}};
  AddFitJson(f, &j);
  j["runs"] = nlohmann::json::array();
  j["validation"] = nlohmann::json::array();
  for (const auto& r : res.runs) {
    nlohmann::json rj = {{"label", r.label},
                         {"file", r.file},
                         {"role", r.validation ? "validation" : "estimation"},
                         {"sha256", r.sha256},
                         {"samples", r.rows},
                         {"sample_period_s", r.sample_period_s}};
    nlohmann::json x0 = nlohmann::json::object();
    for (std::size_t i = 0; i < r.state_names.size() && i < r.initial_state.size(); ++i)
      x0[r.state_names[i]] = Jd(r.initial_state[i]);
    rj["initial_state"] = x0;
    if (!r.simulation_message.empty()) rj["simulation_message"] = r.simulation_message;
    rj["quality"] = nlohmann::json::array();
    for (const auto& q : r.quality) {
      rj["quality"].push_back(QualityJson(q));
      if (r.validation)
        j["validation"].push_back({{"label", r.label},
                                   {"signal", q.signal},
                                   {"unit", q.unit},
                                   {"fit_pct", Jd(q.fit_pct)},
                                   {"relative_error_pct", Jd(q.relative_error_pct)},
                                   {"residual_rms", Jd(q.residual_rms)}});
    }
    j["runs"].push_back(rj);
  }
  if (res.has_idim) {
    j["initial_idim"] = {{"model", spec.model.name},
                         {"usable", res.idim.IsSolutionUsable()},
                         {"iterations", res.idim.iterations},
                         {"parameters", ParametersJson(res.idim.fit)}};
  }
  j["warnings"] = res.warnings;
  nlohmann::json ch = {{"time", spec.channels.time}};
  for (const auto& [n, c] : oe.outputs) ch["outputs"][n] = ScaledChannelJson(c);
  for (const auto& [n, c] : oe.inputs) ch["inputs"][n] = ScaledChannelJson(c);
  if (oe.excitation == OeExcitation::kEmpsCascade) {
    ch["reference"] = ScaledChannelJson(oe.reference);
    for (const auto& [n, c] : oe.command) ch["command"][n] = ScaledChannelJson(c);
  }
  if (oe.excitation == OeExcitation::kJointPd) {
    for (const auto& [n, c] : oe.joint_reference) ch["reference"][n] = ScaledChannelJson(c);
    for (const auto& [n, c] : oe.joint_reference_rate)
      ch["reference_rate"][n] = ScaledChannelJson(c);
    if (oe.joint_reference_rate.empty()) ch["reference_rate"] = "central differences";
    for (const auto& [n, c] : oe.command) ch["command"][n] = ScaledChannelJson(c);
    j["pd"] = {{"Kp", oe.pd_kp}, {"Kd", oe.pd_kd}};
  }
  j["channels"] = ch;
  const OutputErrorOptions& o = oe.options;
  j["oe"] = {{"substeps", o.substeps},
             {"residual_stride", o.residual_stride},
             {"command_weight", o.command_weight},
             {"max_iterations", o.max_iterations},
             {"function_tolerance", o.function_tolerance},
             {"gradient_tolerance", o.gradient_tolerance},
             {"parameter_tolerance", o.parameter_tolerance},
             {"num_threads", o.num_threads},
             {"compute_covariance", o.compute_covariance},
             {"null_space_tolerance", o.null_space_tolerance},
             {"estimate_initial_state", oe.estimate_initial_state}};
  j["oe"].update(SigmaCovarianceJson(o.covariance, o.hac));
  j["oe"]["residual_analysis"] = {{"max_lags", o.residual_analysis.max_lags},
                                  {"confidence", o.residual_analysis.confidence}};
  j["timings_s"] = {{"load", res.load_s},
                    {"preprocess", res.preprocess_s},
                    {"idim", res.idim_s},
                    {"solve", res.solve_s},
                    {"validate", res.validate_s}};
  return j.dump(2) + "\n";
}

}  // namespace

std::string ResolveDataPath(const std::string& file, const std::string& spec_dir,
                            const std::string& field) {
  namespace fs = std::filesystem;
  const fs::path p(file);
  if (p.is_absolute()) {
    if (fs::exists(p)) return file;
    throw std::invalid_argument(field + " = '" + file + "': no such file");
  }
  std::vector<std::string> tried;
  if (!spec_dir.empty()) {
    const fs::path a = fs::path(spec_dir) / p;
    if (fs::exists(a)) return a.lexically_normal().string();
    tried.push_back(a.lexically_normal().string());
  }
  if (fs::exists(p)) return p.lexically_normal().string();
  tried.push_back((fs::current_path() / p).lexically_normal().string());
  std::string t;
  for (const auto& s : tried) t += (t.empty() ? "" : ", ") + s;
  throw std::invalid_argument(field + " = '" + file + "': no such file (tried " + t +
                              "); give an absolute path or --set " + field + "=PATH");
}

namespace {

// `text_files: [{file, channels: [NAME, ...], unit}, ...]` of a run.
std::vector<InterleavedTextFile> ReadTextFiles(const Field& f, const std::string& spec_dir) {
  if (!f.IsSequence() || f.Size() == 0)
    f.Fail("a list of {file, channels: [names], unit} (numbers interleaved channel-fastest)");
  std::vector<InterleavedTextFile> out;
  for (std::size_t i = 0; i < f.Size(); ++i) {
    const Field e = f.At(i);
    if (!e.IsMap()) e.Fail("a map {file, channels, unit}");
    schema::CheckKeys(e, IdentifySpecSchema().text_file);
    InterleavedTextFile t;
    try {
      t.path = ResolveDataPath(e["file"].AsString(), spec_dir, e["file"].Path());
    } catch (const std::invalid_argument& x) {
      throw ConfigError(e["file"].Where() + ": " + x.what());
    }
    t.channels = e["channels"].AsStrings();
    if (t.channels.empty()) e["channels"].Fail("a list of >= 1 channel names");
    t.unit = e.String("unit", "");
    out.push_back(t);
  }
  return out;
}

}  // namespace

IdentifySpec ParseIdentifySpec(const Field& root) {
  // The whole spec against the schema first (identify/identify_spec_schema.h): unknown keys,
  // types, ranges and choices; what follows reads the values and checks what depends on the model.
  schema::Validate(root, IdentifySpecSchema().root);
  IdentifySpec s;
  s.source = root.File();
  s.description = root.String("description", "");
  s.method = root.String("method", "idim");
  if (s.method != "idim" && s.method != "oe") root["method"].Fail("idim or oe");
  if (s.method == "oe" && !root["oe"].IsDefined())
    root["oe"].Fail("an `oe:` section (plant, excitation, channels, estimate, ...)");
  s.has_idim_model = s.method == "idim" || root["model"].IsDefined();
  const std::string spec_dir = std::filesystem::path(s.source).parent_path().string();
  if (s.has_idim_model && root["model"].IsMap()) {
    s.chain = ParseSerialChainModel(root["model"], spec_dir, &s.model);
  } else if (s.has_idim_model) {
    try {
      s.model = FindIdentifyModel(root["model"].AsString(), "model");
    } catch (const std::invalid_argument& e) {
      throw ConfigError(root["model"].Where() + ": " + e.what());
    }
  }

  // --- runs ----------------------------------------------------------------------------------
  const Field rf = root["runs"];
  if (!rf.IsSequence() || rf.Size() == 0) rf.Fail("a list of runs, each {file, role, ...}");
  int estimation = 0;
  for (std::size_t i = 0; i < rf.Size(); ++i) {
    const Field r = rf.At(i);
    if (!r.IsMap()) r.Fail("a map {file, label, role, weight, window_s}");
    schema::CheckKeys(r, IdentifySpecSchema().run);
    RunSpec run;
    if (r["text_files"].IsDefined()) {
      if (r["file"].IsDefined()) r["file"].Fail("absent with text_files (one of them)");
      run.text_files = ReadTextFiles(r["text_files"], spec_dir);
      run.file = run.text_files[0].path;
      run.file_given = r["text_files"].At(0)["file"].AsString();
    } else {
      run.file_given = r["file"].AsString();
      try {
        run.file = ResolveDataPath(run.file_given, spec_dir, r["file"].Path());
      } catch (const std::invalid_argument& e) {
        throw ConfigError(r["file"].Where() + ": " + e.what());
      }
    }
    run.label = r.String("label", std::filesystem::path(run.file_given).filename().string());
    const std::string role = r.String("role", "estimation");
    if (role != "estimation" && role != "validation") r["role"].Fail("estimation or validation");
    run.validation = role == "validation";
    if (!run.validation) ++estimation;
    run.selection.weight = r.Double("weight", 1.0);
    if (!(run.selection.weight > 0.0) || !std::isfinite(run.selection.weight))
      r["weight"].Fail("finite and > 0");
    if (r["window_s"].IsDefined()) {
      const std::vector<double> w = r["window_s"].AsDoubles();
      if (w.size() != 2 || !(w[0] < w[1])) r["window_s"].Fail("[start, end] in s with start < end");
      run.selection.window_start_s = w[0];
      run.selection.window_end_s = w[1];
    }
    s.runs.push_back(run);
  }
  if (estimation == 0) rf.Fail("at least one run with role: estimation");

  // --- channels ------------------------------------------------------------------------------
  const Field cf = root["channels"];
  if (!s.has_idim_model) {
    schema::CheckKeys(cf, IdentifySpecSchema().channels);
    s.channels.time = cf["time"].IsDefined() ? cf["time"].AsString() : "t";
    if (cf["axes"].IsDefined())
      cf["axes"].Fail("absent without `model:` (the idim channel map of oe.initial: idim)");
    for (const char* key : {"preprocessing", "idim", "parameters"})
      if (root[key].IsDefined())
        root[key].Fail(std::string("absent without `model:` (") + key +
                       " configures the idim fit; the oe parameters are in oe.estimate)");
    s.oe = ParseOe(root["oe"], s);
    return s;
  }
  if (!cf.IsMap()) cf.Fail("a map {time, axes: [{position, force, ...}]}");
  schema::CheckKeys(cf, IdentifySpecSchema().channels);
  s.channels.time = cf["time"].IsDefined() ? cf["time"].AsString() : "t";
  const Field af = cf["axes"];
  if (!af.IsSequence()) af.Fail("a list with one entry per axis of model " + s.model.name);
  if (static_cast<int>(af.Size()) != s.model.axes)
    af.Fail(std::to_string(s.model.axes) + " entries (axes of model " + s.model.name + ")");
  for (std::size_t j = 0; j < af.Size(); ++j) {
    const Field a = af.At(j);
    if (!a.IsMap()) a.Fail("a map {position, force, position_scale, force_scale, unit}");
    schema::CheckKeys(a, IdentifySpecSchema().axis);
    AxisChannels ax;
    ax.position = a["position"].AsString();
    ax.velocity = a.String("velocity", "");
    ax.velocity_scale = a.Double("velocity_scale", 1.0);
    if (!std::isfinite(ax.velocity_scale) || ax.velocity_scale == 0.0)
      a["velocity_scale"].Fail("finite and non-zero");
    ax.force = a["force"].AsString();
    ReadScale(a["position_scale"], &ax.position_scale, &ax.position_scale_scalar);
    ReadScale(a["force_scale"], &ax.force_scale, &ax.force_scale_scalar);
    ax.unit = a.String("unit", s.model.axis_units[j]);
    s.channels.axes.push_back(ax);
  }

  // --- preprocessing -------------------------------------------------------------------------
  const Field pf = root["preprocessing"];
  schema::CheckKeys(pf, IdentifySpecSchema().preprocessing);
  PreprocessOptions& pre = s.preprocess;
  pre.sample_period_s = pf.Double("sample_period_s", 0.0);
  if (!(pre.sample_period_s >= 0.0)) pf["sample_period_s"].Fail(">= 0 (0 = from the time channel)");
  const Field lf = pf["lowpass"];
  schema::CheckKeys(lf, IdentifySpecSchema().lowpass);
  pre.lowpass = lf.Bool("enabled", true);
  pre.lowpass_order = lf.Int("order", 4);
  if (pre.lowpass_order < 1 || pre.lowpass_order > 20) lf["order"].Fail("1..20");
  if (lf["cutoff_hz"].IsDefined() && lf["cutoff_normalised"].IsDefined())
    lf["cutoff_normalised"].Fail("absent when cutoff_hz is given (one of them)");
  if (lf["cutoff_hz"].IsDefined()) {
    pre.lowpass_cutoff_hz = lf["cutoff_hz"].AsDouble();
    if (!(pre.lowpass_cutoff_hz > 0.0)) lf["cutoff_hz"].Fail("> 0");
  }
  pre.lowpass_cutoff_normalised = lf.Double("cutoff_normalised", 0.2);
  if (!(pre.lowpass_cutoff_normalised > 0.0 && pre.lowpass_cutoff_normalised < 1.0))
    lf["cutoff_normalised"].Fail("in (0, 1)");
  // The force/torque low-pass: present = on (enabled: true), its order and cut-off defaulting
  // to the position low-pass's.
  const Field ff = pf["force_lowpass"];
  schema::CheckKeys(ff, IdentifySpecSchema().force_lowpass);
  if (ff.IsDefined() && !ff.IsMap())
    ff.Fail("a map {enabled, order, cutoff_hz | cutoff_normalised}");
  pre.force_lowpass = ff.IsDefined() && ff.Bool("enabled", true);
  pre.force_lowpass_order = ff.Int("order", pre.lowpass_order);
  if (pre.force_lowpass_order < 1 || pre.force_lowpass_order > 20) ff["order"].Fail("1..20");
  if (ff["cutoff_hz"].IsDefined() && ff["cutoff_normalised"].IsDefined())
    ff["cutoff_normalised"].Fail("absent when cutoff_hz is given (one of them)");
  pre.force_lowpass_cutoff_hz = pre.lowpass_cutoff_hz;
  pre.force_lowpass_cutoff_normalised = pre.lowpass_cutoff_normalised;
  if (ff["cutoff_hz"].IsDefined()) {
    pre.force_lowpass_cutoff_hz = ff["cutoff_hz"].AsDouble();
    if (!(pre.force_lowpass_cutoff_hz > 0.0)) ff["cutoff_hz"].Fail("> 0");
  }
  if (ff["cutoff_normalised"].IsDefined()) {
    pre.force_lowpass_cutoff_hz = std::numeric_limits<double>::quiet_NaN();
    pre.force_lowpass_cutoff_normalised = ff["cutoff_normalised"].AsDouble();
    if (!(pre.force_lowpass_cutoff_normalised > 0.0 && pre.force_lowpass_cutoff_normalised < 1.0))
      ff["cutoff_normalised"].Fail("in (0, 1)");
  }
  const Field tf = pf["trim"];
  schema::CheckKeys(tf, IdentifySpecSchema().trim);
  pre.trim_start = tf.Int("start_samples", 0);
  pre.trim_end = tf.Int("end_samples", 0);
  if (pre.trim_start < 0) tf["start_samples"].Fail(">= 0");
  if (pre.trim_end < 0) tf["end_samples"].Fail(">= 0");
  pre.decimation = pf.Int("decimate", 1);
  if (pre.decimation < 1) pf["decimate"].Fail(">= 1 (1 = no decimation)");
  pre.zoh_force_average = pf.Bool("zoh_force_average", false);
  pre.sign_deadband = pf.Double("sign_deadband", 0.0);
  if (!(pre.sign_deadband >= 0.0)) pf["sign_deadband"].Fail(">= 0");
  pre.drop_repeated_samples = pf.Bool("drop_repeated_samples", false);
  pre.snap_time_s = pf.Double("snap_time_s", 0.0);
  if (!(pre.snap_time_s >= 0.0)) pf["snap_time_s"].Fail(">= 0 [s] (0 = off)");
  pre.resample_s = pf.Double("resample_s", 0.0);
  if (!(pre.resample_s >= 0.0)) pf["resample_s"].Fail(">= 0 [s] (0 = off)");
  if (pre.resample_s > 0.0 && pre.sample_period_s > 0.0 && pre.sample_period_s != pre.resample_s)
    pf["sample_period_s"].Fail("0 or equal to resample_s (the grid is the sample period)");

  // --- idim ----------------------------------------------------------------------------------
  const Field idf = root["idim"];
  schema::CheckKeys(idf, IdentifySpecSchema().idim);
  const std::string loss = idf.String("loss", "squared");
  if (loss == "squared")
    s.idim.loss = IdimLoss::kSquared;
  else if (loss == "huber")
    s.idim.loss = IdimLoss::kHuber;
  else if (loss == "cauchy")
    s.idim.loss = IdimLoss::kCauchy;
  else if (loss == "soft_l1")
    s.idim.loss = IdimLoss::kSoftL1;
  else
    idf["loss"].Fail("squared, huber, cauchy or soft_l1");
  s.idim.loss_scale = idf.Double("loss_scale", 1.0);
  if (!(s.idim.loss_scale > 0.0)) idf["loss_scale"].Fail("> 0 (in the unit of the force/torque)");
  const std::string nv = idf.String("noise_variance", "residual_dof");
  if (nv == "residual_dof")
    s.idim.noise_variance = NoiseVariance::kResidualDof;
  else if (nv == "matlab_std")
    s.idim.noise_variance = NoiseVariance::kMatlabStd;
  else
    idf["noise_variance"].Fail("residual_dof or matlab_std");
  s.idim.rank_tolerance = idf.Double("rank_tolerance", 1e-9);
  if (!(s.idim.rank_tolerance > 0.0 && s.idim.rank_tolerance < 1.0))
    idf["rank_tolerance"].Fail("in (0, 1)");
  const std::string blocks = idf.String("residual_blocks", "dense");
  if (blocks != "dense" && blocks != "per_sample")
    idf["residual_blocks"].Fail("dense or per_sample");
  s.idim.dense_block = blocks == "dense";
  s.idim.max_iterations = idf.Int("max_iterations", 50);
  if (s.idim.max_iterations < 1) idf["max_iterations"].Fail(">= 1");
  ReadSigmaCovariance(idf, &s.idim.covariance, &s.idim.hac);
  ReadResidualAnalysis(idf["residual_analysis"], &s.idim.residual_analysis);

  // --- parameters ----------------------------------------------------------------------------
  s.parameters.assign(s.model.parameters.size(), ParameterSetup{});
  for (std::size_t i = 0; i < s.model.parameters.size(); ++i)
    s.parameters[i].initial = s.model.parameters[i].nominal;
  const Field prf = root["parameters"];
  if (prf.IsDefined()) {
    if (!prf.IsMap()) prf.Fail("a map {NAME: {initial, lower, upper, fixed}}");
    for (const auto& key : prf.Keys()) {
      const int i = FindParameter(s.model.parameters, key);
      if (i < 0)
        prf[key].FailMessage("unknown parameter of model " + s.model.name +
                             "; known: " + ParameterNames(s.model.parameters));
      const Field e = prf[key];
      schema::CheckKeys(e, IdentifySpecSchema().parameter);
      ParameterSetup& ps = s.parameters[static_cast<std::size_t>(i)];
      ps.initial = e.Double("initial", ps.initial);
      ps.lower = e.Double("lower", ps.lower);
      ps.upper = e.Double("upper", ps.upper);
      ps.fixed = e.Bool("fixed", false);
      if (!(ps.lower <= ps.upper)) e.Fail("lower <= upper");
      if (!std::isfinite(ps.initial)) e["initial"].Fail("finite");
    }
  }
  if (root["oe"].IsDefined()) s.oe = ParseOe(root["oe"], s);
  return s;
}

IdentifySpec LoadIdentifySpec(const std::string& path, const std::vector<std::string>& overrides) {
  IdentifySpec s = ParseIdentifySpec(LoadYamlFile(path, overrides));
  s.source = path;
  return s;
}

IdentificationResult RunIdentification(const IdentifySpec& spec) {
  for (std::size_t i = 0; i < spec.runs.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (spec.runs[i].label == spec.runs[k].label)
        throw std::invalid_argument("runs." + std::to_string(i) + ".label = '" +
                                    spec.runs[i].label + "' is also the label of runs." +
                                    std::to_string(k) + "; expected unique labels");
  if (spec.method == "oe") return RunOutputErrorIdentification(spec);
  IdentificationResult res;
  // Each run is read, hashed and turned into its regression independently, one task per run
  // (the runs are independent; errors surface in spec order).
  struct Prepared {
    RunOutcome outcome;
    Regression regression;
    double load_s = 0.0, preprocess_s = 0.0;
  };
  auto prepare = [&spec](std::size_t i, int est_index) {
    const RunSpec& r = spec.runs[i];
    Prepared p;
    auto t = Clock::now();
    auto hash = std::async(std::launch::async, [&r] { return RunSha256(r); });
    LoggedRun run = r.text_files.empty() ? ReadMappedRun(r.file, spec.channels)
                                         : ReadInterleavedText(r.text_files);
    p.outcome.sha256 = hash.get();
    p.load_s = Seconds(t);
    t = Clock::now();
    p.outcome.label = r.label;
    p.outcome.file = r.file;
    p.outcome.validation = r.validation;
    p.regression =
        BuildRegression(run, spec.model, spec.channels, spec.preprocess, r.selection, est_index);
    p.outcome.rows = static_cast<int>(p.regression.X.rows());
    p.outcome.sample_period_s =
        p.regression.sample_period_s.empty() ? 0.0 : p.regression.sample_period_s[0];
    p.preprocess_s = Seconds(t);
    return p;
  };
  std::vector<std::future<Prepared>> tasks;
  int n_est = 0;
  for (std::size_t i = 0; i < spec.runs.size(); ++i)
    tasks.push_back(
        std::async(std::launch::async, prepare, i, spec.runs[i].validation ? 0 : n_est++));
  std::vector<Prepared> prepared;
  for (auto& t : tasks) prepared.push_back(t.get());

  std::vector<Regression> est;
  std::vector<std::string> est_labels;
  std::vector<Regression> val(spec.runs.size());
  std::vector<std::size_t> est_of_run(spec.runs.size(), 0);  // index into est
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    Prepared& p = prepared[i];
    res.load_s = std::max(res.load_s, p.load_s);
    res.preprocess_s = std::max(res.preprocess_s, p.preprocess_s);
    res.runs.push_back(p.outcome);
    res.warnings.insert(res.warnings.end(), p.regression.warnings.begin(),
                        p.regression.warnings.end());
    if (spec.runs[i].validation) {
      val[i] = std::move(p.regression);
    } else {
      est_labels.push_back(spec.runs[i].label);
      est_of_run[i] = est.size();
      est.push_back(std::move(p.regression));
    }
  }
  auto t0 = Clock::now();
  const Regression joint = StackRegressions(est);
  std::vector<std::string> units;
  for (const auto& a : spec.channels.axes) units.push_back(a.unit);
  res.idim = SolveIdim(joint, spec.model.parameters, spec.parameters, spec.idim, est_labels, units);
  res.solve_s = Seconds(t0);
  if (spec.chain.regressor != nullptr && res.idim.IsSolutionUsable()) {
    res.relative_error_all_pct = RelativeErrorAllRows(joint, ParameterValues(res.idim.fit));
    if (spec.chain.feasible.enabled) {
      t0 = Clock::now();
      res.feasible =
          FitFeasibleChain(*spec.chain.regressor, joint, res.idim.fit, spec.chain.feasible, units);
      res.feasible_s = Seconds(t0);
      if (!res.feasible.AllFeasible())
        res.warnings.push_back("feasible fit: a link fails the feasibility checks");
    }
  }
  res.warnings.insert(res.warnings.end(), res.idim.fit.warnings.begin(),
                      res.idim.fit.warnings.end());

  t0 = Clock::now();
  const Eigen::VectorXd theta = ParameterValues(res.idim.fit);
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    const bool validation = spec.runs[i].validation;
    const Regression& reg = validation ? val[i] : est[est_of_run[i]];
    if (!validation) {
      const std::string prefix = spec.runs[i].label + " axis ";
      for (const auto& q : res.idim.fit.quality)
        if (q.signal.rfind(prefix, 0) == 0) res.runs[i].quality.push_back(q);
    }
    for (int a = 0; a < spec.model.axes; ++a) {
      const AxisRows part = RowsOfAxis(reg, a);
      const std::string& unit = spec.channels.axes[static_cast<std::size_t>(a)].unit;
      if (validation)
        res.runs[i].quality.push_back(
            EvaluateFit(part.X, part.y, theta, spec.runs[i].label + " axis " + std::to_string(a),
                        unit, &spec.idim.residual_analysis, &spec.model.parameters));
      SignalTrace s;
      s.signal = spec.runs[i].label + " axis " + std::to_string(a);
      s.axis = a;
      s.unit = unit;
      s.t_s = part.t_s;
      s.measured.assign(part.y.data(), part.y.data() + part.y.size());
      const Eigen::VectorXd yhat = part.X * theta;
      s.predicted.assign(yhat.data(), yhat.data() + yhat.size());
      res.runs[i].traces.push_back(std::move(s));
    }
  }
  res.validate_s = Seconds(t0);
  return res;
}

LoggedRun PredictionSeries(const IdentificationResult& res) {
  LoggedRun out;
  if (res.method == "oe") return out;
  std::vector<double> run, validation, axis, t, measured, predicted, residual;
  for (std::size_t i = 0; i < res.runs.size(); ++i)
    for (const auto& s : res.runs[i].traces)
      for (std::size_t k = 0; k < s.measured.size(); ++k) {
        run.push_back(static_cast<double>(i));
        validation.push_back(res.runs[i].validation ? 1.0 : 0.0);
        axis.push_back(s.axis);
        t.push_back(s.t_s[k]);
        measured.push_back(s.measured[k]);
        predicted.push_back(s.predicted[k]);
        residual.push_back(s.measured[k] - s.predicted[k]);
      }
  std::string units;  // e.g. "N; N m": the force/torque unit of each axis
  if (!res.runs.empty())
    for (const auto& s : res.runs[0].traces)
      units += (units.empty() ? "" : "; ") + (s.unit.empty() ? std::string("-") : s.unit);
  out.Add("run", "-", run);
  out.Add("validation", "-", validation);
  out.Add("axis", "-", axis);
  out.Add("t", "s", t);
  out.Add("measured", units, measured);
  out.Add("predicted", units, predicted);
  out.Add("residual", units, residual);
  return out;
}

std::string FittedParametersYaml(const IdentifySpec& spec, const IdentificationResult& res) {
  std::ostringstream o;
  o << "# Fitted parameters written by `adaptune identify` (docs/identify.md). Usable by\n"
       "# `adaptune simulate` as controller.model_parameters_file or plant.parameters_file.\n";
  const bool oe = res.method == "oe";
  o << "method: " << res.method << "\n";
  if (oe) {
    o << "plant: " << spec.oe.plant_model << "\n";
    o << "excitation: " << OeExcitationName(spec.oe.excitation) << "\n";
    o << "initial: " << (spec.oe.initial_from_idim ? "idim" : "given") << "\n";
  } else {
    o << "model: " << spec.model.name << "\n";
    o << "regressor: " << spec.model.regressor << "\n";
  }
  o << "spec: " << Quoted(spec.source) << "\n";
  o << "status: " << (res.IsSolutionUsable() ? "ok" : "failed") << "\n";
  o << "inputs:\n";
  for (const auto& r : res.runs)
    o << "  - {file: " << Quoted(r.file)
      << ", role: " << (r.validation ? "validation" : "estimation") << ", sha256: " << r.sha256
      << "}\n";
  // A serial chain whose feasible fit ran and passed: its parameters are the model a simulation
  // can run (the OLS ones may give a link a negative inertia); the OLS estimates stay beside them.
  const FeasibleChainFit& feasible = res.feasible;
  const auto& fitted = res.Fit().parameters;
  const bool use_feasible = !oe && spec.chain.regressor && feasible.ran && feasible.AllFeasible() &&
                            feasible.base.size() == static_cast<Eigen::Index>(fitted.size());
  if (use_feasible)
    o << "# parameters: the physically feasible fit (log-Cholesky, every link feasible); value is\n"
         "# its estimate, ols_value the least-squares one, sigma that of the least-squares "
         "estimate\n"
         "# (the feasible fit has no covariance of its own).\n"
         "parameter_set: feasible\n";
  o << "parameters:\n";
  for (std::size_t i = 0; i < fitted.size(); ++i) {
    const FittedParameter& p = fitted[i];
    const double value = use_feasible ? feasible.base(static_cast<Eigen::Index>(i)) : p.value;
    o << "  " << p.name << ": {value: " << Yd(value);
    if (use_feasible) o << ", ols_value: " << Yd(p.value);
    o << ", sigma: " << Yd(p.sigma) << ", sigma_pct: " << Yd(p.SigmaPercent())
      << ", unit: " << Quoted(p.unit) << ", lower: " << Yd(p.lower) << ", upper: " << Yd(p.upper)
      << ", fixed: " << (p.fixed ? "true" : "false")
      << ", identifiable: " << (p.identifiable ? "true" : "false") << "}\n";
  }
  return o.str();
}

std::string ReportJson(const IdentifySpec& spec, const IdentificationResult& res) {
  if (res.method == "oe") return OeReportJson(spec, res);
  const IdimSummary& s = res.idim;
  const ParameterFit& f = s.fit;
  nlohmann::json j;
  j["method"] = f.method;
  j["spec"] = spec.source;
  j["description"] = spec.description;
  j["model"] = spec.model.name;
  j["regressor"] = spec.model.regressor;
  j["status"] = s.status == IdimStatus::kConverged       ? "converged"
                : s.status == IdimStatus::kNoConvergence ? "no_convergence"
                                                         : "failed";
  j["usable"] = s.IsSolutionUsable();
  j["solver"] = {{"ceres_termination", s.ceres_termination},
                 {"message", s.message},
                 {"iterations", s.iterations},
                 {"initial_cost", Jd(s.initial_cost)},
                 {"final_cost", Jd(s.final_cost)},
                 {"covariance", s.covariance_method}};
  AddFitJson(f, &j);
  j["condition_number"] = Jd(s.condition_number_unscaled);
  j["rank"] = s.rank;
  j["rows"] = s.rows;
  j["runs"] = nlohmann::json::array();
  for (const auto& r : res.runs) {
    nlohmann::json rj = {{"label", r.label},
                         {"file", r.file},
                         {"role", r.validation ? "validation" : "estimation"},
                         {"sha256", r.sha256},
                         {"rows", r.rows},
                         {"sample_period_s", r.sample_period_s}};
    rj["quality"] = nlohmann::json::array();
    for (const auto& q : r.quality) rj["quality"].push_back(QualityJson(q));
    j["runs"].push_back(rj);
  }
  j["warnings"] = res.warnings;
  const PreprocessOptions& p = spec.preprocess;
  j["preprocessing"] = {{"sample_period_s", p.sample_period_s},
                        {"lowpass",
                         {{"enabled", p.lowpass},
                          {"order", p.lowpass_order},
                          {"cutoff_hz", Jd(p.lowpass_cutoff_hz)},
                          {"cutoff_normalised", p.lowpass_cutoff_normalised}}},
                        {"derivatives", "central differences (MATLAB gradient), twice"},
                        {"trim", {{"start_samples", p.trim_start}, {"end_samples", p.trim_end}}},
                        {"force_lowpass",
                         {{"enabled", p.force_lowpass},
                          {"order", p.force_lowpass_order},
                          {"cutoff_hz", Jd(p.force_lowpass_cutoff_hz)},
                          {"cutoff_normalised", p.force_lowpass_cutoff_normalised}}},
                        {"decimate", p.decimation},
                        {"sign_deadband", p.sign_deadband},
                        {"zoh_force_average", p.zoh_force_average}};
  j["idim"] = {
      {"loss", LossName(spec.idim.loss)},
      {"loss_scale", spec.idim.loss_scale},
      {"noise_variance",
       spec.idim.noise_variance == NoiseVariance::kMatlabStd ? "matlab_std" : "residual_dof"},
      {"rank_tolerance", spec.idim.rank_tolerance},
      {"residual_blocks", spec.idim.dense_block ? "dense" : "per_sample"},
      {"residual_analysis",
       {{"max_lags", spec.idim.residual_analysis.max_lags},
        {"confidence", spec.idim.residual_analysis.confidence}}}};
  j["idim"].update(SigmaCovarianceJson(spec.idim.covariance, spec.idim.hac));
  j["timings_s"] = {{"load", res.load_s},
                    {"preprocess", res.preprocess_s},
                    {"solve", res.solve_s},
                    {"validate", res.validate_s}};
  if (p.drop_repeated_samples || p.snap_time_s > 0.0 || p.resample_s > 0.0)
    j["preprocessing"]["irregular_time"] = {{"drop_repeated_samples", p.drop_repeated_samples},
                                            {"snap_time_s", p.snap_time_s},
                                            {"resample_s", p.resample_s}};
  nlohmann::json velocity = nlohmann::json::object();
  for (std::size_t a = 0; a < spec.channels.axes.size(); ++a)
    if (!spec.channels.axes[a].velocity.empty())
      velocity[std::to_string(a)] = {{"channel", spec.channels.axes[a].velocity},
                                     {"scale", spec.channels.axes[a].velocity_scale}};
  if (!velocity.empty())
    j["preprocessing"]["measured_velocity"] = {
        {"axes", velocity},
        {"derivatives", "q' = the low-passed measured velocity, q'' its central difference"}};
  if (spec.chain.regressor != nullptr) {
    j["serial_chain"] = SerialChainJson(spec, res);
    j["timings_s"]["feasible"] = res.feasible_s;
  }
  return j.dump(2) + "\n";
}

std::string SerialChainBrief(const IdentifySpec& spec, const IdentificationResult& res) {
  if (spec.chain.regressor == nullptr || res.method != "idim") return "";
  const SerialChainRegressor& m = *spec.chain.regressor;
  const BaseParameters& b = m.base();
  std::ostringstream o;
  char buf[320];
  std::snprintf(buf, sizeof(buf),
                "  serial chain %s (%s, %d joints): %d base parameters of %d standard; relative "
                "error over all joints %.4f %%\n",
                m.chain().Description().name.c_str(), m.source().c_str(), m.chain().NumJoints(),
                b.rank, b.num_standard, res.relative_error_all_pct);
  o << buf << "  base parameters (standard -> base):\n";
  for (int k = 0; k < b.rank; ++k)
    o << "    " << b.parameters[static_cast<std::size_t>(k)].name << " = "
      << b.names[static_cast<std::size_t>(k)] << "\n";
  const FeasibleChainFit& f = res.feasible;
  if (f.ran) {
    std::snprintf(buf, sizeof(buf),
                  "  feasible (log-Cholesky): %s after %d iterations, %s; residual +%.3f %% vs "
                  "OLS, relative error %.4f %%\n",
                  f.converged ? "converged" : "NOT converged", f.iterations,
                  f.AllFeasible() ? "every link physically consistent" : "A LINK IS INFEASIBLE",
                  f.residual_growth_pct, f.relative_error_pct);
    o << buf;
    for (std::size_t i = 0; i < f.links.size(); ++i) {
      const LinkFeasibility& l = f.links[i];
      std::snprintf(buf, sizeof(buf),
                    "    link %zu: m %.4g kg, com (%.4g, %.4g, %.4g) m, principal inertia at com "
                    "(%.3g, %.3g, %.3g) kg m^2, min eig(J) %.3g%s\n",
                    i + 1, l.mass, l.com(0), l.com(1), l.com(2), l.principal(0), l.principal(1),
                    l.principal(2), l.min_pseudo_eigenvalue, l.Feasible() ? "" : "  INFEASIBLE");
      o << buf;
    }
  }
  return o.str();
}

std::vector<ExpectedParameter> LoadExpectedParameters(const std::string& path, double cli_rtol) {
  const Field root = LoadYamlFile(path, {});
  root.CheckKeys({"description", "rtol", "atol", "parameters", "method", "model", "regressor",
                  "plant", "excitation", "initial", "spec", "status", "inputs", "parameter_set"});
  const double file_rtol = root.Double("rtol", 1e-3);
  const double file_atol = root.Double("atol", 0.0);
  if (!(file_rtol >= 0.0)) root["rtol"].Fail(">= 0");
  if (!(file_atol >= 0.0)) root["atol"].Fail(">= 0");
  const double rtol = cli_rtol >= 0.0 ? cli_rtol : file_rtol;
  const Field pf = root["parameters"];
  if (!pf.IsMap() || pf.Size() == 0) pf.Fail("a map {NAME: VALUE or {value, rtol, atol}}");
  std::vector<ExpectedParameter> out;
  for (const auto& key : pf.Keys()) {
    const Field e = pf[key];
    ExpectedParameter x;
    x.name = key;
    x.rtol = rtol;
    x.atol = file_atol;
    if (e.IsScalar()) {
      x.value = e.AsDouble();
    } else {
      e.CheckKeys({"value", "ols_value", "rtol", "atol", "sigma", "sigma_pct", "unit", "lower",
                   "upper", "fixed", "identifiable"});
      // A fitted file of a feasible chain fit: --expect checks the least-squares estimate.
      x.value = (e["ols_value"].IsDefined() ? e["ols_value"] : e["value"]).AsDouble();
      x.rtol = e.Double("rtol", x.rtol);
      x.atol = e.Double("atol", x.atol);
      if (!(x.rtol >= 0.0)) e["rtol"].Fail(">= 0");
      if (!(x.atol >= 0.0)) e["atol"].Fail(">= 0");
    }
    if (!std::isfinite(x.value)) e.Fail("a finite expected value");
    out.push_back(x);
  }
  return out;
}

std::vector<std::string> CheckExpected(const ParameterFit& fit,
                                       const std::vector<ExpectedParameter>& expected) {
  std::vector<std::string> drift;
  for (const auto& x : expected) {
    const FittedParameter* p = nullptr;
    for (const auto& q : fit.parameters)
      if (q.name == x.name) p = &q;
    if (p == nullptr) {
      drift.push_back(x.name + ": not a parameter of the fit");
      continue;
    }
    const double tol = x.atol + x.rtol * std::abs(x.value);
    if (!(std::abs(p->value - x.value) <= tol)) {
      std::ostringstream m;
      m << std::setprecision(10) << x.name << " = " << p->value << " " << p->unit << "; expected "
        << x.value << " +- " << std::setprecision(4) << tol << " (rtol " << x.rtol << ", atol "
        << x.atol << ")";
      drift.push_back(m.str());
    }
  }
  return drift;
}

}  // namespace adaptune
