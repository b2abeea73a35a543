#include "cli/identify.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cli/app.h"
#include "cli/checks.h"
#include "cli/progress.h"
#include "data/atomic_write.h"
#include "identify/identify_figures.h"
#include "identify/identify_spec.h"

namespace adaptune::cli {
namespace {

RunSpec CommandLineRun(const std::string& file, bool validation, const std::string& flag) {
  RunSpec r;
  r.file_given = file;
  r.file = ResolveDataPath(file, "", flag);
  r.label = std::filesystem::path(file).filename().string();
  r.validation = validation;
  return r;
}

void PrintParameters(const ParameterFit& fit, std::ostream& out) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "  %-10s %17s %13s %9s  %s\n", "parameter", "value", "sigma",
                "sigma %", "unit");
  out << buf;
  for (const auto& p : fit.parameters) {
    std::snprintf(buf, sizeof(buf), "  %-10s %17.10g %13.6g %9.4f  %s%s\n", p.name.c_str(), p.value,
                  p.sigma, p.SigmaPercent(), p.unit.c_str(),
                  p.fixed ? " (fixed)" : (p.at_bound ? " (at bound)" : ""));
    out << buf;
  }
}

plot::ReportTable ParameterTable(const ParameterFit& fit) {
  plot::ReportTable t;
  t.caption = "Parameters";
  t.header = {"parameter", "value", "sigma", "sigma [%]", "unit", "note"};
  char buf[64];
  for (const auto& p : fit.parameters) {
    std::vector<std::string> row = {p.name};
    for (const double v : {p.value, p.sigma}) {
      std::snprintf(buf, sizeof(buf), "%.6g", v);
      row.push_back(buf);
    }
    std::snprintf(buf, sizeof(buf), "%.3f", p.SigmaPercent());
    row.push_back(buf);
    row.push_back(p.unit);
    row.push_back(p.fixed ? "fixed" : (p.at_bound ? "at bound" : ""));
    t.rows.push_back(std::move(row));
  }
  return t;
}

void PrintBriefOe(const IdentifySpec& spec, const IdentificationResult& res, std::ostream& out) {
  const OutputErrorSummary& s = res.oe;
  char buf[320];
  int n_est = 0, samples = 0;
  for (const auto& r : res.runs)
    if (!r.validation) {
      ++n_est;
      samples += r.rows;
    }
  out << spec.source << "\n";
  if (!spec.description.empty()) out << "  " << spec.description << "\n";
  std::snprintf(buf, sizeof(buf),
                "  oe, plant %s, excitation %s, initial %s: %d samples from %d run(s), %zu free, "
                "%d residuals, cond %.4g (column-scaled)\n",
                spec.oe.plant_model.c_str(), OeExcitationName(spec.oe.excitation),
                spec.oe.initial_from_idim ? "idim" : "given", samples, n_est,
                s.fit.free_indices.size(), s.num_residuals, s.fit.condition_number);
  out << buf;
  if (res.has_idim) {
    out << "  initial from idim (model " << spec.model.name << "):";
    for (const auto& p : res.idim.fit.parameters) {
      std::snprintf(buf, sizeof(buf), " %s %.6g", p.name.c_str(), p.value);
      out << buf;
    }
    out << "\n";
  }
  std::snprintf(buf, sizeof(buf), "  status: %s (%d LM iterations), cost %.6g -> %.6g\n",
                s.termination == ceres::CONVERGENCE      ? "converged"
                : s.termination == ceres::NO_CONVERGENCE ? "no convergence"
                                                         : "failed",
                s.iterations, s.initial_cost, s.final_cost);
  out << buf;
  PrintParameters(s.fit, out);
  for (const auto& r : res.runs) {
    for (const auto& q : r.quality) {
      std::snprintf(buf, sizeof(buf),
                    "  %-11s %s (simulated): relative error %.4f %%, fit %.4f %%, residual rms "
                    "%.5g %s\n",
                    r.validation ? "validation" : "estimation", q.signal.c_str(),
                    q.relative_error_pct, q.fit_pct, q.residual_rms, q.unit.c_str());
      out << buf;
    }
  }
  for (const auto& w : res.warnings) out << "  warning: " << w << "\n";
  out << "  time: load ";
  std::snprintf(buf, sizeof(buf), "%.3g s", res.load_s);
  out << buf;
  if (res.has_idim) {
    std::snprintf(buf, sizeof(buf), ", idim %.3g s", res.preprocess_s + res.idim_s);
    out << buf;
  }
  std::snprintf(buf, sizeof(buf), ", solve %.3g s, validate %.3g s\n", res.solve_s, res.validate_s);
  out << buf;
}

void PrintBrief(const IdentifySpec& spec, const IdentificationResult& res, std::ostream& out) {
  if (res.method == "oe") return PrintBriefOe(spec, res, out);
  const IdimSummary& s = res.idim;
  char buf[256];
  int n_est = 0;
  for (const auto& r : res.runs) n_est += r.validation ? 0 : 1;
  out << spec.source << "\n";
  if (!spec.description.empty()) out << "  " << spec.description << "\n";
  std::snprintf(buf, sizeof(buf),
                "  idim, model %s (regressor %s): %d rows from %d run(s), rank %d of %zu free, "
                "cond %.4g (column-scaled), %.4g (X)\n",
                spec.model.name.c_str(), spec.model.regressor.c_str(), s.rows, n_est, s.rank,
                s.fit.free_indices.size(), s.fit.condition_number, s.condition_number_unscaled);
  out << buf;
  out << "  status: " << (s.status == IdimStatus::kConverged ? "converged" : s.ceres_termination)
      << " (" << s.iterations << " Ceres iterations)\n";
  PrintParameters(s.fit, out);
  for (const auto& r : res.runs) {
    for (const auto& q : r.quality) {
      std::snprintf(buf, sizeof(buf),
                    "  %-11s %s: relative error %.4f %%, fit %.3f %%, residual rms %.5g %s\n",
                    r.validation ? "cross-test" : "estimation", q.signal.c_str(),
                    q.relative_error_pct, q.fit_pct, q.residual_rms, q.unit.c_str());
      out << buf;
    }
  }
  for (const auto& w : res.warnings) out << "  warning: " << w << "\n";
  std::snprintf(buf, sizeof(buf),
                "  time: load %.3g s, preprocess %.3g s, solve %.3g s, validate %.3g s\n",
                res.load_s, res.preprocess_s, res.solve_s, res.validate_s);
  out << buf;
}

}  // namespace

