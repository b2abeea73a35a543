// The `optimizer:` section as every problem that runs Minimize (design/optimizer.h) reads it: the
// fields of OptimizerOptions shared by `design` problems and excitation specs, each checked with a
// message naming the file, line, field and rule.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "data/config_schema.h"
#include "data/yaml_reader.h"
#include "design/optimizer.h"

namespace adaptune {

// The schema fields (data/config_schema.h) of the options ReadOptimizerOptions reads besides
// `algorithm` (whose choices differ by caller), with `defaults`' values as the documented
// defaults. A caller's schema section lists these; ReadOptimizerOptions takes its keys from them.
std::vector<schema::FieldDef> OptimizerOptionFields(const OptimizerOptions& defaults);

// Reads algorithm, max_evaluations, max_time_s, x_tol_rel, f_tol_rel, num_starts, seed,
// constraint_tol, fd_step_rel and fd_central of `f` into `o` (absent fields keep o's values; seed
// defaults to 1). `algorithms`: the accepted names, `algorithm_rule` the expectation printed for
// another one. `extra_keys`: the section's other fields, read by the caller. Throws ConfigError.
void ReadOptimizerOptions(const Field& f, const std::set<std::string>& algorithms,
                          const std::string& algorithm_rule,
                          const std::set<std::string>& extra_keys, OptimizerOptions* o);

}  // namespace adaptune
