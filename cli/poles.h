// `adaptune poles CONFIG.yaml --at T [--mode pd|adaptation-off|adaptive] [--without-coulomb]
//  [--no-actuator-states] [--design-model] [--set key=value]... [--json] [--markdown]
//  [--sweep-time T0:T1:N]`: frozen-time closed-loop poles (docs/poles.md).
// `adaptune poles CONFIG.yaml --sweep-gamma ENTRY --at T [--gamma-start V] [--gamma-factor F]
//  [--gamma-steps N] [--max-adaptation-fraction A] [--max-control-shift S] [--json]`: the App. F
//  Gamma-raising procedure (design/gamma_sweep.h).
#pragma once

#include <CLI/CLI.hpp>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "cli/figure_output.h"

namespace adaptune::cli {

struct PolesOptions {
  std::string config;
  std::vector<std::string> overrides;  // --set key=value
  // --at: frozen time [s]; NaN = not given (required unless --sweep-time)
  double at_s = std::numeric_limits<double>::quiet_NaN();
  std::string mode = "adaptive";           // --mode
  bool without_coulomb = false;            // --without-coulomb
  bool no_actuator_states = false;         // --no-actuator-states
  bool design_model = false;               // --design-model
  double pd_friction_compensation = -1.0;  // --pd-friction-compensation (< 0: from the config)
  std::string sweep;                       // --sweep-time T0:T1:N
  int sweep_gamma = -1;                    // --sweep-gamma ENTRY (0-based; < 0: off)
  double gamma_start = 1e-6;               // --gamma-start
  double gamma_factor = 10.0;              // --gamma-factor
  int gamma_steps = 12;                    // --gamma-steps
  double max_adaptation_fraction = 0.5;    // --max-adaptation-fraction
  double max_control_shift = 0.1;          // --max-control-shift
  bool sampled = false;                    // --sampled: also the sampled-loop poles
  double sample_period_s = 0.0;            // --sample-period [s]; 0 = the config's
  bool json = false;
  bool markdown = false;
  // The region drawn on the pole map of --plot/--html: |lambda| <= plot_omega_max_rad_s (0 = none)
  // and zeta >= plot_zeta_min (< 0 = none).
  double plot_omega_max_rad_s = 0.0;
  double plot_zeta_min = -1.0;
  FigureOutputOptions figures;  // --plot, --html
};

void SetupPoles(CLI::App& app, PolesOptions& options);
int RunPoles(const PolesOptions& options, std::ostream& out, std::ostream& err);

}  // namespace adaptune::cli
