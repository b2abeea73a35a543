// The adaptune Python module: simulate, identify, poles, gamma_sweep and design from a script,
// on the same YAML configs as the command line and through the same functions (cli/core/), so
// that every number equals the CLI's. Reports are the dicts of the CLI's JSON output, with numpy
// arrays added for the signals and matrices (docs/python.md).
#include <dlfcn.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/core/design_report.h"
#include "cli/core/identify_runs.h"
#include "cli/core/poles_report.h"
#include "cli/core/simulate_run.h"
#include "cli/python/to_python.h"
#include "data/sha256.h"
#include "data/yaml_reader.h"
#include "design/optimizer.h"

#ifndef ADAPTUNE_VERSION
#define ADAPTUNE_VERSION "0.0.0"
#endif

namespace py = pybind11;

namespace adaptune::python {
namespace {

using Strings = std::vector<std::string>;

// The source name of a config given as YAML text (relative paths in it resolve against the
// current folder).
constexpr const char* kTextSource = "<text>";

// One input file or YAML text: exactly one of `path` (str or os.PathLike) and `text`. A path that
// is no file raises FileNotFoundError.
struct Input {
  std::optional<std::string> path;
  std::optional<std::string> text;
};

Input ReadInput(const py::object& path, const std::optional<std::string>& text, const char* what) {
  Input in;
  if (path.is_none() == !text.has_value())
    throw py::value_error(std::string("give the ") + what + " as a file path or as text=, not " +
                          (text ? "both" : "neither"));
  if (text) {
    in.text = text;
    return in;
  }
  in.path = py::module_::import("os").attr("fspath")(path).cast<std::string>();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(*in.path, ec)) {
    py::object error = py::module_::import("builtins").attr("FileNotFoundError");
    PyErr_SetObject(
        error.ptr(),
        py::make_tuple(2, std::string(what) + " file not found: " + *in.path, *in.path).ptr());
    throw py::error_already_set();
  }
  return in;
}

// The same loader as the CLI for a file; for text, the parser on the text.
template <typename T, typename LoadFile, typename Parse>
T Load(const Input& in, const Strings& overrides, LoadFile load_file, Parse parse) {
  if (in.path) return load_file(*in.path, overrides);
  return parse(LoadYamlText(*in.text, kTextSource, overrides));
}

SimulationConfig LoadConfig(const Input& in, const Strings& overrides) {
  return Load<SimulationConfig>(
      in, overrides,
      [](const std::string& p, const Strings& o) { return LoadSimulationConfig(p, o); },
      [](const Field& f) { return ParseSimulationConfig(f); });
}

// ---------------------------------------------------------------------------------------------
// simulate

py::dict SimulateConfig(const py::object& config, const Strings& set,
                        const std::optional<std::string>& text) {
  SimulationConfig c = LoadConfig(ReadInput(config, text, "config"), set);
  const std::optional<LoopObserverDesign> observer = PrepareLoopObserver(c);
  if (observer && !observer->usable)
    throw std::runtime_error(c.source + ": observer: " + observer->message);
  SimulationSummary s;
  {
    py::gil_scoped_release release;
    s = Simulate(c.Problem(), c.options);
  }
  py::dict d =
      ToPython(SimulationReportJson(c, s, observer ? &*observer : nullptr)).cast<py::dict>();
  py::dict log, units;
  for (std::size_t i = 0; i < s.log.names.size(); ++i) {
    log[py::str(s.log.names[i])] = ToArray(s.log.columns[i]);
    units[py::str(s.log.names[i])] = s.log.units[i];
  }
  if (!s.log.names.empty()) d["time"] = py::object(log[py::str(s.log.names[0])]);
  d["log"] = log;
  d["log_units"] = units;
  return d;
}

// ---------------------------------------------------------------------------------------------
// identify

py::dict Identify(const py::object& spec_path, const Strings& set, const Strings& runs,
                  const Strings& validate, const std::optional<std::string>& text) {
  IdentifySpec spec = Load<IdentifySpec>(
      ReadInput(spec_path, text, "spec"), set,
      [](const std::string& p, const Strings& o) { return LoadIdentifySpec(p, o); },
      [](const Field& f) { return ParseIdentifySpec(f); });
  SelectRuns(spec, runs, validate, "runs", "validate");
  IdentificationResult res;
  {
    py::gil_scoped_release release;
    res = RunIdentification(spec);
  }
  if (!res.IsSolutionUsable())
    throw std::runtime_error(spec.source + ": the fit failed: " + res.SolverMessage());
  py::dict d = ToPython(nlohmann::json::parse(ReportJson(spec, res))).cast<py::dict>();
  const ParameterFit& fit = res.Fit();
  Strings names, units;
  std::vector<double> values, sigma;
  for (const auto& p : fit.parameters) {
    names.push_back(p.name);
    units.push_back(p.unit);
    values.push_back(p.value);
    sigma.push_back(p.sigma);
  }
  d["names"] = names;
  d["units"] = units;
  d["values"] = ToArray(values);
  d["sigma"] = ToArray(sigma);
  d["covariance"] = ToArray(fit.covariance);
  d["correlation"] = ToArray(fit.correlation);
  d["fitted_yaml"] = FittedParametersYaml(spec, res);
  return d;
}

// ---------------------------------------------------------------------------------------------
// poles

LinearisationOptions LinearisationFrom(double at, const std::string& mode, bool without_coulomb,
                                       bool actuator_states, bool design_model,
                                       std::optional<double> pd_friction_compensation) {
  LinearisationOptions lo;
  lo.t_s = at;
  lo.mode = ParseMode(mode, "mode");
  lo.plant_without_coulomb = without_coulomb;
  lo.include_actuator_states = actuator_states;
  lo.design_model_plant = design_model;
  if (pd_friction_compensation) {
    if (!(*pd_friction_compensation >= 0.0))
      throw std::invalid_argument(
          "pd_friction_compensation = " + std::to_string(*pd_friction_compensation) +
          "; expected a finite number >= 0");
    lo.pd_friction_compensation = *pd_friction_compensation;
  }
  return lo;
}

py::array_t<std::complex<double>> ComplexArray(const std::vector<std::complex<double>>& v) {
  py::array_t<std::complex<double>> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// A discrete-time law: its sampled-loop map, as `poles --json` prints it.
py::dict SampledMap(const SimulationConfig& c, double at, const std::string& mode,
                    bool without_coulomb, bool actuator_states, bool design_model,
                    std::optional<double> pd_friction_compensation, bool sampled,
                    std::optional<double> sample_period) {
  std::string bad;
  if (mode != "adaptive") bad = "mode";
  if (without_coulomb) bad = "without_coulomb";
  if (!actuator_states) bad = "actuator_states";
  if (design_model) bad = "design_model";
  if (pd_friction_compensation) bad = "pd_friction_compensation";
  if (sampled || sample_period) bad = sampled ? "sampled" : "sample_period";
  if (!bad.empty()) RefuseContinuousOption(c, bad);
  SampledMapOptions mo;
  mo.t_s = at;
  SampledMapAnalysis r;
  {
    py::gil_scoped_release release;
    r = AnalyseSampledMap(c, mo);
  }
  py::dict d = ToPython(SampledMapAnalysisJson(r)).cast<py::dict>();
  d["config"] = c.source;
  std::vector<std::complex<double>> z;
  Strings kinds;
  for (const auto& p : r.poles) {
    z.emplace_back(p.z_re, p.z_im);
    kinds.push_back(MapKindName(p.kind));
  }
  d["eigenvalues"] = ComplexArray(z);
  d["kinds"] = kinds;
  return d;
}

py::dict Poles(const py::object& config, double at, const std::string& mode, bool without_coulomb,
               bool actuator_states, bool design_model,
               std::optional<double> pd_friction_compensation, bool sampled,
               std::optional<double> sample_period, const Strings& set,
               const std::optional<std::string>& text) {
  if (!std::isfinite(at) || at < 0)
    throw std::invalid_argument("at = " + std::to_string(at) + "; expected a time >= 0 [s]");
  const SimulationConfig c = LoadConfig(ReadInput(config, text, "config"), set);
  if (c.controller && c.controller->IsDiscreteTime())
    return SampledMap(c, at, mode, without_coulomb, actuator_states, design_model,
                      pd_friction_compensation, sampled, sample_period);
  const LinearisationOptions lo = LinearisationFrom(at, mode, without_coulomb, actuator_states,
                                                    design_model, pd_friction_compensation);
  std::optional<double> period;
  if (sample_period) {
    if (!(*sample_period > 0.0) || !std::isfinite(*sample_period))
      throw std::invalid_argument("sample_period = " + std::to_string(*sample_period) +
                                  "; expected a period > 0 [s]");
    period = sample_period;
  } else if (sampled) {
    period = c.options.sample_period_s;
  }
  PoleReport r;
  {
    py::gil_scoped_release release;
    r = AnalysePolesAt(c, lo, period);
  }
  py::dict d = ToPython(PoleReportJson(r)).cast<py::dict>();
  d["config"] = c.source;
  std::vector<std::complex<double>> lambda;
  Strings kinds;
  for (const auto& p : r.continuous.poles) {
    lambda.emplace_back(p.re, p.im);
    kinds.push_back(StateKindName(p.kind));
  }
  d["eigenvalues"] = ComplexArray(lambda);
  d["kinds"] = kinds;
  if (r.sampled) {
    std::vector<std::complex<double>> z;
    Strings zkinds;
    for (const auto& p : r.sampled->poles) {
      z.emplace_back(p.z_re, p.z_im);
      zkinds.push_back(StateKindName(p.kind));
    }
    py::dict s = d["sampled"].cast<py::dict>();
    s["eigenvalues"] = ComplexArray(z);
    s["kinds"] = zkinds;
  }
  return d;
}

py::dict GammaSweep(const py::object& config, int entry, double at, double start, double factor,
                    int steps, double max_adaptation_fraction, double max_control_shift,
                    bool without_coulomb, bool actuator_states, bool design_model,
                    const Strings& set, const std::optional<std::string>& text) {
  const SimulationConfig c = LoadConfig(ReadInput(config, text, "config"), set);
  const LinearisationOptions lo = LinearisationFrom(at, "adaptive", without_coulomb,
                                                    actuator_states, design_model, std::nullopt);
  GammaSweepOptions go;
  go.entry = entry;
  go.start = start;
  go.factor = factor;
  go.max_steps = steps;
  go.max_adaptation_fraction = max_adaptation_fraction;
  go.max_control_shift_fraction = max_control_shift;
  go.t_s = at;
  std::string why;
  if (!go.IsValid(&why)) throw std::invalid_argument("gamma_sweep: " + why);
  GammaSweepSummary s;
  {
    py::gil_scoped_release release;
    s = SweepGamma(c, go, lo);
  }
  py::dict d = ToPython(GammaSweepJson(s)).cast<py::dict>();
  d["config"] = c.source;
  return d;
}

// ---------------------------------------------------------------------------------------------
// design

py::dict Design(const py::object& problem_path, const Strings& set,
                const std::optional<std::string>& text, bool allow_infeasible) {
  const Input in = ReadInput(problem_path, text, "problem");
  const DesignProblem problem = Load<DesignProblem>(
      in, set, [](const std::string& p, const Strings& o) { return LoadDesignProblem(p, o); },
      [](const Field& f) { return ParseDesignProblem(f); });
  DesignRunSummary s;
  {
    py::gil_scoped_release release;
    s = RunDesign(problem, {});
  }
  if (!s.IsSolutionUsable() && !allow_infeasible)
    throw std::runtime_error("design: no usable feasible design (" + s.optimizer.message + ")");
  py::dict d = ToPython(DesignReportJson(problem, s)).cast<py::dict>();
  py::dict gains;
  for (std::size_t i = 0; i < problem.variables.size(); ++i)
    gains[py::str(problem.variables[i].name)] = s.optimum_values[i];
  d["gains"] = gains;
  d["status"] = DesignStatusName(s.optimizer.status);
  d["usable"] = s.IsSolutionUsable();
  d["controller_yaml"] = py::none();
  if (s.IsSolutionUsable()) {
    DesignProvenance prov;
    if (in.path) {
      prov = FileProvenance(*in.path);
    } else {
      prov.problem_file = kTextSource;
      prov.problem_sha256 = Sha256Hex(*in.text);
      prov.tool = std::string("adaptune ") + ADAPTUNE_VERSION;
    }
    d["controller_yaml"] = DesignedConfigYaml(problem, s, prov);
  }
  return d;
}

// The installed optimiser module relative to this module's file (lib/python3/dist-packages ->
// lib/adaptune), so that `design` finds it in a copied prefix instead of relative to the Python
// interpreter; "" when this file cannot be named. In the build tree the path does not exist and
// the module is found through the RUNPATH (build/design/).
std::string SolversBesideModule() {
  Dl_info info;
  if (::dladdr(reinterpret_cast<void*>(&SolversBesideModule), &info) == 0 || !info.dli_fname)
    return "";
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::absolute(info.dli_fname, ec);
  if (ec) return "";
  return (self.parent_path() / ADAPTUNE_PYTHON_SOLVERS_RELATIVE_DIR / ADAPTUNE_SOLVERS_MODULE_NAME)
      .lexically_normal()
      .string();
}

}  // namespace
}  // namespace adaptune::python

