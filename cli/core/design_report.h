// The `design` subcommand's report without its command line, shared by `adaptune design` and the
// Python module (cli/python): the JSON report (docs/design.md) and the provenance written into a
// designed controller config.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "design/design_problem.h"
#include "design/design_run.h"

namespace adaptune {

// "converged", "budget_exhausted", "infeasible" or "failed".
const char* DesignStatusName(OptimizerSummary::Status status);

// The report `adaptune design --json` prints and `--report` writes.
nlohmann::json DesignReportJson(const DesignProblem& problem, const DesignRunSummary& summary);

// The provenance of a design from the problem file `problem_file`: its name, the sha256 of its
// bytes and "adaptune VERSION".
DesignProvenance FileProvenance(const std::string& problem_file);

}  // namespace adaptune
