#include "cli/design.h"

#include <cmath>
#include <csignal>
#include <exception>
#include <iomanip>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "cli/app.h"
#include "cli/checks.h"
#include "cli/core/design_report.h"
#include "cli/design_ranks.h"
#include "cli/progress.h"
#include "data/atomic_write.h"
#include "data/interrupt.h"
#include "design/design_figures.h"
#include "design/design_run.h"

namespace adaptune::cli {
namespace {

std::string Num(double v, int prec = 5) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  std::ostringstream os;
  os << std::setprecision(prec) << v;
  return os.str();
}

// The brief table (stdout) or the Markdown report.
void PrintReport(const DesignProblem& p, const DesignRunSummary& s, bool md, std::ostream& out) {
  const auto row = [&](std::vector<std::string> cells, const std::vector<int>& widths) {
    if (md) {
      out << "|";
      for (const auto& c : cells) {
        out << " ";
        for (char ch : c) {
          if (ch == '|') out << '\\';
          out << ch;
        }
        out << " |";
      }
      out << "\n";
      return;
    }
    out << "  ";
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i == 0)
        out << std::left << std::setw(widths[i]) << cells[i] << std::right;
      else
        out << std::setw(widths[i]) << cells[i];
    }
    out << "\n";
  };
  const auto rule = [&](int n) {
    if (!md) return;
    out << "|";
    for (int i = 0; i < n; ++i) out << "---|";
    out << "\n";
  };
  const OptimizerSummary& o = s.optimizer;
  if (md) {
    out << "# Design report: " << p.source << "\n\n";
    out << "Base `" << p.base_source << "`, " << p.scenarios.size() << " scenario(s), "
        << p.variables.size() << " variable(s), " << s.constraint_names.size()
        << " constraint(s). Optimiser " << p.optimizer.algorithm << " (seed " << p.optimizer.seed
        << ", " << o.num_starts << " start(s)): " << DesignStatusName(o.status) << " ("
        << o.raw_status << "), " << o.num_evaluations << " evaluations, " << Num(o.time_s, 3)
        << " s on " << s.execution << ".\n\n";
    if (!s.gradient_note.empty()) out << s.gradient_note << ".\n\n";
    out << "## Variables\n\n";
  } else {
    out << p.source << ": " << p.variables.size() << " variable(s), " << p.scenarios.size()
        << " scenario(s), " << s.constraint_names.size() << " constraint(s)\n";
    out << "  optimiser " << p.optimizer.algorithm << ": " << o.BriefReport() << "\n";
    if (!s.gradient_note.empty()) out << "  " << s.gradient_note << "\n";
  }
  const std::vector<int> w4 = {34, 14, 14, 24};
  row({"variable", "baseline", "optimum", "bounds"}, w4);
  rule(4);
  for (std::size_t i = 0; i < p.variables.size(); ++i) {
    const auto& v = p.variables[i];
    row({v.name, Num(s.baseline_values[i], 6), Num(s.optimum_values[i], 6),
         "[" + Num(v.lower, 4) + ", " + Num(v.upper, 4) + "]" + (v.log_scale ? " log" : "")},
        w4);
  }
  if (md)
    out << "\n## Scenarios (objective contribution; "
        << (p.objective.worst_case ? "worst case" : "weighted mean") << ")\n\n";
  const std::vector<int> w3 = {34, 14, 14};
  row({"scenario", "baseline", "optimum"}, w3);
  rule(3);
  const auto value = [](const ScenarioResult& r) {
    if (r.Ok()) return Num(r.value);
    return std::string(r.observer_error.empty() ? "diverged" : "no observer");
  };
  for (std::size_t k = 0; k < p.scenarios.size(); ++k)
    row({p.scenarios[k].name, value(s.baseline.scenarios[k]), value(s.optimum.scenarios[k])}, w3);
  // Why an observer design failed (the same for every point unless a variable changes it).
  for (const auto* point : {&s.baseline, &s.optimum})
    for (const auto& r : point->scenarios)
      if (!r.observer_error.empty()) {
        out << (md ? "\n" : "") << "  " << r.name << " ("
            << (point == &s.baseline ? "baseline" : "optimum") << "): " << r.observer_error << "\n";
      }
  if (!s.constraint_names.empty()) {
    if (md) out << "\n## Constraints (c <= 0 is feasible)\n\n";
    const std::vector<int> w = {58, 12, 12};
    row({"constraint (c <= 0 feasible)", "baseline", "optimum"}, w);
    rule(3);
    for (std::size_t i = 0; i < s.constraint_names.size(); ++i)
      row({s.constraint_names[i], Num(s.baseline.constraints[i], 4),
           Num(s.optimum.constraints[i], 4)},
          w);
  }
  if (md && !s.optimum.poles.empty()) {
    out << "\n## Poles of the optimum\n\n";
    for (const auto& pc : s.optimum.poles) {
      out << "t = " << Num(pc.t_s) << " s: ";
      if (!pc.ok) {
        out << "not analysed (" << pc.error << ")\n\n";
        continue;
      }
      out << pc.analysis.BriefReport() << "\n\n| pole [rad/s] | zeta | kind |\n|---|---|---|\n";
      for (const auto& pole : pc.analysis.poles)
        out << "| " << Num(pole.re, 6) << (pole.im < 0 ? " - " : " + ") << Num(std::abs(pole.im), 6)
            << "j | " << Num(pole.damping_ratio, 3) << " | " << StateKindName(pole.kind)
            << (pole.structural_zero ? " (structural zero)" : "") << " |\n";
      out << "\n";
    }
  }
  if (md && !o.history.empty()) {
    out << "## Objective history\n\n| evaluation | objective | best feasible |\n|---|---|---|\n";
    for (const auto& h : o.history)
      out << "| " << h.evaluation << " | " << Num(h.objective) << " | " << Num(h.best_feasible)
          << " |\n";
    out << "\n";
  }
  out << (md ? "\n**Objective**: " : "  objective: ") << Num(s.baseline.objective, 6)
      << " (baseline) -> " << Num(s.optimum.objective, 6) << " (optimum), ratio " << Num(s.ratio, 4)
      << (s.optimum.feasible ? ", feasible" : ", NOT feasible") << "\n";
}

