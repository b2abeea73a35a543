#include "cli/simulate.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <optional>
#include <sstream>

#include "cli/app.h"
#include "cli/checks.h"
#include "cli/core/simulate_run.h"
#include "data/logged_run.h"
#include "data/sim_config.h"
#include "data/sim_figures.h"
#include "design/observer.h"

namespace adaptune::cli {
namespace {

std::string Num(double v, int prec = 4) {
  std::ostringstream os;
  os << std::setprecision(prec) << v;
  return os.str();
}

void PrintOne(const SimulationConfig& c, const SimulationSummary& s, const LoopObserverDesign* d,
              std::ostream& out) {
  const auto& o = c.options;
  out << c.source << "\n";
  if (!c.description.empty()) out << "  " << c.description << "\n";
  out << "  plant " << c.plant->Name() << ", controller " << c.controller_type << " on model "
      << c.controller->Name() << ", " << c.trajectory->Describe() << "\n";
  const std::string fixed_step = o.integrator == IntegratorKind::kRk4 ? "RK4" : "Euler";
  if (o.mode == ControlMode::kSampled)
    out << "  sampled at " << Num(1.0 / o.sample_period_s) << " Hz, "
        << (o.integrator != IntegratorKind::kDopri5 ? fixed_step + " x" + std::to_string(o.substeps)
                                                    : std::string("Dormand-Prince 5(4)"))
        << ", " << Num(o.duration_s) << " s\n";
  else
    out << "  continuous, "
        << (o.integrator != IntegratorKind::kDopri5 ? fixed_step + " step " + Num(o.step_s) + " s"
                                                    : std::string("Dormand-Prince 5(4)"))
        << ", " << Num(o.duration_s) << " s\n";
  if (d) {
    out << "  observer "
        << (c.observer.type == ObserverConfig::Type::kKalmanOneStep ? "kalman_one_step" : "gains")
        << ", estimate "
        << (d->spec.estimate == ObserverSpec::Estimate::kPredicted ? "predicted x(k|k-1)"
                                                                   : "filtered x(k|k)")
        << "\n";
    for (std::size_t i = 0; i < d->spec.axes.size(); ++i) {
      const auto& ax = d->spec.axes[i];
      out << "    " << c.plant->Coordinates()[ax.dof].name << " from "
          << c.plant->Inputs()[ax.input].name << ": K = [" << Num(ax.K(0), 6) << ", "
          << Num(ax.K(1), 6) << " 1/s], |z| =";
      for (const auto& z : d->poles[i]) out << " " << Num(std::abs(z));
      out << "\n";
    }
  }
  if (s.IsUsable())
    out << "  status: ok\n";
  else
    out << "  status: DIVERGED (" << s.message << ")\n";
  out << "  " << std::left << std::setw(10) << "output" << std::setw(7) << "unit" << std::right
      << std::setw(13) << "max|e|" << std::setw(13) << "mean|e|" << std::setw(13) << "rms e";
  const bool window = o.window_end_s > o.window_start_s;
  const bool between = !s.metrics.empty() && s.metrics[0].inter_sample.samples > 0;
  if (window) out << std::setw(22) << "max|e| in window";
  if (between) out << std::setw(22) << "max|e| incl. between";
  if (between && window) out << std::setw(22) << "(in window)";
  out << "\n";
  for (const auto& m : s.metrics) {
    out << "  " << std::left << std::setw(10) << m.name << std::setw(7) << m.unit << std::right
        << std::setw(13) << Num(m.whole.max_abs) << std::setw(13) << Num(m.whole.mean_abs)
        << std::setw(13) << Num(m.whole.rms);
    if (window) out << std::setw(22) << Num(m.window.max_abs);
    if (between) out << std::setw(22) << Num(m.inter_sample.max_abs);
    if (between && window) out << std::setw(22) << Num(m.inter_sample_window.max_abs);
    out << "\n";
  }
  if (between)
    out << "  (max|e|, mean|e|, rms e: at the " << s.metrics[0].whole.samples
        << " control instants; incl. between: also at the "
        << s.metrics[0].inter_sample.samples - s.metrics[0].whole.samples
        << " integration points between them)\n";
  if (d || !o.sensors.empty()) {
    out << "  fed-back error (vs true state): ";
    for (std::size_t i = 0; i < s.feedback_errors.size(); ++i) {
      const auto& f = s.feedback_errors[i];
      out << (i ? "; " : "") << f.name << " rms " << Num(f.position.rms) << " " << f.unit << ", "
          << Num(f.velocity.rms) << " " << f.velocity_unit;
    }
    out << "\n";
  }
  if (!s.final_estimates.empty() && s.final_estimates != c.controller->InitialContinuousState()) {
    out << "  final estimates:";
    const auto& info = c.controller->ContinuousStates();
    for (std::size_t i = 0; i < s.final_estimates.size(); ++i)
      out << " " << info[i].name << " = " << Num(s.final_estimates[i]) << " " << info[i].unit
          << (i + 1 < s.final_estimates.size() ? ";" : "");
    out << "\n";
  }
}

// Side-by-side max|e| of several runs (the thesis's PD-vs-adaptive tables).
void PrintComparison(const std::vector<SimulationConfig>& cs,
                     const std::vector<SimulationSummary>& ss, std::ostream& out) {
  // A second table over the metrics window when every config has the same window.
  bool windows = true;
  for (const auto& c : cs)
    windows = windows && c.options.window_end_s > c.options.window_start_s &&
              c.options.window_start_s == cs[0].options.window_start_s &&
              c.options.window_end_s == cs[0].options.window_end_s;
  for (const bool window : {false, true}) {
    if (window && !windows) break;
    if (window)
      out << "max|e| in the window " << Num(cs[0].options.window_start_s) << "-"
          << Num(cs[0].options.window_end_s) << " s:\n";
    else
      out << "comparison (max|e| over the run; 'unstable' = diverged):\n";
    out << "  " << std::left << std::setw(44) << "config";
    for (const auto& m : ss[0].metrics)
      out << std::right << std::setw(16) << (m.name + " [" + m.unit + "]");
    out << "\n";
    for (std::size_t k = 0; k < cs.size(); ++k) {
      std::string name = cs[k].source;
      if (name.size() > 43) name = "..." + name.substr(name.size() - 40);
      out << "  " << std::left << std::setw(44) << name << std::right;
      const bool same =
          ss[k].metrics.size() == ss[0].metrics.size() &&
          std::equal(ss[k].metrics.begin(), ss[k].metrics.end(), ss[0].metrics.begin(),
                     [](const auto& a, const auto& b) { return a.name == b.name; });
      for (const auto& m : ss[k].metrics) {
        const double e = window ? m.window.max_abs : m.whole.max_abs;
        const std::string v = ss[k].IsUsable() ? Num(e) : std::string("unstable");
        if (same)
          out << std::setw(16) << v;
        else
          out << "  " << m.name << "=" << v;
      }
      out << "\n";
    }
  }
}

}  // namespace

void SetupSimulate(CLI::App& app, SimulateOptions& o) {
  app.add_option("configs", o.configs, "simulation config(s) (YAML); several are compared")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--set", o.overrides,
                 "override a config field, KEY=VALUE with a dotted KEY and a YAML VALUE in the "
                 "field's unit (repeatable), e.g. --set controller.gains.beta=0.7")
      ->allow_extra_args(false);
  app.add_option("-o,--output", o.output, "write the run's log (.csv or .mat; one config only)");
  app.add_flag("--json", o.json, "print the results as JSON (keys in docs/cli.md)");
  AddWorkLimitOptions(app, o.limits);
  AddFigureOptions(app, o.figures);
  app.footer(
      "Example:\n"
      "  adaptune simulate data/examples/rt_robot_ch3_case2_adaptive_0pct.yaml \\\n"
      "      --set plant.actuators.M.omega_rad_s=10 -o run.csv\n"
      "Exit codes: 0 ok, 1 closed loop diverged (unstable) or observer design failed, 2 bad "
      "input.");
}

