// The `simulate` subcommand's work without its command line, shared by `adaptune simulate` and
// the Python module (cli/python): the observer design of a config, its run and its JSON report.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>

#include "data/logged_run.h"
#include "data/sim_config.h"
#include "design/observer.h"
#include "models/simulator.h"

namespace adaptune {

// The loop observer of a config with an `observer:` section (nullopt without one). When the
// design is usable its spec is stored in `config.options.observer`; otherwise the config is left
// as it was and the caller reports `message` (nothing can be simulated).
std::optional<LoopObserverDesign> PrepareLoopObserver(SimulationConfig& config);

// The simulation log as a logged run (the columns written by `simulate -o`).
LoggedRun ToLoggedRun(const SimulationLog& log);

// The report of one run, the object `adaptune simulate --json` prints (keys in docs/cli.md);
// `observer` is the config's observer design or nullptr.
nlohmann::json SimulationReportJson(const SimulationConfig& config,
                                    const SimulationSummary& summary,
                                    const LoopObserverDesign* observer);

}  // namespace adaptune
