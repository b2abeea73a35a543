// The adaptune command line: parses argv, runs the subcommand, returns the exit code.
#pragma once

#include <exception>
#include <ostream>

namespace adaptune::cli {

// Exit codes shared by every subcommand.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,     // solver or simulation failure (e.g. a diverged closed loop)
  kExitBadInput = 2,    // bad input or usage
  kExitRegression = 3,  // an --expect regression check failed
  kExitSetup = 4,       // setup error: the solver module (design) could not be loaded
  // 128 + the signal: design stopped by SIGINT / SIGTERM (the best point so far is written).
  kExitInterrupted = 130,
  kExitTerminated = 143,
};

int Run(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

// The message ("error: ...") and exit code of an exception that ends a subcommand: bad input 2,
// solver module 4, anything else 1. Rethrows what is not a std::exception.
int ReportError(const std::exception_ptr& error, std::ostream& err);

}  // namespace adaptune::cli
