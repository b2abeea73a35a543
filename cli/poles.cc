#include "cli/poles.h"

#include <cmath>
#include <functional>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "cli/app.h"
#include "cli/checks.h"
#include "cli/core/poles_report.h"
#include "data/sim_config.h"
#include "design/design_figures.h"
#include "design/gamma_sweep.h"
#include "design/linearise.h"
#include "design/poles.h"
#include "design/sampled_map.h"

namespace adaptune::cli {
namespace {

std::string Num(double v, int prec = 4) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}

std::string PoleText(const Pole& p) {
  if (p.im == 0.0) return Num(p.re);
  return Num(p.re) + (p.im < 0 ? " - " : " + ") + Num(std::abs(p.im)) + "j";
}

std::string TimeConstant(const Pole& p) {
  return std::isfinite(p.time_constant_s) ? Num(p.time_constant_s) : std::string("inf");
}

// Which pole sets the sampling advice, and the faster poles it does not cover.
void PrintAdviceSource(const PoleAnalysis& a, bool markdown, std::ostream& out) {
  const std::string indent = markdown ? "" : "  ";
  if (a.response_pole >= 0) {
    const Pole& p = a.poles[static_cast<std::size_t>(a.response_pole)];
    out << (markdown ? "\n" : "") << indent << "advice set by the control pole " << PoleText(p)
        << " rad/s (" << p.dominant_coordinate << ")\n";
  }
  for (int i : a.uncovered_poles) {
    const Pole& p = a.poles[static_cast<std::size_t>(i)];
    out << (markdown ? "\n" : "") << indent << "not covered: the " << StateKindName(p.kind)
        << (p.im != 0.0 ? " pole pair " : " pole ") << Num(p.re)
        << (p.im != 0.0 ? " +/- " + Num(std::abs(p.im)) + "j" : std::string()) << " rad/s ("
        << Num(p.natural_frequency_hz, 3) << " Hz, " << p.dominant_coordinate
        << ") is faster; sampling it needs >= "
        << Num(a.with_observer_factor * p.natural_frequency_hz, 1)
        << " Hz with an observer, >= " << Num(a.without_observer_factor * p.natural_frequency_hz, 1)
        << " Hz without\n";
  }
}

void PrintTable(const SimulationConfig& c, const PoleAnalysis& a, bool markdown,
                std::ostream& out) {
  if (markdown) {
    out << "| pole [rad/s] | f [Hz] | zeta | time constant [s] | kind |\n|---|---|---|---|---|\n";
    for (const auto& p : a.poles)
      out << "| " << PoleText(p) << " | " << Num(p.natural_frequency_hz) << " | "
          << Num(p.damping_ratio, 3) << " | " << TimeConstant(p) << " | " << StateKindName(p.kind)
          << (p.structural_zero ? " (structural zero)" : "") << " |\n";
  } else {
    out << c.source << ": " << a.BriefReport() << "\n";
    out << "  " << std::left << std::setw(26) << "pole [rad/s]" << std::right << std::setw(10)
        << "f [Hz]" << std::setw(9) << "zeta" << std::setw(12) << "tau [s]"
        << "  kind\n";
    for (const auto& p : a.poles)
      out << "  " << std::left << std::setw(26) << PoleText(p) << std::right << std::setw(10)
          << Num(p.natural_frequency_hz) << std::setw(9) << Num(p.damping_ratio, 3) << std::setw(12)
          << TimeConstant(p) << "  " << StateKindName(p.kind) << " (" << p.dominant_coordinate
          << ")" << (p.structural_zero ? ", structural zero" : "")
          << (p.note.rfind("merged", 0) == 0 ? ", " + p.note : std::string()) << "\n";
  }
  out << (markdown ? "\n" : "  ") << "max response frequency (control poles) "
      << Num(a.max_response_frequency_hz, 3) << " Hz; largest pole "
      << Num(a.max_pole_frequency_hz, 3)
      << " Hz; sampling >= " << Num(a.recommended_sampling_hz_with_observer, 1)
      << " Hz with a one-step-ahead observer, >= "
      << Num(a.recommended_sampling_hz_without_observer, 1) << " Hz without\n";
  PrintAdviceSource(a, markdown, out);
}

std::string ComplexText(double re, double im) {
  if (!std::isfinite(re)) return "-";
  if (im == 0.0) return Num(re);
  return Num(re) + (im < 0 ? " - " : " + ") + Num(std::abs(im)) + "j";
}

void PrintSampledTable(const SimulationConfig& c, const SampledPoleAnalysis& a, bool markdown,
                       std::ostream& out) {
  if (markdown) {
    out << "| z | \\|z\\| | ln(z)/T [rad/s] | f [Hz] | zeta | kind |\n|---|---|---|---|---|---|\n";
    for (const auto& p : a.poles)
      out << "| " << ComplexText(p.z_re, p.z_im) << " | " << Num(p.z_abs, 6) << " | "
          << ComplexText(p.s_re, p.s_im) << " | " << Num(p.natural_frequency_hz) << " | "
          << Num(p.damping_ratio, 3) << " | " << StateKindName(p.kind)
          << (p.structural_zero ? " (structural zero)" : "") << " |\n";
    out << "\n";
  } else {
    out << c.source << ": " << a.BriefReport() << "\n";
    out << "  " << std::left << std::setw(24) << "z" << std::right << std::setw(10) << "|z|"
        << "  " << std::left << std::setw(26) << "ln(z)/T [rad/s]" << std::right << std::setw(9)
        << "f [Hz]" << std::setw(8) << "zeta"
        << "  kind\n";
    for (const auto& p : a.poles)
      out << "  " << std::left << std::setw(24) << ComplexText(p.z_re, p.z_im) << std::right
          << std::setw(10) << Num(p.z_abs, 6) << "  " << std::left << std::setw(26)
          << ComplexText(p.s_re, p.s_im) << std::right << std::setw(9)
          << Num(p.natural_frequency_hz) << std::setw(8) << Num(p.damping_ratio, 3) << "  "
          << StateKindName(p.kind) << " (" << p.dominant_coordinate << ")"
          << (p.structural_zero ? ", structural zero" : "") << "\n";
  }
}

std::vector<double> SweepTimes(const std::string& spec) {
  std::vector<std::string> parts;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ':')) parts.push_back(item);
  // Each point is one frozen-time analysis: the count is bounded like other work.
  constexpr int kMaxSweepPoints = 100000;
  const std::string rule = "--sweep-time = '" + spec +
                           "'; expected T0:T1:N with 2 <= N <= " + std::to_string(kMaxSweepPoints);
  if (parts.size() != 3) throw std::invalid_argument(rule);
  double t0, t1;
  int n;
  try {
    std::size_t k0, k1, k2;
    t0 = std::stod(parts[0], &k0);
    t1 = std::stod(parts[1], &k1);
    n = std::stoi(parts[2], &k2);
    if (k0 != parts[0].size() || k1 != parts[1].size() || k2 != parts[2].size())
      throw std::invalid_argument(rule);
  } catch (const std::logic_error&) {
    throw std::invalid_argument(rule);
  }
  if (n < 2 || n > kMaxSweepPoints || !std::isfinite(t0) || !std::isfinite(t1))
    throw std::invalid_argument(rule);
  std::vector<double> t;
  for (int k = 0; k < n; ++k) t.push_back(t0 + (t1 - t0) * k / (n - 1));
  return t;
}

