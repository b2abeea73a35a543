#include "cli/excite.h"

#include <cstdio>
#include <string>
#include <vector>

#include "cli/app.h"
#include "cli/checks.h"
#include "design/excitation.h"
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
      << "\n  " << s.optimizer.BriefReport() << "\n\n";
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
      << "/" << Fmt("%g", 100 * o.torque_margin) << " %\n  joint"
      << (baseline_fine ? "  baseline: pos   vel   acc   tau" : "")
      << "  optimised: pos   vel   acc   tau\n";
  for (size_t j = 0; j < fine.usage.size(); ++j) {
    out << "  " << Fmt("%5.0f", static_cast<double>(j + 1));
    if (baseline_fine) out << "     " << UsageCells(baseline_fine->usage[j], o.torque_limits);
    out << "      " << UsageCells(fine.usage[j], o.torque_limits) << "\n";
  }
  out << "  max usage: optimised " << Fmt("%.1f", 100 * fine.MaxUsage()) << " %";
  if (baseline_fine) out << ", baseline " << Fmt("%.1f", 100 * baseline_fine->MaxUsage()) << " %";
  out << "\n";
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
      "Exit codes: 0 ok, 1 the optimiser failed or found no point within the limits, 2 bad "
      "input, 3 --expect-improvement failed, 4 the solver module could not be loaded.");
}

int RunExcite(const ExciteOptions& o, std::ostream& out, std::ostream& err) {
  const ExcitationSpec spec = LoadExcitationSpec(o.spec, o.overrides);
  if (!o.output.empty()) CheckOutputPath("-o", o.output);
  if (!o.coefficients.empty()) CheckOutputPath("--coefficients", o.coefficients);
  if (o.expect_improvement && !spec.baseline)
    throw std::invalid_argument(o.spec + ": --expect-improvement needs a `baseline:` section");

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

  if (!s.IsSolutionUsable() || fine_checked.MaxUsage() > 1.0) {
    err << o.spec << ": no usable excitation: " << s.optimizer.message
        << (fine_checked.MaxUsage() > 1.0 ? " (a limit is exceeded on the check grid)" : "")
        << "\n";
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
        "max limit usage " + Fmt("%.1f", 100 * fine_checked.MaxUsage()) +
            " % on the check grid; units: q0 rad, a and b rad/s (m, m/s for prismatic joints)"};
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
