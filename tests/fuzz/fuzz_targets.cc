#include "tests/fuzz/fuzz_targets.h"

namespace adaptune::fuzz {

const std::vector<Target>& Targets() {
  static const std::vector<Target> targets = {{"sim_config", FuzzSimConfig, true},
                                              {"identify_spec", FuzzIdentifySpec, true},
                                              {"design_problem", FuzzDesignProblem, true},
                                              {"csv", FuzzCsv, false},
                                              {"mat5", FuzzMat5, false}};
  return targets;
}

}  // namespace adaptune::fuzz