PYBIND11_MODULE(adaptune, m) {
  using namespace adaptune::python;
  using py::arg;
  m.doc() =
      "adaptune: simulate closed loops, identify plant parameters, analyse poles and design\n"
      "controllers from Python, on the YAML configs of the adaptune command line.\n\n"
      "Every function returns the report the command prints with --json, as a dict, with numpy\n"
      "arrays added for signals and matrices; the numbers are the command's. A config, spec or\n"
      "problem is a file path (str or os.PathLike) or YAML text (text=...); `set` takes the\n"
      "command line's KEY=VALUE overrides. Bad input raises ValueError with the message the\n"
      "command prints (FileNotFoundError for a missing file), a solver failure RuntimeError.\n"
      "See docs/python.md.";
  m.attr("__version__") = ADAPTUNE_VERSION;
  py::register_exception<adaptune::SolverModuleError>(m, "SolverModuleError", PyExc_RuntimeError);
  adaptune::SetSolversModuleCandidate(SolversBesideModule());

  m.def("simulate", &SimulateConfig, arg("config") = py::none(), py::kw_only(),
        arg("set") = Strings{}, arg("text") = py::none(),
        R"doc(Closed-loop simulation, as `adaptune simulate CONFIG --json`.

Args:
    config: simulation config file (YAML, docs/config.md).
    set: overrides "KEY=VALUE" (a dotted KEY, a YAML VALUE in the field's unit), as --set.
    text: the config as YAML text instead of a file.

Returns:
    dict with the keys of `simulate --json` ("status" is "ok" or "diverged", "metrics" per
    output with its "unit", "final_estimates", ...), plus
    "log": {column: numpy array} in the order of the -o log ("t" [s], desired, outputs, errors,
    commands, estimates), "log_units": {column: unit}, and "time": the "t" column [s].
    A diverged run is a status, not an exception; its log ends at the divergence.

Raises:
    ValueError: bad config (the message names the file, line, field, value and rule).
    FileNotFoundError: no such config file.
    RuntimeError: the observer design failed.)doc");

  m.def("identify", &Identify, arg("spec") = py::none(), py::kw_only(), arg("set") = Strings{},
        arg("runs") = Strings{}, arg("validate") = Strings{}, arg("text") = py::none(),
        R"doc(Fit plant parameters to logged runs, as `adaptune identify SPEC --json`.

Args:
    spec: identification spec file (YAML, docs/identify.md).
    set: overrides "KEY=VALUE", as --set.
    runs: estimation runs (.csv/.mat) replacing the spec's, as --run.
    validate: validation runs added, as --validate.
    text: the spec as YAML text instead of a file.

Returns:
    dict with the keys of the report JSON (`identify --json`: "parameters" with value, sigma and
    unit, "covariance" rows, "quality" per run, condition numbers, warnings, ...), where
    "covariance" and "correlation" are numpy arrays (n x n, parameter order, NaN rows for
    unidentifiable parameters), plus "names", "units", "values" and "sigma" (numpy arrays) in
    parameter order and "fitted_yaml": the text `identify -o` writes.

Raises:
    ValueError: bad spec or data (the message names the file and field).
    FileNotFoundError: no such spec file.
    RuntimeError: the fit failed (solver failure), with the message the command prints.)doc");

  m.def("poles", &Poles, arg("config") = py::none(), py::kw_only(), arg("at"),
        arg("mode") = "adaptive", arg("without_coulomb") = false, arg("actuator_states") = true,
        arg("design_model") = false, arg("pd_friction_compensation") = py::none(),
        arg("sampled") = false, arg("sample_period") = py::none(), arg("set") = Strings{},
        arg("text") = py::none(),
        R"doc(Frozen-time closed-loop poles, as `adaptune poles CONFIG --at AT --json`.

Args:
    config: simulation config file (YAML) with plant, controller and trajectory.
    at: frozen time t [s] on the trajectory.
    mode: "pd", "adaptation-off" or "adaptive".
    without_coulomb: plant Jacobian without friction (--without-coulomb).
    actuator_states: False = plant without actuator lags (--no-actuator-states).
    design_model: plant = the controller's decoupled design model (--design-model).
    pd_friction_compensation: pd mode, fraction [-] of a*'s friction entries (None = config's).
    sampled: also the sampled loop's poles at the config's sample period (--sampled).
    sample_period: sample period T [s] for the sampled poles (implies sampled).
    set: overrides "KEY=VALUE", as --set.
    text: the config as YAML text instead of a file.

Returns:
    dict with the keys of `poles --json` ("poles": list of dicts with re, im [rad/s], damping
    ratio, kind, ...; "stable"; sampling recommendations), plus "eigenvalues": numpy complex
    array [rad/s] and "kinds" ("control", "adaptation", "unmodelled") in the same order; with
    sampling, "sampled" holds the z-plane poles and its own "eigenvalues" (z) and "kinds".
    A discrete-time law (rfpt, rfpt_mimo, rfpt_underactuated, rfpt_mrac, mrac_lyapunov): the
    sampled-loop map of its run at the control instant nearest `at` (docs/poles.md
    "Discrete-time loops"; only config, at, set, text apply), "eigenvalues" its z and "kinds"
    ("plant", "controller", "unmodelled").

Raises:
    ValueError: bad config or argument.
    RuntimeError: a discrete-time law's run diverged before `at`.)doc");

  m.def(
      "gamma_sweep", &GammaSweep, arg("config") = py::none(), py::kw_only(), arg("entry"),
      arg("at"), arg("start") = 1e-6, arg("factor") = 10.0, arg("steps") = 12,
      arg("max_adaptation_fraction") = 0.5, arg("max_control_shift") = 0.1,
      arg("without_coulomb") = false, arg("actuator_states") = true, arg("design_model") = false,
      arg("set") = Strings{}, arg("text") = py::none(),
      R"doc(The App. F Gamma-raising procedure, as `adaptune poles CONFIG --sweep-gamma ENTRY --at AT --json`.

Args:
    config: simulation config file (YAML) of a Slotine-Li loop.
    entry: 0-based index into gamma_inv (the regressor's parameter order).
    at: frozen time t [s].
    start: first value, in the unit of gamma_inv[entry].
    factor: factor [-] per step (> 1).
    steps: maximum number of steps.
    max_adaptation_fraction: largest adaptation pole / control bandwidth [-].
    max_control_shift: largest relative control-pole shift [-].
    without_coulomb, actuator_states, design_model, set, text: as for poles().

Returns:
    dict with the keys of the "gamma_sweep" object ("steps", "chosen_value", "status", ...)
    and "config".

Raises:
    ValueError: bad config or argument.)doc");

  m.def("design", &Design, arg("problem") = py::none(), py::kw_only(), arg("set") = Strings{},
        arg("text") = py::none(), arg("allow_infeasible") = false,
        R"doc(Controller design, as `adaptune design PROBLEM --json`.

Args:
    problem: design problem file (YAML, docs/design.md).
    set: overrides "KEY=VALUE", as --set (e.g. "optimizer.max_evaluations=50").
    text: the problem as YAML text instead of a file.
    allow_infeasible: return the report when no usable feasible design was found instead of
        raising RuntimeError.

Returns:
    dict with the keys of the JSON report (`design --json`: "optimizer", "variables" with
    baseline and optimum, "constraints", "objective", "baseline" and "optimum" points, "history"),
    plus "gains": {variable: optimum value}, "status" (the optimiser's: "converged",
    "budget_exhausted", "infeasible", "failed"), "usable" and "controller_yaml": the designed
    controller config `design -o` writes (None when not usable).

Raises:
    ValueError: bad problem.
    RuntimeError: no usable feasible design (unless allow_infeasible), with the message the
        command prints.
    SolverModuleError: the optimiser module (libadaptune_solvers.so) could not be loaded; set
        ADAPTUNE_SOLVERS_MODULE to its path.)doc");
}
