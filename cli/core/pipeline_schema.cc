#include "cli/core/pipeline_schema.h"

namespace adaptune {

using namespace schema;  // NOLINT: the declarations below read as a table

namespace {

// A step's `set:` overrides of its input file.
FieldDef SetField(const std::string& file) {
  return MapOfValues("set", "dotted path of the " + file, Type::kAny, "",
                     "overrides of the " + file +
                         ", applied in file order like --set PATH=VALUE "
                         "(VALUE is any YAML)");
}

// The controller config of emit and poles: only without a design step.
FieldDef ControllerConfig() {
  return Text("config",
              "the controller config (a simulate config, relative to the pipeline file), only "
              "without a design step (which gives controller.yaml)")
      .Default("required without a design step");
}

// A list of names from `choices` (or one name).
FieldDef NamesOf(std::string key, std::vector<std::string> choices, std::string doc) {
  FieldDef f = Names(std::move(key), std::move(doc));
  f.choices = std::move(choices);
  return f;
}

}  // namespace

PipelineSchema::PipelineSchema() {
  simulate = {"simulate",
              "One logged simulation (`adaptune simulate`).",
              {
                  Text("config",
                       "the simulate config (relative to the pipeline file; its fields: "
                       "docs/config/simulate.md)")
                      .Required(),
                  SetField("simulate config"),
                  Choice("log_format", {"csv", "mat"}, "OUTDIR/log.csv or log.mat").Default("csv"),
              }};
  identify = {
      "identify",
      "The identification (`adaptune identify`), of the simulated log when there is a "
      "simulate step.",
      {
          Text("spec", "the identify spec (relative to the pipeline file; docs/identify.md)")
              .Required(),
          SetField("identify spec"),
          Text("log_field",
               "the spec field that receives the simulated log's path (only with a "
               "simulate step)")
              .Default("runs.0.file"),
          Text("expect", "expected parameters (as identify --expect): exit 3 on drift"),
          Number("rtol", "", "default relative tolerance of the expect entries")
              .Default("the expect file's")
              .AtLeast(0),
      }};
  design = {"design",
            "The controller design (`adaptune design`), on the fitted parameters when there is an "
            "identify step.",
            {
                Text("problem",
                     "the design problem (relative to the pipeline file; its fields: "
                     "docs/config/design.md)")
                    .Required(),
                SetField("design problem"),
                Names("fitted_parameters",
                      "where the fitted values go: controller (controller.model_parameters) and/or "
                      "plant (plant.parameters) of the base; [] for neither; only with an identify "
                      "step")
                    .Default("[controller, plant] with an identify step, else []"),
                Number("expect_objective_max", "",
                       "the largest accepted optimum objective (finite; dimensionless, as the "
                       "problem's objective): exit 3 when larger"),
            }};
  emit = {"emit",
          "The designed (or given) controller in deployable formats (`adaptune emit`).",
          {
              NamesOf("formats", {"yaml", "ros2_control", "header"},
                      "output formats, each at most once")
                  .Default("[yaml, ros2_control, header]"),
              Text("name", "ROS node name / C identifier prefix").Default("adaptune_controller"),
              ControllerConfig(),
              SetField("controller config"),
          }};
  poles = {"poles",
           "Frozen-time closed-loop poles of the designed (or given) controller (`adaptune "
           "poles`).",
           {
               Numbers("at_s", "s", "frozen times, one analysis each").Required().AtLeast(0),
               Choice("mode", {"pd", "adaptation-off", "adaptive"}, "as poles --mode")
                   .Default("adaptive"),
               Flag("design_model", "as poles --design-model").Default("false"),
               Flag("sampled", "as poles --sampled").Default("false"),
               ControllerConfig(),
               SetField("controller config"),
           }};
  root = {"pipeline file",
          "The commissioning loop simulate -> identify -> design -> emit -> poles: any subset of "
          "the steps, run in that order (docs/pipeline.md).",
          {
              Text("description", "free text"),
              Sub("simulate", simulate, "the simulate step"),
              Sub("identify", identify, "the identify step"),
              Sub("design", design, "the design step"),
              Sub("emit", emit, "the emit step"),
              Sub("poles", poles, "the poles step"),
          }};
}

const PipelineSchema& PipelineFileSchema() {
  static const PipelineSchema s;
  return s;
}

}  // namespace adaptune
