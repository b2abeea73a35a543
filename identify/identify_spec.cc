#include "identify/identify_spec.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <iomanip>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "data/logged_run.h"
#include "data/sha256.h"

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

nlohmann::json QualityJson(const FitQuality& q) {
  return {{"signal", q.signal},
          {"unit", q.unit},
          {"samples", q.num_samples},
          {"residual_rms", Jd(q.residual_rms)},
          {"relative_error_pct", Jd(q.relative_error_pct)},
          {"fit_pct", Jd(q.fit_pct)}};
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

IdentifySpec ParseIdentifySpec(const Field& root) {
  root.CheckKeys({"description", "method", "model", "runs", "channels", "preprocessing", "idim",
                  "oe", "parameters"});
  IdentifySpec s;
  s.source = root.File();
  s.description = root.String("description", "");
  s.method = root.String("method", "idim");
  if (s.method == "oe")
    root["method"].Fail(
        "idim (the output-error method `oe` is reserved; it is not available in "
        "this version)");
  if (s.method != "idim") root["method"].Fail("idim or oe");
  if (root["oe"].IsDefined()) s.oe = YAML::Clone(root["oe"].Node());
  try {
    s.model = FindIdentifyModel(root["model"].AsString(), "model");
  } catch (const std::invalid_argument& e) {
    throw ConfigError(root["model"].Where() + ": " + e.what());
  }
  const std::string spec_dir = std::filesystem::path(s.source).parent_path().string();

  // --- runs ----------------------------------------------------------------------------------
  const Field rf = root["runs"];
  if (!rf.IsSequence() || rf.Size() == 0) rf.Fail("a list of runs, each {file, role, ...}");
  int estimation = 0;
  for (std::size_t i = 0; i < rf.Size(); ++i) {
    const Field r = rf.At(i);
    if (!r.IsMap()) r.Fail("a map {file, label, role, weight, window_s}");
    r.CheckKeys({"file", "label", "role", "weight", "window_s"});
    RunSpec run;
    run.file_given = r["file"].AsString();
    try {
      run.file = ResolveDataPath(run.file_given, spec_dir, r["file"].Path());
    } catch (const std::invalid_argument& e) {
      throw ConfigError(r["file"].Where() + ": " + e.what());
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
  if (!cf.IsMap()) cf.Fail("a map {time, axes: [{position, force, ...}]}");
  cf.CheckKeys({"time", "axes"});
  s.channels.time = cf["time"].IsDefined() ? cf["time"].AsString() : "t";
  const Field af = cf["axes"];
  if (!af.IsSequence()) af.Fail("a list with one entry per axis of model " + s.model.name);
  if (static_cast<int>(af.Size()) != s.model.axes)
    af.Fail(std::to_string(s.model.axes) + " entries (axes of model " + s.model.name + ")");
  for (std::size_t j = 0; j < af.Size(); ++j) {
    const Field a = af.At(j);
    if (!a.IsMap()) a.Fail("a map {position, force, position_scale, force_scale, unit}");
    a.CheckKeys({"position", "force", "position_scale", "force_scale", "unit"});
    AxisChannels ax;
    ax.position = a["position"].AsString();
    ax.force = a["force"].AsString();
    ReadScale(a["position_scale"], &ax.position_scale, &ax.position_scale_scalar);
    ReadScale(a["force_scale"], &ax.force_scale, &ax.force_scale_scalar);
    ax.unit = a.String("unit", s.model.axis_units[j]);
    s.channels.axes.push_back(ax);
  }

  // --- preprocessing -------------------------------------------------------------------------
  const Field pf = root["preprocessing"];
  pf.CheckKeys(
      {"sample_period_s", "lowpass", "trim", "decimate", "sign_deadband", "zoh_force_average"});
  PreprocessOptions& pre = s.preprocess;
  pre.sample_period_s = pf.Double("sample_period_s", 0.0);
  if (!(pre.sample_period_s >= 0.0)) pf["sample_period_s"].Fail(">= 0 (0 = from the time channel)");
  const Field lf = pf["lowpass"];
  lf.CheckKeys({"enabled", "order", "cutoff_hz", "cutoff_normalised"});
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
  const Field tf = pf["trim"];
  tf.CheckKeys({"start_samples", "end_samples"});
  pre.trim_start = tf.Int("start_samples", 0);
  pre.trim_end = tf.Int("end_samples", 0);
  if (pre.trim_start < 0) tf["start_samples"].Fail(">= 0");
  if (pre.trim_end < 0) tf["end_samples"].Fail(">= 0");
  pre.decimation = pf.Int("decimate", 1);
  if (pre.decimation < 1) pf["decimate"].Fail(">= 1 (1 = no decimation)");
  pre.zoh_force_average = pf.Bool("zoh_force_average", false);
  pre.sign_deadband = pf.Double("sign_deadband", 0.0);
  if (!(pre.sign_deadband >= 0.0)) pf["sign_deadband"].Fail(">= 0");

  // --- idim ----------------------------------------------------------------------------------
  const Field idf = root["idim"];
  idf.CheckKeys({"loss", "loss_scale", "noise_variance", "rank_tolerance", "residual_blocks",
                 "max_iterations"});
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
      e.CheckKeys({"initial", "lower", "upper", "fixed"});
      ParameterSetup& ps = s.parameters[static_cast<std::size_t>(i)];
      ps.initial = e.Double("initial", ps.initial);
      ps.lower = e.Double("lower", ps.lower);
      ps.upper = e.Double("upper", ps.upper);
      ps.fixed = e.Bool("fixed", false);
      if (!(ps.lower <= ps.upper)) e.Fail("lower <= upper");
      if (!std::isfinite(ps.initial)) e["initial"].Fail("finite");
    }
  }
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
    auto hash = std::async(std::launch::async, [&r] { return Sha256FileHex(r.file); });
    LoggedRun run;
    {
      // matio (and HDF5 behind it for v7.3 files) is not guaranteed thread-safe: one reader at
      // a time; hashing and preprocessing still overlap.
      static std::mutex reader_mutex;
      const std::lock_guard<std::mutex> lock(reader_mutex);
      run = ReadLoggedRun(r.file);
    }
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
      est.push_back(std::move(p.regression));
    }
  }
  auto t0 = Clock::now();
  const Regression joint = StackRegressions(est);
  std::vector<std::string> units;
  for (const auto& a : spec.channels.axes) units.push_back(a.unit);
  res.idim = SolveIdim(joint, spec.model.parameters, spec.parameters, spec.idim, est_labels, units);
  res.solve_s = Seconds(t0);
  res.warnings.insert(res.warnings.end(), res.idim.fit.warnings.begin(),
                      res.idim.fit.warnings.end());

  t0 = Clock::now();
  const Eigen::VectorXd theta = ParameterValues(res.idim.fit);
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    if (!spec.runs[i].validation) {
      const std::string prefix = spec.runs[i].label + " axis ";
      for (const auto& q : res.idim.fit.quality)
        if (q.signal.rfind(prefix, 0) == 0) res.runs[i].quality.push_back(q);
      continue;
    }
    const Regression& reg = val[i];
    for (int a = 0; a < spec.model.axes; ++a) {
      std::vector<Eigen::Index> rows;
      for (Eigen::Index k = 0; k < reg.X.rows(); ++k)
        if (reg.row_axis[static_cast<std::size_t>(k)] == a) rows.push_back(k);
      Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), reg.X.cols());
      Eigen::VectorXd y(static_cast<Eigen::Index>(rows.size()));
      for (std::size_t k = 0; k < rows.size(); ++k) {
        X.row(static_cast<Eigen::Index>(k)) = reg.X.row(rows[k]);
        y(static_cast<Eigen::Index>(k)) = reg.y(rows[k]);
      }
      res.runs[i].quality.push_back(
          EvaluateFit(X, y, theta, spec.runs[i].label + " axis " + std::to_string(a),
                      spec.channels.axes[static_cast<std::size_t>(a)].unit));
    }
  }
  res.validate_s = Seconds(t0);
  return res;
}

