#include "data/sim_config_schema.h"

#include "models/plant.h"

namespace adaptune {

using namespace schema;  // NOLINT: the declarations below read as a table

namespace {

std::vector<std::string> PlantModels() {
  std::vector<std::string> names = PlantNames();
  names.push_back("serial_chain");
  return names;
}

const char* kForceUnit = "N or N m (the coordinate's)";

}  // namespace

SimulateSchema::SimulateSchema() {
  // ---- plant ---------------------------------------------------------------------------------
  friction = {
      "friction (per coordinate)",
      "The friction of one plant coordinate (models/friction.h). Force values are in the "
      "coordinate's force unit: N for a linear coordinate, N m for a rotary one.",
      {
          Choice("kind", {"none", "coulomb", "coulomb_viscous", "asymmetric", "stribeck", "lugre"},
                 "friction model")
              .Default("the plant's"),
          Choice("shape", {"exponential", "gaussian"},
                 "Stribeck curve: exp(-|v|/vs) or exp(-(v/vs)^2)")
              .Default("exponential"),
          Number("smooth_sign_width", "m/s or rad/s",
                 "velocity over which sign(v) is smoothed by tanh (0 = exact sign)")
              .AtLeast(0),
          Number("Fc", kForceUnit, "Coulomb level"),
          Number("Fv", "N s/m or N m s/rad", "viscous coefficient"),
          Number("Fc_neg", kForceUnit, "Coulomb level for v < 0 (kind asymmetric)"),
          Number("Fv_neg", "N s/m or N m s/rad", "viscous coefficient for v < 0"),
          Number("Fs", kForceUnit, "static (breakaway) level (stribeck, lugre)"),
          Number("vs", "m/s or rad/s", "Stribeck velocity"),
          Number("sigma0", "N/m or N m/rad", "LuGre bristle stiffness"),
          Number("sigma1", "N s/m or N m s/rad", "LuGre bristle damping"),
          Flag("harmonic", "add a position-periodic term Fh sin(2 pi q / period + phase)")
              .Default("false"),
          Number("Fh", kForceUnit, "amplitude of the position-periodic term"),
          Number("harmonic_period", "m or rad", "period of the position-periodic term"),
          Number("harmonic_phase", "rad", "phase of the position-periodic term"),
          Flag("offset", "add a constant offset Fo").Default("false"),
          Number("Fo", kForceUnit, "constant offset"),
      }};
  actuator = {
      "actuator (per input)",
      "Actuator dynamics between the commanded and the applied input.",
      {
          Flag("lag", "second-order lag omega^2 / (s^2 + 2 zeta omega s + omega^2)")
              .Default("false"),
          Number("omega_rad_s", "rad/s", "lag bandwidth").Above(0),
          Number("zeta", "", "lag damping ratio").AtLeast(0),
          Number("saturation", "N or N m (the input's)", "|input| limit (0 = none)").AtLeast(0),
      }};
  sensor = {
      "sensor (per coordinate)",
      "Measurement of one coordinate at the control instants.",
      {
          Number("resolution", "m or rad", "encoder quantisation step (0 = none)")
              .Default("0")
              .AtLeast(0),
          Number("noise_std", "m or rad", "white position noise, standard deviation")
              .Default("0")
              .AtLeast(0),
          Number("velocity_noise_std", "m/s or rad/s", "white velocity noise, standard deviation")
              .Default("0")
              .AtLeast(0),
      }};
  base_parameters = {"plant.base_parameters",
                     "How the chain's base parameters are found (random samples, QR with "
                     "pivoting).",
                     {
                         Integer("samples", "random states stacked").AtLeast(1),
                         Integer("seed", "random seed").Default("1").AtLeast(0),
                         Number("rank_tolerance", "", "relative rank tolerance of the QR").Above(0),
                     }};
  plant_chain = {"plant (model: serial_chain)",
                 "A serial arm from a URDF or modified-DH YAML file (docs/serial_chain.md).",
                 {
                     Text("chain", "robot description: FILE.urdf or FILE_dh.yaml").Required(),
                     Numbers("gravity_m_s2", "m/s^2", "gravity vector in the base frame")
                         .Default("[0, 0, -9.81]"),
                     Sub("base_parameters", base_parameters, "base-parameter options"),
                 }};
  plant = {"plant",
           "The simulated (\"true\") system.",
           {
               Choice("model", PlantModels(), "plant model (models/plant_registry.h)").Required(),
               Any("parameters",
                   "plant parameters: a list in the model's order or a map {NAME: value} (SI, "
                   "the units of `adaptune simulate --list-parameters`)"),
               Text("parameters_file",
                    "a fitted-parameter file written by `adaptune identify -o` (only the names "
                    "the plant has are taken)"),
               MapOf("friction", "coordinate name", friction, "friction per coordinate"),
               MapOf("actuators", "input name", actuator, "actuator dynamics per input"),
               MapOf("sensors", "coordinate name", sensor, "sensor model per coordinate"),
               Numbers("initial_state", "SI (the state's)",
                       "initial state (positions, velocities, internal states)")
                   .Default("at rest at the trajectory's start"),
           },
           "model",
           "",
           {{"serial_chain", &plant_chain}},
           true};

  // ---- controller ------------------------------------------------------------------------
  gains = {
      "controller.gains",
      "One of three forms: {omega0_rad_s, beta[, working_point]} (Kp = omega0^2 x inertia, "
      "Kd = 2 beta omega0 x inertia), {Kd, Lambda} (Kp = Lambda Kd) or {Kp, Kd}. One value "
      "per axis, or one for every axis.",
      {
          Numbers("omega0_rad_s", "rad/s", "closed-loop bandwidth per axis").Above(0),
          Numbers("beta", "", "damping ratio per axis").Above(0),
          Numbers("working_point", "m or rad", "configuration at which the model inertia is taken")
              .Default("the trajectory's start"),
          Numbers("Kp", "N/m or N m/rad", "position gain per axis").AtLeast(0),
          Numbers("Kd", "N s/m or N m s/rad", "velocity gain per axis").Above(0),
          Numbers("Lambda", "1/s", "sliding-surface slope per axis").AtLeast(0),
      }};
  const std::vector<FieldDef> slotine_li_common = {
      Sub("gains", gains, "PD gains").Required(),
      Numbers("motor_weight", "", "weight of the motor-side measurement in the feedback")
          .Default("1")
          .AtLeast(0),
      Numbers("end_effector_weight", "", "weight of the end-effector measurement")
          .Default("0")
          .AtLeast(0),
  };
  slotine_li = {"controller (type: slotine_li)",
                "The Slotine–Li adaptive controller (slotine-li.md eq. 2.9–2.11).",
                slotine_li_common};
  slotine_li.fields.push_back(
      Numbers("gamma_inv", "",
              "adaptation gains Gamma^-1 (>= 0, the parameter's unit^2 per (force unit^2 s)), "
              "one per model parameter (or one for all of a chain)")
          .Required());
  slotine_li.fields.push_back(
      Any("initial_estimates",
          "initial parameter estimates: a list, a map {NAME: value}, or {fraction: f, NAME: "
          "value, ...} (f times the model parameters, then named values); default: the model "
          "parameters (100 %)"));
  pd = {"controller (type: pd)", "PD control: the Slotine–Li law with the estimates frozen.",
        slotine_li_common};
  pd.fields.push_back(
      Number("friction_compensation", "", "fraction of the model's friction fed forward (0 = none)")
          .Default("0")
          .AtLeast(0));

  kinematic_third_order = {
      "kinematic (type: third_order_pid)",
      "",
      {Numbers("Lambda", "1/s", "pole of (d/dt + Lambda)^3 per axis").Required().Above(0)}};
  kinematic_pid = {"kinematic (type: pid)",
                   "",
                   {
                       Numbers("P", "1/s^2", "proportional gain per axis").Required().AtLeast(0),
                       Numbers("D", "1/s", "derivative gain per axis").Required().AtLeast(0),
                       Numbers("I", "1/s^3", "integral gain per axis").Required().AtLeast(0),
                   }};
  kinematic = {
      "controller.kinematic",
      "The kinematic block: the desired acceleration from the tracking error "
      "(rfpt.md §1).",
      {Choice("type", {"third_order_pid", "pid"}, "kinematic block").Default("third_order_pid")},
      "type",
      "third_order_pid",
      {{"third_order_pid", &kinematic_third_order}, {"pid", &kinematic_pid}}};
  tuning = {
      "controller.tuning",
      "Adaptive tuning of A (rfpt.md §2.3).",
      {
          Number("alpha_per_s", "1/s", "tuning rate alpha").Above(0),
          Integer("wait_cycles", "control cycles between tuning steps").AtLeast(3),
          Number("eps_goal", "", "target of the contraction estimate sigma(eps_est)")
              .Above(-1)
              .Below(0),
          Number("eps_denominator", "", "regularisation of the estimate's denominator").AtLeast(0),
          Choice("estimator", {"input_ratio", "sensitivity"},
                 "eps_est from the ratio of input differences (the reconstruction), or the slope "
                 "of the deformation with the measured plant sensitivity")
              .Default("input_ratio"),
          Number("sensitivity_window_s", "s",
                 "forgetting time of the sensitivity estimate (estimator: sensitivity)")
              .Default("2")
              .Above(0),
      }};
  safe_region = {"controller.safe_region",
                 "The underactuated cart + pendulums' safe-region logic (rfpt.md §5.4).",
                 {
                     Number("C_per_s", "1/s", "return rate").Above(0),
                     Numbers("q1_range_rad", "rad", "[min, max] of the safe region"),
                     Number("target_rad", "rad", "target angle"),
                 }};
  grid = {"controller.grid",
          "The SVD grid of the MIMO FPT controller (rfpt.md §3).",
          {
              Any("axes", "two axis indices spanning the grid"),
              Integer("nodes", "nodes per grid axis").Within(2, 101),
              Numbers("range", "the coordinate's", "[min, max] of the grid"),
              Flag("periodic", "the grid wraps around"),
              Number("gamma", "1/unit^2", "Gaussian interpolation width").Above(0),
          }};
  reduction = {"controller.reduction",
               "Reduced desired acceleration (off by default).",
               {
                   Number("xi_a_shape", "", "shape factor (0 = off)").AtLeast(0),
                   Number("eps1", "acceleration unit", "inner threshold").Above(0),
                   Number("eps2", "acceleration unit", "outer threshold").Above(0),
               }};
  const std::vector<FieldDef> rfpt_transformation = {
      Choice("deformation", {"siso", "none"},
             "siso: component-wise RFPT; none: the non-adaptive baseline")
          .Default("siso"),
      Choice("squash", {"tanh", "sigmoid"}, "the transformation's squashing function")
          .Default("tanh"),
      Number("K", "acceleration unit", "Kctrl (finite, != 0)"),
      Number("B", "", "Bctrl: +1 or -1 with sign(B K) = -1"),
      Number("A", "1 / acceleration unit", "Actrl").Above(0),
      Any("deform_axes", "a list of true/false per axis: which axes are deformed"),
      Integer("warmup_cycles", "cycles before the deformation starts").AtLeast(1),
      Sub("tuning", tuning, "adaptive tuning of A (absent: A fixed)"),
  };
  rfpt = {"controller (type: rfpt)", "SISO RFPT applied component-wise (rfpt.md §2).",
          rfpt_transformation};
  rfpt_underactuated = {"controller (type: rfpt_underactuated)",
                        "RFPT for the underactuated cart + pendulums (Q3 = 0, rfpt.md §5.4).",
                        rfpt_transformation};
  rfpt_underactuated.fields.push_back(Sub("safe_region", safe_region, "safe-region logic"));
  rfpt_mimo = {
      "controller (type: rfpt_mimo)",
      "The MIMO FPT/SVD controller (rfpt.md §3).",
      {
          Numbers("rough_inertia", "kg or kg m^2", "rough inertia per axis").Above(0),
          Flag("adaptive", "deformation on (false: the non-adaptive baseline)").Default("true"),
          Choice("step", {"newton", "rotation"},
                 "newton: W = V Sigma_c^-1 U^T; rotation: W = V U^T")
              .Default("newton"),
          Number("K", "acceleration unit", "tanh smoothing").Above(0),
          Number("C_cut", "", "singular-value cut").Above(0),
          Number("alpha_max", "", "largest step factor").Above(0),
          Sub("grid", grid, "the SVD grid"),
          Sub("reduction", reduction, "reduced desired acceleration"),
          Number("beta", "", "forgetting filter (0 = none)").AtLeast(0).Below(1),
      }};
  const FieldDef report_after =
      Number("report_after_s", "s", "start of the reported error window").AtLeast(0);
  rfpt_mrac = {"controller (type: rfpt_mrac)",
               "The novel RFPT-based MRAC (rfpt.md §4).",
               {
                   Choice("deformation", {"rfpt", "none"},
                          "rfpt: the novel MRAC; none: the non-adaptive baseline")
                       .Default("rfpt"),
                   Choice("squash", {"tanh", "sigmoid"}, "squashing function").Default("tanh"),
                   Number("K", "force unit", "Kctrl (finite, != 0)"),
                   Number("B", "", "Bctrl: +1 or -1 with sign(B K) = -1"),
                   Number("A", "1 / force unit", "Actrl").Above(0),
                   Integer("warmup_cycles", "cycles before the deformation starts").AtLeast(1),
                   Choice("output", {"direct", "approximate_model"},
                          "direct: Q = Q_Def; approximate_model: Q = M^ M_ref^-1 (Q_Def - h_ref) "
                          "+ h^")
                       .Default("direct"),
                   Any("approximate_parameters",
                       "model parameters of the approximate model (output: approximate_model)"),
                   report_after,
               }};
  mrac_lyapunov = {"controller (type: mrac_lyapunov)",
                   "The traditional Lyapunov MRAC (rfpt.md §4).",
                   {
                       Numbers("Lambda", "1/s", "error-filter slope per axis").Required().Above(0),
                       Numbers("Gamma", "force unit / position unit", "adaptation gain per axis")
                           .Required()
                           .AtLeast(0),
                       Number("alpha", "", "constant factor").Above(0),
                       report_after,
                   }};
  for (Section* s : {&rfpt, &rfpt_underactuated, &rfpt_mimo, &rfpt_mrac, &mrac_lyapunov})
    s->fields.insert(s->fields.begin(),
                     Sub("kinematic", kinematic, "the kinematic block (RFPT family)"));
  controller = {
      "controller",
      "The control law and the controller's own model of the plant.",
      {
          Choice("type",
                 {"slotine_li", "pd", "rfpt", "rfpt_underactuated", "rfpt_mimo", "rfpt_mrac",
                  "mrac_lyapunov"},
                 "control law")
              .Default("slotine_li"),
          Text("model", "controller model (a regressor model, or serial_chain for an arm plant)")
              .Required(),
          Any("model_parameters", "model parameters: a list or a map {NAME: value} (SI)"),
          Text("model_parameters_file", "a fitted-parameter file (`adaptune identify -o`)"),
      },
      "type",
      "slotine_li",
      {{"slotine_li", &slotine_li},
       {"pd", &pd},
       {"rfpt", &rfpt},
       {"rfpt_underactuated", &rfpt_underactuated},
       {"rfpt_mimo", &rfpt_mimo},
       {"rfpt_mrac", &rfpt_mrac},
       {"mrac_lyapunov", &mrac_lyapunov}}};

  // ---- trajectory ------------------------------------------------------------------------
  const FieldDef duration = Number("duration_s", "s", "duration of one cycle");
  traj_duration = {"trajectory (type: rt_robot_3_10 | xy_table_4_8)",
                   "The thesis' point-to-point trajectories (slotine-li.md Fig. 3.10, 4.8).",
                   {duration}};
  traj_fixed = {"trajectory (type: xy_table_5_18)",
                "The 4 s sine cycle of the actual XY-table (slotine-li.md Fig. 5.18).",
                {}};
  traj_circle = {"trajectory (type: circle | xy_table_4_12)",
                 "A circle in the x-y plane (two axes).",
                 {
                     Numbers("center", "m", "[x, y] of the centre"),
                     Number("radius", "m", "radius"),
                     Number("period_s", "s", "time for one turn"),
                     Number("phase_rad", "rad", "start angle"),
                     Flag("counterclockwise", "direction"),
                     duration,
                 }};
  sine_axis = {"trajectory.axes (sine)",
               "One axis: offset + amplitude sin(2 pi f t + phase).",
               {
                   Number("offset", "m or rad", "constant term"),
                   Number("amplitude", "m or rad", "amplitude"),
                   Number("frequency_hz", "Hz", "frequency"),
                   Number("phase_rad", "rad", "phase"),
                   Choice("waveform", {"sin", "cos"}, "waveform").Default("sin"),
               }};
  traj_sine = {"trajectory (type: sine)",
               "A sine per axis.",
               {ListOf("axes", sine_axis, "one entry per axis").Required(),
                Number("duration_s", "s", "duration").Default("0 (the run's duration_s)")}};
  traj_quintic = {"trajectory (type: quintic)",
                  "A quintic rest-to-rest move from q0 to q1.",
                  {Numbers("q0", "m or rad", "start per axis").Required(),
                   Numbers("q1", "m or rad", "end per axis").Required(), duration}};
  traj_constant = {"trajectory (type: constant)",
                   "Hold a constant position.",
                   {Numbers("q", "m or rad", "position per axis").Required(),
                    Number("duration_s", "s", "duration").Default("1")}};
  traj_piecewise = {"trajectory (type: piecewise)",
                    "Trajectories one after another.",
                    {ListOf("segments", trajectory, "the segments, in order").Required()}};
  traj_table = {"trajectory (type: csv | table)",
                "A logged or generated table (CSV or .mat), interpolated.",
                {
                    Text("file", "the table (relative to the config's folder)").Required(),
                    Text("time", "time channel").Default("t"),
                    Names("axes", "position channels, one per axis").Required(),
                    Names("velocities", "velocity channels (default: differentiated)"),
                    Names("accelerations", "acceleration channels (default: differentiated)"),
                }};
  traj_fourier = {
      "trajectory (type: fourier)",
      "A finite Fourier series per joint (serial-robots.md): q_j(t) = q0_j + sum_l a_lj/(l w_f) "
      "sin(l w_f t) - b_lj/(l w_f) cos(l w_f t).",
      {
          Number("omega_f_rad_s", "rad/s", "fundamental").Required().Above(0),
          Number("duration_s", "s", "duration").Default("0 (one period)"),
          Choice("q0_is", {"mean", "start"}, "mean: q0 is the constant term; start: q(0) = q0")
              .Default("mean"),
          Numbers("q0_rad", "rad", "q0 per joint (or q0_file)"),
          Text("q0_file", "a file of n numbers (or q0_rad)"),
          Any("a_rad_s", "n rows (one per joint) of L numbers [rad/s] (or coefficients_file)"),
          Any("b_rad_s", "n rows of L numbers [rad/s]"),
          Text("coefficients_file", "a gen_params-style table: 2n rows x L (a, then b)"),
      }};
  trajectory = {
      "trajectory",
      "The reference trajectory.",
      {Choice("type",
              {"rt_robot_3_10", "xy_table_4_8", "xy_table_5_18", "circle", "xy_table_4_12", "sine",
               "quintic", "constant", "piecewise", "csv", "table", "fourier"},
              "trajectory kind")
           .Required(),
       Integer("cycles", "repetitions of the trajectory").Default("1").AtLeast(1)},
      "type",
      "",
      {{"rt_robot_3_10", &traj_duration},
       {"xy_table_4_8", &traj_duration},
       {"xy_table_5_18", &traj_fixed},
       {"circle", &traj_circle},
       {"xy_table_4_12", &traj_circle},
       {"sine", &traj_sine},
       {"quintic", &traj_quintic},
       {"constant", &traj_constant},
       {"piecewise", &traj_piecewise},
       {"csv", &traj_table},
       {"table", &traj_table},
       {"fourier", &traj_fourier}}};

  // ---- run options -----------------------------------------------------------------------
  sampling = {"sampling",
              "When the controller runs.",
              {
                  Choice("mode", {"sampled", "continuous"},
                         "sampled: zero-order hold at the control instants; continuous: the "
                         "law inside the integrator")
                      .Default("sampled"),
                  Number("period_s", "s", "control period (or rate_hz)").Default("0.001").Above(0),
                  Number("rate_hz", "Hz", "control rate (or period_s)").Above(0),
                  Choice("velocity", {"state", "difference"},
                         "state: measured velocity; difference: of positions")
                      .Default("state"),
              }};
  integrator = {"integrator",
                "The plant's integration.",
                {
                    Choice("method", {"rk4", "euler", "dopri5"}, "method").Default("rk4"),
                    Integer("substeps", "fixed steps per control period (sampled rk4/euler)")
                        .Default("10")
                        .AtLeast(1),
                    Number("step_s", "s", "largest fixed step (instead of substeps)").Above(0),
                    Number("rel_tol", "", "dopri5 relative tolerance").Default("1e-08").Above(0),
                    Number("abs_tol", "", "dopri5 absolute tolerance").Default("1e-10").Above(0),
                }};
  divergence = {
      "divergence",
      "A run that leaves these bounds is stopped as diverged (exit 1).",
      {
          Number("error_bound", "m or rad", "largest |tracking error|").Default("1000").Above(0),
          Number("state_bound", "SI", "largest |state|").Default("1e+09").Above(0),
      }};
  metrics = {
      "metrics",
      "What the reported figures cover.",
      {
          Numbers("window_s", "s", "[start, end] of the error window").Default("the whole run"),
          Flag("inter_sample", "also the error between the control instants")
              .Default("true (sampled mode)"),
      }};
  log = {"log",
         "The written log.",
         {Integer("every", "log every n-th control instant").Default("1").AtLeast(1)}};
  units = {"units",
           "Units of the file's values (converted to SI when read).",
           {Choice("length", {"m", "mm"}, "length unit").Default("m"),
            Choice("force", {"N", "mN"}, "force unit").Default("N (mN with mm)")}};
  observer_axis = {
      "observer.axes (per coordinate)",
      "The observer of one coordinate. Mass and Coulomb keys follow the coordinate: mass_kg and "
      "coulomb_N for a linear one, inertia_kg_m2 and coulomb_N_m for a rotary one.",
      {
          Text("input", "the input that drives it").Default("the input on this coordinate"),
          Number("mass_kg", "kg", "design mass (linear coordinate)").Above(0),
          Number("inertia_kg_m2", "kg m^2", "design inertia (rotary coordinate)").Above(0),
          Number("coulomb_N", "N", "Coulomb compensation (linear)").AtLeast(0),
          Number("coulomb_N_m", "N m", "Coulomb compensation (rotary)").AtLeast(0),
          Number("Q", "N^2 or N^2 m^2", "process noise variance (kalman_one_step)").AtLeast(0),
          Number("R", "m^2 or rad^2", "measurement noise variance (kalman_one_step)").Above(0),
          Number("encoder_resolution", "m or rad", "R = 2 q^2 / 12 (instead of R)").Above(0),
          Numbers("K", "[1, 1/s]", "predictor gain (type gains, estimate predicted)"),
          Numbers("L", "[1, 1/s]", "filter gain (type gains, estimate filtered)"),
          Numbers("initial_estimate", "[m or rad, m/s or rad/s]", "initial position, velocity"),
      }};
  observer = {
      "observer",
      "An observer in the sampled loop (slotine-li.md, the Kalman observer).",
      {
          Choice("type", {"kalman_one_step", "gains"},
                 "kalman_one_step: gains from Q, R; gains: K or L given")
              .Required(),
          Choice("estimate", {"predicted", "filtered"}, "predicted x(k|k-1) or filtered x(k|k)")
              .Default("predicted"),
          MapOf("axes", "coordinate name", observer_axis, "observed coordinates").Required(),
      }};
  const FieldDef input = Text("input", "the plant input it acts on").Required();
  const FieldDef start = Number("start_s", "s", "start time").Default("0").AtLeast(0);
  const FieldDef force = Number("force_N", "N", "level (linear input)");
  const FieldDef torque = Number("torque_N_m", "N m", "level (rotary input)");
  disturbance_constant = {"disturbance (shape: constant)", "", {force, torque}};
  disturbance_step = {"disturbance (shape: step)",
                      "",
                      {force, torque, Number("end_s", "s", "end time (> start_s)").Required()}};
  disturbance_sine = {"disturbance (shape: sine)",
                      "offset + amplitude sin(2 pi f t + phase) from start_s on.",
                      {
                          Number("amplitude_N", "N", "amplitude (linear input)"),
                          Number("amplitude_N_m", "N m", "amplitude (rotary input)"),
                          Number("offset_N", "N", "offset (linear input)").Default("0"),
                          Number("offset_N_m", "N m", "offset (rotary input)").Default("0"),
                          Number("frequency_hz", "Hz", "frequency").Required().AtLeast(0),
                          Number("phase_rad", "rad", "phase").Default("0"),
                      }};
  disturbance_pulse = {
      "disturbance (shape: pulse_train)",
      "",
      {force, torque, Number("period_s", "s", "period").Required().Above(0),
       Number("duty", "", "fraction of the period on").Default("0.5").Above(0).AtMost(1)}};
  disturbance = {
      "disturbances (entry)",
      "An additive input disturbance (SI only).",
      {input, Choice("shape", {"constant", "step", "sine", "pulse_train"}, "waveform").Required(),
       start},
      "shape",
      "",
      {{"constant", &disturbance_constant},
       {"step", &disturbance_step},
       {"sine", &disturbance_sine},
       {"pulse_train", &disturbance_pulse}}};

  root = {
      "simulate config",
      "One closed-loop simulation (docs/config.md).",
      {
          Text("description", "free text, printed under the file name"),
          Sub("plant", plant, "the simulated system").Required(),
          Sub("controller", controller, "the control law").Required(),
          Sub("trajectory", trajectory, "the reference").Required(),
          Number("duration_s", "s", "simulated time").Default("the trajectory's duration").Above(0),
          Sub("sampling", sampling, "control instants"),
          Sub("integrator", integrator, "integration of the plant"),
          Integer("seed", "random seed (sensor noise)").Default("1").AtLeast(0),
          Sub("divergence", divergence, "divergence bounds"),
          Sub("metrics", metrics, "reported figures"),
          Sub("log", log, "the written log"),
          Sub("observer", observer, "an observer in the loop (optional)"),
          Sub("units", units, "units of the file's values"),
          ListOf("disturbances", disturbance, "additive input disturbances"),
          Any("design",
              "provenance written by `adaptune design` into a designed config "
              "(ignored)"),
      }};
}

const SimulateSchema& SimulateConfigSchema() {
  static const SimulateSchema s;
  return s;
}

}  // namespace adaptune
