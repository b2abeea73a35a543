// The App. F design procedure for the adaptation gains (slotine-li.md §3): raise one Gamma^-1
// entry by factors of 10 and keep the last value for which, at a frozen point of the desired
// trajectory, the adaptation pole stays slow compared with the control bandwidth and the control
// poles stay close to those with adaptation off (docs/poles.md, "Gamma sweep").
#pragma once

#include <string>
#include <vector>

#include "data/sim_config.h"
#include "design/linearise.h"
#include "design/poles.h"

namespace adaptune {

// Defaults and App. F (x axis, t = 0.01 s, adaptation off: control poles -17.95, -35.19, so the
// control bandwidth is Lambda = 17.95 rad/s):
// - Gamma11 = 1e-3 mm units (1e3 SI): adaptation pole -1.39 (0.08 Lambda), control poles -17.95,
//   -33.79: the -35.19 pole moves by 4.0 %. Gamma11 = 1e-2: -17.95, -17.59 +- 12.70j: the -35.19
//   pole becomes part of a complex pair (62 % shift, |lambda| = 21.7 > Lambda). The thesis keeps
//   1e-3 (F.2).
// - Gamma33 = 1e3: adaptation pole -0.62, -35.19 -> -34.56 (1.8 %); 1e4: -7.87 (0.44 Lambda) and
//   -35.19 -> -27.31 (22 %). The thesis keeps 1e3.
// - y axis: Gamma22 = 1e-4 mm (1e2 SI): -1.51, 4.3 % shift; 1e3 SI: complex pair. Gamma44 = 1e2:
//   -0.67, 1.9 %; 1e3: -8.82 (0.49 Lambda), 25 % shift. The thesis analysis uses 1e2.
// Every kept value has a shift <= 6.4 % (also with the other entries at their final values) and
// every rejected one >= 22 %, so max_control_shift_fraction = 0.1 separates them with margin on
// both sides; it reads "the control poles move by less than 10 %". max_adaptation_fraction = 0.5
// ("the adaptation pole at most an octave below the control bandwidth", time-scale separation)
// is a second, looser guard: the kept values have 0.03-0.13 Lambda, and the rejected friction
// steps 0.44-0.70 Lambda, so in App. F the shift criterion is the one that decides.
struct GammaSweepOptions {
  int entry = 0;         // index into gamma_inv (the regressor's parameter order); >= 0
  double start = 1e-6;   // first value, in the config's units; > 0, finite
  double factor = 10.0;  // value_k = start * factor^k; > 1, finite
  int max_steps = 12;    // >= 1
  // Largest adaptation-pole magnitude allowed, as a fraction of the control bandwidth (the
  // smallest control-pole magnitude of the adaptation-off analysis); > 0, finite.
  double max_adaptation_fraction = 0.5;
  // Largest relative shift |p - p_off| / |p_off| of any adaptation-off control pole p_off to its
  // matched (non-structural-zero) pole p of the adaptive analysis; the match is one-to-one,
  // nearest pairs first, so that an unchanged axis keeps its own poles; > 0, finite.
  double max_control_shift_fraction = 0.1;
  double t_s = 0.0;  // frozen time [s]; finite (overrides the base options' t_s)
  bool IsValid(std::string* why) const;
};

struct GammaSweepStep {
  double value = 0.0;                  // the Gamma^-1 entry for this step
  double adaptation_pole_rad_s = 0.0;  // largest |lambda| of non-zero adaptation poles (0: none)
  // true: no non-zero pole is of kind adaptation (the adaptation pole merged with a control pole);
  // adaptation_pole_rad_s is then the largest |lambda| of the non-zero, non-unmodelled poles left
  // over after matching the adaptation-off control poles (0 if none).
  bool adaptation_pole_merged = false;
  double adaptation_fraction = 0.0;     // adaptation_pole_rad_s / control bandwidth
  double control_shift_fraction = 0.0;  // largest relative shift of an adaptation-off control pole
  bool stable = false;                  // PoleAnalysis::stable of the adaptive analysis
  bool accepted = false;                // stable and both fractions within their limits
  std::string reason;                   // why rejected (empty when accepted)
  PoleAnalysis analysis;                // the adaptive analysis of this step
};

struct GammaSweepSummary {
  enum Status {
    kStoppedAtRejection,  // a step was rejected; chosen_value = the last accepted one
    kNoValueAccepted,     // the first step was rejected; chosen_value = 0
    kAllAccepted,         // all max_steps steps accepted; chosen_value = the last (raise more?)
  };
  int entry = 0;
  double t_s = 0.0;
  double control_bandwidth_rad_s = 0.0;       // smallest control |lambda|, adaptation off
  std::vector<Pole> reference_control_poles;  // adaptation-off control poles (non-zero)
  std::vector<GammaSweepStep> steps;          // up to and including the first rejection
  double chosen_value = 0.0;                  // last accepted value (0 if none)
  Status status = kNoValueAccepted;
  std::string message;
};
const char* GammaSweepStatusName(GammaSweepSummary::Status status);
// "stopped_at_rejection", "no_value_accepted", "all_accepted"

// Runs the procedure on `config` with only gamma_inv[options.entry] changed (the other entries as
// in the config; a gamma_inv shorter than the model's parameter list is padded with zeros). `base`
// supplies the other linearisation options (mode and t_s are set here). Throws
// std::invalid_argument for invalid options, an entry outside the parameter list, or an
// adaptation-off analysis without control poles.
GammaSweepSummary SweepGamma(const SimulationConfig& config, const GammaSweepOptions& options,
                             const LinearisationOptions& base = {},
                             const PoleAnalysisOptions& pole_options = {});

}  // namespace adaptune
