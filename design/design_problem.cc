#include "design/design_problem.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "data/config_schema.h"
#include "design/design_problem_schema.h"
#include "design/design_scenarios.h"
#include "design/optimizer_config.h"
#include "design/rfpt_design.h"

namespace adaptune {
namespace {

const DesignSchema& S() { return DesignProblemSchema(); }

std::string FlowText(const YAML::Node& value) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::Flow << value;
  return e.c_str();
}

std::string NumberText(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// The node at a dotted path of `root` (list entries by index), or an invalid node.
YAML::Node NodeAt(const YAML::Node& root, const std::string& path) {
  std::vector<YAML::Node> stack{root};
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    const YAML::Node cur = stack.back();
    if (cur.IsSequence()) {
      std::size_t idx = 0;
      try {
        idx = std::stoul(part);
      } catch (...) {
        return YAML::Node(YAML::NodeType::Undefined);
      }
      if (idx >= cur.size()) return YAML::Node(YAML::NodeType::Undefined);
      stack.push_back(cur[idx]);
    } else if (cur.IsMap()) {
      const YAML::Node next = cur[part];
      if (!next) return YAML::Node(YAML::NodeType::Undefined);
      stack.push_back(next);
    } else {
      return YAML::Node(YAML::NodeType::Undefined);
    }
  }
  return stack.back();
}

std::vector<std::string> StringOrList(const Field& f) {
  if (f.IsScalar()) return {f.AsString()};
  if (f.IsSequence() && f.Size() > 0) return f.AsStrings();
  f.Fail("a dotted config path or a non-empty list of them");
}

void ApplyAll(YAML::Node node, const std::vector<std::string>& assignments) {
  for (const auto& a : assignments) ApplyOverride(node, a);
}

// Scenario entry {name, set: {path: value}, scale: {path: factor}, weight}, applied on top of
// `node` (which is updated).
DesignScenario ParseScenario(const Field& f, YAML::Node node, const std::string& fallback_name) {
  if (!f.IsMap()) f.Fail("a map {name, set, scale, weight}");
  schema::CheckKeys(f, S().scenario);
  DesignScenario s;
  s.name = f.String("name", fallback_name);
  s.weight = f.Double("weight", 1.0);
  if (!(s.weight > 0)) f["weight"].Fail("> 0");
  auto apply = [&](const Field& entry, const std::string& assignment) {
    try {
      ApplyOverride(node, assignment);
    } catch (const ConfigError& e) {
      entry.FailMessage(std::string("cannot apply to the base config: ") + e.what());
    }
    s.assignments.push_back(assignment);
  };
  const Field set = f["set"];
  if (set.IsDefined()) {
    if (!set.IsMap()) set.Fail("a map {dotted.config.path: value}");
    for (const auto& key : set.Keys()) apply(set[key], key + "=" + FlowText(set[key].Node()));
  }
  const Field scale = f["scale"];
  if (scale.IsDefined()) {
    if (!scale.IsMap()) scale.Fail("a map {dotted.config.path: factor}");
    for (const auto& key : scale.Keys()) {
      const double factor = scale[key].AsDouble();
      const YAML::Node target = NodeAt(node, key);
      if (!target || !(target.IsScalar() || target.IsSequence()))
        scale[key].FailMessage("scales " + key +
                               ", which the base config does not set to a number or a list");
      YAML::Node scaled;
      try {
        if (target.IsScalar()) {
          scaled = YAML::Node(target.as<double>() * factor);
        } else {
          scaled = YAML::Node(YAML::NodeType::Sequence);
          for (const auto& v : target) scaled.push_back(v.as<double>() * factor);
        }
      } catch (const YAML::Exception&) {
        scale[key].FailMessage("scales " + key + ", which is not numeric in the base config");
      }
      apply(scale[key], key + "=" + FlowText(scaled));
    }
  }
  return s;
}

// Config paths of the parameters a generator perturbs: a list of plant parameter names
// (plant.parameters.NAME) or a map {NAME: dotted.config.path}.
std::vector<std::pair<std::string, std::string>> GeneratorTargets(const Field& f,
                                                                  const SimulationConfig& c) {
  std::vector<std::pair<std::string, std::string>> out;
  const ParameterList& known = c.plant->Parameters();
  std::string names;
  for (const auto& p : known) names += (names.empty() ? "" : ", ") + p.name;
  if (f.IsSequence() && f.Size() > 0) {
    for (std::size_t i = 0; i < f.Size(); ++i) {
      const std::string name = f.At(i).AsString();
      bool found = false;
      for (const auto& p : known) found |= p.name == name;
      if (!found)
        f.At(i).FailMessage("plant " + c.plant->Name() + " has no parameter " + name +
                            " (its parameters: " + names +
                            "); map the name to a config path instead, e.g. {" + name +
                            ": plant.friction.x.Fc}");
      out.emplace_back(name, "plant.parameters." + name);
    }
  } else if (f.IsMap() && f.Size() > 0) {
    for (const auto& key : f.Keys()) out.emplace_back(key, f[key].AsString());
  } else {
    f.Fail("a non-empty list of plant parameter names or a map {NAME: dotted.config.path}");
  }
  return out;
}

// The number a generator perturbs: the plant parameter (parsed, so also one from
// plant.parameters_file or the plant's nominal value), else the config's number at the path.
double NominalAt(const Field& entry, const YAML::Node& node, const SimulationConfig& c,
                 const std::string& path) {
  const std::string prefix = "plant.parameters.";
  if (path.rfind(prefix, 0) == 0) {
    const auto& known = c.plant->Parameters();
    for (std::size_t i = 0; i < known.size(); ++i)
      if (known[i].name == path.substr(prefix.size())) return c.plant_parameters[i];
  }
  const YAML::Node at = NodeAt(node, path);
  try {
    if (at && at.IsScalar()) return at.as<double>();
  } catch (const YAML::Exception&) {
  }
  entry.FailMessage("the base config has no number at " + path + " to perturb");
}

std::string Percent(double v) {
  std::ostringstream os;
  os << v << "%";
  return os.str();
}

// A generator entry {name, corners: {...} | samples: {...}, weight} (docs/design.md) on top of
// `node`: the scenarios it stands for.
std::vector<DesignScenario> ExpandGenerator(const Field& f, const YAML::Node& node,
                                            const std::string& base_source) {
  f.CheckKeys({"name", "corners", "samples", "weight"});  // a generator: no set or scale
  const bool corners = f["corners"].IsDefined();
  if (corners == f["samples"].IsDefined())
    f.FailMessage("a generator has either corners or samples, not both");
  const double weight = f.Double("weight", 1.0);
  if (!(weight > 0)) f["weight"].Fail("> 0");
  const std::string prefix = f["name"].IsDefined() ? f["name"].AsString() + ":" : "";
  SimulationConfig c;
  try {
    c = ParseSimulationConfig(Field(node, "", std::make_shared<const std::string>(base_source)));
  } catch (const ConfigError& e) {
    f.FailMessage(std::string("the config to perturb is invalid: ") + e.what());
  }
  if (c.length_unit != "m" || c.force_unit != "N")
    f.FailMessage("generated scenarios write SI values; the base config has units: " +
                  c.length_unit + "/" + c.force_unit + " (use an SI base)");
  std::vector<DesignScenario> out;
  auto assign = [](const std::string& path, double v) { return path + "=" + NumberText(v); };
  if (corners) {
    const Field g = f["corners"];
    if (!g.IsMap()) g.Fail("a map {parameters, percent, mode}");
    schema::CheckKeys(g, S().corners);
    const auto targets = GeneratorTargets(g["parameters"], c);
    const double pct = g["percent"].AsDouble();
    if (!(pct > 0 && pct < 100)) g["percent"].Fail("a percentage in (0, 100)");
    const std::string mode = g.String("mode", "all");
    if (mode != "all" && mode != "uniform")
      g["mode"].Fail("all (every one of the 2^n corners) or uniform (all +x % and all -x %)");
    if (mode == "all" && targets.size() > 16)
      g["parameters"].Fail("at most 16 parameters with mode: all (2^n corners)");
    std::vector<double> nominal;
    for (const auto& t : targets) nominal.push_back(NominalAt(g["parameters"], node, c, t.second));
    for (const auto& signs : CornerSigns(static_cast<int>(targets.size()), mode == "all")) {
      DesignScenario s;
      s.weight = weight;
      s.name = prefix;
      if (mode == "uniform")
        s.name += std::string("all") + (signs[0] > 0 ? "+" : "-") + Percent(pct);
      for (std::size_t i = 0; i < targets.size(); ++i) {
        if (mode == "all") s.name += targets[i].first + (signs[i] > 0 ? "+" : "-");
        s.assignments.push_back(
            assign(targets[i].second, nominal[i] * (1.0 + signs[i] * pct / 100.0)));
      }
      out.push_back(std::move(s));
    }
    return out;
  }
  const Field g = f["samples"];
  if (!g.IsMap()) g.Fail("a map {from, parameters, count, seed, center}");
  schema::CheckKeys(g, S().samples);
  const int count = g.Int("count", 0);
  if (count < 1 || static_cast<std::size_t>(count) > kMaxDesignScenarios)
    g["count"].Fail("within [1, " + std::to_string(kMaxDesignScenarios) + "] samples");
  std::string file = g["from"].AsString();
  const std::string dir = std::filesystem::path(g.File()).parent_path().string();
  if (!std::filesystem::path(file).is_absolute() && !dir.empty())
    file = (std::filesystem::path(dir) / file).string();
  ParameterUncertainty u;
  try {
    u = LoadParameterUncertainty(file);
  } catch (const ConfigError& e) {
    g["from"].FailMessage(std::string("cannot read the identification result: ") + e.what());
  }
  const auto targets = GeneratorTargets(g["parameters"], c);
  const int seed = g.Int("seed", 1);
  if (seed < 0) g["seed"].Fail(">= 0");
  const std::string center = g.String("center", "fit");
  if (center != "fit" && center != "base")
    g["center"].Fail(
        "fit (draws around the fitted values) or base (the draws' deviations from "
        "the fit added to the base config's values)");
  const Eigen::Index n = static_cast<Eigen::Index>(targets.size());
  Eigen::VectorXd mean(n);
  Eigen::MatrixXd cov(n, n);
  std::vector<int> idx;
  std::string known;
  for (const auto& name : u.names) known += (known.empty() ? "" : ", ") + name;
  for (const auto& t : targets) {
    const int i = u.Index(t.first);
    if (i < 0)
      g["parameters"].FailMessage(file + " has no parameter " + t.first + " (it has " + known +
                                  ")");
    idx.push_back(i);
    const std::string& unit = u.units[static_cast<std::size_t>(i)];
    const std::string prefix_path = "plant.parameters.";
    if (t.second.rfind(prefix_path, 0) == 0 && !unit.empty())
      for (const auto& p : c.plant->Parameters())
        if (p.name == t.second.substr(prefix_path.size()) && p.unit != unit)
          g["parameters"].FailMessage(t.first + " is in " + unit + " in " + file +
                                      ", but the plant's " + p.name + " is in " + p.unit);
  }
  for (Eigen::Index r = 0; r < n; ++r) {
    mean(r) = u.value(idx[r]);
    for (Eigen::Index k = 0; k < n; ++k) cov(r, k) = u.covariance(idx[r], idx[k]);
    if (!std::isfinite(cov(r, r)))
      g["parameters"].FailMessage(targets[r].first + " has no variance in " + file +
                                  " (not identifiable in the fit)");
  }
  if (!cov.allFinite())
    g["parameters"].FailMessage("the covariance of these parameters in " + file +
                                " has non-finite entries");
  std::vector<double> nominal;
  if (center == "base")
    for (const auto& t : targets) nominal.push_back(NominalAt(g["parameters"], node, c, t.second));
  std::vector<Eigen::VectorXd> draws;
  try {
    draws = DrawNormalSamples(mean, cov, count, static_cast<std::uint64_t>(seed));
  } catch (const std::invalid_argument& e) {
    g["parameters"].FailMessage(std::string("cannot sample: ") + e.what());
  }
  for (int k = 0; k < count; ++k) {
    DesignScenario s;
    s.weight = weight;
    s.name = (prefix.empty() ? std::string("sample") : prefix) + std::to_string(k);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double v = center == "fit"
                           ? draws[k](i)
                           : nominal[static_cast<std::size_t>(i)] + draws[k](i) - mean(i);
      s.assignments.push_back(assign(targets[i].second, v));
    }
    out.push_back(std::move(s));
  }
  return out;
}

