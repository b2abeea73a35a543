// `adaptune poles CONFIG.yaml --at T [--mode pd|adaptation-off|adaptive] [--without-coulomb]
//  [--no-actuator-states] [--design-model] [--set key=value]... [--json] [--markdown]
//  [--sweep-time T0:T1:N]`: frozen-time closed-loop poles (docs/poles.md).
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace adaptune::cli {

struct PolesOptions {
  std::string config;
  std::vector<std::string> overrides;      // --set key=value
  double at_s = 0.0;                       // --at: frozen time [s]
  std::string mode = "adaptive";           // --mode
  bool without_coulomb = false;            // --without-coulomb
  bool no_actuator_states = false;         // --no-actuator-states
  bool design_model = false;               // --design-model
  double pd_friction_compensation = -1.0;  // --pd-friction-compensation (< 0: from the config)
  std::string sweep;                       // --sweep-time T0:T1:N
  bool json = false;
  bool markdown = false;
};

void SetupPoles(CLI::App& app, PolesOptions& options);
int RunPoles(const PolesOptions& options, std::ostream& out, std::ostream& err);

}  // namespace adaptune::cli
