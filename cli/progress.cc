#include "cli/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace adaptune::cli {
namespace {

std::string Duration(double s) {
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof(buf), "%.1f s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof(buf), "%d min %02d s", static_cast<int>(s / 60),
                  static_cast<int>(std::fmod(s, 60.0)));
  else
    std::snprintf(buf, sizeof(buf), "%d h %02d min", static_cast<int>(s / 3600),
                  static_cast<int>(std::fmod(s, 3600.0) / 60));
  return buf;
}

}  // namespace

std::string ProgressText(int done, int budget, double best, double elapsed_s, double time_budget_s,
                         const std::string& noun, const std::string& best_name) {
  char buf[160];
  std::string text;
  if (budget > 0) {
    std::snprintf(buf, sizeof(buf), "%s %d/%d (%d %%)", noun.c_str(), done, budget,
                  static_cast<int>(100.0 * done / budget));
  } else {
    std::snprintf(buf, sizeof(buf), "%s %d", noun.c_str(), done);
  }
  text = buf;
  if (std::isfinite(best)) {
    std::snprintf(buf, sizeof(buf), ", %s %.6g", best_name.c_str(), best);
    text += buf;
  } else {
    text += ", no feasible point yet";
  }
  text += ", " + Duration(elapsed_s) + " elapsed";
  if (budget > 0 && done > 0) {
    double left = elapsed_s / done * std::max(0, budget - done);
    if (time_budget_s > 0) left = std::min(left, std::max(0.0, time_budget_s - elapsed_s));
    text += ", ~" + Duration(left) + " left";
  }
  return text;
}

bool ShowProgress(bool forced, bool quiet) { return forced || (!quiet && ::isatty(STDERR_FILENO)); }

void ProgressLine::Update(const std::string& text) {
  width_ = std::max(width_, text.size());
  err_ << "\r  " << text << std::string(width_ - text.size(), ' ') << std::flush;
  started_ = true;
}

void ProgressLine::Finish() {
  if (started_) err_ << "\n";
  started_ = false;
}

}  // namespace adaptune::cli
