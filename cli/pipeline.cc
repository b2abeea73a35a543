#include "cli/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "cli/app.h"
#include "cli/checks.h"
#include "cli/core/pipeline_schema.h"
#include "cli/design.h"
#include "cli/emit.h"
#include "cli/identify.h"
#include "cli/poles.h"
#include "cli/simulate.h"
#include "data/atomic_write.h"
#include "data/config_schema.h"
#include "data/plot/html_report.h"
#include "data/sha256.h"
#include "data/sim_config.h"
#include "data/yaml_reader.h"
#include "design/design_problem.h"
#include "design/optimizer.h"
#include "models/slotine_li.h"

#ifndef ADAPTUNE_VERSION
#define ADAPTUNE_VERSION "0.0.0"
#endif

namespace adaptune::cli {
namespace {

namespace fs = std::filesystem;

// The steps, in the order they run.
const std::vector<std::string>& StepNames() {
  static const auto* names =
      new std::vector<std::string>{"simulate", "identify", "design", "emit", "poles"};
  return *names;
}

// The fixed output names inside OUTDIR.
constexpr const char* kFitted = "fitted.yaml";
constexpr const char* kIdentifyReport = "identify_report.json";
constexpr const char* kController = "controller.yaml";
constexpr const char* kDesignReport = "design_report.json";
constexpr const char* kDesignMarkdown = "design_report.md";
constexpr const char* kPoles = "poles.json";
constexpr const char* kPipelineReport = "pipeline_report.json";
constexpr const char* kHtmlReport = "index.html";
constexpr const char* kPlots = "plots";  // folder of the figures, one subfolder per step call

// emit format -> output file name.
const std::map<std::string, std::string>& EmitFiles() {
  static const auto* files = new std::map<std::string, std::string>{
      {"yaml", "controller_gains.yaml"},
      {"ros2_control", "controller.ros2.yaml"},
      {"header", "controller.h"},
  };
  return *files;
}

std::string LogName(const std::string& format) { return "log." + format; }

// Every name a pipeline may write: removed from OUTDIR before a run, so that the folder never
// mixes this run's files with an earlier run's.
std::vector<std::string> AllOutputNames() {
  std::vector<std::string> names = {
      LogName("csv"), LogName("mat"),  kFitted, kIdentifyReport, kController,
      kDesignReport,  kDesignMarkdown, kPoles,  kPipelineReport, kHtmlReport};
  for (const auto& [format, file] : EmitFiles()) names.push_back(file);
  return names;
}

// Flow style all the way down (a node cloned from a file keeps its block style otherwise).
void SetFlowStyle(YAML::Node node) {
  if (node.IsMap() || node.IsSequence()) {
    node.SetStyle(YAML::EmitterStyle::Flow);
    for (auto it = node.begin(); it != node.end(); ++it)
      SetFlowStyle(node.IsMap() ? it->second : *it);
  }
}

std::string FlowText(const YAML::Node& value) {
  YAML::Node copy = YAML::Clone(value);
  SetFlowStyle(copy);
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::Flow << copy;
  return e.c_str();
}

std::string NumberText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// A step of the pipeline file: its input file and its --set overrides.
struct StepSpec {
  bool enabled = false;
  std::string file;                    // resolved against the pipeline file's folder
  std::vector<std::string> overrides;  // the step's `set:` entries, then STEP:KEY=VALUE from --set
};

struct PipelineSpec {
  std::string source;
  std::string description;
  StepSpec simulate, identify, design, emit, poles;
  // simulate
  std::string log_format = "csv";
  // identify
  std::string log_field = "runs.0.file";  // the spec field that receives the simulated log
  std::string expect;                     // expected-parameter YAML ("" = no check)
  double rtol = -1.0;
  // design
  std::vector<std::string> fitted_to;  // "controller" and/or "plant"
  std::string fitted_where;            // the field, for messages
  double objective_max = std::numeric_limits<double>::quiet_NaN();
  // emit
  std::vector<std::string> formats = {"yaml", "ros2_control", "header"};
  std::string emit_name = "adaptune_controller";
  // poles
  std::vector<double> at_s;
  std::string mode = "adaptive";
  bool design_model = false;
  bool sampled = false;

