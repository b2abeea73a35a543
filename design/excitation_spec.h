// The excitation design spec (YAML, docs/serial_chain.md "Excitation design";
// data/examples/excite_panda.yaml) and the outputs of a design: the trajectory as a CSV table and
// the coefficients as a `type: fourier` trajectory section (docs/config.md).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "design/excitation.h"
#include "models/base_parameters.h"
#include "models/serial_chain.h"
#include "models/trajectory.h"

namespace adaptune {

struct ExcitationSpec {
  std::string source;       // the spec file
  std::string description;  // free text
  std::string chain_file;   // the URDF or DH file, resolved
  std::unique_ptr<SerialChain> chain;
  BaseParameterOptions base_options;
  BaseParameters base;
  ExcitationOptions options;
  std::string torque_parameters_file;      // identify result used for the torques ("" = nominal)
  std::optional<FourierOptions> baseline;  // the `baseline:` trajectory (type fourier)
  double check_rate_hz = 0.0;              // the fine grid of the limit check [Hz]
  double output_rate_hz = 0.0;             // rows of the CSV table [Hz]
  // `closed_loop:` the closed-loop check (design/excitation_check.h); config "" = none.
  std::string closed_loop_config;                  // a simulate config, resolved
  std::vector<std::string> closed_loop_overrides;  // `set:` KEY=VALUE applied to it
  double closed_loop_max_usage = 1.0;  // the largest usage of any limit it may reach [-]
};

// Reads and validates a spec (with `--set KEY=VALUE` overrides applied first). Relative paths are
// taken from the spec's folder, then from the current folder. Throws ConfigError naming the file,
// line, field, value and rule (also for a missing chain or baseline file).
ExcitationSpec LoadExcitationSpec(const std::string& path,
                                  const std::vector<std::string>& overrides = {});

// The trajectory on t = k / rate_hz, k = 0..floor(duration rate): columns t [s], q1.. [rad or m],
// qd1.. [rad/s or m/s], qdd1.. [rad/s^2 or m/s^2] (CSV of data/csv.h, readable as a `table`
// trajectory with velocities and accelerations).
std::string ExcitationCsv(const SerialChain& chain, const FourierOptions& coefficients,
                          double rate_hz);

// The map of a `type: fourier` trajectory (17 significant digits), every line prefixed with
// `indent`: what follows `trajectory:` in FourierYaml, and a `--set trajectory=...` value.
std::string FourierTrajectoryYaml(const FourierOptions& coefficients, const std::string& indent);

// `trajectory: {type: fourier, ...}` YAML of the coefficients (17 significant digits), loadable by
// ParseTrajectory; `comment` lines are written first, each prefixed with "# ".
std::string FourierYaml(const FourierOptions& coefficients,
                        const std::vector<std::string>& comment);

}  // namespace adaptune