// One entry of a scenario list or product factor: a scenario, or a generator of several.
std::vector<DesignScenario> ExpandEntry(const Field& f, YAML::Node node,
                                        const std::string& fallback_name,
                                        const std::string& base_source) {
  schema::Validate(f, S().scenario);
  if (f.IsMap() && (f["corners"].IsDefined() || f["samples"].IsDefined())) {
    std::vector<DesignScenario> out = ExpandGenerator(f, node, base_source);
    for (const auto& s : out)  // checked here so that the message names the generator entry
      for (const auto& a : s.assignments) {
        try {
          ApplyOverride(YAML::Clone(node), a);
        } catch (const ConfigError& e) {
          f.FailMessage("scenario " + s.name + ": cannot apply to the base config: " + e.what());
        }
      }
    return out;
  }
  return {ParseScenario(f, node, fallback_name)};
}

std::string Label(const char* prefix, std::size_t i) {
  std::ostringstream os;
  os << prefix << i;
  return os.str();
}

[[noreturn]] void TooManyScenarios(const Field& f, std::size_t entries) {
  f.FailMessage("more than " + std::to_string(kMaxDesignScenarios) + " scenarios (after " +
                std::to_string(entries) + " entries or factors); expected at most " +
                std::to_string(kMaxDesignScenarios) + " (use fewer corners, samples or factors)");
}

