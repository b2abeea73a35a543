// The schema of a design problem file (`adaptune design PROBLEM.yaml`, docs/design.md;
// data/config_schema.h): every section and field that ParseDesignProblem reads, with type, unit,
// default, range and doc. The base simulate config is the simulate schema's
// (data/sim_config_schema.h), checked when the base is read; the scenario entries, which a list or
// a product of lists holds, are checked entry by entry as they are expanded.
#pragma once

#include "data/config_schema.h"

namespace adaptune {

struct DesignSchema {
  schema::Section root, base_file, product, scenario, corners, samples, variable;
  schema::Section objective, term, effort, constraints, pole, contraction, optimizer;
  DesignSchema();
};

const DesignSchema& DesignProblemSchema();

}  // namespace adaptune
