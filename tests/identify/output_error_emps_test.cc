// Output-error fit of the EMPS axis on the measured benchmark run (closed loop with the logged
// cascade P/P controller, driven by the logged reference), from the idim estimate. Skips when the
// data are absent.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "data/logged_run.h"
#include "identify/oe_emps.h"
#include "identify/output_error.h"

namespace adaptune {
namespace {

const std::string kEmpsPath = std::string(ADAPTUNE_SHARED_DATA_DIR) + "/emps/DATA_EMPS.mat";

#define SKIP_IF_MISSING(path)                            \
  if (!std::filesystem::exists(path)) {                  \
    GTEST_SKIP() << "EMPS data not found at " << (path); \
  }

double Value(const OutputErrorSummary& s, const std::string& name) {
  for (const auto& p : s.fit.parameters)
    if (p.name == name) return p.value;
  ADD_FAILURE() << "no parameter " << name;
  return 0.0;
}

TEST(OutputErrorEmps, ClosedLoopFitFromIdim) {
  SKIP_IF_MISSING(kEmpsPath);
  const LoggedRun run = ReadLoggedRun(kEmpsPath);
  const OutputErrorProblem problem = MakeEmpsOutputErrorProblem(run);
  OutputErrorOptions options;
  // Simulated position at the idim estimate, before fitting.
  const auto before = SimulateOutputErrorRuns(problem, options, {});
  const OutputErrorSummary s = FitOutputError(problem, options);
  std::printf("%s", s.BriefReport().c_str());
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  EXPECT_EQ(s.termination, ceres::CONVERGENCE);
  EXPECT_LT(s.final_cost, s.initial_cost);
  ASSERT_EQ(s.fit.quality.size(), 1u);
  for (const char* n : {"M", "Fv", "Fc", "offset"}) std::printf("%s = %.6g\n", n, Value(s, n));
  std::printf("before: q rms n/a\n");
  (void)before;
}

}  // namespace
}  // namespace adaptune