std::vector<DesignScenario> ParseScenarios(const Field& f, const YAML::Node& base,
                                           const std::string& base_source) {
  std::vector<DesignScenario> out;
  if (!f.IsDefined()) {
    out.push_back({"base", {}, 1.0});
    return out;
  }
  if (f.IsSequence()) {
    if (f.Size() == 0) f.Fail("a non-empty list of scenarios");
    for (std::size_t i = 0; i < f.Size(); ++i)
      for (auto& s : ExpandEntry(f.At(i), YAML::Clone(base), Label("s", i), base_source))
        out.push_back(std::move(s));
    if (out.size() > kMaxDesignScenarios) TooManyScenarios(f, f.Size());
  } else if (f.IsMap()) {
    schema::CheckKeys(f, S().product);
    const Field p = f["product"];
    if (!p.IsSequence() || p.Size() == 0) p.Fail("a non-empty list of factor lists");
    // Cartesian product, the last factor varying fastest; names joined by '/'.
    out.push_back({"", {}, 1.0});
    for (std::size_t k = 0; k < p.Size(); ++k) {
      const Field factor = p.At(k);
      if (!factor.IsSequence() || factor.Size() == 0)
        factor.Fail("a non-empty list of scenarios {name, set, scale, weight}");
      std::vector<DesignScenario> next;
      for (const auto& prefix : out) {
        for (std::size_t j = 0; j < factor.Size(); ++j) {
          YAML::Node node = YAML::Clone(base);
          ApplyAll(node, prefix.assignments);
          std::ostringstream fallback;
          fallback << "f" << k << "_" << j;
          for (const DesignScenario& s :
               ExpandEntry(factor.At(j), node, fallback.str(), base_source)) {
            DesignScenario merged = prefix;
            if (!merged.name.empty()) merged.name.push_back('/');
            merged.name.append(s.name);
            merged.assignments.insert(merged.assignments.end(), s.assignments.begin(),
                                      s.assignments.end());
            merged.weight *= s.weight;
            next.push_back(std::move(merged));
            if (next.size() > kMaxDesignScenarios) TooManyScenarios(p, k + 1);
          }
        }
      }
      out = std::move(next);
    }
  } else {
    f.Fail("a list of scenarios or {product: [[...], [...]]}");
  }
  std::set<std::string> names;
  for (const auto& s : out)
    if (!names.insert(s.name).second) f.FailMessage("two scenarios are named '" + s.name + "'");
  return out;
}

