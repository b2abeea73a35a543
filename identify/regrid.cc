#include "identify/regrid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace adaptune {
namespace {

std::string Num(double v) { return FormatShortest(v); }

// Keeps the samples k with keep[k] of every channel of `run`.
void KeepSamples(const std::vector<char>& keep, LoggedRun* run) {
  for (Channel& c : run->channels) {
    std::size_t w = 0;
    for (std::size_t k = 0; k < c.values.size(); ++k)
      if (keep[k]) c.values[w++] = c.values[k];
    c.values.resize(w);
  }
  run->source_lines.clear();
}

}  // namespace

RegridResult RegridRun(const LoggedRun& run, const std::string& time,
                       const std::vector<std::string>& used, const RegridOptions& o) {
  for (double v : {o.snap_time_s, o.resample_s})
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument(run.DisplayName() + ": snap/resample period " + Num(v) +
                                  " s; expected finite and >= 0");
  RegridResult out;
  LoggedRun& g = out.run;
  g.source = run.source;
  g.source_lines = run.source_lines;
  g.scalars = run.scalars;
  g.Add(time, run.Get(time).unit, run.Get(time).values);
  for (const std::string& name : used)
    if (name != time && g.Find(name) == nullptr) {
      const Channel& c = run.Get(name);
      g.Add(c.name, c.unit, c.values);
    }
  g.Validate(time);  // finite samples, strictly increasing time (messages name file and line)
  const std::size_t n = g.NumSamples();
  std::vector<double>& t = g.Find(time)->values;

  if (o.drop_repeated_samples) {
    std::vector<char> keep(n, 1);
    for (std::size_t k = 1; k < n; ++k) {
      bool same = true;
      for (const Channel& c : g.channels)
        if (c.name != time && c.values[k] != c.values[k - 1]) same = false;
      if (same) {
        keep[k] = 0;
        ++out.repeated_dropped;
      }
    }
    KeepSamples(keep, &g);
  }
  if (o.snap_time_s > 0.0) {
    std::vector<char> keep(t.size(), 1);
    double last = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < t.size(); ++k) {
      t[k] = std::round(t[k] / o.snap_time_s) * o.snap_time_s;
      if (!(t[k] > last)) {
        keep[k] = 0;
        ++out.ticks_dropped;
      } else {
        last = t[k];
      }
    }
    KeepSamples(keep, &g);
  }
  const std::size_t m = t.size();
  if (m < 2)
    throw std::invalid_argument(run.DisplayName() + ": " + std::to_string(m) +
                                " sample(s) left after dropping repeats and shared ticks; "
                                "expected at least 2");
  const double h = o.resample_s > 0.0 ? o.resample_s : o.snap_time_s;
  for (std::size_t k = 1; k < m; ++k) {
    const double d = t[k] - t[k - 1];
    out.max_gap_s = std::max(out.max_gap_s, d);
    if (h > 0.0 && d > 1.5 * h) ++out.gaps;
  }
  if (o.resample_s > 0.0) {
    const double t0 = t.front();
    const std::size_t len =
        static_cast<std::size_t>(std::floor((t.back() - t0) / o.resample_s + 1e-9)) + 1;
    std::vector<double> grid(len);
    for (std::size_t i = 0; i < len; ++i) grid[i] = t0 + static_cast<double>(i) * o.resample_s;
    // Interval index and weight of every grid point, shared by all channels.
    std::vector<std::size_t> at(len);
    std::vector<double> w(len);
    std::size_t k = 0;
    for (std::size_t i = 0; i < len; ++i) {
      while (k + 2 < m && t[k + 1] <= grid[i]) ++k;
      at[i] = k;
      w[i] = std::clamp((grid[i] - t[k]) / (t[k + 1] - t[k]), 0.0, 1.0);
    }
    for (Channel& c : g.channels) {
      if (c.name == time) continue;
      std::vector<double> v(len);
      for (std::size_t i = 0; i < len; ++i)
        v[i] = c.values[at[i]] + w[i] * (c.values[at[i] + 1] - c.values[at[i]]);
      c.values = std::move(v);
    }
    t = std::move(grid);
    g.source_lines.clear();
  }
  return out;
}

}  // namespace adaptune