  StepSpec& Step(const std::string& name);
  const StepSpec& Step(const std::string& name) const;
};

template <typename Spec>
auto& StepIn(Spec& spec, const std::string& name) {
  if (name == "simulate") return spec.simulate;
  if (name == "identify") return spec.identify;
  if (name == "design") return spec.design;
  if (name == "emit") return spec.emit;
  return spec.poles;
}
StepSpec& PipelineSpec::Step(const std::string& name) { return StepIn(*this, name); }
const StepSpec& PipelineSpec::Step(const std::string& name) const { return StepIn(*this, name); }

std::string Join(const std::vector<std::string>& v, const std::string& sep = ", ") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// A step's input file, relative to the pipeline file's folder; it must exist.
std::string ResolveFile(const Field& f, const std::string& dir) {
  if (!f.IsScalar()) f.Fail("a file name (relative to the pipeline file's folder)");
  std::string path = f.AsString();
  if (!fs::path(path).is_absolute() && !dir.empty())
    path = (fs::path(dir) / path).lexically_normal().string();
  if (!fs::is_regular_file(path)) f.FailMessage("no such file " + path);
  return path;
}

std::vector<std::string> SetEntries(const Field& f) {
  std::vector<std::string> out;
  if (!f.IsDefined()) return out;
  if (!f.IsMap()) f.Fail("a map {dotted.path: VALUE}, applied like the step's --set");
  for (const auto& key : f.Keys()) out.push_back(key + "=" + FlowText(f[key].Node()));
  return out;
}

// Splits --set into overrides of the pipeline file and STEP:KEY=VALUE overrides of the steps.
void SplitOverrides(const std::vector<std::string>& all, std::vector<std::string>* file,
                    std::map<std::string, std::vector<std::string>>* steps) {
  for (const auto& o : all) {
    const auto eq = o.find('=');
    const auto colon = o.find(':');
    if (colon == std::string::npos || (eq != std::string::npos && eq < colon)) {
      file->push_back(o);
      continue;
    }
    const std::string step = o.substr(0, colon);
    if (std::find(StepNames().begin(), StepNames().end(), step) == StepNames().end())
      throw ConfigError("--set '" + o + "': unknown step '" + step + "'; expected KEY=VALUE or " +
                        "STEP:KEY=VALUE with STEP one of " + Join(StepNames()));
    (*steps)[step].push_back(o.substr(colon + 1));
  }
}

PipelineSpec LoadPipeline(const PipelineOptions& o) {
  std::vector<std::string> file_overrides;
  std::map<std::string, std::vector<std::string>> step_overrides;
  SplitOverrides(o.overrides, &file_overrides, &step_overrides);
  const Field root = LoadYamlFile(o.pipeline, file_overrides);
  if (!root.IsMap()) root.Fail("a map with the steps simulate, identify, design, emit, poles");
  const PipelineSchema& file_schema = PipelineFileSchema();
  schema::Validate(root, file_schema.root);  // keys, types, ranges and choices of the whole file
  PipelineSpec s;
  s.source = o.pipeline;
  const std::string dir = fs::path(o.pipeline).parent_path().string();
  s.description = root.String("description", "");

  const auto step = [&](const std::string& name, const schema::Section& section) -> Field {
    const Field f = root[name];
    if (!f.IsDefined()) return f;
    schema::CheckKeys(f, section);
    StepSpec& st = s.Step(name);
    st.enabled = true;
    st.overrides = SetEntries(f["set"]);
    return f;
  };

  const Field sim = step("simulate", file_schema.simulate);
  if (s.simulate.enabled) {
    s.simulate.file = ResolveFile(sim["config"], dir);
    s.log_format = sim.String("log_format", "csv");
    if (s.log_format != "csv" && s.log_format != "mat") sim["log_format"].Fail("csv or mat");
  }

  const Field id = step("identify", file_schema.identify);
  if (s.identify.enabled) {
    s.identify.file = ResolveFile(id["spec"], dir);
    if (id["log_field"].IsDefined()) {
      if (!s.simulate.enabled)
        id["log_field"].FailMessage("takes the simulate step's log; there is no simulate step");
      s.log_field = id["log_field"].AsString();
      if (s.log_field.empty()) id["log_field"].Fail("a dotted spec field, e.g. runs.0.file");
    }
    if (id["expect"].IsDefined()) s.expect = ResolveFile(id["expect"], dir);
    s.rtol = id.Double("rtol", -1.0);
    if (id["rtol"].IsDefined() && !(s.rtol >= 0.0)) id["rtol"].Fail(">= 0");
  }

  const Field de = step("design", file_schema.design);
  if (s.design.enabled) {
    s.design.file = ResolveFile(de["problem"], dir);
    const Field fp = de["fitted_parameters"];
    if (fp.IsDefined()) {
      s.fitted_to = fp.AsStrings();
      s.fitted_where = fp.Where() + ": " + fp.Path();
      for (std::size_t i = 0; i < s.fitted_to.size(); ++i) {
        const std::string& d = s.fitted_to[i];
        if (d != "controller" && d != "plant")
          fp.At(i).Fail("controller (controller.model_parameters) or plant (plant.parameters)");
        if (std::count(s.fitted_to.begin(), s.fitted_to.end(), d) > 1)
          fp.At(i).FailMessage("given twice");
      }
      if (!s.fitted_to.empty() && !s.identify.enabled)
        fp.FailMessage("takes the identify step's fitted parameters; there is no identify step");
    } else if (s.identify.enabled) {
      s.fitted_to = {"controller", "plant"};
      s.fitted_where = de.Where() + ": design.fitted_parameters (default [controller, plant])";
    }
    s.objective_max = de.Double("expect_objective_max", s.objective_max);
    if (de["expect_objective_max"].IsDefined() && !std::isfinite(s.objective_max))
      de["expect_objective_max"].Fail("a finite number (the largest accepted objective)");
  }

  const auto controller_input = [&](const Field& f, StepSpec& st) {
    if (s.design.enabled) {
      if (f["config"].IsDefined())
        f["config"].FailMessage("not with a design step: this step reads the designed " +
                                std::string(kController));
    } else {
      if (!f["config"].IsDefined())
        f.FailMessage("without a design step, give the controller config as config: FILE");
      st.file = ResolveFile(f["config"], dir);
    }
  };

  const Field em = step("emit", file_schema.emit);
  if (s.emit.enabled) {
    controller_input(em, s.emit);
    if (em["formats"].IsDefined()) s.formats = em["formats"].AsStrings();
    if (s.formats.empty()) em["formats"].Fail("at least one of yaml, ros2_control, header");
    for (std::size_t i = 0; i < s.formats.size(); ++i) {
      const Field fi = em["formats"].IsSequence() ? em["formats"].At(i) : em["formats"];
      if (!EmitFiles().count(s.formats[i])) fi.Fail("yaml, ros2_control or header");
      if (std::count(s.formats.begin(), s.formats.end(), s.formats[i]) > 1)
        fi.FailMessage("given twice");
    }
    s.emit_name = em.String("name", s.emit_name);
  }

  const Field po = step("poles", file_schema.poles);
  if (s.poles.enabled) {
    controller_input(po, s.poles);
    if (!po["at_s"].IsDefined()) po.FailMessage("at_s (the frozen times [s]) is required");
    s.at_s = po["at_s"].AsDoubles();
    if (s.at_s.empty()) po["at_s"].Fail("at least one time [s]");
    for (double t : s.at_s)
      if (!std::isfinite(t) || t < 0.0) po["at_s"].Fail("finite times >= 0 [s]");
    s.mode = po.String("mode", s.mode);
    if (s.mode != "pd" && s.mode != "adaptation-off" && s.mode != "adaptive")
      po["mode"].Fail("pd, adaptation-off or adaptive");
    s.design_model = po.Bool("design_model", false);
    s.sampled = po.Bool("sampled", false);
  }

  for (const auto& [name, list] : step_overrides) {
    StepSpec& st = s.Step(name);
    if (!st.enabled)
      throw ConfigError("--set " + name + ":" + list.front() + ": " + o.pipeline + " has no " +
                        name + " step");
    st.overrides.insert(st.overrides.end(), list.begin(), list.end());
  }
  bool any = false;
  for (const auto& name : StepNames()) any = any || s.Step(name).enabled;
  if (!any) root.FailMessage("no steps; give at least one of " + Join(StepNames()));
  if (!o.expect.empty()) {
    if (!s.identify.enabled)
      throw ConfigError("--expect " + o.expect + ": " + o.pipeline + " has no identify step");
    s.expect = o.expect;
  }
  if (o.rtol >= 0.0) s.rtol = o.rtol;
  if (!std::isnan(o.expect_objective)) {
    if (!s.design.enabled)
      throw ConfigError("--expect-objective: " + o.pipeline + " has no design step");
    s.objective_max = o.expect_objective;
  }
  return s;
}

// What one step did, for the pipeline report.
struct StepRecord {
  std::string name;
  std::string status = "not_run";  // ok, failed, regression, bad_input or not_run
  int exit_code = -1;
  double time_s = 0.0;
  std::vector<std::vector<std::string>> commands;  // the equivalent `adaptune` command lines
  std::vector<std::string> outputs;                // file names in OUTDIR the step wrote
  nlohmann::json figures = nlohmann::json::object();
  std::string messages;  // the step's stderr text
  std::string text;      // the step's report text
  // The figures drawn, paths relative to OUTDIR.
  std::vector<plot::ReportFigure> drawn;
};

std::vector<std::string> WithSets(std::vector<std::string> args,
                                  const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  return args;
}

std::string ShellWord(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./=:,+") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

nlohmann::json ReadJsonFile(const fs::path& path) {
  if (!fs::is_regular_file(path)) return nullptr;
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
}

nlohmann::json ParseJson(const std::string& text) {
  return nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
}

// The fitted parameters of an identify output, in file order.
std::vector<std::pair<std::string, double>> ReadFitted(const std::string& path) {
  const Field root = LoadYamlFile(path, {});
  const Field pf = root["parameters"];
  if (!pf.IsMap()) pf.Fail("a map {NAME: {value: ...}} of fitted parameters");
  std::vector<std::pair<std::string, double>> out;
  for (const auto& key : pf.Keys()) {
    const Field e = pf[key];
    out.emplace_back(key, e.IsMap() ? e["value"].AsDouble() : e.AsDouble());
  }
  return out;
}

// The problem's --set that gives the base config the assignments `sets` (dotted config paths
// -> values), whatever form the problem's `base` has: a file name becomes {config: FILE, set:
// ...}, {config, set} gets the entries appended to its set, and an inline base gets them as
// base.PATH overrides.
std::vector<std::string> BaseOverrides(const std::string& problem,
                                       const std::vector<std::string>& overrides,
                                       const std::vector<std::pair<std::string, double>>& sets) {
  const Field base = LoadYamlFile(problem, overrides)["base"];
  std::vector<std::string> out;
  if (base.IsMap() && !base["config"].IsDefined()) {
    for (const auto& [path, value] : sets) out.push_back("base." + path + "=" + NumberText(value));
    return out;
  }
  YAML::Node set(YAML::NodeType::Map);
  if (base.IsMap() && base["set"].IsMap()) set = YAML::Clone(base["set"].Node());
  for (const auto& [path, value] : sets) set[path] = NumberText(value);
  if (base.IsScalar()) {
    YAML::Node b(YAML::NodeType::Map);
    b["config"] = base.Node();
    b["set"] = set;
    out.push_back("base=" + FlowText(b));
  } else {
    out.push_back("base.set=" + FlowText(set));
  }
  return out;
}

// Which fitted parameters reach which base field: controller -> controller.model_parameters
// (names of the controller model), plant -> plant.parameters (names of the plant).
std::vector<std::pair<std::string, double>> FittedAssignments(
    const PipelineSpec& s, const std::vector<std::string>& overrides,
    const std::vector<std::pair<std::string, double>>& fitted, nlohmann::json* figures) {
  const DesignProblem p = LoadDesignProblem(s.design.file, overrides);
  const SimulationConfig c = BuildConfig(p, p.BaselineValues(), nullptr);
  std::vector<std::pair<std::string, double>> sets;
  for (const auto& dest : s.fitted_to) {
    std::vector<std::string> names;
    if (dest == "controller") {
      for (const auto& q : RegressorParameters(c.controller_options.model, "controller.model"))
        names.push_back(q.name);
    } else {
      for (const auto& q : c.plant->Parameters()) names.push_back(q.name);
    }
    const std::string prefix =
        dest == "controller" ? "controller.model_parameters." : "plant.parameters.";
    nlohmann::json used = nlohmann::json::object();
    for (const auto& [name, value] : fitted) {
      if (std::find(names.begin(), names.end(), name) == names.end()) continue;
      sets.emplace_back(prefix + name, value);
      used[name] = value;
    }
    if (used.empty()) {
      std::vector<std::string> fitted_names;
      for (const auto& f : fitted) fitted_names.push_back(f.first);
      throw ConfigError(s.fitted_where + ": " + dest + ": none of the fitted parameters (" +
                        Join(fitted_names) + ") is a parameter of the " +
                        (dest == "controller" ? "controller model " + c.controller_options.model
                                              : "plant " + c.plant->Name()) +
                        " (" + Join(names) + ")");
    }
    (*figures)["fitted_parameters"][prefix.substr(0, prefix.size() - 1)] = used;
  }
  return sets;
}

// Runs one subcommand call: its stdout goes to `text`, its stderr to the record; exceptions
// become exit codes as in `adaptune` itself (bad input 2, solver module missing 4, anything
// else 1).
int Call(StepRecord& r, const std::function<int(std::ostream&)>& fn) {
  std::ostringstream se;
  int code = kExitFailure;
  try {
    code = fn(se);
  } catch (const std::invalid_argument& e) {
    se << "error: " << e.what() << "\n";
    code = kExitBadInput;
  } catch (const SolverModuleError& e) {
    se << "error: setup: " << e.what() << "\n";
    code = kExitSetup;
  } catch (const std::exception& e) {
    se << "error: " << e.what() << "\n";
    code = kExitFailure;
  }
  r.messages += se.str();
  return code;
}

struct Paths {
  fs::path dir;
  std::string In(const std::string& name) const { return (dir / name).string(); }
};

// A step call's figure folder, OUTDIR/plots/FOLDER: the call draws into it and reports what it
// drew (paths relative to OUTDIR) into the record.
struct StepPlots {
  std::string folder;
  std::vector<plot::ReportFigure> drawn;
  StepPlots(const Paths& p, const std::string& name, FigureOutputOptions* options)
      : folder(std::string(kPlots) + "/" + name) {
    options->plot_dir = p.In(folder);
    options->drawn = &drawn;
  }
  void AddTo(StepRecord& r) {
    for (auto f : drawn) {
      f.svg = folder + "/" + f.svg;
      f.png = folder + "/" + f.png;
      r.drawn.push_back(std::move(f));
    }
  }
};

int SimulateStep(const PipelineSpec& s, const Paths& p, StepRecord& r, std::ostream& text) {
  SimulateOptions so;
  so.configs = {s.simulate.file};
  so.overrides = s.simulate.overrides;
  so.output = p.In(LogName(s.log_format));
  so.json = true;
  StepPlots plots(p, "simulate", &so.figures);
  r.commands.push_back(WithSets(
      {"simulate", so.configs[0], "-o", so.output, "--plot", so.figures.plot_dir}, so.overrides));
  r.outputs = {LogName(s.log_format)};
  std::ostringstream json;
  const int code = Call(r, [&](std::ostream& err) { return RunSimulate(so, json, err); });
  plots.AddTo(r);
  const nlohmann::json j = ParseJson(json.str());
  if (j.is_object()) {
    r.figures["status"] = j.value("status", "");
    r.figures["simulated_s"] = j.value("simulated_s", 0.0);
    text << "  " << s.simulate.file << ": " << j.value("status", "") << ", "
         << j.value("simulated_s", 0.0) << " s simulated, log " << so.output << "\n";
    if (j.contains("metrics"))
      for (const auto& [name, m] : j["metrics"].items()) {
        r.figures["max_abs_error"][name] = m.value("max_abs_error", 0.0);
        text << "  max|e| " << name << " = " << m.value("max_abs_error", 0.0) << " "
             << m.value("unit", "") << "\n";
      }
  }
  return code;
}

int IdentifyStep(const PipelineSpec& s, const Paths& p, StepRecord& r, std::ostream& text) {
  IdentifyOptions io;
  io.spec = s.identify.file;
  if (s.simulate.enabled) {
    // Absolute: a relative name would be looked up in the spec's folder first.
    const std::string log = fs::absolute(p.In(LogName(s.log_format))).lexically_normal().string();
    io.overrides.push_back(s.log_field + "=" + nlohmann::json(log).dump());
  }
  io.overrides.insert(io.overrides.end(), s.identify.overrides.begin(), s.identify.overrides.end());
  io.output = p.In(kFitted);
  io.report = p.In(kIdentifyReport);
  io.expect = s.expect;
  io.rtol = s.rtol;
  StepPlots plots(p, "identify", &io.figures);
  std::vector<std::string> cmd = WithSets(
      {"identify", io.spec, "-o", io.output, "--report", io.report, "--plot", io.figures.plot_dir},
      io.overrides);
  if (!io.expect.empty()) {
    cmd.insert(cmd.end(), {"--expect", io.expect});
    if (io.rtol >= 0.0) cmd.insert(cmd.end(), {"--rtol", NumberText(io.rtol)});
  }
  r.commands.push_back(cmd);
  r.outputs = {kFitted, kIdentifyReport};
  const int code = Call(r, [&](std::ostream& err) { return RunIdentify(io, text, err); });
  plots.AddTo(r);
  const nlohmann::json j = ReadJsonFile(io.report);
  if (j.is_object()) {
    r.figures["status"] = j.value("status", "");
    r.figures["rank"] = j.value("rank", 0);
    r.figures["condition_number_scaled"] = j["condition_number_scaled"];
    r.figures["parameters"] = nlohmann::json::object();
    for (const auto& q : j.value("parameters", nlohmann::json::array()))
      r.figures["parameters"][q.value("name", "")] = {{"value", q["value"]},
                                                      {"sigma", q["sigma"]},
                                                      {"sigma_pct", q["sigma_pct"]},
                                                      {"unit", q.value("unit", "")}};
  }
  if (!io.expect.empty())
    r.figures["expect"] = {{"file", io.expect},
                           {"result", code == kExitOk           ? "within tolerance"
                                      : code == kExitRegression ? "drift"
                                                                : "not checked"}};
  return code;
}

int DesignStep(const PipelineSpec& s, const Paths& p, StepRecord& r, std::ostream& text) {
  DesignOptions d;
  d.problem = s.design.file;
  d.output = p.In(kController);
  d.report = p.In(kDesignReport);
  d.markdown = p.In(kDesignMarkdown);
  d.quiet = true;
  r.outputs = {kController, kDesignReport, kDesignMarkdown};
  StepPlots plots(p, "design", &d.figures);
  const int code = Call(r, [&](std::ostream& err) -> int {
    d.overrides = s.design.overrides;
    if (!s.fitted_to.empty()) {
      const auto sets = FittedAssignments(s, d.overrides, ReadFitted(p.In(kFitted)), &r.figures);
      const auto base = BaseOverrides(d.problem, d.overrides, sets);
      d.overrides.insert(d.overrides.end(), base.begin(), base.end());
    }
    r.commands.push_back(WithSets({"design", d.problem, "-o", d.output, "--report", d.report,
                                   "--markdown", d.markdown, "-q", "--plot", d.figures.plot_dir},
                                  d.overrides));
    const int code = RunDesign(d, text, err);
    const nlohmann::json j = ReadJsonFile(d.report);
    if (j.is_object()) {
      r.figures["objective"] = j["objective"];
      r.figures["optimizer"] = {{"algorithm", j["optimizer"].value("algorithm", "")},
                                {"status", j["optimizer"].value("status", "")},
                                {"evaluations", j["optimizer"].value("evaluations", 0)},
                                {"time_s", j["optimizer"].value("time_s", 0.0)}};
      r.figures["variables"] = nlohmann::json::object();
      for (const auto& v : j.value("variables", nlohmann::json::array()))
        r.figures["variables"][v.value("name", "")] = v["optimum"];
    }
    if (code != kExitOk || std::isnan(s.objective_max)) return code;
    const nlohmann::json optimum =
        j.is_object() ? j["objective"].value("optimum", nlohmann::json()) : nlohmann::json();
    const bool within = optimum.is_number() && optimum.get<double>() <= s.objective_max;
    r.figures["expect_objective_max"] = s.objective_max;
    if (!within) {
      err << s.design.file << ": objective " << (optimum.is_number() ? optimum.dump() : "missing")
          << "; expected <= " << NumberText(s.objective_max) << "\n";
      return kExitRegression;
    }
    return kExitOk;
  });
  plots.AddTo(r);
  return code;
}

std::string ControllerConfig(const StepSpec& step, const Paths& p) {
  return step.file.empty() ? p.In(kController) : step.file;
}

int EmitStep(const PipelineSpec& s, const Paths& p, StepRecord& r, std::ostream& text) {
  r.figures["formats"] = s.formats;
  for (const auto& format : s.formats) {
    EmitOptions eo;
    eo.config = ControllerConfig(s.emit, p);
    eo.overrides = s.emit.overrides;
    eo.format = format;
    eo.name = s.emit_name;
    eo.output = p.In(EmitFiles().at(format));
    r.commands.push_back(WithSets(
        {"emit", eo.config, "--format", format, "--name", eo.name, "-o", eo.output}, eo.overrides));
    r.outputs.push_back(EmitFiles().at(format));
    const int code = Call(r, [&](std::ostream& err) { return RunEmit(eo, text, err); });
    if (code != kExitOk) return code;
    text << "  " << format << ": " << eo.output << "\n";
  }
  return kExitOk;
}

int PolesStep(const PipelineSpec& s, const Paths& p, StepRecord& r, std::ostream& text) {
  nlohmann::json analyses = nlohmann::json::array();
  r.outputs = {kPoles};
  r.figures["mode"] = s.mode;
  r.figures["at"] = nlohmann::json::array();
  for (std::size_t k = 0; k < s.at_s.size(); ++k) {
    const double t = s.at_s[k];
    PolesOptions po;
    po.config = ControllerConfig(s.poles, p);
    po.overrides = s.poles.overrides;
    po.at_s = t;
    po.mode = s.mode;
    po.design_model = s.design_model;
    po.sampled = s.sampled;
    StepPlots plots(p, "poles_" + std::to_string(k), &po.figures);
    std::vector<std::string> cmd = {"poles", po.config, "--at", NumberText(t), "--mode", s.mode};
    if (s.design_model) cmd.push_back("--design-model");
    if (s.sampled) cmd.push_back("--sampled");
    cmd.insert(cmd.end(), {"--plot", po.figures.plot_dir, "--json"});
    r.commands.push_back(WithSets(cmd, po.overrides));
    PolesOptions as_json = po;
    as_json.json = true;
    as_json.figures = {};
    std::ostringstream json;
    int code = Call(r, [&](std::ostream& err) { return RunPoles(as_json, json, err); });
    if (code != kExitOk) return code;
    code = Call(r, [&](std::ostream& err) { return RunPoles(po, text, err); });
    plots.AddTo(r);
    if (code != kExitOk) return code;
    nlohmann::json j = ParseJson(json.str());
    if (!j.is_object()) {
      r.messages += "poles: the analysis at t = " + NumberText(t) + " s gave no JSON\n";
      return kExitFailure;
    }
    r.figures["at"].push_back({{"t_s", t},
                               {"stable", j.value("stable", false)},
                               {"max_pole_frequency_hz", j["max_pole_frequency_hz"]},
                               {"max_response_frequency_hz", j["max_response_frequency_hz"]}});
    analyses.push_back(std::move(j));
  }
  const nlohmann::json out = {{"config", ControllerConfig(s.poles, p)},
                              {"mode", s.mode},
                              {"design_model", s.design_model},
                              {"sampled", s.sampled},
                              {"analyses", analyses}};
  return Call(r, [&](std::ostream&) -> int {
    AtomicWriteText(p.In(kPoles), out.dump(2) + "\n");
    return kExitOk;
  });
}

const char* StatusOf(int code) {
  switch (code) {
    case kExitOk:
      return "ok";
    case kExitBadInput:
      return "bad_input";
    case kExitRegression:
      return "regression";
    case kExitSetup:
      return "setup_error";
    default:
      return "failed";
  }
}

std::string Num(const nlohmann::json& v) {
  if (!v.is_number()) return v.is_null() ? "-" : v.dump();
  std::ostringstream o;
  o.precision(6);
  o << v.get<double>();
  return o.str();
}

// One line of the summary table: the step's key figures and its files.
std::string Brief(const StepRecord& r) {
  std::vector<std::string> parts;
  const nlohmann::json& f = r.figures;
  if (r.name == "simulate" && f.contains("status")) {
    parts.push_back(f.value("status", "") + ", " + Num(f["simulated_s"]) + " s");
  } else if (r.name == "identify" && f.contains("parameters")) {
    // Stopped on the solver's iteration limit rather than a convergence criterion.
    if (f.value("status", "") == "no_convergence")
      parts.push_back("stopped on its iteration budget, not converged");
    for (const auto& [name, q] : f["parameters"].items())
      parts.push_back(name + " = " + Num(q["value"]) + " " + q.value("unit", "") + " (sigma " +
                      Num(q["sigma_pct"]) + " %)");
  } else if (r.name == "design" && f.contains("objective")) {
    const nlohmann::json& j = f["objective"];
    if (f.contains("optimizer") && f["optimizer"].value("status", "") == "budget_exhausted")
      parts.push_back(
          "stopped on its budget (max evaluations/time: " + Num(f["optimizer"]["evaluations"]) +
          " evaluations, " + Num(f["optimizer"]["time_s"]) + " s), not converged");
    parts.push_back("objective " + Num(j["baseline"]) + " -> " + Num(j["optimum"]) + " (ratio " +
                    Num(j["ratio"]) +
                    (j.value("feasible", false) ? "), feasible" : "), NOT feasible"));
  } else if (r.name == "poles" && f.contains("at")) {
    for (const auto& a : f["at"])
      parts.push_back("t = " + Num(a["t_s"]) + " s " +
                      (a.value("stable", false) ? "stable" : "UNSTABLE"));
  }
  std::string line = Join(parts, "; ");
  if (!r.outputs.empty())
    line += (line.empty() ? "" : "; ") + std::string("wrote ") + Join(r.outputs, " ");
  return line;
}

// index.html: the step table, then per step its commands, report text and figures, and links to
// every file written.
plot::ReportPage HtmlPage(const PipelineSpec& s, const std::vector<StepRecord>& records,
                          int exit_code) {
  plot::ReportPage page;
  page.title = "adaptune pipeline " + s.source;
  page.tool = std::string("adaptune ") + ADAPTUNE_VERSION;
  plot::ReportSection summary;
  summary.heading = "Summary";
  summary.text = (s.description.empty() ? "" : s.description + "\n") +
                 "status: " + (exit_code == kExitOk ? "ok" : StatusOf(exit_code));
  plot::ReportTable steps;
  steps.caption = "Steps";
  steps.header = {"step", "status", "time [s]", "result"};
  for (const auto& r : records) {
    char t[32];
    std::snprintf(t, sizeof(t), "%.3f", r.time_s);
    steps.rows.push_back({r.name, r.status, t, Brief(r)});
  }
  summary.tables.push_back(std::move(steps));
  page.sections.push_back(std::move(summary));
  for (const auto& r : records) {
    if (r.status == "not_run") continue;
    plot::ReportSection sec;
    sec.heading = r.name;
    for (const auto& cmd : r.commands) {
      sec.text += "$ adaptune";
      for (const auto& a : cmd) sec.text += " " + ShellWord(a);
      sec.text += "\n";
    }
    sec.text += r.text + r.messages;
    sec.figures = r.drawn;
    page.sections.push_back(std::move(sec));
    for (const auto& f : r.outputs) page.artefacts.push_back({f, r.name + " output"});
    for (const auto& f : r.drawn) {
      page.artefacts.push_back({f.svg, f.title});
      page.artefacts.push_back({f.png, f.title});
    }
  }
  page.artefacts.push_back({kPipelineReport, "the pipeline report (JSON)"});
  return page;
}

}  // namespace

void SetupPipeline(CLI::App& app, PipelineOptions& o) {
  app.add_option("pipeline", o.pipeline, "pipeline (YAML, docs/pipeline.md)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("-d,--outdir", o.outdir,
                 "output folder (default: the pipeline file's name without .yaml, in the current "
                 "folder)");
  app.add_option("--set", o.overrides,
                 "KEY=VALUE overrides a field of the pipeline file; STEP:KEY=VALUE passes "
                 "--set KEY=VALUE to that step (simulate, identify, design, emit, poles); "
                 "repeatable")
      ->allow_extra_args(false);
  app.add_flag("--json", o.json, "print the pipeline report JSON instead of the step reports");
  app.add_option("--expect", o.expect,
                 "expected parameters (YAML) for the identify step; exit 3 on drift")
      ->check(CLI::ExistingFile);
  app.add_option("--rtol", o.rtol,
                 "relative tolerance [-] for --expect parameters without their own rtol")
      ->check(FiniteNumber(0.0));
  app.add_option("--expect-objective", o.expect_objective,
                 "largest accepted design objective (the optimum, in the unit of the design "
                 "report's objective); exit 3 when above")
      ->check(FiniteNumber());
  app.footer(
      "Example (synthesised XY-table log -> IDIM fit -> PD design -> ros2_control, C header, "
      "poles):\n"
      "  adaptune pipeline data/examples/pipeline_xy_table.yaml -d xy_table_out\n"
      "Exit codes: those of the first failing step (1 solver/simulation failure or no feasible "
      "design, 2 bad input, 3 an --expect check failed, 4 setup error: the solver module could "
      "not be loaded); 0 when every step succeeded.");
}

int RunPipeline(const PipelineOptions& o, std::ostream& out, std::ostream& err) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const PipelineSpec s = LoadPipeline(o);
  Paths p;
  p.dir = o.outdir.empty() ? fs::path(fs::path(o.pipeline).stem()) : fs::path(o.outdir);
  std::error_code ec;
  fs::create_directories(p.dir, ec);
  if (ec || !fs::is_directory(p.dir)) {
    err << "adaptune pipeline: cannot create the output folder " << p.dir.string() << ": "
        << (ec ? ec.message() : "exists and is not a folder") << "\n";
    return kExitBadInput;
  }
  for (const auto& name : AllOutputNames()) {
    const fs::path f = p.dir / name;
    if (fs::is_regular_file(f) || fs::is_symlink(f)) fs::remove(f, ec);
    if (ec) {
      err << "adaptune pipeline: cannot remove the earlier output " << f.string() << ": "
          << ec.message() << "\n";
      return kExitBadInput;
    }
  }
  fs::remove_all(p.dir / kPlots, ec);
  if (ec) {
    err << "adaptune pipeline: cannot remove the earlier figures " << (p.dir / kPlots).string()
        << ": " << ec.message() << "\n";
    return kExitBadInput;
  }