ObjectiveTerm::Metric ParseMetric(const Field& f) {
  const std::string m = f.AsString();
  if (m == "max_abs") return ObjectiveTerm::kMaxAbs;
  if (m == "mean_abs") return ObjectiveTerm::kMeanAbs;
  if (m == "rms") return ObjectiveTerm::kRms;
  if (m == "iae") return ObjectiveTerm::kIae;
  f.Fail("max_abs, mean_abs, rms or iae");
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// constraints.contraction {max_abs, window_s} (design/rfpt_design.h).
void ParseContraction(const Field& f, const SimulationConfig& base, const YAML::Node& base_node,
                      ContractionConstraint* out) {
  if (!f.IsDefined()) return;
  if (!f.IsMap()) f.Fail("a map {max_abs, window_s}");
  schema::CheckKeys(f, S().contraction);
  try {
    out->channels = ContractionChannels(base, base_node);
  } catch (const std::invalid_argument& e) {
    f.FailMessage(std::string("constrains the RFPT contraction factor, but ") + e.what());
  }
  out->max_abs = f["max_abs"].AsDouble();
  if (!(out->max_abs > 0 && out->max_abs <= 1))
    f["max_abs"].Fail("in (0, 1]: |G'_est| <= max_abs, below 1 by the margin wanted [-]");
  if (f["window_s"].IsDefined()) {
    out->window_s = f["window_s"].AsDoubles();
    if (out->window_s.size() != 2 || !(out->window_s[0] >= 0) ||
        !(out->window_s[1] > out->window_s[0]))
      f["window_s"].Fail("[start_s, end_s] with 0 <= start < end");
    if (!(out->window_s[0] < base.options.duration_s))
      f["window_s"].Fail("a window that starts inside the base's run (duration_s = " +
                         NumberText(base.options.duration_s) + " s)");
  }
}

// Pole constraints on a discrete-time base: refused with the linearisation's own reason.
[[noreturn]] void RefusePoles(const Field& pf, const SimulationConfig& base) {
  std::string why = "design's pole constraints take slotine_li or pd bases only";
  try {
    Linearise(base, LinearisationOptions{});
  } catch (const std::exception& e) {
    why = e.what();
  }
  pf.FailMessage("pole constraints need the frozen-time linearisation: " + why +
                 "; constrain the estimated contraction factor instead (constraints.contraction: "
                 "{max_abs, window_s}, docs/design.md)");
}

}  // namespace

