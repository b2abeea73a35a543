// The progress line of long runs (design, identify) on stderr: evaluations done of the budget,
// the best value, elapsed and estimated remaining time.
#pragma once

#include <ostream>
#include <string>

namespace adaptune::cli {

// "evaluations 40/200 (20 %), best 0.01234, 3.2 s elapsed, ~13 s left" (`noun` and `best_name`
// name the counted steps and the value). `budget` <= 0: no
// budget (no percentage, no estimate); `time_budget_s` > 0 caps the estimate by the time left of
// a wall-clock budget. The estimate assumes the remaining evaluations cost what the done ones
// did on average.
std::string ProgressText(int done, int budget, double best, double elapsed_s,
                         double time_budget_s = 0.0, const std::string& noun = "evaluations",
                         const std::string& best_name = "best");

// True when a progress line should be shown: `--progress` given, or stderr is a terminal and
// `quiet` is not set.
bool ShowProgress(bool forced, bool quiet);

// Rewrites one line on `err` (carriage return) per Update; Finish ends it with a newline.
class ProgressLine {
 public:
  explicit ProgressLine(std::ostream& err) : err_(err) {}
  void Update(const std::string& text);
  void Finish();

 private:
  std::ostream& err_;
  std::size_t width_ = 0;  // of the longest line so far (shorter ones are padded)
  bool started_ = false;
};

}  // namespace adaptune::cli
