#include "cli/core/poles_report.h"

#include <cmath>
#include <stdexcept>

namespace adaptune {
namespace {

nlohmann::json Finite(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

PoleReport AnalysePolesAt(const SimulationConfig& config, const LinearisationOptions& options,
                          std::optional<double> sample_period_s) {
  const Linearisation lin = Linearise(config, options);
  PoleReport r{AnalysePoles(lin), std::nullopt};
  if (sample_period_s) r.sampled = AnalyseSampledPoles(lin, *sample_period_s);
  return r;
}

nlohmann::json PoleReportJson(const PoleReport& report) {
  nlohmann::json j = PoleAnalysisJson(report.continuous);
  if (report.sampled) j["sampled"] = SampledPoleAnalysisJson(*report.sampled);
  return j;
}

nlohmann::json PoleAnalysisJson(const PoleAnalysis& a) {
  nlohmann::json j;
  j["t_s"] = a.t_s;
  j["mode"] = ModeName(a.mode);
  j["poles"] = nlohmann::json::array();
  for (const auto& p : a.poles) {
    nlohmann::json pj = {{"re", p.re},
                         {"im", p.im},
                         {"natural_frequency_rad_s", p.natural_frequency_rad_s},
                         {"natural_frequency_hz", p.natural_frequency_hz},
                         {"damping_ratio", p.damping_ratio},
                         {"time_constant_s", Finite(p.time_constant_s)},
                         {"kind", StateKindName(p.kind)},
                         {"share", p.share},
                         {"dominant_coordinate", p.dominant_coordinate},
                         {"structural_zero", p.structural_zero}};
    if (!p.note.empty()) pj["note"] = p.note;
    j["poles"].push_back(pj);
  }
  j["stable"] = a.stable;
  j["num_structural_zeros"] = a.num_structural_zeros;
  j["max_response_frequency_hz"] = a.max_response_frequency_hz;
  j["max_pole_frequency_hz"] = a.max_pole_frequency_hz;
  j["recommended_sampling_hz"] = {{"with_observer", a.recommended_sampling_hz_with_observer},
                                  {"without_observer", a.recommended_sampling_hz_without_observer}};
  nlohmann::json advice;
  advice["set_by"] = nullptr;
  if (a.response_pole >= 0) {
    const Pole& p = a.poles[static_cast<std::size_t>(a.response_pole)];
    advice["set_by"] = {{"re", p.re},
                        {"im", p.im},
                        {"natural_frequency_hz", p.natural_frequency_hz},
                        {"kind", StateKindName(p.kind)},
                        {"dominant_coordinate", p.dominant_coordinate}};
  }
  advice["not_covered"] = nlohmann::json::array();
  for (int i : a.uncovered_poles) {
    const Pole& p = a.poles[static_cast<std::size_t>(i)];
    advice["not_covered"].push_back(
        {{"re", p.re},
         {"im", p.im},
         {"natural_frequency_hz", p.natural_frequency_hz},
         {"kind", StateKindName(p.kind)},
         {"dominant_coordinate", p.dominant_coordinate},
         {"sampling_hz_to_cover",
          {{"with_observer", a.with_observer_factor * p.natural_frequency_hz},
           {"without_observer", a.without_observer_factor * p.natural_frequency_hz}}}});
  }
  j["sampling_advice"] = advice;
  return j;
}

nlohmann::json SampledPoleAnalysisJson(const SampledPoleAnalysis& a) {
  nlohmann::json j;
  j["t_s"] = a.t_s;
  j["sample_period_s"] = a.sample_period_s;
  j["poles"] = nlohmann::json::array();
  for (const auto& p : a.poles)
    j["poles"].push_back({{"z_re", p.z_re},
                          {"z_im", p.z_im},
                          {"z_abs", p.z_abs},
                          {"s_re", Finite(p.s_re)},
                          {"s_im", Finite(p.s_im)},
                          {"natural_frequency_hz", Finite(p.natural_frequency_hz)},
                          {"damping_ratio", p.damping_ratio},
                          {"kind", StateKindName(p.kind)},
                          {"share", p.share},
                          {"dominant_coordinate", p.dominant_coordinate},
                          {"structural_zero", p.structural_zero}});
  j["stable"] = a.stable;
  j["max_abs"] = a.max_abs;
  return j;
}

nlohmann::json SampledMapAnalysisJson(const SampledMapAnalysis& a) {
  nlohmann::json j;
  j["analysis"] = "sampled_loop_map";
  j["controller_type"] = a.family;
  j["t_requested_s"] = a.t_requested_s;
  j["t_s"] = a.t_s;
  j["k"] = a.k;
  j["sample_period_s"] = a.sample_period_s;
  j["poles"] = nlohmann::json::array();
  for (const auto& p : a.poles)
    j["poles"].push_back(
        {{"z_re", p.z_re},
         {"z_im", p.z_im},
         {"z_abs", p.z_abs},
         {"z_angle_rad", p.z_angle_rad},
         {"s_re", Finite(p.s_re)},
         {"s_im", Finite(p.s_im)},
         {"natural_frequency_rad_s", Finite(p.natural_frequency_rad_s)},
         {"natural_frequency_hz", Finite(p.natural_frequency_hz)},
         {"damping_ratio", p.damping_ratio},
         {"kind", MapKindName(p.kind)},
         {"share", p.share},
         {"kind_clear", p.Clear()},
         {"shares",
          {{"plant", p.kind_shares[static_cast<int>(StateKind::kControl)]},
           {"controller", p.kind_shares[static_cast<int>(StateKind::kAdaptation)]},
           {"unmodelled", p.kind_shares[static_cast<int>(StateKind::kUnmodelled)]}}},
         {"dominant_coordinate", p.dominant_coordinate}});
  j["spectral_radius"] = a.spectral_radius;
  j["stable"] = a.stable;
  j["states"] = nlohmann::json::array();
  for (const auto& s : a.states)
    j["states"].push_back({{"name", s.name},
                           {"unit", s.unit},
                           {"kind", MapKindName(s.kind)},
                           {"role", MapStateRoleName(s.role)},
                           {"value", s.value},
                           {"map_diagonal", s.diagonal}});
  const ContractionFactor& c = a.contraction;
  nlohmann::json cj = {{"available", c.available}};
  if (c.available) {
    nlohmann::json g = nlohmann::json::array();
    for (Eigen::Index r = 0; r < c.G.rows(); ++r) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index q = 0; q < c.G.cols(); ++q) row.push_back(c.G(r, q));
      g.push_back(row);
    }
    cj["inputs"] = c.inputs;
    cj["G"] = g;
    cj["spectral_radius"] = c.spectral_radius;
    cj["logged"] = nlohmann::json::object();
    for (std::size_t i = 0; i < c.logged.size(); ++i)
      cj["logged"][c.logged_names[i]] = Finite(c.logged[i]);
  } else {
    cj["reason"] = c.reason;
  }
  j["contraction"] = cj;
  j["cannot_say"] = SampledMapCaveat();
  return j;
}

void RefuseContinuousOption(const SimulationConfig& c, const std::string& option) {
  throw std::invalid_argument(c.source + ": " + option +
                              " is given; controller.type = " + c.controller_type +
                              " is a discrete-time law, analysed by its sampled-loop map on the "
                              "config's own plant and period, which takes the time and the output "
                              "format only; expected none of the continuous analysis's options");
}

nlohmann::json GammaSweepJson(const GammaSweepSummary& s) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& st : s.steps)
    steps.push_back({{"value", st.value},
                     {"adaptation_pole_rad_s", st.adaptation_pole_rad_s},
                     {"adaptation_pole_merged", st.adaptation_pole_merged},
                     {"adaptation_fraction", st.adaptation_fraction},
                     {"control_shift_fraction", Finite(st.control_shift_fraction)},
                     {"stable", st.stable},
                     {"accepted", st.accepted},
                     {"reason", st.reason}});
  return {{"entry", s.entry},
          {"t_s", s.t_s},
          {"control_bandwidth_rad_s", s.control_bandwidth_rad_s},
          {"steps", steps},
          {"chosen_value", s.chosen_value},
          {"status", GammaSweepStatusName(s.status)},
          {"message", s.message}};
}

}  // namespace adaptune