void PrintSweep(const SimulationConfig& c, const GammaSweepSummary& s, bool markdown,
                std::ostream& out) {
  auto sci = [](double v) {
    std::ostringstream os;
    os << std::setprecision(3) << v;
    return os.str();
  };
  if (markdown) {
    out << "| gamma_inv[" << s.entry
        << "] | adaptation pole [rad/s] | max control shift [%] | accepted |\n"
        << "|---|---|---|---|\n";
    for (const auto& st : s.steps)
      out << "| " << sci(st.value) << " | " << Num(-st.adaptation_pole_rad_s) << " | "
          << Num(100 * st.control_shift_fraction, 2) << " | " << (st.accepted ? "yes" : "no")
          << " |\n";
    out << "\n";
  } else {
    out << c.source << ": gamma sweep of gamma_inv[" << s.entry << "] at t = " << s.t_s
        << " s; control bandwidth (adaptation off) " << Num(s.control_bandwidth_rad_s)
        << " rad/s\n";
    out << "  " << std::left << std::setw(12) << "value" << std::right << std::setw(18)
        << "adapt. pole" << std::setw(12) << "x bandw." << std::setw(12) << "shift [%]"
        << "  accepted\n";
    for (const auto& st : s.steps)
      out << "  " << std::left << std::setw(12) << sci(st.value) << std::right << std::setw(18)
          << (st.adaptation_pole_merged ? "(merged) " : "") + Num(-st.adaptation_pole_rad_s)
          << std::setw(12) << Num(st.adaptation_fraction, 3) << std::setw(12)
          << Num(100 * st.control_shift_fraction, 2) << "  "
          << (st.accepted ? "yes" : "no (" + st.reason + ")") << "\n";
  }
  out << (markdown ? "" : "  ") << "chosen gamma_inv[" << s.entry << "] = " << sci(s.chosen_value)
      << " (" << GammaSweepStatusName(s.status) << ": " << s.message << ")\n";
}

