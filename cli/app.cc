#include "cli/app.h"

#include <CLI/CLI.hpp>
#include <exception>

#include "cli/checks.h"
#include "cli/design.h"
#include "cli/emit.h"
#include "cli/excite.h"
#include "cli/identify.h"
#include "cli/observer.h"
#include "cli/pipeline.h"
#include "cli/poles.h"
#include "cli/schema.h"
#include "cli/simulate.h"
#include "data/yaml_reader.h"
#include "design/optimizer.h"

#ifndef ADAPTUNE_VERSION
#define ADAPTUNE_VERSION "0.0.0"
#endif

namespace adaptune::cli {

int Run(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{
      "adaptune: identify plant parameters, design and check adaptive/PD controllers for servo "
      "axes and robots.",
      "adaptune"};
  app.set_version_flag("--version", std::string("adaptune ") + ADAPTUNE_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Run `adaptune <subcommand> --help` for a worked example.\n"
      "Exit codes: 0 ok, 1 solver/simulation failure (also: design found no feasible point), 2 bad "
      "input or usage, 3 regression check failed, 4 setup error (the solver module could not be "
      "loaded).");

  SimulateOptions sim;
  CLI::App* simulate = app.add_subcommand(
      "simulate", "closed-loop simulation of a plant under PD or Slotine-Li adaptive control");
  SetupSimulate(*simulate, sim);

  IdentifyOptions identify;
  CLI::App* identify_cmd = app.add_subcommand(
      "identify", "fit plant parameters to logged runs (inverse model or output error, Ceres)");
  SetupIdentify(*identify_cmd, identify);

  PolesOptions poles;
  CLI::App* poles_cmd = app.add_subcommand(
      "poles", "frozen-time closed-loop poles at a point of the desired trajectory");
  SetupPoles(*poles_cmd, poles);

  ObserverOptions observer;
  CLI::App* observer_cmd = app.add_subcommand(
      "observer", "steady-state Kalman one-step-ahead observer gains per axis (dlqe)");
  SetupObserver(*observer_cmd, observer);

  DesignOptions design;
  CLI::App* design_cmd = app.add_subcommand(
      "design", "controller design: optimise simulated tracking error under pole constraints");
  SetupDesign(*design_cmd, design);

  EmitOptions emit;
  CLI::App* emit_cmd = app.add_subcommand(
      "emit",
      "controller gains as ros2_control (pid/JTC), C header, YAML; fitted friction as URDF/MuJoCo");
  SetupEmit(*emit_cmd, emit);

  ExciteOptions excite;
  CLI::App* excite_cmd = app.add_subcommand(
      "excite",
      "excitation trajectory for a serial arm: Fourier coefficients minimising the "
      "base regressor's condition number within the joint limits");
  SetupExcite(*excite_cmd, excite);

  PipelineOptions pipeline;
  CLI::App* pipeline_cmd = app.add_subcommand(
      "pipeline", "logged run -> identify -> design -> emit and poles, in one reproducible run");
  SetupPipeline(*pipeline_cmd, pipeline);

  SchemaOptions schema_options;
  CLI::App* schema_cmd = app.add_subcommand(
      "schema", "the schema of a config file: JSON Schema for editors, or the reference page");
  SetupSchema(*schema_cmd, schema_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    out << app.help(e.what() == std::string() ? "" : "", CLI::AppFormatMode::Normal);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    // --help on a subcommand, --version and real usage errors all arrive here.
    std::ostringstream o, er;
    const int code = app.exit(e, o, er);
    out << o.str();
    err << er.str();
    if (code != 0) err << DidYouMean(app, argc, argv);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  try {
    if (simulate->parsed()) return RunSimulate(sim, out, err);
    if (poles_cmd->parsed()) return RunPoles(poles, out, err);
    if (observer_cmd->parsed()) return RunObserver(observer, out, err);
    if (design_cmd->parsed()) return RunDesign(design, out, err);
    if (emit_cmd->parsed()) return RunEmit(emit, out, err);
    if (identify_cmd->parsed()) return RunIdentify(identify, out, err);
    if (pipeline_cmd->parsed()) return RunPipeline(pipeline, out, err);
    if (excite_cmd->parsed()) return RunExcite(excite, out, err);
    if (schema_cmd->parsed()) return RunSchema(schema_options, out, err);
  } catch (const std::exception&) {
    return ReportError(std::current_exception(), err);
  }
  return kExitBadInput;
}

int ReportError(const std::exception_ptr& error, std::ostream& err) {
  try {
    std::rethrow_exception(error);
  } catch (const std::invalid_argument& e) {
    err << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const SolverModuleError& e) {
    err << "error: setup: " << e.what() << "\n";
    return kExitSetup;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace adaptune::cli
