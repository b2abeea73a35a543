// `adaptune excite SPEC.yaml [-o trajectory.csv] [--coefficients coefficients.yaml]
//  [--set key=value]... [--expect-improvement]`: excitation trajectory design for a serial arm
// (design/excitation.h, docs/serial_chain.md "Excitation design").
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace adaptune::cli {

struct ExciteOptions {
  std::string spec;                    // excitation spec (YAML)
  std::vector<std::string> overrides;  // --set key=value
  std::string output;                  // -o: trajectory CSV (t, q, qd, qdd per joint)
  std::string coefficients;            // --coefficients: `type: fourier` trajectory YAML
  // --expect-improvement: exit 3 unless the design beats the baseline's condition number and
  // keeps every limit on the check grid.
  bool expect_improvement = false;
};

void SetupExcite(CLI::App& app, ExciteOptions& options);
int RunExcite(const ExciteOptions& options, std::ostream& out, std::ostream& err);

}  // namespace adaptune::cli
