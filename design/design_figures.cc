#include "design/design_figures.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "data/sim_figures.h"
#include "design/observer.h"

namespace adaptune {
namespace {

using plot::Figure;
using plot::Marker;
using plot::Panel;
using plot::Series;

constexpr int kArcPoints = 48;

// The region's outline: the sector zeta >= zeta_min (half-angle acos(zeta_min) about the negative
// real axis) cut by the circle |lambda| = radius.
Series RegionSeries(const PoleRegion& region, double extent) {
  const double radius = region.max_abs_rad_s > 0 ? region.max_abs_rad_s : extent;
  const double half_angle =
      region.min_damping >= 0 ? std::acos(std::min(1.0, region.min_damping)) : std::numbers::pi;
  Series s;
  s.style = Series::Style::kPolygon;
  s.color = 2;
  std::string label;
  if (region.max_abs_rad_s > 0) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "|λ| ≤ %.4g rad/s", region.max_abs_rad_s);
    label = buf;
  }
  if (region.min_damping >= 0) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "ζ ≥ %.3g", region.min_damping);
    label += (label.empty() ? "" : ", ") + std::string(buf);
  }
  s.label = "allowed: " + label;
  const bool full_disc = half_angle >= std::numbers::pi - 1e-12;
  if (!full_disc) {
    s.x.push_back(0.0);
    s.y.push_back(0.0);
  }
  for (int k = 0; k <= kArcPoints; ++k) {
    const double a = std::numbers::pi - half_angle + 2.0 * half_angle * k / kArcPoints;
    s.x.push_back(radius * std::cos(a));
    s.y.push_back(radius * std::sin(a));
  }
  return s;
}

struct KindStyle {
  StateKind kind;
  Marker marker;
  int colour;
};
constexpr KindStyle kKinds[] = {{StateKind::kControl, Marker::kCircle, 0},
                                {StateKind::kAdaptation, Marker::kTriangle, 1},
                                {StateKind::kUnmodelled, Marker::kSquare, 3}};

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

Panel PolePanel(const std::vector<PoleAnalysis>& analyses, const PoleRegion& region,
                const std::string& title, const std::string& over) {
  Panel p;
  p.title = title;
  p.x_label = "Re λ [rad/s]";
  p.y_label = "Im λ [rad/s]";
  p.equal_axes = true;
  double extent = 0.0;
  for (const auto& a : analyses)
    for (const auto& pole : a.poles)
      if (!pole.structural_zero) extent = std::max(extent, std::hypot(pole.re, pole.im));
  if (region.Any()) p.series.push_back(RegionSeries(region, std::max(1.0, 1.1 * extent)));
  for (const auto& ks : kKinds) {
    Series s;
    s.style = Series::Style::kPoints;
    s.marker = ks.marker;
    s.color = ks.colour;
    s.label = std::string(StateKindName(ks.kind)) + over;
    for (const auto& a : analyses)
      for (const auto& pole : a.poles)
        if (pole.kind == ks.kind && !pole.structural_zero) {
          s.x.push_back(pole.re);
          s.y.push_back(pole.im);
        }
    if (!s.x.empty()) p.series.push_back(std::move(s));
  }
  Series zeros;
  zeros.style = Series::Style::kPoints;
  zeros.marker = Marker::kCross;
  zeros.color = 7;
  zeros.label = "structural zero";
  for (const auto& a : analyses)
    for (const auto& pole : a.poles)
      if (pole.structural_zero) {
        zeros.x.push_back(pole.re);
        zeros.y.push_back(pole.im);
      }
  if (!zeros.x.empty()) p.series.push_back(std::move(zeros));
  return p;
}