const char* MetricName(ObjectiveTerm::Metric metric) {
  switch (metric) {
    case ObjectiveTerm::kMaxAbs:
      return "max_abs";
    case ObjectiveTerm::kMeanAbs:
      return "mean_abs";
    case ObjectiveTerm::kRms:
      return "rms";
    case ObjectiveTerm::kIae:
      return "iae";
  }
  return "?";
}

double DesignVariable::ToCoordinate(double value) const {
  return log_scale ? std::log10(value) : value;
}
double DesignVariable::FromCoordinate(double coordinate) const {
  return log_scale ? std::pow(10.0, coordinate) : coordinate;
}

std::vector<double> DesignProblem::BaselineValues() const {
  std::vector<double> x;
  for (const auto& v : variables) x.push_back(v.x0);
  return x;
}

YAML::Node BuildConfigNode(const DesignProblem& problem, const std::vector<double>& values,
                           const DesignScenario* scenario) {
  if (values.size() != problem.variables.size())
    throw std::invalid_argument("design: " + std::to_string(values.size()) + " values for " +
                                std::to_string(problem.variables.size()) + " variables");
  YAML::Node node = YAML::Clone(problem.base);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const DesignVariable& v = problem.variables[i];
    for (const auto& p : v.paths) ApplyOverride(node, p + "=" + NumberText(values[i]));
    for (const auto& p : v.complement_paths)
      ApplyOverride(node, p + "=" + NumberText(1.0 - values[i]));
  }
  if (scenario) ApplyAll(node, scenario->assignments);
  return node;
}

SimulationConfig BuildConfig(const DesignProblem& problem, const std::vector<double>& values,
                             const DesignScenario* scenario) {
  const YAML::Node node = BuildConfigNode(problem, values, scenario);
  auto keys = std::make_shared<std::vector<std::string>>();
  for (const auto& v : problem.variables) {
    keys->insert(keys->end(), v.paths.begin(), v.paths.end());
    keys->insert(keys->end(), v.complement_paths.begin(), v.complement_paths.end());
  }
  if (scenario)
    for (const auto& a : scenario->assignments) keys->push_back(a.substr(0, a.find('=')));
  SimulationConfig c = ParseSimulationConfig(
      Field(node, "", std::make_shared<const std::string>(problem.base_source),
            YAML::Mark::null_mark(), std::move(keys)));
  c.source = problem.base_source;
  return c;
}