  using StepFn = int (*)(const PipelineSpec&, const Paths&, StepRecord&, std::ostream&);
  const std::vector<std::pair<std::string, StepFn>> steps = {{"simulate", SimulateStep},
                                                             {"identify", IdentifyStep},
                                                             {"design", DesignStep},
                                                             {"emit", EmitStep},
                                                             {"poles", PolesStep}};
  std::vector<StepRecord> records;
  int exit_code = kExitOk;
  std::string failed_step;
  for (const auto& [name, fn] : steps) {
    if (!s.Step(name).enabled) continue;
    StepRecord r;
    r.name = name;
    if (exit_code != kExitOk) {
      records.push_back(std::move(r));
      continue;
    }
    std::ostringstream text;
    const auto t0 = Clock::now();
    r.exit_code = fn(s, p, r, text);
    r.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    r.status = StatusOf(r.exit_code);
    r.text = text.str();
    // Only what exists: a failed step may have written its reports but not its result.
    std::vector<std::string> written;
    for (const auto& f : r.outputs)
      if (fs::is_regular_file(p.dir / f)) written.push_back(f);
    r.outputs = written;
    if (!o.json) {
      out << "== " << name << " ==\n";
      for (const auto& cmd : r.commands) {
        out << "$ adaptune";
        for (const auto& a : cmd) out << " " << ShellWord(a);
        out << "\n";
      }
      out << text.str();
    }
    err << r.messages;
    if (r.exit_code != kExitOk) {
      exit_code = r.exit_code;
      failed_step = name;
    }
    records.push_back(std::move(r));
  }