void PrintTables(const SimulationConfig& c, const std::vector<PoleReport>& results, bool markdown,
                 std::ostream& out) {
  for (std::size_t k = 0; k < results.size(); ++k) {
    const auto& r = results[k].continuous;
    if (results.size() > 1) out << (markdown ? "### t = " : "t = ") << r.t_s << " s\n";
    PrintTable(c, r, markdown, out);
    if (results[k].sampled) PrintSampledTable(c, *results[k].sampled, markdown, out);
  }
}

// The kind, or the shares of a mode no kind holds two thirds of.
std::string MapKind(const SampledMapPole& p) {
  if (p.Clear()) return MapKindName(p.kind);
  std::string out = "mixed:";
  for (StateKind k : {StateKind::kControl, StateKind::kAdaptation, StateKind::kUnmodelled}) {
    const double share = p.kind_shares[static_cast<int>(k)];
    if (share >= 0.05) out += std::string(" ") + MapKindName(k) + " " + Num(share, 2);
  }
  return out;
}

void PrintMapTable(const SimulationConfig& c, const SampledMapAnalysis& a, bool markdown,
                   std::ostream& out) {
  const std::string indent = markdown ? "" : "  ";
  const std::string gap = markdown ? "\n" : "";
  if (markdown) {
    out << "| z | \\|z\\| | angle [rad] | ln(z)/T_s [rad/s] | f [Hz] | zeta | kind |\n"
        << "|---|---|---|---|---|---|---|\n";
    for (const auto& p : a.poles)
      out << "| " << ComplexText(p.z_re, p.z_im) << " | " << Num(p.z_abs, 6) << " | "
          << Num(p.z_angle_rad) << " | " << ComplexText(p.s_re, p.s_im) << " | "
          << Num(p.natural_frequency_hz) << " | " << Num(p.damping_ratio, 3) << " | " << MapKind(p)
          << " (" << p.dominant_coordinate << ") |\n";
  } else {
    out << c.source << ": " << a.BriefReport() << "\n";
    out << "  " << std::left << std::setw(24) << "z" << std::right << std::setw(10) << "|z|"
        << std::setw(9) << "angle"
        << "  " << std::left << std::setw(26) << "ln(z)/T_s [rad/s]" << std::right << std::setw(9)
        << "f [Hz]" << std::setw(8) << "zeta"
        << "  kind\n";
    for (const auto& p : a.poles)
      out << "  " << std::left << std::setw(24) << ComplexText(p.z_re, p.z_im) << std::right
          << std::setw(10) << Num(p.z_abs, 6) << std::setw(9) << Num(p.z_angle_rad) << "  "
          << std::left << std::setw(26) << ComplexText(p.s_re, p.s_im) << std::right << std::setw(9)
          << Num(p.natural_frequency_hz) << std::setw(8) << Num(p.damping_ratio, 3) << "  "
          << MapKind(p) << " (" << p.dominant_coordinate << ")\n";
  }
  for (MapStateRole role :
       {MapStateRole::kHeld, MapStateRole::kNotFedBack, MapStateRole::kNotDifferentiable}) {
    std::string list;
    for (const auto& s : a.states)
      if (s.role == role)
        list += (list.empty() ? "" : ", ") + s.name +
                (role == MapStateRole::kNotFedBack ? " (z = " + Num(s.diagonal) + ")" : "");
    if (list.empty()) continue;
    out << gap << indent
        << (role == MapStateRole::kHeld ? "left out, held over this cycle (z = 1): "
            : role == MapStateRole::kNotFedBack
                ? "left out, not fed back: "
                : "left out, not differentiable here (held at its value): ")
        << list << "\n";
  }
  const ContractionFactor& cf = a.contraction;
  out << gap << indent << "fixed-point iteration, dr(k+1)/dr(k) at this instant: ";
  if (!cf.available) {
    out << "none (" << cf.reason << ")\n";
  } else {
    for (std::size_t i = 0; i < cf.inputs.size(); ++i)
      out << (i ? ", " : "") << "G'(" << cf.inputs[i]
          << ") = " << Num(cf.G(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
    out << "; spectral radius " << Num(cf.spectral_radius)
        << (cf.spectral_radius < 1 ? " (contracting)" : " (NOT contracting)");
    if (!cf.logged.empty()) {
      out << "; logged";
      for (std::size_t i = 0; i < cf.logged.size(); ++i)
        out << (i ? ", " : " ") << cf.logged_names[i] << " = " << Num(cf.logged[i]);
    }
    out << "\n";
  }
  out << gap << indent << SampledMapCaveat() << "\n";
}

void PrintMapTables(const SimulationConfig& c, const std::vector<SampledMapAnalysis>& results,
                    bool markdown, std::ostream& out) {
  for (const auto& r : results) {
    if (results.size() > 1) out << (markdown ? "### t = " : "t = ") << r.t_requested_s << " s\n";
    PrintMapTable(c, r, markdown, out);
  }
}

// Options that select a continuous-time analysis have no meaning for a discrete-time law.
void RequireMapOptions(const SimulationConfig& c, const PolesOptions& o) {
  std::string bad;
  if (o.mode != "adaptive") bad = "--mode";
  if (o.without_coulomb) bad = "--without-coulomb";
  if (o.no_actuator_states) bad = "--no-actuator-states";
  if (o.design_model) bad = "--design-model";
  if (o.pd_friction_compensation >= 0) bad = "--pd-friction-compensation";
  if (o.sweep_gamma >= 0) bad = "--sweep-gamma";
  if (o.sampled || o.sample_period_s > 0) bad = o.sampled ? "--sampled" : "--sample-period";
  if (!bad.empty()) RefuseContinuousOption(c, bad);
}

int WriteFigures(const PolesOptions& o, const std::function<std::vector<plot::Figure>()>& build,
                 const std::string& text, std::ostream& err) {
  try {
    WriteFigureOutputs(o.figures, build, {"adaptune poles " + o.config, text, {}, {}});
  } catch (const std::exception& e) {
    err << "adaptune poles: cannot write the figures: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

// `poles` of a discrete-time law: the sampled-loop map at each time.
int RunSampledMap(const SimulationConfig& c, const PolesOptions& o, std::ostream& out,
                  std::ostream& err) {
  RequireMapOptions(c, o);
  std::vector<double> times = {std::isnan(o.at_s) ? 0.0 : o.at_s};
  if (!o.sweep.empty()) times = SweepTimes(o.sweep);
  std::vector<SampledMapAnalysis> results;
  for (double t : times) {
    SampledMapOptions mo;
    mo.t_s = t;
    results.push_back(AnalyseSampledMap(c, mo));
  }
  if (!o.json) {
    PrintMapTables(c, results, o.markdown, out);
  } else if (o.sweep.empty()) {
    nlohmann::json j = SampledMapAnalysisJson(results[0]);
    j["config"] = c.source;
    out << j.dump(2) << "\n";
  } else {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& r : results) j.push_back(SampledMapAnalysisJson(r));
    out << j.dump(2) << "\n";
  }
  if (!o.figures.Any()) return kExitOk;
  std::ostringstream text;
  PrintMapTables(c, results, false, text);
  return WriteFigures(
      o,
      [&] {
        return std::vector<plot::Figure>{
            SampledMapFigure(results, "poles_z_plane",
                             results.size() > 1 ? "Sampled-loop map eigenvalues over the time sweep"
                                                : "Sampled-loop map eigenvalues")};
      },
      text.str(), err);
}

}  // namespace

void SetupPoles(CLI::App& app, PolesOptions& o) {
  app.add_option("config", o.config,
                 "simulation config (YAML) holding plant, controller, trajectory")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--at", o.at_s,
                 "frozen time t [s] on the trajectory (required unless --sweep-time)")
      ->check(FiniteNumber(0.0));
  app.add_option("--mode", o.mode, "pd, adaptation-off or adaptive (default)")
      ->check(CLI::IsMember({"pd", "adaptation-off", "adaptive"}));
  app.add_flag("--without-coulomb", o.without_coulomb,
               "plant Jacobian without friction (controller keeps its friction columns)");
  app.add_flag("--no-actuator-states", o.no_actuator_states,
               "plant without actuator lags (the controller's own model)");
  app.add_flag("--design-model", o.design_model,
               "plant = the controller's decoupled design model I q'' = tau at q_d(t)");
  app.add_option("--pd-friction-compensation", o.pd_friction_compensation,
                 "pd mode: fraction [-] of a*'s friction entries as frozen estimates (default: "
                 "the config's PD compensation; 0 for a slotine_li config)")
      ->check(FiniteNumber(0.0));
  app.add_option("--set", o.overrides,
                 "override a config field, KEY=VALUE in the field's unit (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--sweep-time", o.sweep,
                 "pole map over t: T0:T1:N, times T0, T1 [s], N points (ignores --at)");
  app.add_option("--sweep-gamma", o.sweep_gamma,
                 "App. F procedure: raise gamma_inv[ENTRY] (0-based index) by --gamma-factor "
                 "from --gamma-start until the adaptation pole or the control-pole shift is too "
                 "large")
      ->check(FiniteNumber(0.0, 1000.0));
  app.add_option("--gamma-start", o.gamma_start,
                 "--sweep-gamma: first value, in the unit of gamma_inv[ENTRY] (default 1e-6)")
      ->check(FiniteNumber(0.0, HUGE_VAL, /*lo_open=*/true));
  app.add_option("--gamma-factor", o.gamma_factor,
                 "--sweep-gamma: factor [-] per step (default 10)")
      ->check(FiniteNumber(1.0, HUGE_VAL, /*lo_open=*/true));
  app.add_option("--gamma-steps", o.gamma_steps,
                 "--sweep-gamma: maximum number of steps (default 12)")
      ->check(FiniteNumber(1.0, 1000.0));
  app.add_option("--max-adaptation-fraction", o.max_adaptation_fraction,
                 "--sweep-gamma: largest adaptation pole / control bandwidth [-] (default 0.5)")
      ->check(FiniteNumber(0.0, HUGE_VAL, /*lo_open=*/true));
  app.add_option("--max-control-shift", o.max_control_shift,
                 "--sweep-gamma: largest relative control-pole shift [-] (default 0.1)")
      ->check(FiniteNumber(0.0, HUGE_VAL, /*lo_open=*/true));
  app.add_flag("--sampled", o.sampled,
               "also the sampled loop's poles z (ZOH plant, discrete law and adaptation) at the "
               "config's sampling period");
  app.add_option("--sample-period", o.sample_period_s,
                 "--sampled: sample period T [s] instead of the config's (implies --sampled)")
      ->check(FiniteNumber(0.0, HUGE_VAL, /*lo_open=*/true));
  app.add_flag("--json", o.json, "print JSON (keys in docs/poles.md)");
  app.add_flag("--markdown", o.markdown, "print the table as Markdown");
  AddFigureOptions(app, o.figures);
  app.add_option("--omega-max", o.plot_omega_max_rad_s,
                 "--plot/--html: shade |lambda| <= OMEGA [rad/s] on the pole map")
      ->check(FiniteNumber(0.0, HUGE_VAL, /*lo_open=*/true));
  app.add_option("--zeta-min", o.plot_zeta_min,
                 "--plot/--html: shade zeta >= ZETA [-] on the pole map")
      ->check(FiniteNumber(0.0, 1.0));
  app.footer(
      "Example (thesis App. F, x axis):\n"
      "  adaptune poles data/examples/poles_app_f_x.yaml --at 0.01 --mode adaptive\n"
      "  adaptune poles data/examples/poles_app_f_x.yaml --at 0.01 --sweep-gamma 0\n"
      "  adaptune poles data/examples/agv_rfpt_adaptive.yaml --at 10   # RFPT: sampled-loop map\n"
      "Exit codes: 0 ok, 1 the run diverged before --at (discrete-time laws), 2 bad input.");
}

int RunPoles(const PolesOptions& o, std::ostream& out, std::ostream& err) {
  if (std::isnan(o.at_s) && o.sweep.empty())
    throw std::invalid_argument("--at T (the frozen time [s]) is required unless --sweep-time");
  CheckFigureOutputs(o.figures);
  const SimulationConfig c = LoadSimulationConfig(o.config, o.overrides);
  if (c.controller && c.controller->IsDiscreteTime()) return RunSampledMap(c, o, out, err);
  LinearisationOptions lo;
  lo.t_s = std::isnan(o.at_s) ? 0.0 : o.at_s;
  lo.mode = ParseMode(o.mode, "--mode");
  lo.plant_without_coulomb = o.without_coulomb;
  lo.include_actuator_states = !o.no_actuator_states;
  lo.design_model_plant = o.design_model;
  lo.pd_friction_compensation = o.pd_friction_compensation;
  if (o.sweep_gamma >= 0) {
    if (!o.sweep.empty())
      throw std::invalid_argument("--sweep-gamma and --sweep-time cannot be combined");
    if (lo.mode != LinearisationOptions::kAdaptive)
      throw std::invalid_argument("--sweep-gamma analyses adaptive mode; --mode = '" + o.mode +
                                  "' is not allowed with it");
    GammaSweepOptions go;
    go.entry = o.sweep_gamma;
    go.start = o.gamma_start;
    go.factor = o.gamma_factor;
    go.max_steps = o.gamma_steps;
    go.max_adaptation_fraction = o.max_adaptation_fraction;
    go.max_control_shift_fraction = o.max_control_shift;
    go.t_s = lo.t_s;
    std::string why;
    if (!go.IsValid(&why)) throw std::invalid_argument("--sweep-gamma: " + why);
    const GammaSweepSummary s = SweepGamma(c, go, lo);
    if (o.json) {
      nlohmann::json j = {{"gamma_sweep", GammaSweepJson(s)}, {"config", c.source}};
      out << j.dump(2) << "\n";
    } else {
      PrintSweep(c, s, o.markdown, out);
    }
    if (!o.figures.Any()) return kExitOk;
    std::ostringstream text;
    PrintSweep(c, s, false, text);
    return WriteFigures(
        o, [&] { return GammaSweepFigures(s, go.max_adaptation_fraction); }, text.str(), err);
  }
  std::vector<double> times = {lo.t_s};
  if (!o.sweep.empty()) times = SweepTimes(o.sweep);
  const bool sampled = o.sampled || o.sample_period_s > 0;
  const double period = o.sample_period_s > 0 ? o.sample_period_s : c.options.sample_period_s;
  std::vector<PoleReport> results;
  for (double t : times) {
    lo.t_s = t;
    results.push_back(
        AnalysePolesAt(c, lo, sampled ? std::optional<double>(period) : std::nullopt));
  }
  auto one_json = [&](std::size_t k) { return PoleReportJson(results[k]); };
  if (o.json) {
    if (o.sweep.empty()) {
      nlohmann::json j = one_json(0);
      j["config"] = c.source;
      out << j.dump(2) << "\n";
    } else {
      // Streamed element by element (the same text as dumping the whole array with indent 2)
      // so that a long sweep never holds one large JSON tree and string.
      out << "[\n";
      for (std::size_t k = 0; k < results.size(); ++k) {
        std::string item = one_json(k).dump(2);
        std::string indented = "  ";
        indented.reserve(item.size() + item.size() / 8);
        for (char ch : item) {
          indented += ch;
          if (ch == '\n') indented += "  ";
        }
        out << indented << (k + 1 < results.size() ? ",\n" : "\n");
      }
      out << "]\n";
    }
  } else {
    PrintTables(c, results, o.markdown, out);
  }
  if (!o.figures.Any()) return kExitOk;  // the text below is only the report's
  std::ostringstream text;
  PrintTables(c, results, false, text);
  std::vector<PoleAnalysis> continuous;
  for (const auto& r : results) continuous.push_back(r.continuous);
  return WriteFigures(
      o,
      [&] {
        return std::vector<plot::Figure>{PoleMapFigure(
            continuous, {o.plot_omega_max_rad_s, o.plot_zeta_min}, "poles_map",
            results.size() > 1 ? "Pole loci over the time sweep" : "Closed-loop poles")};
      },
      text.str(), err);
}

}  // namespace adaptune::cli
