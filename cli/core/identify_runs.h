// The `identify` subcommand's run selection without its command line, shared by
// `adaptune identify` (--run, --validate) and the Python module (cli/python).
#pragma once

#include <string>
#include <vector>

#include "identify/identify_spec.h"

namespace adaptune {

// Replaces the spec's estimation runs by `runs` when any are given (its validation runs are kept)
// and appends `validate` as validation runs. Files are resolved against the current folder;
// `run_field` and `validate_field` name them in errors (std::invalid_argument for a missing
// file), e.g. "--run" on the command line.
void SelectRuns(IdentifySpec& spec, const std::vector<std::string>& runs,
                const std::vector<std::string>& validate, const std::string& run_field,
                const std::string& validate_field);

}  // namespace adaptune
