// The `poles` subcommand's work without its command line, shared by `adaptune poles` and the
// Python module (cli/python): the frozen-time analysis at one time and the JSON objects of
// `adaptune poles --json` (keys in docs/poles.md).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>

#include "data/sim_config.h"
#include "design/gamma_sweep.h"
#include "design/linearise.h"
#include "design/poles.h"
#include "design/sampled_map.h"

namespace adaptune {

// The continuous-time poles of the loop linearised at `options.t_s`, and the sampled loop's at
// the period `sample_period_s` [s] when one is given (AnalyseSampledPoles throws
// std::invalid_argument for a period <= 0).
struct PoleReport {
  PoleAnalysis continuous;
  std::optional<SampledPoleAnalysis> sampled;
};
PoleReport AnalysePolesAt(const SimulationConfig& config, const LinearisationOptions& options,
                          std::optional<double> sample_period_s = std::nullopt);

// One analysis as printed by `poles --json` (with "sampled" when the report has it; without the
// "config" key).
nlohmann::json PoleReportJson(const PoleReport& report);
nlohmann::json PoleAnalysisJson(const PoleAnalysis& analysis);
nlohmann::json SampledPoleAnalysisJson(const SampledPoleAnalysis& analysis);
// One sampled-loop map analysis of a discrete-time loop as printed by `poles --json` (keys in
// docs/poles.md "Discrete-time loops"; without the "config" key).
nlohmann::json SampledMapAnalysisJson(const SampledMapAnalysis& analysis);
// Throws std::invalid_argument "CONFIG: OPTION is given; controller.type = TYPE is a
// discrete-time law, ..." for an option of the continuous analysis (named as the caller spells
// it) given for a discrete-time law, which `poles` analyses by its sampled-loop map.
[[noreturn]] void RefuseContinuousOption(const SimulationConfig& config, const std::string& option);
// The "gamma_sweep" object of `poles --sweep-gamma --json`.
nlohmann::json GammaSweepJson(const GammaSweepSummary& summary);

}  // namespace adaptune
