#include "design/gamma_sweep.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace adaptune {
namespace {

std::string Str(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// A config that shares the caller's plant, controller and trajectory (Linearise reads them only)
// with its own controller options; the borrowed pointers are released, never deleted.
struct BorrowedConfig {
  SimulationConfig c;
  explicit BorrowedConfig(const SimulationConfig& from) {
    c.source = from.source;
    c.description = from.description;
    c.plant.reset(from.plant.get());
    c.plant_parameters = from.plant_parameters;
    c.controller_type = from.controller_type;
    c.controller_options = from.controller_options;
    c.controller_model_parameters = from.controller_model_parameters;
    c.chain_controller_model = from.chain_controller_model;
    c.controller.reset(from.controller.get());
    c.trajectory.reset(from.trajectory.get());
    c.options = from.options;
  }
  ~BorrowedConfig() {
    (void)c.plant.release();
    (void)c.controller.release();
    (void)c.trajectory.release();
  }
  BorrowedConfig(const BorrowedConfig&) = delete;
  BorrowedConfig& operator=(const BorrowedConfig&) = delete;
};

// The largest relative shift |p - r| / |r| over the reference poles r, each matched one-to-one to
// a non-structural-zero pole p (greedy on the smallest relative distance first, so that an axis
// whose poles did not move keeps its own poles and the moved axis is compared with its own; a
// nearest-pole match without this would pair both axes' -35.19 with the unchanged one). +inf
// when there are fewer candidates than reference poles. *used marks the matched poles.
double MatchedShift(const std::vector<Pole>& reference, const std::vector<Pole>& poles,
                    std::vector<bool>* used) {
  struct Pair {
    double d;
    std::size_t r, p;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < reference.size(); ++i)
    for (std::size_t j = 0; j < poles.size(); ++j) {
      if (poles[j].structural_zero) continue;
      const double d = std::abs(std::complex<double>(poles[j].re - reference[i].re,
                                                     poles[j].im - reference[i].im)) /
                       reference[i].natural_frequency_rad_s;
      pairs.push_back({d, i, j});
    }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<bool> ref_done(reference.size(), false);
  std::vector<bool>& pole_used = *used;
  pole_used.assign(poles.size(), false);
  std::size_t matched = 0;
  double shift = 0.0;
  for (const Pair& q : pairs) {
    if (ref_done[q.r] || pole_used[q.p]) continue;
    ref_done[q.r] = pole_used[q.p] = true;
    shift = std::max(shift, q.d);
    ++matched;
  }
  return matched == reference.size() ? shift : std::numeric_limits<double>::infinity();
}

}  // namespace

bool GammaSweepOptions::IsValid(std::string* why) const {
  auto bad = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (entry < 0) return bad("entry = " + std::to_string(entry) + "; expected >= 0");
  if (!(start > 0) || !std::isfinite(start))
    return bad("start = " + Str(start) + "; expected a finite value > 0");
  if (!(factor > 1) || !std::isfinite(factor))
    return bad("factor = " + Str(factor) + "; expected a finite value > 1");
  if (max_steps < 1) return bad("max_steps = " + std::to_string(max_steps) + "; expected >= 1");
  if (!(max_adaptation_fraction > 0) || !std::isfinite(max_adaptation_fraction))
    return bad("max_adaptation_fraction = " + Str(max_adaptation_fraction) +
               "; expected a finite value > 0");
  if (!(max_control_shift_fraction > 0) || !std::isfinite(max_control_shift_fraction))
    return bad("max_control_shift_fraction = " + Str(max_control_shift_fraction) +
               "; expected a finite value > 0");
  if (!std::isfinite(t_s)) return bad("t_s = " + Str(t_s) + "; expected a finite time");
  const double last = start * std::pow(factor, max_steps - 1);
  if (!std::isfinite(last))
    return bad("start * factor^(max_steps - 1) = " + Str(last) + " overflows");
  return true;
}

const char* GammaSweepStatusName(GammaSweepSummary::Status status) {
  switch (status) {
    case GammaSweepSummary::kStoppedAtRejection:
      return "stopped_at_rejection";
    case GammaSweepSummary::kNoValueAccepted:
      return "no_value_accepted";
    case GammaSweepSummary::kAllAccepted:
      return "all_accepted";
  }
  return "unknown";
}

GammaSweepSummary SweepGamma(const SimulationConfig& config, const GammaSweepOptions& options,
                             const LinearisationOptions& base,
                             const PoleAnalysisOptions& pole_options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("gamma sweep: " + why);
  const int m = static_cast<int>(config.controller_model_parameters.size());
  if (options.entry >= m)
    throw std::invalid_argument("gamma sweep: entry = " + std::to_string(options.entry) +
                                "; expected 0.." + std::to_string(m - 1) + " (the model has " +
                                std::to_string(m) + " parameters)");
  BorrowedConfig view(config);
  std::vector<double>& gamma = view.c.controller_options.gamma_inv;
  if (static_cast<int>(gamma.size()) < m) gamma.resize(m, 0.0);

  LinearisationOptions lo = base;
  lo.t_s = options.t_s;

  GammaSweepSummary out;
  out.entry = options.entry;
  out.t_s = options.t_s;

  // Reference: adaptation off (a_hat = a* frozen).
  lo.mode = LinearisationOptions::kAdaptationOff;
  const PoleAnalysis off = AnalysePoles(Linearise(view.c, lo), pole_options);
  double bandwidth = std::numeric_limits<double>::infinity();
  for (const Pole& p : off.poles) {
    if (p.kind != StateKind::kControl || p.structural_zero) continue;
    out.reference_control_poles.push_back(p);
    bandwidth = std::min(bandwidth, p.natural_frequency_rad_s);
  }
  if (out.reference_control_poles.empty())
    throw std::invalid_argument("gamma sweep: the adaptation-off analysis at t = " +
                                Str(options.t_s) + " s has no non-zero control poles");
  out.control_bandwidth_rad_s = bandwidth;

  lo.mode = LinearisationOptions::kAdaptive;
  for (int k = 0; k < options.max_steps; ++k) {
    GammaSweepStep step;
    step.value = options.start * std::pow(options.factor, k);
    gamma[options.entry] = step.value;
    step.analysis = AnalysePoles(Linearise(view.c, lo), pole_options);
    step.stable = step.analysis.stable;
    std::vector<bool> matched;
    step.control_shift_fraction =
        MatchedShift(out.reference_control_poles, step.analysis.poles, &matched);
    const auto& poles = step.analysis.poles;
    for (const Pole& p : poles)
      if (p.kind == StateKind::kAdaptation && !p.structural_zero)
        step.adaptation_pole_rad_s =
            std::max(step.adaptation_pole_rad_s, p.natural_frequency_rad_s);
    if (step.adaptation_pole_rad_s == 0.0) {
      // No pole is dominated by the estimates: the adaptation pole has merged with a control
      // pole (App. F Gamma11 = 1e-2: -17.59 +- 12.70j). Use the unmatched non-zero poles that are
      // not unmodelled dynamics, i.e. the modes the adaptation added.
      for (std::size_t j = 0; j < poles.size(); ++j)
        if (!matched[j] && !poles[j].structural_zero && poles[j].kind != StateKind::kUnmodelled) {
          step.adaptation_pole_rad_s =
              std::max(step.adaptation_pole_rad_s, poles[j].natural_frequency_rad_s);
          step.adaptation_pole_merged = true;
        }
    }
    step.adaptation_fraction = step.adaptation_pole_rad_s / bandwidth;
    std::vector<std::string> reasons;
    if (!step.stable) reasons.push_back("unstable");
    if (step.adaptation_fraction > options.max_adaptation_fraction)
      reasons.push_back("adaptation pole " + Str(step.adaptation_fraction) + " x bandwidth > " +
                        Str(options.max_adaptation_fraction));
    if (step.control_shift_fraction > options.max_control_shift_fraction)
      reasons.push_back("control-pole shift " + Str(step.control_shift_fraction) + " > " +
                        Str(options.max_control_shift_fraction));
    step.accepted = reasons.empty();
    for (std::size_t i = 0; i < reasons.size(); ++i) step.reason += (i ? "; " : "") + reasons[i];
    out.steps.push_back(step);
    if (!step.accepted) break;
    out.chosen_value = step.value;
  }

  const GammaSweepStep& last = out.steps.back();
  const std::string name = "gamma_inv[" + std::to_string(options.entry) + "]";
  if (last.accepted) {
    out.status = GammaSweepSummary::kAllAccepted;
    out.message = "all " + std::to_string(options.max_steps) + " steps accepted up to " + name +
                  " = " + Str(out.chosen_value) +
                  " (max_steps reached; a larger value may also be acceptable)";
  } else if (out.steps.size() == 1) {
    out.status = GammaSweepSummary::kNoValueAccepted;
    out.message = "no value accepted: the first step " + name + " = " + Str(last.value) +
                  " is rejected (" + last.reason + "); try a smaller start";
  } else {
    out.status = GammaSweepSummary::kStoppedAtRejection;
    out.message = name + " = " + Str(out.chosen_value) + " kept; " + Str(last.value) +
                  " rejected (" + last.reason + ")";
  }
  return out;
}

}  // namespace adaptune
