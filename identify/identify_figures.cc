#include "identify/identify_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "data/sim_figures.h"

namespace adaptune {
namespace {

using plot::Figure;
using plot::Panel;
using plot::Series;

constexpr std::size_t kMaxPoints = 2500;
constexpr int kMaxLag = 50;

struct LabelledTrace {
  const SignalTrace* trace;
  bool validation;
};

std::vector<LabelledTrace> Traces(const IdentificationResult& r) {
  std::vector<LabelledTrace> out;
  for (const auto& run : r.runs)
    for (const auto& t : run.traces) out.push_back({&t, run.validation});
  return out;
}

std::string Role(const IdentificationResult& r, bool validation) {
  if (!validation) return "estimation";
  return r.method == "oe" ? "validation" : "cross-test";
}

std::vector<double> Residual(const SignalTrace& t) {
  std::vector<double> e(t.measured.size());
  for (std::size_t k = 0; k < e.size(); ++k) e[k] = t.measured[k] - t.predicted[k];
  return e;
}

Series Line(const std::string& label, const std::vector<double>& x, const std::vector<double>& y,
            int colour) {
  Series s;
  s.label = label;
  s.x = plot::Thinned(x, kMaxPoints);
  s.y = plot::Thinned(y, kMaxPoints);
  s.color = colour;
  return s;
}

// One panel per trace, built by `fill`.
Figure TraceFigure(const IdentificationResult& r, const std::string& name, const std::string& title,
                   const std::string& description,
                   const std::function<void(const SignalTrace&, Panel*)>& fill) {
  Figure f;
  f.name = name;
  f.title = title;
  f.description = description;
  const auto traces = Traces(r);
  f.columns = traces.size() > 3 ? 2 : 1;
  for (const auto& lt : traces) {
    Panel p;
    p.title = lt.trace->signal + " (" + Role(r, lt.validation) + ")";
    fill(*lt.trace, &p);
    f.panels.push_back(std::move(p));
  }
  return f;
}

Figure ParameterFigure(const ParameterFit& fit) {
  Figure f;
  f.name = "identify_parameters";
  f.title = "Estimated parameters";
  f.description =
      "Each parameter's estimate as a bar with its error bar of ±1 standard deviation "
      "(σ as the fit reports it); fixed parameters have no error bar.";
  f.columns =
      static_cast<int>(std::min<std::size_t>(4, std::max<std::size_t>(1, fit.parameters.size())));
  const int rows = (static_cast<int>(fit.parameters.size()) + f.columns - 1) / f.columns;
  f.height_px = 380 * std::max(1, rows);
  for (const auto& p : fit.parameters) {
    Panel panel;
    char value[96];
    if (!p.fixed && std::isfinite(p.sigma))
      std::snprintf(value, sizeof(value), " = %.5g ± %.2g %s", p.value, p.sigma, p.unit.c_str());
    else
      std::snprintf(value, sizeof(value), " = %.5g %s", p.value, p.unit.c_str());
    panel.title = p.name + value +
                  (p.fixed          ? " (fixed)"
                   : p.identifiable ? ""
                                    : " (not identifiable)");
    panel.y_label = p.name + " [" + p.unit + "]";
    panel.x_categories = {p.name};
    Series s;
    s.style = Series::Style::kBars;
    s.x = {0.0};
    s.y = {p.value};
    s.bar_width = 0.5;
    if (!p.fixed && std::isfinite(p.sigma)) s.y_error = {p.sigma};
    s.color = 0;
    panel.series.push_back(std::move(s));
    f.panels.push_back(std::move(panel));
  }
  return f;
}

}  // namespace

std::vector<double> ResidualAutocorrelation(const std::vector<double>& e, int max_lag) {
  const std::size_t n = e.size();
  if (n < 2) return {};
  double mean = 0.0;
  for (double v : e) mean += v;
  mean /= static_cast<double>(n);
  const std::size_t lags =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(0, max_lag)), n - 1);
  std::vector<double> r(lags + 1, 0.0);
  for (std::size_t k = 0; k <= lags; ++k) {
    double s = 0.0;
    for (std::size_t t = 0; t + k < n; ++t) s += (e[t] - mean) * (e[t + k] - mean);
    r[k] = s;
  }
  const double r0 = r[0];
  for (double& v : r) v = r0 > 0 ? v / r0 : 0.0;
  return r;
}

std::vector<plot::Figure> IdentificationFigures(const IdentificationResult& result) {
  std::vector<Figure> figures;
  if (!Traces(result).empty()) {
    figures.push_back(TraceFigure(
        result, "identify_fit", "Measured and predicted",
        result.method == "oe"
            ? "Each run's measured output and the output simulated with the fitted parameters."
            : "Each run's measured force/torque per axis and the fitted model's prediction X θ "
              "(the regression's rows after filtering and decimation).",
        [](const SignalTrace& t, Panel* p) {
          p->x_label = "time [s]";
          p->y_label = "measured, predicted [" + t.unit + "]";
          p->series.push_back(Line("measured", t.t_s, t.measured, 0));
          p->series.push_back(Line("predicted", t.t_s, t.predicted, 1));
        }));
    figures.push_back(TraceFigure(result, "identify_residuals", "Residuals",
                                  "Measured minus predicted over time, per run and signal.",
                                  [](const SignalTrace& t, Panel* p) {
                                    p->x_label = "time [s]";
                                    p->y_label = "residual [" + t.unit + "]";
                                    p->series.push_back(Line("", t.t_s, Residual(t), 3));
                                  }));
    figures.push_back(TraceFigure(
        result, "identify_autocorrelation", "Residual autocorrelation",
        "Normalised autocorrelation of each residual over lags 0-50 samples; the shaded band is "
        "±1.96/√N, where 95 % of a white residual's values would fall. Values outside it mean "
        "coloured residuals.",
        [](const SignalTrace& t, Panel* p) {
          const std::vector<double> r = ResidualAutocorrelation(Residual(t), kMaxLag);
          const double band =
              1.96 / std::sqrt(static_cast<double>(std::max<std::size_t>(1, t.measured.size())));
          const double last = static_cast<double>(r.empty() ? 1 : r.size() - 1);
          Series b;
          b.label = "95 % band (white)";
          b.style = Series::Style::kPolygon;
          b.x = {0.0, last, last, 0.0};
          b.y = {-band, -band, band, band};
          b.color = 7;
          p->series.push_back(std::move(b));
          Series s;
          s.label = "r(k)/r(0)";
          s.style = Series::Style::kPoints;
          s.marker = plot::Marker::kCircle;
          for (std::size_t k = 0; k < r.size(); ++k) {
            s.x.push_back(static_cast<double>(k));
            s.y.push_back(r[k]);
          }
          s.color = 0;
          p->series.push_back(std::move(s));
          p->x_label = "lag [samples]";
          p->y_label = "autocorrelation [-]";
        }));
  }
  figures.push_back(ParameterFigure(result.Fit()));
  return figures;
}

}  // namespace adaptune
