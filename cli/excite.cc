#include "cli/excite.h"

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "cli/app.h"
#include "cli/checks.h"
#include "design/excitation.h"
#include "design/excitation_check.h"
#include "design/excitation_spec.h"

namespace adaptune::cli {
namespace {

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// Percent usage per joint and limit: "pos vel acc tau" of one metrics set.
std::string UsageCells(const JointLimitUsage& u, bool torque) {
  return Fmt("%6.1f", 100 * u.position) + Fmt("%6.1f", 100 * u.velocity) +
         Fmt("%6.1f", 100 * u.acceleration) +
         (torque ? Fmt("%6.1f", 100 * u.torque) : std::string("     -"));
}

// Per joint: "pos vel acc tau" usage [%] of the baseline (may be null) and the optimised design,
// then the largest of each.
void PrintUsageTable(const std::vector<JointLimitUsage>* baseline,
                     const std::vector<JointLimitUsage>& optimised, bool torque,
                     std::ostream& out) {
  out << "  joint" << (baseline ? "  baseline: pos   vel   acc   tau" : "")
      << "  optimised: pos   vel   acc   tau\n";
  for (size_t j = 0; j < optimised.size(); ++j) {
    out << "  " << Fmt("%5.0f", static_cast<double>(j + 1));
    if (baseline) out << "     " << UsageCells((*baseline)[j], torque);
    out << "      " << UsageCells(optimised[j], torque) << "\n";
  }
  out << "  max usage: optimised " << Fmt("%.1f", 100 * MaxUsage(optimised)) << " %";
  if (baseline) out << ", baseline " << Fmt("%.1f", 100 * MaxUsage(*baseline)) << " %";
  out << "\n";
}

void PrintSummary(const ExcitationSpec& spec, const ExcitationSummary& s,
                  const ExcitationMetrics* baseline_fine, const ExcitationMetrics& fine,
                  std::ostream& out) {
  const ExcitationOptions& o = spec.options;
  const bool unit = o.scaling == ExcitationColumnScaling::kUnitNorm;
  out << "adaptune excite " << spec.source << ": " << spec.chain->Description().name << ", "
      << spec.chain->NumJoints() << " joints, " << spec.base.rank
      << " base parameters (friction included), L = " << o.num_harmonics
      << ", omega_f = " << Fmt("%.6g", o.omega_f_rad_s) << " rad/s, " << Fmt("%g", o.duration_s)
      << " s\n";
  out << "  objective " << (o.objective == ExcitationObjective::kLogDet ? "-log det" : "cond")
      << " of the base regressor on " << s.optimised.num_samples << " instants ("
      << Fmt("%g", o.sample_rate_hz) << " Hz), columns " << (unit ? "unit-norm" : "unscaled")
      << "; torques from "
      << (spec.torque_parameters_file.empty() ? "the chain's nominal parameters"
                                              : spec.torque_parameters_file)
      << "\n  " << s.optimizer.BriefReport() << "\n";
  if (o.refine_rounds > 0) {
    out << "  constraint refinement on the check grid (" << Fmt("%g", o.refine_rate_hz)
        << " Hz): " << s.refinements.size() << " round(s), " << s.constraint_instants.size()
        << " constraint instants added, " << s.total_evaluations
        << " evaluations in all; max usage / margin " << Fmt("%.6f", s.refined_max_usage_ratio)
        << "\n";
    for (size_t r = 0; r < s.refinements.size(); ++r)
      out << "    round " << r + 1 << ": usage / margin was "
          << Fmt("%.6f", s.refinements[r].max_usage_ratio) << ", +"
          << s.refinements[r].added_instants << " instants, " << s.refinements[r].num_evaluations
          << " evaluations\n";
  }
  out << "\n";
  out << "                          " << (s.has_baseline ? "    baseline" : "") << "   optimised\n";
  auto row = [&](const char* name, double b, double v) {
    out << "  " << name << (s.has_baseline ? Fmt("%12.6g", b) : "") << Fmt("%12.6g", v) << "\n";
  };
  row("cond (objective's)     ", s.baseline.condition_number, s.optimised.condition_number);
  row("cond, unit-norm columns", s.baseline.condition_number_unit,
      s.optimised.condition_number_unit);
  row("cond, unscaled         ", s.baseline.condition_number_raw, s.optimised.condition_number_raw);
  row("-log det (objective's) ", s.baseline.neg_log_det, s.optimised.neg_log_det);
  out << "\n  limit usage [%] on the check grid (" << fine.num_samples << " instants, "
      << Fmt("%g", spec.check_rate_hz) << " Hz); margins " << Fmt("%g", 100 * o.position_margin)
      << "/" << Fmt("%g", 100 * o.velocity_margin) << "/" << Fmt("%g", 100 * o.acceleration_margin)
      << "/" << Fmt("%g", 100 * o.torque_margin) << " %\n";
  PrintUsageTable(baseline_fine ? &baseline_fine->usage : nullptr, fine.usage, o.torque_limits,
                  out);
}

// The trajectory the closed-loop config is validated with before the design: the baseline, or
// the spec's shape at rest at q0.
FourierOptions ValidationCoefficients(const ExcitationSpec& spec) {
  if (spec.baseline) return *spec.baseline;
  const ExcitationOptions& o = spec.options;
  const size_t n = static_cast<size_t>(spec.chain->NumJoints());
  FourierOptions f;
  f.omega_f_rad_s = o.omega_f_rad_s;
  f.duration_s = o.duration_s;
  f.offset = o.offset;
  f.q0 = o.q0.empty() ? std::vector<double>(n, 0.0) : o.q0;
  f.a.assign(n, std::vector<double>(static_cast<size_t>(o.num_harmonics), 0.0));
  f.b = f.a;
  return f;
}

ClosedLoopCheck RunClosedLoop(const ExcitationSpec& spec, const FourierOptions& coefficients) {
  const SimulationConfig c = LoadClosedLoopConfig(spec.closed_loop_config, coefficients,
                                                  *spec.chain, spec.closed_loop_overrides);
  return CheckClosedLoop(c, *spec.chain, spec.options.torque_limits);
}

void PrintClosedLoop(const ExcitationSpec& spec, const ClosedLoopCheck* baseline,
                     const ClosedLoopCheck& optimised, std::ostream& out) {
  out << "\n  closed-loop check: " << optimised.config << " tracking the trajectory, sampled at "
      << Fmt("%g", optimised.sample_rate_hz) << " Hz, " << Fmt("%g", optimised.duration_s)
      << " s, started on it\n  limit usage [%] at the " << optimised.num_instants
      << " control instants (simulated q, q', q'' and commanded tau; limits of " << spec.chain_file
      << ")\n";
  for (const ClosedLoopCheck* c : {baseline, &optimised})
    if (c && !c->simulated)
      out << "  " << (c == baseline ? "baseline" : "optimised") << ": DIVERGED (" << c->message
          << "); usage up to then\n";
  PrintUsageTable(baseline ? &baseline->usage : nullptr, optimised.usage,
                  spec.options.torque_limits, out);
  out << "  allowed: " << Fmt("%g", 100 * spec.closed_loop_max_usage) << " % of every limit\n";
}

// Why the design is not usable ("" = it is): the optimiser, the check grid, the closed loop.
std::string Failure(const ExcitationSpec& spec, const ExcitationSummary& s,
                    const ExcitationMetrics& fine, const ClosedLoopCheck* loop) {
  if (!s.IsSolutionUsable()) return "no usable excitation: " + s.optimizer.message;
  if (fine.MaxUsage() > 1.0)
    return "no usable excitation: " + s.optimizer.message +
           " (a limit is exceeded on the check grid)";
  if (!loop) return "";
  if (!loop->simulated) return "closed-loop check: " + loop->config + " diverged: " + loop->message;
  const std::vector<std::string> exceeded = loop->Exceeded(*spec.chain, spec.closed_loop_max_usage);
  if (exceeded.empty()) return "";
  std::string why = "closed-loop check: " + std::to_string(exceeded.size()) +
                    " limit(s) exceeded (allowed " + Fmt("%g", 100 * spec.closed_loop_max_usage) +
                    " %): ";
  for (size_t i = 0; i < exceeded.size(); ++i) why += (i ? "; " : "") + exceeded[i];
  return why;
}

}  // namespace

void SetupExcite(CLI::App& app, ExciteOptions& o) {
  app.add_option("spec", o.spec, "excitation spec (YAML), e.g. data/examples/excite_panda.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--set", o.overrides,
                 "override a spec field, KEY=VALUE with a dotted KEY and a YAML VALUE "
                 "(repeatable), e.g. --set optimizer.max_evaluations=500")
      ->allow_extra_args(false);
  app.add_option("-o,--output", o.output,
                 "write the trajectory as CSV: t [s], q, qd, qdd per joint (output_rate_hz)");
  app.add_option("--coefficients", o.coefficients,
                 "write the coefficients as a `trajectory: {type: fourier}` YAML section");
  app.add_flag("--expect-improvement", o.expect_improvement,
               "exit 3 unless the condition number is below the baseline's and every limit is "
               "kept on the check grid");
  app.footer(
      "Example:\n"
      "  adaptune excite data/examples/excite_panda.yaml -o traj.csv \\\n"
      "      --coefficients excitation.yaml --expect-improvement\n"
      "Exit codes: 0 ok, 1 the optimiser failed or found no point within the limits, a limit is "
      "exceeded on the check grid, or (with a closed_loop: section) the simulated loop exceeds "
      "closed_loop.max_usage of a limit or diverges, 2 bad input, 3 --expect-improvement "
      "failed, 4 the solver module could not be loaded.");
}

int RunExcite(const ExciteOptions& o, std::ostream& out, std::ostream& err) {
  const ExcitationSpec spec = LoadExcitationSpec(o.spec, o.overrides);
  if (!o.output.empty()) CheckOutputPath("-o", o.output);
  if (!o.coefficients.empty()) CheckOutputPath("--coefficients", o.coefficients);
  if (o.expect_improvement && !spec.baseline)
    throw std::invalid_argument(o.spec + ": --expect-improvement needs a `baseline:` section");

  // A closed-loop config the check cannot take fails before the design.
  if (!spec.closed_loop_config.empty())
    LoadClosedLoopConfig(spec.closed_loop_config, ValidationCoefficients(spec), *spec.chain,
                         spec.closed_loop_overrides);

  const ExcitationSummary s = DesignExcitation(*spec.chain, spec.base, spec.options,
                                               spec.baseline ? &*spec.baseline : nullptr);
  // The limit check on the fine grid (the trajectory evaluated between the design instants).
  const std::vector<double> check = SampleInstants(spec.options.duration_s, spec.check_rate_hz);
  const Eigen::VectorXd& beta = spec.options.torque_parameters;
  const ExcitationMetrics fine = EvaluateExcitation(
      *spec.chain, spec.base, FourierTrajectory(s.coefficients), check, beta, spec.options.scaling);
  ExcitationMetrics baseline_fine;
  if (spec.baseline)
    baseline_fine = EvaluateExcitation(*spec.chain, spec.base, FourierTrajectory(*spec.baseline),
                                       check, beta, spec.options.scaling);
  auto torque_free = [&](ExcitationMetrics m) {  // usage of the limits actually constrained
    if (!spec.options.torque_limits)
      for (auto& u : m.usage) u.torque = 0.0;
    return m;
  };
  const ExcitationMetrics fine_checked = torque_free(fine);
  PrintSummary(spec, s, spec.baseline ? &baseline_fine : nullptr, fine_checked, out);

  // The closed-loop check: the designed (and the baseline) trajectory simulated.
  std::optional<ClosedLoopCheck> loop, loop_baseline;
  if (!spec.closed_loop_config.empty() && s.IsSolutionUsable()) {
    loop = RunClosedLoop(spec, s.coefficients);
    if (spec.baseline) loop_baseline = RunClosedLoop(spec, *spec.baseline);
    PrintClosedLoop(spec, loop_baseline ? &*loop_baseline : nullptr, *loop, out);
  }

  const std::string failure = Failure(spec, s, fine_checked, loop ? &*loop : nullptr);
  if (!failure.empty()) {
    err << o.spec << ": " << failure << "\n";
    return kExitFailure;
  }
  std::vector<OutputFile> files;
  if (!o.output.empty())
    files.push_back({o.output, ExcitationCsv(*spec.chain, s.coefficients, spec.output_rate_hz)});
  if (!o.coefficients.empty()) {
    const std::vector<std::string> comment = {
        "Excitation designed by `adaptune excite " + o.spec + "` for " +
            spec.chain->Description().name + ": cond " + Fmt("%.6g", s.optimised.condition_number) +
            (s.has_baseline ? " (baseline " + Fmt("%.6g", s.baseline.condition_number) + ")" : ""),
        "max limit usage " + Fmt("%.1f", 100 * fine_checked.MaxUsage()) + " % on the check grid" +
            (loop ? ", " + Fmt("%.1f", 100 * loop->MaxUsage()) + " % in the closed loop (" +
                        loop->config + ")"
                  : std::string()) +
            "; units: q0 rad, a and b rad/s (m, m/s for prismatic joints)"};
    files.push_back({o.coefficients, FourierYaml(s.coefficients, comment)});
  }
  WriteAllOrNothing(files);
  for (const auto& f : files) out << "  wrote " << f.path << "\n";

  if (o.expect_improvement) {
    const bool better = s.optimised.condition_number < s.baseline.condition_number;
    if (!better) {
      err << o.spec << ": --expect-improvement: cond " << s.optimised.condition_number
          << " is not below the baseline's " << s.baseline.condition_number << "\n";
      return kExitRegression;
    }
    out << "  --expect-improvement: cond below the baseline's, every limit kept\n";
  }
  return kExitOk;
}

}  // namespace adaptune::cli