void SetupIdentify(CLI::App& app, IdentifyOptions& o) {
  app.add_option("spec", o.spec, "identification spec (YAML; schema in docs/identify.md)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--set", o.overrides,
                 "override a spec field, KEY=VALUE with a dotted KEY and a YAML VALUE "
                 "in the field's unit (repeatable), e.g. --set runs.0.file=/data/DATA_EMPS.mat")
      ->allow_extra_args(false);
  app.add_option("--run", o.runs,
                 "estimation run (.csv or .mat; repeatable): replaces the spec's estimation runs")
      ->allow_extra_args(false);
  app.add_option("--validate", o.validate,
                 "validation run (same channel map; repeatable): cross-test of the fitted model")
      ->allow_extra_args(false);
  app.add_option("-o,--output", o.output, "write the fitted-parameter YAML (usable by simulate)");
  app.add_option("--report", o.report, "write the full report JSON");
  app.add_flag("--json", o.json, "print the report JSON on stdout instead of the brief report");
  AddFigureOptions(app, o.figures);
  app.add_flag("--progress", o.progress,
               "method oe: show the iteration progress line on stderr even when it is not a "
               "terminal (shown on a terminal anyway)");
  app.add_option("--expect", o.expect,
                 "expected parameters (YAML); exit 3 naming every parameter out of tolerance")
      ->check(CLI::ExistingFile);
  app.add_option("--rtol", o.rtol,
                 "relative tolerance [-] for --expect parameters without their own rtol")
      ->check(FiniteNumber(0.0));
  app.footer(
      "Example:\n"
      "  adaptune identify data/examples/identify_emps_idim.yaml -o fitted.yaml \\\n"
      "      --report report.json --expect data/examples/expected_emps_idim.yaml\n"
      "Exit codes: 0 ok (also with a reported rank deficiency), 1 solver failure, 2 bad input, "
      "3 an --expect parameter drifted.");
}

int RunIdentify(const IdentifyOptions& o, std::ostream& out, std::ostream& err) {
  IdentifySpec spec = LoadIdentifySpec(o.spec, o.overrides);
  if (!o.runs.empty()) {
    std::vector<RunSpec> kept;
    for (auto& r : spec.runs)
      if (r.validation) kept.push_back(r);
    for (const auto& f : o.runs) kept.push_back(CommandLineRun(f, false, "--run"));
    spec.runs = std::move(kept);
  }
  for (const auto& f : o.validate) spec.runs.push_back(CommandLineRun(f, true, "--validate"));
  std::vector<ExpectedParameter> expected;
  if (!o.expect.empty()) expected = LoadExpectedParameters(o.expect, o.rtol);
  if (!o.output.empty()) CheckOutputPath("-o", o.output);
  if (!o.report.empty()) CheckOutputPath("--report", o.report);
  CheckFigureOutputs(o.figures);

  ProgressLine line(err);
  if (spec.method == "oe" && ShowProgress(o.progress, false))
    spec.oe.options.progress = [&line](const FitProgress& p) {
      line.Update(ProgressText(p.iterations, p.max_iterations, p.cost, p.elapsed_s, 0.0,
                               "LM iterations", "cost"));
    };
  const IdentificationResult res = RunIdentification(spec);
  line.Finish();
  const bool usable = res.IsSolutionUsable();
  const std::string report = ReportJson(spec, res);
  // Both or neither: a fitted file is never left without its report.
  std::vector<OutputFile> files;
  try {
    if (usable && !o.output.empty()) files.push_back({o.output, FittedParametersYaml(spec, res)});
    if (!o.report.empty()) files.push_back({o.report, report});
    WriteAllOrNothing(files);
  } catch (const std::exception& e) {
    err << "adaptune identify: cannot write an output: " << e.what() << "\n";
    return kExitBadInput;
  }
  std::ostringstream brief;
  PrintBrief(spec, res, brief);
  if (o.json)
    out << report;
  else
    out << brief.str();
  try {
    std::vector<std::string> written;
    for (const auto& f : files) written.push_back(f.path);
    WriteFigureOutputs(
        o.figures, [&] { return IdentificationFigures(res); },
        {"adaptune identify " + o.spec, brief.str(), {ParameterTable(res.Fit())}, written});
  } catch (const std::exception& e) {
    err << "adaptune identify: cannot write the figures: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!usable) {
    err << o.spec << ": the fit failed: " << res.SolverMessage() << "\n";
    return kExitFailure;
  }
  for (const auto& w : res.warnings) err << "warning: " << w << "\n";
  if (!expected.empty()) {
    const std::vector<std::string> drift = CheckExpected(res.Fit(), expected);
    for (const auto& d : drift) err << o.expect << ": " << d << "\n";
    if (!drift.empty()) return kExitRegression;
    if (!o.json)
      out << "  --expect " << o.expect << ": all " << expected.size()
          << " parameters within tolerance\n";
  }
  return kExitOk;
}

}  // namespace adaptune::cli
