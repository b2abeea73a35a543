// `adaptune observer CONFIG.yaml [--json]`: steady-state Kalman one-step-ahead observer gains per
// axis (thesis §5.3 / App. E, dlqe semantics; docs/observer.md).
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

namespace adaptune::cli {

struct ObserverOptions {
  std::string config;
  bool json = false;
};

void SetupObserver(CLI::App& app, ObserverOptions& options);
int RunObserver(const ObserverOptions& options, std::ostream& out, std::ostream& err);

}  // namespace adaptune::cli