// The optimiser's history: every evaluation's objective and the best feasible one so far.
Figure HistoryFigure(const OptimizerSummary& o) {
  Figure f;
  f.name = "design_history";
  f.title = "Objective history";
  f.description =
      "The objective of every evaluation (points) and the best feasible objective so far (line).";
  Panel p;
  p.title = "objective per evaluation";
  p.x_label = "evaluation [-]";
  p.y_label = "objective [-]";
  Series all, best;
  all.style = Series::Style::kPoints;
  all.marker = Marker::kCross;
  all.label = "evaluation";
  all.color = 0;
  best.label = "best feasible";
  best.color = 3;
  bool positive = true;
  for (const auto& h : o.history) {
    if (std::isfinite(h.objective)) {
      all.x.push_back(h.evaluation);
      all.y.push_back(h.objective);
      positive = positive && h.objective > 0;
    }
    if (std::isfinite(h.best_feasible)) {
      best.x.push_back(h.evaluation);
      best.y.push_back(h.best_feasible);
      positive = positive && h.best_feasible > 0;
    }
  }
  // Logarithmic when the values span more than a decade (PLplot labels decades only).
  double lo = HUGE_VAL, hi = 0.0;
  for (const auto* v : {&all.y, &best.y})
    for (double y : *v) {
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
  p.log_y = positive && !all.y.empty() && hi > 20.0 * lo;
  p.series = {all, best};
  f.panels.push_back(std::move(p));
  return f;
}

Figure ScenarioFigure(const DesignProblem& problem, const DesignRunSummary& s) {
  Figure f;
  f.name = "design_scenarios";
  f.title = "Baseline and optimum per scenario";
  f.description =
      "Each scenario's objective contribution at the baseline (the problem's x0) and at the "
      "optimum; a diverged scenario scores objective.diverged_value.";
  Panel p;
  p.title = "objective contribution per scenario";
  p.y_label = "scenario value [-]";
  Series base, opt;
  base.style = opt.style = Series::Style::kBars;
  base.bar_width = opt.bar_width = 0.38;
  base.label = "baseline";
  opt.label = "optimum";
  base.color = 7;
  opt.color = 0;
  for (std::size_t k = 0; k < problem.scenarios.size(); ++k) {
    p.x_categories.push_back(problem.scenarios[k].name);
    const double x = static_cast<double>(k);
    if (k < s.baseline.scenarios.size()) {
      base.x.push_back(x - 0.2);
      base.y.push_back(s.baseline.scenarios[k].value);
    }
    if (k < s.optimum.scenarios.size()) {
      opt.x.push_back(x + 0.2);
      opt.y.push_back(s.optimum.scenarios[k].value);
    }
  }
  p.series = {base, opt};
  f.panels.push_back(std::move(p));
  return f;
}

// The optimum's scenarios simulated again with logs; the baseline's too, dashed.
std::vector<Figure> ErrorFigures(const DesignProblem& problem, const DesignRunSummary& s) {
  std::vector<SimulationSummary> sims;
  std::vector<std::string> labels;
  for (const auto& sc : problem.scenarios) {
    SimulationConfig c = BuildConfig(problem, s.optimum_values, &sc);
    if (c.observer.type != ObserverConfig::Type::kNone) {
      const LoopObserverDesign d = DesignLoopObserver(c.observer, c.options.sample_period_s);
      if (!d.usable) continue;  // the scenario failed in the design too
      c.options.observer = d.spec;
    }
    sims.push_back(Simulate(c.Problem(), c.options));
    labels.push_back(sc.name);
  }
  std::vector<plot::LabelledLog> logs;
  for (std::size_t k = 0; k < sims.size(); ++k) logs.push_back({labels[k], &sims[k].log});
  std::vector<Figure> figs = plot::SimulationFigures(logs, "design_optimum");
  std::vector<Figure> out;
  for (auto& f : figs)
    if (f.name == "design_optimum_errors") {
      f.title = "Tracking errors of the optimum";
      f.description = "The designed controller's tracking errors over time in every scenario.";
      out.push_back(std::move(f));
    }
  return out;
}

}  // namespace

plot::Figure PoleMapFigure(const std::vector<PoleAnalysis>& analyses, const PoleRegion& region,
                           const std::string& name, const std::string& title) {
  Figure f;
  f.name = name;
  f.title = title;
  std::string over;
  if (analyses.size() > 1)
    over = " (t = " + Num(analyses.front().t_s) + "-" + Num(analyses.back().t_s) + " s)";
  f.description =
      analyses.size() > 1
          ? "Closed-loop poles at " + std::to_string(analyses.size()) + " frozen times from " +
                Num(analyses.front().t_s) + " to " + Num(analyses.back().t_s) +
                " s; the markers trace the loci. Markers by pole kind."
          : "Closed-loop poles at t = " + Num(analyses.empty() ? 0.0 : analyses.front().t_s) +
                " s, markers by pole kind.";
  if (region.Any()) f.description += " Shaded: the allowed region.";
  f.panels.push_back(PolePanel(analyses, region, title, over));
  return f;
}

namespace {

// One z-plane panel: the unit circle's arc over the angles [-a, a] and the eigenvalues within
// `radius` of z = 1 (every one for radius = inf), markers by kind.
Panel ZPlanePanel(const std::vector<SampledMapAnalysis>& analyses, double a, double radius,
                  const std::string& title) {
  Panel p;
  p.title = title;
  p.x_label = "Re z [-]";
  p.y_label = "Im z [-]";
  p.equal_axes = true;
  Series circle;
  circle.label = "|z| = 1";
  circle.dashed = true;
  circle.color = 7;
  for (int k = 0; k <= kArcPoints; ++k) {
    const double angle = -a + 2.0 * a * k / kArcPoints;
    circle.x.push_back(std::cos(angle));
    circle.y.push_back(std::sin(angle));
  }
  p.series.push_back(std::move(circle));
  for (const auto& ks : kKinds) {
    Series s;
    s.style = Series::Style::kPoints;
    s.marker = ks.marker;
    s.color = ks.colour;
    s.label = MapKindName(ks.kind);
    for (const auto& m : analyses)
      for (const auto& z : m.poles)
        if (z.kind == ks.kind && std::hypot(z.z_re - 1.0, z.z_im) <= radius) {
          s.x.push_back(z.z_re);
          s.y.push_back(z.z_im);
        }
    if (!s.x.empty()) p.series.push_back(std::move(s));
  }
  return p;
}

}  // namespace

