#include "cli/identify.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cli/app.h"
#include "cli/checks.h"
#include "cli/core/identify_runs.h"
#include "cli/progress.h"
#include "data/atomic_write.h"
#include "data/csv.h"
#include "data/mat.h"
#include "identify/identify_figures.h"
#include "identify/identify_spec.h"

namespace adaptune::cli {
namespace {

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

// The columns of PrintParameters, then the other covariance's sigma (the classical one beside a
// HAC `sigma`, the HAC one beside a classical `sigma`) and the 95 % interval (always from the
// HAC sigma); `key` is the option that chooses (idim.covariance, oe.options.covariance).
void PrintParametersWithHac(const ParameterFit& fit, const char* key, std::ostream& out) {
  if (fit.covariance_hac.size() == 0) return PrintParameters(fit, out);
  const bool hac = fit.sigma_method == "hac";
  char buf[320];
  std::snprintf(buf, sizeof(buf), "  %-10s %17s %13s %9s  %-6s %15s  %s\n", "parameter", "value",
                "sigma", "sigma %", "unit", hac ? "sigma classical" : "sigma HAC", "95 % CI (HAC)");
  out << buf;
  for (const auto& p : fit.parameters) {
    std::snprintf(buf, sizeof(buf), "  %-10s %17.10g %13.6g %9.4f  %-6s %15.6g  [%.8g, %.8g]%s\n",
                  p.name.c_str(), p.value, p.sigma, p.SigmaPercent(), p.unit.c_str(),
                  hac ? p.sigma_classical : p.sigma_hac, p.ci95_low, p.ci95_high,
                  p.fixed ? " (fixed)" : (p.at_bound ? " (at bound)" : ""));
    out << buf;
  }
  if (hac)
    std::snprintf(buf, sizeof(buf),
                  "  sigma: HAC (%s: hac), Newey-West, Bartlett bandwidth %.3g "
                  "samples; sigma classical assumes white residuals\n",
                  key, fit.hac_bandwidth);
  else
    std::snprintf(buf, sizeof(buf),
                  "  sigma: classical, assumes white residuals (%s: classical); "
                  "sigma HAC: Newey-West, Bartlett bandwidth %.3g samples\n",
                  key, fit.hac_bandwidth);
  out << buf;
}

// "whiteness ok (2 of 25 lags outside the 99 % band, p 0.31); input independence ok (...)".
std::string ResidualVerdict(const ResidualAnalysis& a) {
  char buf[400];
  const CorrelationTest& w = a.whiteness;
  std::string s;
  std::snprintf(buf, sizeof(buf), "whiteness %s (%d of %d lags outside the %.0f %% band, p %.3g)",
                w.passes ? "ok" : "FAILS", w.lags_outside, w.Lags(), 100.0 * a.confidence,
                w.p_value);
  s = buf;
  if (a.worst_input >= 0) {
    const CorrelationTest& x = a.independence[static_cast<std::size_t>(a.worst_input)];
    int outside = 0, lags = 0;
    for (const auto& t : a.independence) {
      outside += t.lags_outside;
      lags += t.Lags();
    }
    std::snprintf(buf, sizeof(buf),
                  "; input independence %s (%d of %d lags outside over %zu inputs; worst %s, "
                  "p %.3g Bonferroni)",
                  a.independent ? "ok" : "FAILS", outside, lags, a.independence.size(),
                  x.input.c_str(), a.independence_p);
    s += buf;
  }
  return s;
}

plot::ReportTable ParameterTable(const ParameterFit& fit) {
  plot::ReportTable t;
  t.caption = "Parameters";
  const bool hac = fit.sigma_method == "hac";
  t.header = {"parameter",     "value", "sigma", "sigma [%]", hac ? "sigma classical" : "sigma HAC",
              "95 % CI (HAC)", "unit",  "note"};
  char buf[96];
  for (const auto& p : fit.parameters) {
    std::vector<std::string> row = {p.name};
    for (const double v : {p.value, p.sigma}) {
      std::snprintf(buf, sizeof(buf), "%.6g", v);
      row.push_back(buf);
    }
    std::snprintf(buf, sizeof(buf), "%.3f", p.SigmaPercent());
    row.push_back(buf);
    std::snprintf(buf, sizeof(buf), "%.6g", hac ? p.sigma_classical : p.sigma_hac);
    row.push_back(buf);
    std::snprintf(buf, sizeof(buf), "[%.6g, %.6g]", p.ci95_low, p.ci95_high);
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
  PrintParametersWithHac(s.fit, "oe.options.covariance", out);
  for (const auto& r : res.runs) {
    for (const auto& q : r.quality) {
      std::snprintf(buf, sizeof(buf),
                    "  %-11s %s (simulated): relative error %.4f %%, fit %.4f %%, residual rms "
                    "%.5g %s\n",
                    r.validation ? "validation" : "estimation", q.signal.c_str(),
                    q.relative_error_pct, q.fit_pct, q.residual_rms, q.unit.c_str());
      out << buf;
      if (q.analysed) out << "              residuals: " << ResidualVerdict(q.residuals) << "\n";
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
  PrintParametersWithHac(s.fit, "idim.covariance", out);
  out << SerialChainBrief(spec, res);
  for (const auto& r : res.runs) {
    for (const auto& q : r.quality) {
      std::snprintf(buf, sizeof(buf),
                    "  %-11s %s: relative error %.4f %%, fit %.3f %%, residual rms %.5g %s\n",
                    r.validation ? "cross-test" : "estimation", q.signal.c_str(),
                    q.relative_error_pct, q.fit_pct, q.residual_rms, q.unit.c_str());
      out << buf;
      if (q.analysed) out << "              residuals: " << ResidualVerdict(q.residuals) << "\n";
    }
  }
  for (const auto& w : res.warnings) out << "  warning: " << w << "\n";
  std::snprintf(buf, sizeof(buf),
                "  time: load %.3g s, preprocess %.3g s, solve %.3g s, validate %.3g s\n",
                res.load_s, res.preprocess_s, res.solve_s, res.validate_s);
  out << buf;
}

// The format of a --residuals file by its extension: "csv" or "mat"; else bad input (exit 2).
std::string SeriesFormat(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".csv" || ext == ".mat") return ext.substr(1);
  throw std::invalid_argument("--residuals " + path + ": extension '" + ext +
                              "'; expected .csv or .mat");
}

// The bytes of the series file: CSV text, or MAT 5 written beside the target and read back (the
// MAT writer writes files only), so that the series joins the all-or-nothing write.
std::string SeriesContents(const LoggedRun& series, const std::string& path) {
  if (SeriesFormat(path) == "csv") return FormatCsv(series);
  const std::string tmp = AtomicTempPath(path) + ".series.mat";
  WriteMat(series, tmp);
  std::ifstream in(tmp, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  return bytes.str();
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
  app.add_option("--residuals", o.residuals,
                 "idim: write the measured, predicted and residual force/torque of every run and "
                 "axis (.csv or .mat; columns run, validation, axis, t [s], measured, predicted, "
                 "residual)");
  app.add_flag("--json", o.json, "print the report JSON on stdout instead of the brief report");
  AddFigureOptions(app, o.figures);
  AddMaxStepsOption(app, o.max_steps);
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
  SelectRuns(spec, o.runs, o.validate, "--run", "--validate");
  spec.oe.options.max_steps = o.max_steps;
  std::vector<ExpectedParameter> expected;
  if (!o.expect.empty()) expected = LoadExpectedParameters(o.expect, o.rtol);
  if (!o.output.empty()) CheckOutputPath("-o", o.output);
  if (!o.report.empty()) CheckOutputPath("--report", o.report);
  if (!o.residuals.empty()) {
    CheckOutputPath("--residuals", o.residuals);
    SeriesFormat(o.residuals);
  }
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
  // All or none: a fitted file is never left without its report and series.
  std::vector<OutputFile> files;
  try {
    if (usable && !o.output.empty()) files.push_back({o.output, FittedParametersYaml(spec, res)});
    if (!o.report.empty()) files.push_back({o.report, report});
    if (usable && !o.residuals.empty())
      files.push_back({o.residuals, SeriesContents(PredictionSeries(res), o.residuals)});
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