std::string FittedParametersYaml(const IdentifySpec& spec, const IdentificationResult& res) {
  std::ostringstream o;
  o << "# Fitted parameters written by `adaptune identify` (docs/identify.md). Usable by\n"
       "# `adaptune simulate` as controller.model_parameters_file or plant.parameters_file.\n";
  o << "method: " << res.idim.fit.method << "\n";
  o << "model: " << spec.model.name << "\n";
  o << "regressor: " << spec.model.regressor << "\n";
  o << "spec: " << Quoted(spec.source) << "\n";
  o << "status: " << (res.idim.IsSolutionUsable() ? "ok" : "failed") << "\n";
  o << "inputs:\n";
  for (const auto& r : res.runs)
    o << "  - {file: " << Quoted(r.file)
      << ", role: " << (r.validation ? "validation" : "estimation") << ", sha256: " << r.sha256
      << "}\n";
  o << "parameters:\n";
  for (const auto& p : res.idim.fit.parameters) {
    o << "  " << p.name << ": {value: " << Yd(p.value) << ", sigma: " << Yd(p.sigma)
      << ", sigma_pct: " << Yd(p.SigmaPercent()) << ", unit: " << Quoted(p.unit)
      << ", lower: " << Yd(p.lower) << ", upper: " << Yd(p.upper)
      << ", fixed: " << (p.fixed ? "true" : "false")
      << ", identifiable: " << (p.identifiable ? "true" : "false") << "}\n";
  }
  return o.str();
}