Figure SampledMapFigure(const std::vector<SampledMapAnalysis>& analyses, const std::string& name,
                        const std::string& title) {
  Figure f;
  f.name = name;
  f.title = title;
  const std::string when = analyses.size() > 1
                               ? std::to_string(analyses.size()) +
                                     " instants from t = " + Num(analyses.front().t_s) + " to " +
                                     Num(analyses.back().t_s) + " s"
                               : "t = " + Num(analyses.empty() ? 0.0 : analyses.front().t_s) + " s";
  f.description =
      "Eigenvalues z of the sampled loop's one-cycle map (a frozen-time local map, "
      "not a stability proof) at " +
      when + ", markers by kind; right: zoomed on z = 1.";
  // The zoom: every eigenvalue within 0.2 of z = 1, framed with a margin.
  double reach = 0.0;
  for (const auto& m : analyses)
    for (const auto& z : m.poles) {
      const double d = std::hypot(z.z_re - 1.0, z.z_im);
      if (d <= 0.2) reach = std::max(reach, d);
    }
  reach = std::max(1.5 * reach, 1e-4);
  f.columns = 2;
  f.panels.push_back(ZPlanePanel(analyses, std::numbers::pi, HUGE_VAL, "z-plane"));
  f.panels.push_back(ZPlanePanel(analyses, 2.0 * std::asin(std::min(1.0, reach / 2.0)), reach,
                                 "near z = 1 (|z - 1| <= " + Num(reach) + ")"));
  return f;
}

std::vector<plot::Figure> GammaSweepFigures(const GammaSweepSummary& sweep,
                                            double max_adaptation_fraction) {
  std::vector<PoleAnalysis> analyses;
  for (const auto& st : sweep.steps) analyses.push_back(st.analysis);
  Figure loci = PoleMapFigure(analyses, {}, "poles_gamma_loci",
                              "Pole loci over the Γ⁻¹[" + std::to_string(sweep.entry) + "] sweep");
  loci.description = "Closed-loop poles (adaptive) at every step of the sweep of gamma_inv[" +
                     std::to_string(sweep.entry) + "], markers by pole kind.";
  Figure f;
  f.name = "poles_gamma_sweep";
  f.title = "Adaptation pole over the Γ⁻¹ sweep";
  f.description =
      "The adaptation pole's |λ| against gamma_inv and the limit max_adaptation_fraction x the "
      "control bandwidth; the sweep stops at the first rejected step.";
  Panel p;
  p.title = f.title;
  p.x_label = "gamma_inv[" + std::to_string(sweep.entry) + "] [unit of the entry]";
  p.y_label = "|λ| [rad/s]";
  p.log_x = true;
  p.log_y = true;
  Series pole, limit;
  pole.style = Series::Style::kPoints;
  pole.marker = Marker::kTriangle;
  pole.label = "adaptation pole";
  pole.color = 1;
  limit.label = "limit";
  limit.dashed = true;
  limit.color = 3;
  for (const auto& st : sweep.steps) {
    pole.x.push_back(st.value);
    pole.y.push_back(std::abs(st.adaptation_pole_rad_s));
    limit.x.push_back(st.value);
    limit.y.push_back(max_adaptation_fraction * sweep.control_bandwidth_rad_s);
  }
  p.series = {pole, limit};
  f.panels.push_back(std::move(p));
  return {loci, f};
}

std::vector<plot::Figure> DesignFigures(const DesignProblem& problem,
                                        const DesignRunSummary& summary) {
  std::vector<Figure> figures = {HistoryFigure(summary.optimizer),
                                 ScenarioFigure(problem, summary)};
  for (auto& f : ErrorFigures(problem, summary)) figures.push_back(std::move(f));
  const auto& cons = problem.constraints.poles;
  if (!summary.optimum.poles.empty()) {
    Figure f;
    f.name = "design_poles";
    f.title = "Poles of the optimum";
    f.description =
        "The optimum's closed-loop poles at each pole constraint's frozen times, "
        "markers by pole kind; shaded: the constraint's allowed region.";
    f.columns = summary.optimum.poles.size() > 1 ? 2 : 1;
    for (const auto& pc : summary.optimum.poles) {
      if (!pc.ok) continue;
      PoleRegion region;
      if (pc.constraint >= 0 && static_cast<std::size_t>(pc.constraint) < cons.size()) {
        region.max_abs_rad_s = cons[static_cast<std::size_t>(pc.constraint)].max_abs_rad_s;
        region.min_damping = cons[static_cast<std::size_t>(pc.constraint)].min_damping;
      }
      f.panels.push_back(PolePanel(
          {pc.analysis}, region,
          "poles[" + std::to_string(pc.constraint) + "] at t = " + Num(pc.t_s) + " s", ""));
    }
    if (!f.panels.empty()) figures.push_back(std::move(f));
  }
  return figures;
}

}  // namespace adaptune
