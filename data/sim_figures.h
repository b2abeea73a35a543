// Figures of closed-loop simulation logs (models/simulator.h): tracking errors, commands and
// adaptive estimates over time, several runs overlaid.
#pragma once

#include <string>
#include <vector>

#include "data/figure.h"
#include "models/simulator.h"

namespace adaptune::plot {

// One run to draw: its legend label and its log (not owned).
struct LabelledLog {
  std::string label;
  const SimulationLog* log = nullptr;
};

// The log's channels grouped by the simulator's naming (e_<output>, <input>_cmd, <name>_hat):
// figures `<prefix>_errors`, `<prefix>_commands` and, when a run has estimates,
// `<prefix>_estimates`, one panel per channel, every run that has the channel overlaid.
std::vector<Figure> SimulationFigures(const std::vector<LabelledLog>& runs,
                                      const std::string& prefix = "simulate");

// Every `step`-th point so that at most `max_points` remain (the last point kept): keeps SVG
// files small for long logs. Deterministic.
std::vector<double> Thinned(const std::vector<double>& v, std::size_t max_points);

}  // namespace adaptune::plot