std::string ReportJson(const IdentifySpec& spec, const IdentificationResult& res) {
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
  j["parameters"] = nlohmann::json::array();
  for (const auto& p : f.parameters)
    j["parameters"].push_back({{"name", p.name},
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
  nlohmann::json free_names = nlohmann::json::array();
  for (int i : f.free_indices) free_names.push_back(f.parameters[static_cast<std::size_t>(i)].name);
  j["free_parameters"] = free_names;
  j["covariance"] = MatrixJson(f.covariance);
  j["correlation"] = MatrixJson(f.correlation);
  j["condition_number_scaled"] = Jd(f.condition_number);
  j["condition_number"] = Jd(s.condition_number_unscaled);
  j["rank"] = s.rank;
  j["rows"] = s.rows;
  j["noise_variance"] = Jd(f.noise_variance);
  j["unidentifiable"] = nlohmann::json::array();
  for (const auto& u : f.unidentifiable)
    j["unidentifiable"].push_back({{"parameters", u.parameters},
                                   {"coefficients", u.coefficients},
                                   {"relative_singular_value", u.singular_value},
                                   {"description", u.Describe()}});
  j["quality"] = nlohmann::json::array();
  for (const auto& q : f.quality) j["quality"].push_back(QualityJson(q));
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
                        {"decimate", p.decimation},
                        {"sign_deadband", p.sign_deadband},
                        {"zoh_force_average", p.zoh_force_average}};
  j["idim"] = {
      {"loss", LossName(spec.idim.loss)},
      {"loss_scale", spec.idim.loss_scale},
      {"noise_variance",
       spec.idim.noise_variance == NoiseVariance::kMatlabStd ? "matlab_std" : "residual_dof"},
      {"rank_tolerance", spec.idim.rank_tolerance},
      {"residual_blocks", spec.idim.dense_block ? "dense" : "per_sample"}};
  j["timings_s"] = {{"load", res.load_s},
                    {"preprocess", res.preprocess_s},
                    {"solve", res.solve_s},
                    {"validate", res.validate_s}};
  return j.dump(2) + "\n";
}

std::vector<ExpectedParameter> LoadExpectedParameters(const std::string& path, double cli_rtol) {
  const Field root = LoadYamlFile(path, {});
  root.CheckKeys({"description", "rtol", "atol", "parameters", "method", "model", "regressor",
                  "spec", "status", "inputs"});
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
      e.CheckKeys({"value", "rtol", "atol", "sigma", "sigma_pct", "unit", "lower", "upper", "fixed",
                   "identifiable"});
      x.value = e["value"].AsDouble();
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
