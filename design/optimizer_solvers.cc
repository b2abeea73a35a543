// The entry point of the module adaptune_solvers (design/optimizer_backend.h): the one symbol the
// optimiser core looks up with dlsym after loading the module on first use.
#include "design/optimizer_backend.h"

namespace oi = adaptune::optimizer_internal;

extern "C" __attribute__((visibility("default"))) const oi::SolverTable* adaptune_solvers_table() {
  static const oi::SolverTable table = {oi::kSolversAbiVersion, sizeof(oi::SolverTable),
                                        &oi::RunNlopt, &oi::RunIpopt};
  return &table;
}
