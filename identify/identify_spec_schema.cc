#include "identify/identify_spec_schema.h"

#include <sstream>

#include "data/sim_config_schema.h"
#include "identify/idim.h"
#include "identify/output_error.h"
#include "identify/residual_analysis.h"
#include "identify/serial_chain_identify.h"
#include "models/base_parameters.h"
#include "models/plant.h"

namespace adaptune {

using namespace schema;  // NOLINT: the declarations below read as a table

namespace {

template <class T>
std::string Str(T v) {
  std::ostringstream s;
  s << std::boolalpha << v;
  return s.str();
}

const char* kScale = "a number, or the name of a scalar stored in the run";

}  // namespace

IdentifySchema::IdentifySchema() {
  const BaseParameterOptions base_defaults;
  const FeasibleChainOptions feasible_defaults;
  const IdimOptions idim_defaults;
  const OutputErrorOptions oe_defaults;
  const ResidualAnalysisOptions ra_defaults;

  // ---- model ---------------------------------------------------------------------------------
  base_parameters = {"model.serial_chain.base_parameters",
                     "How the base parameters are found (random samples, QR with pivoting).",
                     {
                         Integer("samples", "random states stacked")
                             .Default(Str(base_defaults.num_samples))
                             .AtLeast(1),
                         Integer("seed", "random seed").Default("1").AtLeast(0),
                         Number("rank_tolerance", "", "relative rank tolerance of the QR")
                             .Default(Str(base_defaults.rank_tolerance))
                             .Above(0),
                     }};
  feasible = {"model.serial_chain.feasible",
              "The physically feasible fit (log-Cholesky links, docs/serial_chain.md).",
              {
                  Flag("enabled", "run it after the least-squares fit").Default("false"),
                  Number("regularisation", "",
                         "pull of the log-Cholesky coordinates towards the start, relative to "
                         "the regressor's mean squared column norm")
                      .Default(Str(feasible_defaults.regularisation))
                      .Within(0, 1e-2),
                  Number("start_eigenvalue_floor", "",
                         "smallest eigenvalue of a start pseudo-inertia, relative to its largest")
                      .Default(Str(feasible_defaults.start_eigenvalue_floor))
                      .Above(0)
                      .Below(1),
                  Integer("max_iterations", "Ceres iterations")
                      .Default(Str(feasible_defaults.max_iterations))
                      .AtLeast(1),
              }};
  serial_chain = {
      "model.serial_chain",
      "A serial arm: base parameters + friction (docs/serial_chain.md).",
      {
          Text("urdf", "robot description (URDF); or dh"),
          Text("dh", "robot description (modified-DH YAML); or urdf"),
          Text("tip_link", "last link of the chain (URDF only)").Default("the URDF's last"),
          Sub("base_parameters", base_parameters, "base-parameter options"),
          Sub("feasible", feasible, "the feasible fit"),
      }};
  model = {"model (map)",
           "A model given as a map instead of a name.",
           {Sub("serial_chain", serial_chain, "a serial arm").Required()}};

  // ---- runs and channels ---------------------------------------------------------------------
  text_file = {"runs.text_files (entry)",
               "A text file of numbers interleaved channel-fastest.",
               {
                   Text("file", "the file (relative to the spec's folder)").Required(),
                   Names("channels", "channel names, in the file's order").Required(),
                   Text("unit", "unit of every channel").Default(""),
               }};
  run = {"runs (entry)",
         "One logged run.",
         {
             Text("file", "the log: CSV or .mat (or text_files)"),
             ListOf("text_files", text_file, "the log as interleaved text files (or file)"),
             Text("label", "name in reports").Default("the file name"),
             Choice("role", {"estimation", "validation"},
                    "estimation: fitted; validation: "
                    "reported only")
                 .Default("estimation"),
             Number("weight", "", "weight of its residuals").Default("1").Above(0),
             Numbers("window_s", "s", "[start, end] of the samples used").Default("all"),
         }};
  axis = {"channels.axes (entry)",
          "The channels of one model axis.",
          {
              Text("position", "position channel").Required(),
              Text("force", "force/torque channel").Required(),
              Any("position_scale", kScale),
              Any("force_scale", kScale),
              Text("unit", "the axis unit (m or rad)").Default("the model's"),
              Text("velocity", "measured velocity channel").Default("differentiated"),
              Number("velocity_scale", "", "factor on the velocity channel (finite, != 0)")
                  .Default("1"),
          }};
  channels = {"channels",
              "Which channels of the runs the fit uses.",
              {Text("time", "time channel (\"\": none, sample_period_s given)").Default("t"),
               ListOf("axes", axis, "one entry per model axis")}};

  // ---- preprocessing -------------------------------------------------------------------------
  const std::vector<FieldDef> filter = {
      Flag("enabled", "filter on"),
      Integer("order", "Butterworth order (zero-phase: applied forwards and backwards)")
          .Within(1, 20),
      Number("cutoff_hz", "Hz", "cut-off (or cutoff_normalised)").Above(0),
      Number("cutoff_normalised", "", "cut-off as a fraction of the Nyquist frequency")
          .Above(0)
          .Below(1),
  };
  lowpass = {"preprocessing.lowpass", "Low-pass of the positions before differentiation.", filter};
  lowpass.fields[0].default_text = "true";
  lowpass.fields[1].default_text = "4";
  lowpass.fields[3].default_text = "0.2";
  force_lowpass = {"preprocessing.force_lowpass",
                   "Low-pass of the forces/torques: present = on; order and cut-off default to "
                   "the position low-pass's.",
                   filter};
  force_lowpass.fields[0].default_text = "true when present";
  trim = {"preprocessing.trim",
          "Samples dropped at each end (filter transients).",
          {Integer("start_samples", "dropped at the start").Default("0").AtLeast(0),
           Integer("end_samples", "dropped at the end").Default("0").AtLeast(0)}};
  preprocessing = {
      "preprocessing",
      "Filtering, differentiation and decimation before the fit (docs/identify.md).",
      {
          Number("sample_period_s", "s", "sample period (0 = from the time channel)")
              .Default("0")
              .AtLeast(0),
          Sub("lowpass", lowpass, "position low-pass"),
          Sub("force_lowpass", force_lowpass, "force low-pass"),
          Sub("trim", trim, "samples dropped"),
          Integer("decimate", "keep every n-th sample (1 = all)").Default("1").AtLeast(1),
          Number("sign_deadband", "m/s or rad/s", "sign(v) = 0 below this |v|")
              .Default("0")
              .AtLeast(0),
          Flag("zoh_force_average", "average the force over the hold interval").Default("false"),
          Flag("drop_repeated_samples", "drop samples with a repeated timestamp").Default("false"),
          Number("snap_time_s", "s", "snap timestamps to this grid (0 = off)")
              .Default("0")
              .AtLeast(0),
          Number("resample_s", "s", "resample irregular timestamps to this grid (0 = off)")
              .Default("0")
              .AtLeast(0),
      }};

  // ---- idim and parameters -------------------------------------------------------------------
  residual_analysis = {
      "residual_analysis",
      "Whiteness and independence tests of the residuals (MATLAB's resid).",
      {Integer("max_lags", "largest lag").Default(Str(ra_defaults.max_lags)).AtLeast(1),
       Number("confidence", "", "of the band and the tests")
           .Default(Str(ra_defaults.confidence))
           .Above(0)
           .Below(1)}};
  const FieldDef covariance =
      Choice("covariance", {"hac", "classical"},
             "hac: heteroscedasticity and autocorrelation consistent; classical: sigma^2 "
             "(X^T X)^-1")
          .Default("hac");
  const FieldDef hac_bandwidth =
      Any("hac_bandwidth_samples", "auto, or the Newey-West bandwidth >= 0 [samples]");
  idim = {"idim",
          "The inverse-model least-squares fit (Ceres).",
          {
              Choice("loss", {"squared", "huber", "cauchy", "soft_l1"}, "robust loss")
                  .Default("squared"),
              Number("loss_scale", "N or N m", "scale of the robust loss").Default("1").Above(0),
              Choice("noise_variance", {"residual_dof", "matlab_std"},
                     "sigma^2 = RSS / (N - p), or MATLAB's std convention")
                  .Default("residual_dof"),
              Number("rank_tolerance", "", "relative singular-value tolerance")
                  .Default(Str(idim_defaults.rank_tolerance))
                  .Above(0)
                  .Below(1),
              Choice("residual_blocks", {"dense", "per_sample"}, "Ceres residual blocks")
                  .Default("dense"),
              Integer("max_iterations", "Ceres iterations")
                  .Default(Str(idim_defaults.max_iterations))
                  .AtLeast(1),
              covariance,
              hac_bandwidth,
              Sub("residual_analysis", residual_analysis, "residual tests"),
          }};
  parameter = {"parameters (per parameter)",
               "Start, bounds and fixing of one model parameter (its unit).",
               {Number("initial", "the parameter's", "start").Default("the model's nominal"),
                Number("lower", "the parameter's", "lower bound"),
                Number("upper", "the parameter's", "upper bound"),
                Flag("fixed", "hold at initial").Default("false")}};

  // ---- oe ------------------------------------------------------------------------------------
  const SimulateSchema& sim = SimulateConfigSchema();
  oe_friction = {"oe.plant.friction (per coordinate)",
                 "The friction of one coordinate of the simulated plant.",
                 {Names("names", "parameter names, one per parameter of the kind")}};
  for (const char* key : {"kind", "smooth_sign_width", "Fc", "Fv", "Fc_neg", "Fv_neg", "Fs", "vs",
                          "sigma0", "sigma1"})
    oe_friction.fields.push_back(*sim.friction.Find(key));
  oe_plant_chain = {
      "oe.plant (model: serial_chain)",
      "A serial arm from a URDF or modified-DH YAML file (docs/serial_chain.md); its parameters "
      "are the standard inertial parameters m_j, mcx_j, ..., Izz_j and the friction fv_j, fc_j, "
      "fo_j.",
      {
          *sim.plant_chain.Find("chain"),
          *sim.plant_chain.Find("gravity_m_s2"),
          *sim.plant_chain.Find("base_parameters"),
          Text("parameters_file",
               "a fitted-parameter file of the chain's idim fit (`adaptune identify -o`): its base "
               "parameters and friction, mapped to the standard parameters nearest the "
               "description's (fixed values and starting values; oe.plant.parameters override)"),
      }};
  std::vector<std::string> oe_models = PlantNames();
  oe_models.push_back("serial_chain");
  oe_plant = {"oe.plant",
              "The plant simulated in the fit.",
              {
                  Choice("model", oe_models, "plant model").Required(),
                  MapOfValues("parameters", "parameter name", Type::kNumber, "the parameter's",
                              "fixed parameter values"),
                  MapOf("friction", "coordinate name", oe_friction, "friction per coordinate"),
                  MapOf("actuators", "input name", sim.actuator, "actuator dynamics per input"),
              },
              "model",
              "",
              {{"serial_chain", &oe_plant_chain}},
              true};
  oe_pd = {"oe.pd",
           "The PD law of excitation joint_pd, u_i = Kp_i (r_i - q_i) + Kd_i (r'_i - q'_i), "
           "sampled at the run's samples and held (docs/output_error.md). The simulator's "
           "pd controller {Kd, Lambda} of a serial chain is Kp = Kd Lambda.",
           {Numbers("Kp", "input unit per coordinate unit (N m/rad for a revolute joint)",
                    "position gain per input, or one for every input")
                .Required(),
            Numbers("Kd", "input unit per coordinate rate unit (N m s/rad)",
                    "velocity gain per input, or one for every input")
                .Required()}};
  cascade = {
      "oe.cascade",
      "The EMPS drive's cascade (excitation: emps_cascade).",
      {Any("kp", "position gain > 0 [1/s], or a run scalar's name"),
       Any("kv", "velocity gain > 0, or a run scalar's name"),
       Any("gtau", "drive gain > 0 [N/V], or a run scalar's name"),
       Number("saturation_V", "V", "command saturation (0 = none)").Default("10").AtLeast(0)}};
  oe_channels = {"oe.channels",
                 "Channels of the simulated outputs and the inputs (or reference and command).",
                 {
                     MapOfValues("outputs", "plant output", Type::kAny, "",
                                 "a channel or {channel, scale} per plant output")
                         .Required(),
                     MapOfValues("inputs", "plant input", Type::kAny, "",
                                 "a channel or {channel, scale} per plant input (open_loop)"),
                     Any("reference",
                         "the position reference channel (emps_cascade), or a map {coordinate: "
                         "channel} over every coordinate (joint_pd)"),
                     MapOfValues("reference_rate", "coordinate", Type::kAny, "",
                                 "the reference's rate per coordinate (joint_pd; default: central "
                                 "differences of the reference)"),
                     MapOfValues("command", "plant input", Type::kAny, "",
                                 "the logged command per input (emps_cascade, joint_pd)"),
                 }};
  oe_estimate = {"oe.estimate (per parameter)",
                 "A parameter to fit: start and bounds.",
                 {Number("initial", "the parameter's", "start")
                      .Default("oe.plant.parameters "
                               "or the nominal"),
                  Number("lower", "the parameter's", "lower bound").Default("the model's"),
                  Number("upper", "the parameter's", "upper bound").Default("the model's")}};
  oe_options = {
      "oe.options",
      "The output-error solver (Ceres Levenberg-Marquardt through the simulated plant).",
      {
          Integer("substeps", "RK4 steps per sample period")
              .Default(Str(oe_defaults.substeps))
              .AtLeast(1),
          Integer("residual_stride", "use every n-th sample")
              .Default(Str(oe_defaults.residual_stride))
              .AtLeast(1),
          Number("command_weight", "(output unit / input unit)^2",
                 "weight of the command residuals (0 = positions only)")
              .Default(Str(oe_defaults.command_weight))
              .AtLeast(0),
          Integer("max_iterations", "Levenberg-Marquardt iterations")
              .Default(Str(oe_defaults.max_iterations))
              .AtLeast(1),
          Number("function_tolerance", "", "Ceres |delta cost| / cost")
              .Default(Str(oe_defaults.function_tolerance))
              .Above(0),
          Number("gradient_tolerance", "", "Ceres projected-gradient max-norm")
              .Default(Str(oe_defaults.gradient_tolerance))
              .Above(0),
          Number("parameter_tolerance", "", "Ceres |delta x| / (|x| + tol)")
              .Default(Str(oe_defaults.parameter_tolerance))
              .Above(0),
          Integer("num_threads", "Ceres threads").Default(Str(oe_defaults.num_threads)).AtLeast(1),
          Flag("compute_covariance", "sigma of the estimates")
              .Default(Str(oe_defaults.compute_covariance)),
          Number("null_space_tolerance", "", "covariance null-space tolerance")
              .Default(Str(oe_defaults.null_space_tolerance)),
          covariance,
          hac_bandwidth,
          Sub("residual_analysis", residual_analysis, "residual tests"),
      }};
  oe = {
      "oe",
      "The output-error fit through the simulated plant (docs/output_error.md).",
      {
          Sub("plant", oe_plant, "the simulated plant").Required(),
          Choice("initial", {"idim", "given"}, "start from the idim fit, or from the given values")
              .Default("given"),
          Choice("excitation", {"open_loop", "emps_cascade", "joint_pd"},
                 "logged inputs, the EMPS cascade driven by the logged reference, or a PD law per "
                 "joint tracking the logged reference (arms)")
              .Default("open_loop"),
          Sub("cascade", cascade, "the cascade's gains (emps_cascade)"),
          Sub("pd", oe_pd, "the PD gains (joint_pd)"),
          Sub("channels", oe_channels, "channels").Required(),
          Number("sample_period_s", "s", "0 = the median spacing of the time channel")
              .Default("0")
              .AtLeast(0),
          MapOfValues("initial_state", "state name", Type::kAny, "",
                      "a number, a channel name or {channel, scale, derivative, "
                      "half_width_samples} per state"),
          Names("estimate_initial_state", "states whose initial value is fitted too"),
          MapOf("estimate", "parameter name", oe_estimate, "the parameters to fit").Required(),
          Sub("options", oe_options, "solver options"),
      }};

  root = {"identify spec",
          "Fit plant parameters to logged runs (docs/identify.md).",
          {
              Text("description", "free text"),
              Choice("method", {"idim", "oe"}, "inverse model (least squares) or output error")
                  .Default("idim"),
              Sub("model", model,
                  "the identification model: a name (docs/identify.md) or {serial_chain: ...}")
                  .OrName(),
              ListOf("runs", run, "the logged runs").Required(),
              Sub("channels", channels, "channels of the runs"),
              Sub("preprocessing", preprocessing, "filtering and decimation"),
              Sub("idim", idim, "the least-squares fit"),
              Sub("oe", oe, "the output-error fit (method: oe, or after idim)"),
              MapOf("parameters", "parameter name", parameter, "start, bounds, fixing"),
          }};
}

const IdentifySchema& IdentifySpecSchema() {
  static const IdentifySchema s;
  return s;
}

}  // namespace adaptune
