// `adaptune pipeline PIPELINE.yaml [-d OUTDIR] [--set [STEP:]KEY=VALUE]... [--json]
//  [--expect EXPECTED.yaml [--rtol R]] [--expect-objective J]`: logged run -> fitted plant
// parameters -> designed controller -> emitted config and pole analysis, in one reproducible
// command (docs/pipeline.md). The steps are the subcommands' own Run functions, called in-process
// in a fixed order (simulate, identify, design, emit, poles); every one is optional. The first
// failing step stops the pipeline and its exit code is the pipeline's.
#pragma once

#include <CLI/CLI.hpp>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

namespace adaptune::cli {

struct PipelineOptions {
  std::string pipeline;  // PIPELINE.yaml
  // --set: KEY=VALUE overrides a field of the pipeline file; STEP:KEY=VALUE (STEP = simulate,
  // identify, design, emit or poles) is passed to that step as its own --set, after the file's
  // `STEP.set` entries.
  std::vector<std::string> overrides;
  std::string outdir;  // -d: output folder; empty = the pipeline file's stem in the current folder
  bool json = false;   // --json: the pipeline report JSON on stdout instead of the step reports
  std::string expect;  // --expect: expected-parameter YAML for the identify step (replaces
                       // identify.expect of the file)
  double rtol = -1.0;  // --rtol: default relative tolerance of --expect (< 0 = the file's)
  // --expect-objective: largest accepted design objective (optimum) [-]; NaN = the file's
  // design.expect_objective_max, if any.
  double expect_objective = std::numeric_limits<double>::quiet_NaN();
};

void SetupPipeline(CLI::App& app, PipelineOptions& options);
int RunPipeline(const PipelineOptions& options, std::ostream& out, std::ostream& err);

}  // namespace adaptune::cli
