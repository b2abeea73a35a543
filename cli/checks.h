// Checks shared by the subcommands: numeric flag validators, output paths checked before a run,
// all-or-nothing writing of a command's outputs, and "did you mean" suggestions.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "data/suggest.h"
#include "data/work_limits.h"

namespace adaptune::cli {

// A CLI11 validator for a finite number (NaN and inf refused) within [lo, hi]; an open end
// excludes the bound. The message names the value and the rule (CLI11 prefixes the flag), e.g.
// "--rtol: value 'nan' is not a finite number; expected a finite number >= 0".
CLI::Validator FiniteNumber(double lo = -HUGE_VAL, double hi = HUGE_VAL, bool lo_open = false,
                            bool hi_open = false);

// Throws std::invalid_argument (exit 2) naming `flag` and `path` when the file cannot be written
// there: its folder does not exist or is not a folder, the path is a folder, or it cannot be
// resolved (e.g. a symlink loop). Called before a (possibly long) run.
void CheckOutputPath(const std::string& flag, const std::string& path);

// Adds --max-steps and --max-log-rows (data/work_limits.h), each a finite number >= 1.
void AddWorkLimitOptions(CLI::App& app, WorkLimits& limits);
// Adds --max-steps alone (`identify`: the integrator steps of an output-error fit).
void AddMaxStepsOption(CLI::App& app, double& max_steps);

// One output of a command: the path and its full contents.
struct OutputFile {
  std::string path;
  std::string contents;
};

// Writes every file or none: each is first written completely beside its target, then all are
// renamed into place. If one cannot be written, the files staged so far are removed and
// std::invalid_argument (exit 2) is thrown naming the file; no output of this call is left behind.
// SIGINT / SIGTERM arriving meanwhile are held until every file is in place (data/interrupt.h).
void WriteAllOrNothing(const std::vector<OutputFile>& files);

// EditDistance and Nearest (data/suggest.h), also under this namespace.
using ::adaptune::EditDistance;
using ::adaptune::Nearest;

// "did you mean" for a failed parse of `argv`: an unknown subcommand or an unknown option of the
// subcommand given, e.g. "error: unknown subcommand 'simulat'; did you mean simulate?\n" ("" when
// there is nothing to suggest).
std::string DidYouMean(const CLI::App& app, int argc, const char* const* argv);

}  // namespace adaptune::cli
