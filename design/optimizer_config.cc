#include "design/optimizer_config.h"

#include <cstdint>

namespace adaptune {

void ReadOptimizerOptions(const Field& f, const std::set<std::string>& algorithms,
                          const std::string& algorithm_rule,
                          const std::set<std::string>& extra_keys, OptimizerOptions* o) {
  std::set<std::string> keys = {"algorithm",   "max_evaluations", "max_time_s", "x_tol_rel",
                                "f_tol_rel",   "num_starts",      "seed",       "constraint_tol",
                                "fd_step_rel", "fd_central"};
  keys.insert(extra_keys.begin(), extra_keys.end());
  f.CheckKeys(keys);
  o->algorithm = f.String("algorithm", o->algorithm);
  if (!algorithms.count(o->algorithm)) f["algorithm"].Fail(algorithm_rule);
  o->max_evaluations = f.Int("max_evaluations", o->max_evaluations);
  if (o->max_evaluations < 1) f["max_evaluations"].Fail(">= 1");
  o->max_time_s = f.Double("max_time_s", o->max_time_s);
  if (!(o->max_time_s >= 0)) f["max_time_s"].Fail(">= 0 s (0 = no limit)");
  o->x_tol_rel = f.Double("x_tol_rel", o->x_tol_rel);
  if (!(o->x_tol_rel >= 0)) f["x_tol_rel"].Fail(">= 0");
  o->f_tol_rel = f.Double("f_tol_rel", o->f_tol_rel);
  if (!(o->f_tol_rel >= 0)) f["f_tol_rel"].Fail(">= 0");
  o->num_starts = f.Int("num_starts", o->num_starts);
  if (o->num_starts < 1) f["num_starts"].Fail(">= 1");
  const int seed = f.Int("seed", 1);
  if (seed < 0) f["seed"].Fail(">= 0");
  o->seed = static_cast<std::uint64_t>(seed);
  o->constraint_tol = f.Double("constraint_tol", o->constraint_tol);
  if (!(o->constraint_tol >= 0)) f["constraint_tol"].Fail(">= 0");
  o->fd_step_rel = f.Double("fd_step_rel", o->fd_step_rel);
  if (!(o->fd_step_rel > 0)) f["fd_step_rel"].Fail("> 0");
  o->fd_central = f.Bool("fd_central", o->fd_central);
}

}  // namespace adaptune