int RunSimulate(const SimulateOptions& o, std::ostream& out, std::ostream& err) {
  if (!o.output.empty() && o.configs.size() != 1) {
    err << "adaptune simulate: -o/--output takes one config, got " << o.configs.size() << "\n";
    return kExitBadInput;
  }
  if (!o.output.empty()) {
    // Checked before the (possibly long) run; WriteLoggedRun picks the format by extension.
    std::string ext = std::filesystem::path(o.output).extension().string();
    for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (ext != ".csv" && ext != ".mat") {
      err << "adaptune simulate: -o " << o.output << ": expected a .csv or .mat file name\n";
      return kExitBadInput;
    }
    CheckOutputPath("-o", o.output);
  }
  CheckFigureOutputs(o.figures);
  std::vector<SimulationConfig> configs;
  for (const auto& path : o.configs) configs.push_back(LoadSimulationConfig(path, o.overrides));
  for (const auto& c : configs) CheckSimulationWork(c.source, c.options, o.limits);
  // Observer gains (kalman_one_step: dlqe per axis) before any run.
  std::vector<std::optional<LoopObserverDesign>> observers(configs.size());
  for (std::size_t k = 0; k < configs.size(); ++k) {
    observers[k] = PrepareLoopObserver(configs[k]);
    if (observers[k] && !observers[k]->usable) {
      err << configs[k].source << ": observer: " << observers[k]->message << "\n";
      return kExitFailure;
    }
  }
  auto observer = [&](std::size_t k) { return observers[k] ? &*observers[k] : nullptr; };
  std::vector<SimulationSummary> results;
  for (const auto& c : configs) results.push_back(Simulate(c.Problem(), c.options));

  if (!o.output.empty()) {
    try {
      WriteLoggedRun(ToLoggedRun(results[0].log), o.output);
    } catch (const std::exception& e) {
      // Not a simulation failure (exit 1 means "diverged"): the output path is bad.
      err << "adaptune simulate: cannot write the log: " << e.what() << "\n";
      return kExitBadInput;
    }
  }

  bool all_ok = true;
  for (const auto& r : results) all_ok = all_ok && r.IsUsable();
  if (o.json) {
    nlohmann::json j;
    if (configs.size() == 1) {
      j = SimulationReportJson(configs[0], results[0], observer(0));
    } else {
      j["runs"] = nlohmann::json::array();
      for (std::size_t k = 0; k < configs.size(); ++k)
        j["runs"].push_back(SimulationReportJson(configs[k], results[k], observer(k)));
      j["status"] = all_ok ? "ok" : "diverged";
    }
    out << j.dump(2) << "\n";
  }
  std::ostringstream text;
  for (std::size_t k = 0; k < configs.size(); ++k) {
    PrintOne(configs[k], results[k], observer(k), text);
    text << "\n";
  }
  if (configs.size() > 1) PrintComparison(configs, results, text);
  if (!o.json) {
    out << text.str();
    if (!o.output.empty()) out << "log written to " << o.output << "\n";
  }
  try {
    WriteFigureOutputs(
        o.figures,
        [&] {
          std::vector<plot::LabelledLog> logs;
          for (std::size_t k = 0; k < configs.size(); ++k)
            logs.push_back(
                {std::filesystem::path(configs[k].source).stem().string(), &results[k].log});
          return plot::SimulationFigures(logs);
        },
        {"adaptune simulate",
         text.str(),
         {},
         o.output.empty() ? std::vector<std::string>{} : std::vector<std::string>{o.output}});
  } catch (const std::exception& e) {
    err << "adaptune simulate: cannot write the figures: " << e.what() << "\n";
    return kExitBadInput;
  }
  for (std::size_t k = 0; k < results.size(); ++k)
    if (!results[k].IsUsable()) err << configs[k].source << ": " << results[k].message << "\n";
  return all_ok ? kExitOk : kExitFailure;
}

}  // namespace adaptune::cli
