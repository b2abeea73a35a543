// Work a run will do, estimated before it starts, against the limits a command refuses to pass
// (docs/cli.md, "Limits"): a huge duration, a tiny sample period or step, a large substep count
// or a large scenario product is refused in a moment with exit 2 instead of running for hours
// or ending in std::bad_alloc.
#pragma once

#include <string>

#include "models/simulator.h"

namespace adaptune {

// Defaults of --max-steps and --max-log-rows.
inline constexpr double kDefaultMaxSteps = 1e9;    // integrator steps of one command, in total
inline constexpr double kDefaultMaxLogRows = 1e7;  // rows of one simulation log held in memory

struct WorkLimits {
  double max_steps = kDefaultMaxSteps;
  double max_log_rows = kDefaultMaxLogRows;
};

// Integrator steps and log rows of one simulation (fixed-step: exact up to rounding; adaptive:
// the count at the largest step allowed, a lower bound).
struct SimulationWork {
  double steps = 0.0;
  double log_rows = 0.0;
};
SimulationWork EstimateSimulationWork(const SimulationOptions& o);

// Throws std::invalid_argument (exit 2) when `runs` simulations like `o` (e.g. scenarios x
// evaluations of a design) take more steps than limits.max_steps, or one holds a log longer than
// limits.max_log_rows. The message starts with `source`, names the figures the count comes from
// (`runs_text` explains `runs`, e.g. "3 scenarios x 200 evaluations") and how to raise the limit.
void CheckSimulationWork(const std::string& source, const SimulationOptions& o,
                         const WorkLimits& limits, double runs = 1.0,
                         const std::string& runs_text = "");

}  // namespace adaptune
