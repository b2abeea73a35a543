#include "data/sim_figures.h"

#include <algorithm>
#include <functional>

namespace adaptune::plot {
namespace {

constexpr std::size_t kMaxPoints = 2500;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Channel names of every run that `match` selects, in first-seen order.
std::vector<std::string> Channels(const std::vector<LabelledLog>& runs,
                                  const std::function<bool(const std::string&)>& match) {
  std::vector<std::string> names;
  for (const auto& r : runs)
    for (const auto& n : r.log->names)
      if (match(n) && std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  return names;
}

// One panel per channel, every run holding it overlaid against its time column "t".
Figure ChannelFigure(const std::vector<LabelledLog>& runs, const std::vector<std::string>& channels,
                     const std::string& name, const std::string& title,
                     const std::string& description,
                     const std::function<std::string(const std::string&)>& quantity) {
  Figure f;
  f.name = name;
  f.title = title;
  f.description = description;
  f.columns = channels.size() > 3 ? 2 : 1;
  for (const auto& ch : channels) {
    Panel p;
    std::string unit;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const SimulationLog& log = *runs[k].log;
      const auto it = std::find(log.names.begin(), log.names.end(), ch);
      if (it == log.names.end() || log.columns.empty()) continue;
      const std::size_t c = static_cast<std::size_t>(it - log.names.begin());
      unit = log.units[c];
      Series s;
      s.label = runs.size() > 1 ? runs[k].label : "";
      s.color = static_cast<int>(k);
      s.x = Thinned(log.columns[0], kMaxPoints);
      s.y = Thinned(log.columns[c], kMaxPoints);
      p.series.push_back(std::move(s));
    }
    p.title = quantity(ch);
    p.x_label = "time [s]";
    p.y_label = ch + " [" + unit + "]";
    f.panels.push_back(std::move(p));
  }
  return f;
}

}  // namespace

std::vector<double> Thinned(const std::vector<double>& v, std::size_t max_points) {
  if (v.size() <= max_points || max_points < 2) return v;
  const std::size_t step = (v.size() + max_points - 2) / (max_points - 1);
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); i += step) out.push_back(v[i]);
  if ((v.size() - 1) % step != 0) out.push_back(v.back());
  return out;
}

std::vector<Figure> SimulationFigures(const std::vector<LabelledLog>& runs,
                                      const std::string& prefix) {
  std::vector<Figure> figures;
  const auto errors =
      Channels(runs, [](const std::string& n) { return n.rfind("e_", 0) == 0 && n.size() > 2; });
  const auto commands = Channels(runs, [](const std::string& n) { return EndsWith(n, "_cmd"); });
  const auto estimates = Channels(runs, [](const std::string& n) { return EndsWith(n, "_hat"); });
  const std::string overlaid = runs.size() > 1 ? ", the runs overlaid" : "";
  if (!errors.empty())
    figures.push_back(ChannelFigure(
        runs, errors, prefix + "_errors", "Tracking errors",
        "Output minus desired trajectory over time, one panel per output" + overlaid + ".",
        [](const std::string& n) { return "tracking error of " + n.substr(2); }));
  if (!commands.empty())
    figures.push_back(
        ChannelFigure(runs, commands, prefix + "_commands", "Commands",
                      "The controller's command to each plant input over time" + overlaid + ".",
                      [](const std::string& n) { return "command " + n.substr(0, n.size() - 4); }));
  if (!estimates.empty())
    figures.push_back(ChannelFigure(
        runs, estimates, prefix + "_estimates", "Adaptive estimates",
        "The adaptive law's parameter estimates over time" + overlaid + ".",
        [](const std::string& n) { return "estimate of " + n.substr(0, n.size() - 4); }));
  return figures;
}

}  // namespace adaptune::plot
