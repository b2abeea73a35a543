#include "design/optimizer_config.h"

#include <cstdint>
#include <sstream>

namespace adaptune {
namespace {

std::string DefaultText(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

std::vector<schema::FieldDef> OptimizerOptionFields(const OptimizerOptions& d) {
  using namespace schema;  // NOLINT: the declarations read as a table
  return {
      Integer("max_evaluations", "evaluations in total over all starts")
          .Default(DefaultText(d.max_evaluations))
          .AtLeast(1),
      // (No declared range: the reader's message says what 0 means.)
      Number("max_time_s", "s", "wall-clock budget (>= 0; 0 = no limit)")
          .Default(DefaultText(d.max_time_s)),
      Number("x_tol_rel", "", "relative step tolerance")
          .Default(DefaultText(d.x_tol_rel))
          .AtLeast(0),
      Number("f_tol_rel", "", "relative objective tolerance")
          .Default(DefaultText(d.f_tol_rel))
          .AtLeast(0),
      Integer("num_starts", "starts: x0, then points drawn uniformly within the bounds from seed")
          .Default(DefaultText(d.num_starts))
          .AtLeast(1),
      Integer("seed", "random seed (starts, stochastic algorithms)").Default("1").AtLeast(0),
      Number("constraint_tol", "", "a point is feasible when every constraint c_i <= this")
          .Default(DefaultText(d.constraint_tol))
          .AtLeast(0),
      Number("fd_step_rel", "", "relative finite-difference step of the gradient-based algorithms")
          .Default(DefaultText(d.fd_step_rel))
          .Above(0),
      Flag("fd_central", "central (instead of forward) finite differences")
          .Default(d.fd_central ? "true" : "false"),
  };
}

void ReadOptimizerOptions(const Field& f, const std::set<std::string>& algorithms,
                          const std::string& algorithm_rule,
                          const std::set<std::string>& extra_keys, OptimizerOptions* o) {
  std::set<std::string> keys = {"algorithm"};
  for (const auto& field : OptimizerOptionFields(*o)) keys.insert(field.key);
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
