// Irregular time axes before the inverse-model preprocessing (PreprocessOptions, "Irregular time
// axes"): stale repeated samples dropped, timestamps snapped to the logger's tick, and every used
// channel interpolated linearly onto a uniform grid on the true timestamps, so that the uniform
// filters and central differences downstream see a uniform record.
#pragma once

#include <string>
#include <vector>

#include "data/logged_run.h"

namespace adaptune {

struct RegridOptions {
  bool drop_repeated_samples = false;  // drop samples equal to the previous one (time excepted)
  double snap_time_s = 0.0;            // round t to multiples of this [s]; 0 = off
  double resample_s = 0.0;             // uniform grid period [s]; 0 = keep the (snapped) times
};

struct RegridResult {
  LoggedRun run;             // the time channel and `used` channels (scalars copied), source kept
  int repeated_dropped = 0;  // samples dropped as repeats of the previous sample
  int ticks_dropped = 0;     // samples dropped because their snapped tick was already taken
  int gaps = 0;              // spacings of the (snapped) time axis above 1.5 grid periods
  double max_gap_s = 0.0;    // the largest spacing [s]
};

// Applies `options` to the channels `used` (and `time`, which must be finite and strictly
// increasing) of `run`. Throws std::invalid_argument naming the file for a missing channel, a bad
// time axis (LoggedRun::Validate's message), non-finite samples, negative or non-finite periods,
// or fewer than 2 samples left.
RegridResult RegridRun(const LoggedRun& run, const std::string& time,
                       const std::vector<std::string>& used, const RegridOptions& options);

}  // namespace adaptune