DesignProblem ParseDesignProblem(const Field& root) {
  // The whole document against the schema first (the base and the scenario entries are checked
  // as they are read: the simulate schema, the scenario entry's).
  schema::Validate(root, S().root);
  DesignProblem p;
  p.source = root.File();
  const std::string dir = std::filesystem::path(p.source).parent_path().string();

  // --- base --------------------------------------------------------------------------------
  // A file name, {config: FILE, set: {path: value}}, or an inline simulate config.
  const Field bf = root["base"];
  const bool from_file = bf.IsScalar() || (bf.IsMap() && bf["config"].IsDefined());
  if (from_file) {
    const Field ff = bf.IsScalar() ? bf : bf["config"];
    if (bf.IsMap()) schema::Validate(bf, S().base_file);
    std::string path = ff.AsString();
    if (!std::filesystem::path(path).is_absolute() && !dir.empty())
      path = (std::filesystem::path(dir) / path).string();
    try {
      p.base = LoadYamlFile(path, {}).Node();  // a fresh document; keeps its marks for messages
    } catch (const ConfigError& e) {
      ff.FailMessage(std::string("cannot read the base config: ") + e.what());
    }
    p.base_source = path;
    const Field set = bf.IsMap() ? bf["set"] : Field(YAML::Node(), "", nullptr);
    if (bf.IsMap() && set.IsDefined()) {
      if (!set.IsMap()) set.Fail("a map {dotted.config.path: value}");
      for (const auto& key : set.Keys()) {
        try {
          ApplyOverride(p.base, key + "=" + FlowText(set[key].Node()));
        } catch (const ConfigError& e) {
          set[key].FailMessage(std::string("cannot apply to the base config: ") + e.what());
        }
      }
    }
  } else if (bf.IsMap()) {
    p.base = bf.Node();  // the problem's own node (not modified): messages keep its lines
    p.base_source = p.source;
  } else {
    bf.Fail(
        "a simulate config: a file name (relative to the problem file), {config: FILE, set: "
        "{path: value}} or an inline map");
  }
  SimulationConfig base_config;
  try {
    // Inline: read as the problem's `base` field, so messages say base.controller... .
    base_config = from_file ? ParseSimulationConfig(Field(
                                  p.base, "", std::make_shared<const std::string>(p.base_source)))
                            : ParseSimulationConfig(bf);
  } catch (const ConfigError& e) {
    if (p.base_source == p.source) throw;
    bf.FailMessage(std::string("the base config is invalid: ") + e.what());
  }
  base_config.source = p.base_source;
  const std::string& type = base_config.controller_type;
  if (!IsDesignableController(type))
    bf.FailMessage("controller.type = " + type +
                   ": design takes slotine_li, pd, rfpt, rfpt_underactuated, rfpt_mimo, "
                   "rfpt_mrac or mrac_lyapunov base configs");
  for (const auto& o : base_config.plant->Outputs()) {
    p.output_names.push_back(o.name);
    p.output_units.push_back(o.unit);
  }
  for (const auto& in : base_config.plant->Inputs()) {
    p.input_names.push_back(in.name);
    p.input_units.push_back(base_config.plant->Coordinates()[in.dof].force_unit);
  }

  // --- scenarios ---------------------------------------------------------------------------
  p.scenarios = ParseScenarios(root["scenarios"], p.base, p.base_source);

  // --- variables ---------------------------------------------------------------------------
  const Field vf = root["variables"];
  if (!vf.IsSequence() || vf.Size() == 0) vf.Fail("a non-empty list of decision variables");
  std::set<std::string> names;
  for (std::size_t i = 0; i < vf.Size(); ++i) {
    const Field f = vf.At(i);
    if (!f.IsMap()) f.Fail("a map {name, path, complement_path, lower, upper, x0, scale}");
    schema::CheckKeys(f, S().variable);
    DesignVariable v;
    v.paths = StringOrList(f["path"]);
    v.name = f.String("name", v.paths[0]);
    if (!names.insert(v.name).second) f["name"].Fail("a name not used by another variable");
    if (f["complement_path"].IsDefined()) v.complement_paths = StringOrList(f["complement_path"]);
    const std::string scale = f.String("scale", "linear");
    if (scale == "log")
      v.log_scale = true;
    else if (scale != "linear")
      f["scale"].Fail("linear or log (the optimiser works on log10)");
    v.lower = f["lower"].AsDouble();
    v.upper = f["upper"].AsDouble();
    if (!std::isfinite(v.lower)) f["lower"].Fail("a finite number");
    if (!std::isfinite(v.upper) || !(v.upper > v.lower))
      f["upper"].Fail("a finite number > lower (" + NumberText(v.lower) + ")");
    if (v.log_scale && !(v.lower > 0)) f["lower"].Fail("> 0 with scale: log");
    if (f["x0"].IsDefined()) {
      v.x0 = f["x0"].AsDouble();
    } else {
      const YAML::Node at = NodeAt(p.base, v.paths[0]);
      double x0 = std::numeric_limits<double>::quiet_NaN();
      try {
        if (at && at.IsScalar()) x0 = at.as<double>();
      } catch (const YAML::Exception&) {
      }
      if (!std::isfinite(x0))
        f.FailMessage("no x0, and the base config has no number at " + v.paths[0] +
                      " to start from; give x0");
      v.x0 = x0;
    }
    if (!(v.x0 >= v.lower && v.x0 <= v.upper))
      (f["x0"].IsDefined() ? f["x0"] : f)
          .Fail("x0 within [lower, upper] = [" + NumberText(v.lower) + ", " + NumberText(v.upper) +
                "] (x0 = " + NumberText(v.x0) + ")");
    p.variables.push_back(std::move(v));
  }
  // Every variable path must be accepted by the base (and by every scenario): try the baseline.
  // One variable at a time first, so that the message names the variable at fault.
  for (std::size_t i = 0; i <= p.variables.size(); ++i) {
    DesignProblem probe = p;
    if (i < p.variables.size()) probe.variables = {p.variables[i]};
    try {
      const SimulationConfig c = BuildConfig(probe, probe.BaselineValues(), nullptr);
    } catch (const ConfigError& e) {
      if (i == p.variables.size())
        vf.FailMessage(std::string("the variables together do not fit the base config: ") +
                       e.what());
      vf.At(i)["path"].FailMessage(std::string("does not fit the base config (") + e.what() +
                                   "); check the path against docs/config.md");
    } catch (const std::invalid_argument& e) {
      (i < p.variables.size() ? vf.At(i)["path"] : vf)
          .FailMessage(std::string("does not fit the base config: ") + e.what());
    }
  }
  if (IsRfptFamily(type)) CheckRfptVariables(p, type, vf);
  for (std::size_t k = 0; k < p.scenarios.size(); ++k) {
    try {
      const SimulationConfig c = BuildConfig(p, p.BaselineValues(), &p.scenarios[k]);
    } catch (const std::invalid_argument& e) {
      root["scenarios"].FailMessage("scenario '" + p.scenarios[k].name +
                                    "' does not give a valid config: " + e.what());
    }
  }

  // --- objective ---------------------------------------------------------------------------
  const Field of = root["objective"];
  if (!of.IsMap()) of.Fail("a map {terms, aggregate, epigraph, window_s, effort, diverged_value}");
  schema::CheckKeys(of, S().objective);
  DesignObjective& ob = p.objective;
  const std::string agg = of.String("aggregate", "worst_case");
  if (agg == "worst_case")
    ob.worst_case = true;
  else if (agg == "weighted_mean")
    ob.worst_case = false;
  else
    of["aggregate"].Fail("worst_case or weighted_mean");
  if (of["window_s"].IsDefined()) {
    ob.window_s = of["window_s"].AsDoubles();
    if (ob.window_s.size() != 2 || !(ob.window_s[1] > ob.window_s[0]))
      of["window_s"].Fail("[start_s, end_s] with end > start");
  }
  ob.epigraph = of.Bool("epigraph", false);
  if (ob.epigraph && !ob.worst_case)
    of["epigraph"].FailMessage("the epigraph form needs aggregate: worst_case");
  ob.diverged_value = of.Double("diverged_value", ob.diverged_value);
  if (!(ob.diverged_value > 0) || !std::isfinite(ob.diverged_value))
    of["diverged_value"].Fail("> 0, finite");
  const Field tf = of["terms"];
  if (!tf.IsSequence() || tf.Size() == 0)
    tf.Fail("a non-empty list of {output, metric, over, at, scale, weight}");
  for (std::size_t i = 0; i < tf.Size(); ++i) {
    const Field t = tf.At(i);
    if (!t.IsMap()) t.Fail("a map {output, metric, over, at, scale, weight}");
    schema::CheckKeys(t, S().term);
    ObjectiveTerm term;
    term.output = t["output"].AsString();
    bool known = false;
    for (const auto& n : p.output_names) known |= n == term.output;
    if (!known) t["output"].Fail("a plant output (" + Join(p.output_names) + ")");
    term.metric = t["metric"].IsDefined() ? ParseMetric(t["metric"]) : ObjectiveTerm::kMaxAbs;
    const std::string over = t.String("over", "run");
    if (over == "window")
      term.over_window = true;
    else if (over != "run")
      t["over"].Fail("run or window");
    if (term.over_window && ob.window_s.empty())
      t["over"].FailMessage("over: window needs objective.window_s");
    const std::string at = t.String("at", "instants");
    if (at == "all")
      term.inter_sample = true;
    else if (at != "instants")
      t["at"].Fail(
          "instants (the control instants) or all (and every integration point between "
          "them)");
    term.scale = t.Double("scale", 1.0);
    if (!(term.scale > 0) || !std::isfinite(term.scale)) t["scale"].Fail("> 0, finite");
    term.weight = t.Double("weight", 1.0);
    if (!(term.weight >= 0) || !std::isfinite(term.weight)) t["weight"].Fail(">= 0, finite");
    ob.terms.push_back(term);
  }
  const Field ef = of["effort"];
  if (ef.IsDefined()) {
    schema::CheckKeys(ef, S().effort);
    ob.effort_weight = ef.Double("weight", 0.0);
    if (!(ob.effort_weight >= 0)) ef["weight"].Fail(">= 0");
    ob.effort_scale = ef["scale"].AsDoubles();
    if (ob.effort_scale.size() == 1)
      ob.effort_scale.assign(p.input_names.size(), ob.effort_scale[0]);
    if (ob.effort_scale.size() != p.input_names.size())
      ef["scale"].Fail("one value per plant input (" + Join(p.input_names) + ")");
    for (double s : ob.effort_scale)
      if (!(s > 0)) ef["scale"].Fail("entries > 0 [input unit]");
  }

  // --- constraints -------------------------------------------------------------------------
  const Field cf = root["constraints"];
  schema::CheckKeys(cf, S().constraints);
  p.constraints.all_stable = cf.Bool("all_stable", true);
  if (cf["peak_command"].IsDefined()) {
    std::vector<double> lim = cf["peak_command"].AsDoubles();
    if (lim.size() == 1) lim.assign(p.input_names.size(), lim[0]);
    if (lim.size() != p.input_names.size())
      cf["peak_command"].Fail("one limit per plant input (" + Join(p.input_names) + ")");
    for (double l : lim)
      if (!(l >= 0)) cf["peak_command"].Fail("entries >= 0 (0 = no limit) [input unit]");
    p.constraints.peak_command = lim;
  }
  ParseContraction(cf["contraction"], base_config, p.base, &p.constraints.contraction);
  const Field pf = cf["poles"];
  if (pf.IsDefined() && IsRfptFamily(type)) RefusePoles(pf, base_config);
  if (pf.IsDefined()) {
    if (!pf.IsSequence()) pf.Fail("a list of pole constraints");
    for (std::size_t i = 0; i < pf.Size(); ++i) {
      const Field f = pf.At(i);
      if (!f.IsMap()) f.Fail("a map {at_s, mode, ...}");
      schema::CheckKeys(f, S().pole);
      PoleConstraint pc;
      pc.at_s = f["at_s"].AsDoubles();
      if (pc.at_s.empty()) f["at_s"].Fail("a non-empty list of times [s]");
      try {
        pc.options.mode = ParseMode(f.String("mode", "adaptive"), f["mode"].Path());
      } catch (const std::invalid_argument& e) {
        throw ConfigError(f["mode"].Where() + ": " + e.what());
      }
      pc.options.plant_without_coulomb = f.Bool("plant_without_coulomb", false);
      pc.options.include_actuator_states = f.Bool("include_actuator_states", true);
      pc.options.design_model_plant = f.Bool("design_model_plant", false);
      pc.a_star_fraction = f.Double("a_star_fraction", 1.0);
      if (!(pc.a_star_fraction >= 0)) f["a_star_fraction"].Fail(">= 0");
      pc.max_abs_rad_s = f.Double("max_abs_rad_s", 0.0);
      if (!(pc.max_abs_rad_s >= 0)) f["max_abs_rad_s"].Fail(">= 0 rad/s (0 = none)");
      pc.min_damping = f.Double("min_damping", -1.0);
      if (!(pc.min_damping <= 1)) f["min_damping"].Fail("<= 1");
      pc.max_adaptation_fraction = f.Double("max_adaptation_fraction", 0.0);
      if (!(pc.max_adaptation_fraction >= 0)) f["max_adaptation_fraction"].Fail(">= 0 (0 = none)");
      pc.stable = f.Bool("stable", false);
      if (pc.max_abs_rad_s == 0 && pc.min_damping < 0 && pc.max_adaptation_fraction == 0 &&
          !pc.stable)
        f.FailMessage(
            "constrains nothing; give max_abs_rad_s, min_damping, "
            "max_adaptation_fraction or stable: true");
      p.constraints.poles.push_back(pc);
    }
  }

  // --- optimizer ---------------------------------------------------------------------------
  const Field zf = root["optimizer"];
  OptimizerOptions& o = p.optimizer;
  const std::vector<std::string>& algorithms = S().optimizer.Find("algorithm")->choices;
  ReadOptimizerOptions(zf, {algorithms.begin(), algorithms.end()}, "one of " + Join(algorithms),
                       S().optimizer.Keys(), &o);
  o.local_algorithm = zf.String("local_algorithm", o.local_algorithm);
  const std::vector<std::string>& local = S().optimizer.Find("local_algorithm")->choices;
  if (std::find(local.begin(), local.end(), o.local_algorithm) == local.end())
    zf["local_algorithm"].Fail("a local algorithm: " + Join(local));
  o.penalty_weight = zf.Double("penalty_weight", o.penalty_weight);
  if (!(o.penalty_weight >= 0)) zf["penalty_weight"].Fail(">= 0");
  p.threads = zf.Int("threads", p.threads);
  if (p.threads < 1) zf["threads"].Fail(">= 1");
  const std::string gradient = zf.String("gradient", "finite_difference");
  if (gradient == "exact")
    p.gradient = GradientMode::kExact;
  else if (gradient != "finite_difference")
    zf["gradient"].Fail("exact or finite_difference");
  return p;
}

DesignProblem LoadDesignProblem(const std::string& path,
                                const std::vector<std::string>& overrides) {
  DesignProblem p = ParseDesignProblem(LoadYamlFile(path, overrides));
  p.source = path;
  return p;
}

}  // namespace adaptune