  nlohmann::json j;
  j["pipeline"] = s.source;
  j["description"] = s.description;
  j["outdir"] = p.dir.string();
  j["tool"] = std::string("adaptune ") + ADAPTUNE_VERSION;
  j["status"] = exit_code == kExitOk ? "ok" : StatusOf(exit_code);
  j["exit_code"] = exit_code;
  j["failed_step"] = failed_step.empty() ? nlohmann::json(nullptr) : nlohmann::json(failed_step);
  j["steps"] = nlohmann::json::array();
  for (const auto& r : records) {
    nlohmann::json sj = {{"name", r.name}, {"status", r.status}};
    sj["exit_code"] = r.exit_code >= 0 ? nlohmann::json(r.exit_code) : nlohmann::json(nullptr);
    sj["time_s"] = r.time_s;
    sj["commands"] = r.commands;
    sj["outputs"] = nlohmann::json::array();
    for (const auto& f : r.outputs) {
      const std::string path = p.In(f);
      sj["outputs"].push_back({{"file", f},
                               {"bytes", static_cast<std::uintmax_t>(fs::file_size(path, ec))},
                               {"sha256", Sha256FileHex(path)}});
    }
    sj["figures"] = r.figures;
    sj["messages"] = r.messages;
    j["steps"].push_back(sj);
  }
  j["time_s"] = std::chrono::duration<double>(Clock::now() - start).count();
  const std::string report = j.dump(2) + "\n";
  try {
    AtomicWriteText(p.In(kPipelineReport), report);
    AtomicWriteText(p.In(kHtmlReport), plot::HtmlReport(HtmlPage(s, records, exit_code)));
  } catch (const std::exception& e) {
    err << "adaptune pipeline: cannot write the report: " << e.what() << "\n";
    return exit_code == kExitOk ? kExitBadInput : exit_code;
  }
  if (o.json) {
    out << report;
  } else {
    out << "== pipeline " << s.source << " -> " << p.dir.string() << " ==\n";
    for (const auto& r : records) {
      char head[64];
      std::snprintf(head, sizeof(head), "  %-9s %-10s %7.3f s  ", r.name.c_str(), r.status.c_str(),
                    r.time_s);
      out << head << Brief(r) << "\n";
    }
    out << "  report " << p.In(kPipelineReport) << "\n";
    out << "  html report " << p.In(kHtmlReport) << "\n";
  }
  return exit_code;
}

}  // namespace adaptune::cli
