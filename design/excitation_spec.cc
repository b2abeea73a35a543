#include "design/excitation_spec.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "data/config_values.h"
#include "data/csv.h"
#include "data/logged_run.h"
#include "data/serial_chain_io.h"
#include "data/sim_config.h"
#include "data/yaml_reader.h"
#include "design/optimizer_config.h"

namespace adaptune {
namespace {

namespace fs = std::filesystem;

// A spec path: absolute, or relative to the spec's folder, then to the current folder.
std::string ResolveSpecPath(const Field& f, const std::string& spec_dir) {
  const std::string file = f.AsString();
  if (fs::path(file).is_absolute()) {
    if (!fs::exists(file)) f.FailMessage("cannot read " + file + ": no such file");
    return file;
  }
  const fs::path in_dir = (fs::path(spec_dir) / file).lexically_normal();
  if (fs::exists(in_dir)) return in_dir.string();
  if (fs::exists(file)) return file;
  f.FailMessage("cannot read " + file + ": no such file (tried " + in_dir.string() + ", " +
                (fs::current_path() / file).lexically_normal().string() + ")");
}

// `chain: {urdf: PATH | dh: PATH, tip_link, base_parameters: {samples, seed, rank_tolerance}}`,
// the keys of identify's `model: {serial_chain: ...}` so that both find the same base parameters.
void ParseChain(const Field& f, const std::string& spec_dir, ExcitationSpec* s) {
  if (!f.IsMap()) f.Fail("a map {urdf: PATH | dh: PATH, tip_link, base_parameters}");
  f.CheckKeys({"urdf", "dh", "tip_link", "base_parameters"});
  const bool urdf = f["urdf"].IsDefined();
  if (urdf == f["dh"].IsDefined()) f.Fail("exactly one of urdf: PATH or dh: PATH");
  if (!urdf && f["tip_link"].IsDefined()) f["tip_link"].Fail("absent with dh: (URDF only)");
  const Field file = urdf ? f["urdf"] : f["dh"];
  s->chain_file = ResolveSpecPath(file, spec_dir);
  try {
    if (urdf) {
      UrdfChainOptions uo;
      uo.tip_link = f.String("tip_link", "");
      uo.lock_beyond_tip = !uo.tip_link.empty();
      s->chain = std::make_unique<SerialChain>(LoadUrdfChain(s->chain_file, uo));
    } else {
      s->chain = std::make_unique<SerialChain>(LoadDhChain(s->chain_file));
    }
  } catch (const std::exception& e) {
    throw ConfigError(file.Where() + ": " + e.what());
  }
  const Field bf = f["base_parameters"];
  bf.CheckKeys({"samples", "seed", "rank_tolerance"});
  s->base_options.num_samples = bf.Int("samples", s->base_options.num_samples);
  const int seed = bf.Int("seed", 1);
  if (seed < 0) bf["seed"].Fail(">= 0");
  s->base_options.seed = static_cast<unsigned>(seed);
  s->base_options.rank_tolerance = bf.Double("rank_tolerance", s->base_options.rank_tolerance);
  s->base_options.include_friction = true;  // as identification uses them
  std::string why;
  if (!s->base_options.IsValid(&why)) bf.FailMessage(why);
  s->base = ComputeBaseParameters(*s->chain, s->base_options);
}

double Positive(const Field& f, double fallback) {
  if (!f.IsDefined()) return fallback;
  const double v = f.AsDouble();
  if (!(v > 0.0) || !std::isfinite(v)) f.Fail("> 0 and finite");
  return v;
}

double Fraction(const Field& f, double fallback) {
  if (!f.IsDefined()) return fallback;
  const double v = f.AsDouble();
  if (!(v > 0.0 && v <= 1.0)) f.Fail("a fraction of the limit in (0, 1]");
  return v;
}

// `trajectory: {harmonics, omega_f_rad_s, duration_s, q0_is, q0_rad, optimise_q0}`.
void ParseTrajectoryShape(const Field& f, int joints, ExcitationOptions* o) {
  f.CheckKeys({"harmonics", "omega_f_rad_s", "duration_s", "q0_is", "q0_rad", "optimise_q0"});
  o->num_harmonics = f.Int("harmonics", o->num_harmonics);
  if (o->num_harmonics < 1) f["harmonics"].Fail(">= 1");
  o->omega_f_rad_s = Positive(f["omega_f_rad_s"], o->omega_f_rad_s);
  o->duration_s = Positive(f["duration_s"], o->duration_s);
  const std::string q0_is = f.String("q0_is", "start");
  if (q0_is == "start")
    o->offset = FourierOffset::kStart;
  else if (q0_is == "mean")
    o->offset = FourierOffset::kMean;
  else
    f["q0_is"].Fail("start (q(0) = q0) or mean (q0 is the constant term)");
  if (f["q0_rad"].IsDefined()) {
    o->q0 = f["q0_rad"].AsDoubles();
    if (static_cast<int>(o->q0.size()) != joints)
      f["q0_rad"].Fail(std::to_string(joints) + " values, one per joint");
  }
  o->optimise_q0 = f.Bool("optimise_q0", o->optimise_q0);
}

// `limits: {position_margin, velocity_margin, acceleration_margin, torque_margin, torque,
// torque_parameters_file}`.
void ParseLimits(const Field& f, const std::string& spec_dir, ExcitationSpec* s) {
  f.CheckKeys({"position_margin", "velocity_margin", "acceleration_margin", "torque_margin",
               "torque", "torque_parameters_file"});
  ExcitationOptions& o = s->options;
  o.position_margin = Fraction(f["position_margin"], o.position_margin);
  o.velocity_margin = Fraction(f["velocity_margin"], o.velocity_margin);
  o.acceleration_margin = Fraction(f["acceleration_margin"], o.acceleration_margin);
  o.torque_margin = Fraction(f["torque_margin"], o.torque_margin);
  o.torque_limits = f.Bool("torque", o.torque_limits);
  const Field pf = f["torque_parameters_file"];
  if (!pf.IsDefined()) return;
  s->torque_parameters_file = ResolveSpecPath(pf, spec_dir);
  // The base parameters by name (an `adaptune identify` result); names it does not have keep
  // their nominal value K pi.
  std::vector<double> prior;
  for (const auto& p : s->base.parameters) prior.push_back(p.nominal);
  const std::vector<double> beta =
      ParametersFromFile(pf, spec_dir, s->base.parameters, prior, false);
  o.torque_parameters =
      Eigen::Map<const Eigen::VectorXd>(beta.data(), static_cast<Eigen::Index>(beta.size()));
}

// `optimizer: {algorithm, max_evaluations, max_time_s, x_tol_rel, f_tol_rel, num_starts, seed,
// constraint_tol, fd_step_rel, fd_central}` (design/optimizer.h).
void ParseOptimizer(const Field& f, OptimizerOptions* o) {
  ReadOptimizerOptions(f, {"cobyla", "isres", "ipopt"},
                       "cobyla, isres or ipopt (algorithms with native constraints)", {}, o);
  std::string why;
  if (!o->IsValid(&why)) f.FailMessage(why);
}

// `baseline:` a trajectory map of type fourier (docs/config.md), e.g. the paper's gen_params.txt.
void ParseBaseline(const Field& f, const std::string& spec_dir, ExcitationSpec* s) {
  if (!f.IsDefined()) return;
  if (!f.IsMap() || f.String("type", "") != "fourier")
    f.Fail("a trajectory map of type fourier (docs/config.md)");
  if (f["cycles"].IsDefined()) f["cycles"].FailMessage("not used by a baseline");
  const auto traj = ParseTrajectory(f, spec_dir);
  const auto* fourier = dynamic_cast<const FourierTrajectory*>(traj.get());
  if (fourier->NumAxes() != s->chain->NumJoints())
    f.FailMessage("has " + std::to_string(fourier->NumAxes()) + " joints; expected " +
                  std::to_string(s->chain->NumJoints()) + " (the chain's)");
  s->baseline = fourier->Options();
}

// `closed_loop: {config: PATH, set: [KEY=VALUE, ...], max_usage}`: the simulate config of the
// closed-loop check, overrides applied to it, the largest usage of a limit it may reach.
void ParseClosedLoop(const Field& f, const std::string& spec_dir, ExcitationSpec* s) {
  if (!f.IsDefined()) return;
  if (!f.IsMap()) f.Fail("a map {config: PATH, set: [KEY=VALUE, ...], max_usage}");
  f.CheckKeys({"config", "set", "max_usage"});
  if (!f["config"].IsDefined()) f["config"].Fail("a simulate config (plant.model serial_chain)");
  s->closed_loop_config = ResolveSpecPath(f["config"], spec_dir);
  if (f["set"].IsDefined()) s->closed_loop_overrides = f["set"].AsStrings();
  s->closed_loop_max_usage = Positive(f["max_usage"], s->closed_loop_max_usage);
}

// `constraint_refinement: {rounds, evaluations}` on the check grid (check_rate_hz).
void ParseRefinement(const Field& f, ExcitationOptions* o) {
  if (!f.IsDefined()) return;
  if (!f.IsMap()) f.Fail("a map {rounds, evaluations}");
  f.CheckKeys({"rounds", "evaluations"});
  o->refine_rounds = f.Int("rounds", o->refine_rounds);
  if (o->refine_rounds < 0) f["rounds"].Fail(">= 0 (0 = off)");
  o->refine_evaluations = f.Int("evaluations", o->refine_evaluations);
  if (o->refine_evaluations < 1) f["evaluations"].Fail(">= 1 (per round)");
}

ExcitationSpec ParseExcitationSpec(const Field& root, const std::string& source) {
  root.CheckKeys({"description", "chain", "trajectory", "sample_rate_hz", "check_rate_hz",
                  "output_rate_hz", "limits", "objective", "column_scaling", "optimizer",
                  "baseline", "closed_loop", "constraint_refinement"});
  ExcitationSpec s;
  s.source = source;
  const std::string dir = fs::path(source).parent_path().string();
  s.description = root.String("description", "");
  ParseChain(root["chain"], dir, &s);
  const int n = s.chain->NumJoints();
  ExcitationOptions& o = s.options;
  ParseTrajectoryShape(root["trajectory"], n, &o);
  o.sample_rate_hz = Positive(root["sample_rate_hz"], o.sample_rate_hz);
  s.check_rate_hz = Positive(root["check_rate_hz"], 10.0 * o.sample_rate_hz);
  o.refine_rate_hz = s.check_rate_hz;
  ParseRefinement(root["constraint_refinement"], &o);
  s.output_rate_hz = Positive(root["output_rate_hz"], 1000.0);
  ParseLimits(root["limits"], dir, &s);
  const std::string objective = root.String("objective", "condition_number");
  if (objective == "condition_number")
    o.objective = ExcitationObjective::kConditionNumber;
  else if (objective == "neg_log_det")
    o.objective = ExcitationObjective::kLogDet;
  else
    root["objective"].Fail("condition_number or neg_log_det");
  const std::string scaling = root.String("column_scaling", "unit_norm");
  if (scaling == "unit_norm")
    o.scaling = ExcitationColumnScaling::kUnitNorm;
  else if (scaling == "none")
    o.scaling = ExcitationColumnScaling::kNone;
  else
    root["column_scaling"].Fail("unit_norm (columns of W scaled to norm 1) or none");
  ParseOptimizer(root["optimizer"], &o.optimizer);
  ParseBaseline(root["baseline"], dir, &s);
  ParseClosedLoop(root["closed_loop"], dir, &s);
  std::string why;
  if (!o.IsValid(n, &why)) throw ConfigError(source + ": " + why);
  return s;
}

std::string G17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Row(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + G17(v[i]);
  return s + "]";
}

}  // namespace

ExcitationSpec LoadExcitationSpec(const std::string& path,
                                  const std::vector<std::string>& overrides) {
  return ParseExcitationSpec(LoadYamlFile(path, overrides), path);
}

std::string ExcitationCsv(const SerialChain& chain, const FourierOptions& coefficients,
                          double rate_hz) {
  const FourierTrajectory traj(coefficients);
  const int n = traj.NumAxes();
  const std::vector<double> t = SampleInstants(traj.Duration(), rate_hz);
  std::vector<std::vector<double>> q(static_cast<size_t>(3 * n), std::vector<double>(t.size()));
  std::vector<double> a(static_cast<size_t>(n)), ad(a), add(a);
  for (size_t k = 0; k < t.size(); ++k) {
    traj.Evaluate(t[k], a.data(), ad.data(), add.data());
    for (int j = 0; j < n; ++j) {
      q[static_cast<size_t>(j)][k] = a[static_cast<size_t>(j)];
      q[static_cast<size_t>(n + j)][k] = ad[static_cast<size_t>(j)];
      q[static_cast<size_t>(2 * n + j)][k] = add[static_cast<size_t>(j)];
    }
  }
  LoggedRun run;
  run.source = "excitation";
  run.Add("t", "s", t);
  const char* prefix[] = {"q", "qd", "qdd"};
  for (int d = 0; d < 3; ++d)
    for (int j = 0; j < n; ++j) {
      const bool prismatic =
          chain.Description().joints[static_cast<size_t>(j)].type == JointType::kPrismatic;
      const char* unit[] = {prismatic ? "m" : "rad", prismatic ? "m/s" : "rad/s",
                            prismatic ? "m/s^2" : "rad/s^2"};
      run.Add(prefix[d] + std::to_string(j + 1), unit[d], q[static_cast<size_t>(d * n + j)]);
    }
  return FormatCsv(run);
}

std::string FourierTrajectoryYaml(const FourierOptions& c, const std::string& indent) {
  std::string s = indent + "type: fourier\n";
  s += indent + "omega_f_rad_s: " + G17(c.omega_f_rad_s) + "\n";
  s += indent + "duration_s: " + G17(c.duration_s) + "\n";
  s += indent + "q0_is: " + (c.offset == FourierOffset::kStart ? "start" : "mean") + "\n";
  s += indent + "q0_rad: " + Row(c.q0) + "\n";
  for (const auto& [key, m] : {std::pair{"a_rad_s", &c.a}, std::pair{"b_rad_s", &c.b}}) {
    s += indent + key + ":\n";
    for (const auto& row : *m) s += indent + "  - " + Row(row) + "\n";
  }
  return s;
}

std::string FourierYaml(const FourierOptions& c, const std::vector<std::string>& comment) {
  std::string s;
  for (const auto& line : comment) s += "# " + line + "\n";
  return s + "trajectory:\n" + FourierTrajectoryYaml(c, "  ");
}

}  // namespace adaptune