// The reports, the designed config (every output or none), the report on stdout and the figures;
// kExitBadInput when the figures cannot be written.
int WriteDesignOutputs(const DesignOptions& o, const DesignProblem& problem,
                       const DesignRunSummary& s, std::ostream& out, std::ostream& err) {
  const nlohmann::json report = DesignReportJson(problem, s);
  std::vector<OutputFile> files;
  if (!o.report.empty()) files.push_back({o.report, report.dump(2) + "\n"});
  if (!o.markdown.empty()) {
    std::ostringstream md;
    PrintReport(problem, s, true, md);
    files.push_back({o.markdown, md.str()});
  }
  if (s.IsSolutionUsable() && !o.output.empty()) {
    files.push_back({o.output, DesignedConfigYaml(problem, s, FileProvenance(o.problem))});
  }
  WriteAllOrNothing(files);
  std::ostringstream text;
  PrintReport(problem, s, false, text);
  if (o.json)
    out << report.dump(2) << "\n";
  else
    out << text.str();
  try {
    std::vector<std::string> written;
    for (const auto& f : files) written.push_back(f.path);
    WriteFigureOutputs(o.figures, [&] { return DesignFigures(problem, s); },
                       {"adaptune design " + o.problem, text.str(), {}, written});
  } catch (const std::exception& e) {
    err << "adaptune design: cannot write the figures: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

// Refuses a design whose simulations (scenarios x evaluations, each estimated from the base
// config) would take more than the limits allow.
void CheckDesignWork(const DesignProblem& p, const WorkLimits& limits) {
  const SimulationConfig base = BuildConfig(p, p.BaselineValues(), nullptr);
  // The optimiser's budget, plus the baseline and the optimum evaluated for the report.
  const double evaluations = p.optimizer.max_evaluations + 2.0;
  SimulationOptions o = base.options;
  if (p.constraints.contraction.Enabled()) o.log_every = 1;  // it reads every cycle's log row
  CheckSimulationWork(p.source, o, limits, evaluations * static_cast<double>(p.scenarios.size()),
                      std::to_string(p.scenarios.size()) +
                          " scenario(s) x (optimizer.max_evaluations " +
                          std::to_string(p.optimizer.max_evaluations) + " + 2)");
}

}  // namespace

void SetupDesign(CLI::App& app, DesignOptions& o) {
  app.add_option("problem", o.problem, "design problem (YAML, docs/design.md)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--set", o.overrides,
                 "override a problem field, KEY=VALUE in the field's unit (repeatable), e.g. "
                 "--set optimizer.max_evaluations=50")
      ->allow_extra_args(false);
  app.add_option("-o,--output", o.output,
                 "write the designed controller config (a simulate config with a design: block)");
  app.add_option("--report", o.report, "write the JSON report");
  app.add_option("--markdown", o.markdown, "write the Markdown report");
  app.add_flag("--json", o.json, "print the JSON report instead of the table");
  app.add_flag("-q,--quiet", o.quiet, "no progress line on stderr");
  AddWorkLimitOptions(app, o.limits);
  app.add_flag("--progress", o.progress,
               "show the progress line on stderr even when it is not a terminal");
  AddFigureOptions(app, o.figures);
  app.footer(
      "Example (thesis §4.4, motor/end-effector weighting):\n"
      "  adaptune design data/examples/design_xy_flex_weighting.yaml -o weighting.yaml\n"
      "  adaptune simulate weighting.yaml\n"
      "Exit codes: 0 ok, 1 no feasible design found (reports written, no controller config), 2 "
      "bad input or usage, 4 setup error: the solver module could not be loaded, 130/143 "
      "stopped by SIGINT/SIGTERM (the best point so far written, labelled interrupted).");
}

namespace {

// Every process of the run: reads the problem, then runs the optimiser in step with the others
// (one process without MPI). Rank 0 alone checks and writes the outputs and prints; `out` and `err`
// are silent streams on the other ranks.
int RunDesignOnRanks(const DesignOptions& o, const DesignRanks& ranks, std::ostream& out,
                     std::ostream& err) {
  const bool writer = ranks.rank() == 0;
  // The problem file is read on every rank (on another node it may be missing): a failure on any
  // rank ends every rank, with that rank's message.
  std::optional<DesignProblem> loaded;
  std::exception_ptr setup_error;
  try {
    loaded.emplace(LoadDesignProblem(o.problem, o.overrides));
    // Before the (long) run: a path that cannot be written is a usage error (exit 2).
    if (writer) {
      if (!o.output.empty()) CheckOutputPath("-o", o.output);
      if (!o.report.empty()) CheckOutputPath("--report", o.report);
      if (!o.markdown.empty()) CheckOutputPath("--markdown", o.markdown);
      CheckDesignWork(*loaded, o.limits);
      CheckFigureOutputs(o.figures);
    }
  } catch (...) {
    setup_error = std::current_exception();
  }
  try {
    ranks.RethrowFirstError(setup_error);
  } catch (...) {
    // Every process fails here together. Rank 0 reports it before any process exits: the MPI
    // launcher ends the whole job at the first non-zero exit, which could cut rank 0 off before
    // it printed the message.
    const int code = ReportError(std::current_exception(), err);
    ranks.Barrier();
    return code;
  }
  const DesignProblem& problem = *loaded;
  DesignRunOptions ro;
  ro.executor = ranks.Executor(problem.threads);
  ProgressLine line(err);
  if (writer && ShowProgress(o.progress, o.quiet))
    ro.progress = [&line, &problem](const OptimizerProgress& p) {
      line.Update(ProgressText(p.num_evaluations, problem.optimizer.max_evaluations,
                               p.best_objective, p.elapsed_s, problem.optimizer.max_time_s));
    };
  // SIGINT / SIGTERM stop the optimiser at its next evaluation (on every rank at the same one);
  // the best point so far is then written like a finished design, labelled interrupted.
  const InterruptScope interrupt_scope;
  const DesignRunSummary s = adaptune::RunDesign(problem, ro);
  line.Finish();
  if (writer) {
    const int code = WriteDesignOutputs(o, problem, s, out, err);
    if (code != kExitOk) return code;
  }
  if (s.optimizer.interrupted) {
    err << "design: " << s.optimizer.message << "; outputs labelled interrupted\n";
    return InterruptSignal() == SIGTERM ? kExitTerminated : kExitInterrupted;
  }
  if (!s.IsSolutionUsable()) {
    err << "design: no usable feasible design (" << s.optimizer.message << ")"
        << (o.output.empty() ? "" : "; " + o.output + " not written") << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

int RunDesign(const DesignOptions& o, std::ostream& out, std::ostream& err) {
  const DesignRanks ranks;
  if (ranks.rank() == 0) return RunDesignOnRanks(o, ranks, out, err);
  // The other ranks end as rank 0 does (the exit codes of cli/app.cc), without a word: rank 0
  // prints the message.
  std::ostream silent(nullptr);
  try {
    return RunDesignOnRanks(o, ranks, silent, silent);
  } catch (const std::invalid_argument&) {
    return kExitBadInput;
  } catch (const SolverModuleError&) {
    return kExitSetup;
  } catch (const std::exception&) {
    return kExitFailure;
  }
}

}  // namespace adaptune::cli
