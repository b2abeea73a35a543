// The inverse-dynamic-model regression y = X theta built from logged runs: channel map (which
// logged signal is each axis's position and force/torque, with scale factors), preprocessing
// (zero-phase Butterworth low-pass, central differences, edge trimming, MATLAB-style decimation)
// and the model's regressor Y(q, q', q'') (models/regressors.h), stacked over axes and runs.
#ifndef ADAPTUNE_IDENTIFY_REGRESSION_H_
#define ADAPTUNE_IDENTIFY_REGRESSION_H_

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "data/logged_run.h"
#include "models/parameters.h"

namespace adaptune {

// Where one axis's signals are in a logged run. A scale is a number or the name of a scalar
// stored in the run (e.g. the EMPS drive gain `gtau` in a .mat file); the scalar wins if named.
struct AxisChannels {
  std::string position;               // position channel (required); q = position_scale * channel
  double position_scale = 1.0;        // [m or rad per channel unit], default 1
  std::string position_scale_scalar;  // name of a run scalar used as position_scale ("" = none)
  std::string force;               // force/torque channel (required); tau = force_scale * channel
  double force_scale = 1.0;        // [N or N m per channel unit], default 1
  std::string force_scale_scalar;  // name of a run scalar used as force_scale ("" = none)
  std::string unit;  // unit of tau for reports, e.g. "N" or "N m" ("" = model default)
  // Measured velocity channel ("" = none: q' from the positions). When given, q' = velocity_scale
  // * channel (low-passed like the positions) and q'' its central difference.
  std::string velocity;
  double velocity_scale = 1.0;  // [m/s or rad/s per channel unit], default 1
};

// Which channels of a run feed the regression.
struct ChannelMap {
  std::string time = "t";          // time channel [s]; "" = none (then sample_period_s is needed)
  std::vector<AxisChannels> axes;  // one per axis of the model, in the model's axis order
};

// Preprocessing of every run, in this order: time window, low-pass of the positions (and, when
// asked, of the forces/torques), velocity and
// acceleration by central differences (MATLAB gradient, applied twice), edge trimming, decimation
// of every regressor column and the force in parallel (the EMPS benchmark recipe).
struct PreprocessOptions {
  bool lowpass = true;    // zero-phase Butterworth (FiltFilt(ButterLowPass)) on the positions
  int lowpass_order = 4;  // Butterworth order, 1..20; default 4
  // Cut-off [Hz]; NaN = use lowpass_cutoff_normalised. Must lie below the Nyquist frequency.
  double lowpass_cutoff_hz = std::numeric_limits<double>::quiet_NaN();
  double lowpass_cutoff_normalised = 0.2;  // cut-off / Nyquist in (0, 1) when no Hz is given
  // Zero-phase Butterworth on the force/torque channels too (after scaling, before the
  // zero-order-hold average), so that tau and q'' see the same filter (the usual IDIM recipe
  // filters both). Default false. Order and cut-off: force_lowpass_order (1..20),
  // force_lowpass_cutoff_hz [Hz] or, when NaN, force_lowpass_cutoff_normalised (in (0, 1)).
  bool force_lowpass = false;
  int force_lowpass_order = 4;
  double force_lowpass_cutoff_hz = std::numeric_limits<double>::quiet_NaN();
  double force_lowpass_cutoff_normalised = 0.2;
  int trim_start = 0;  // samples dropped at the start after differentiation (>= 0); default 0
  int trim_end = 0;    // samples dropped at the end after differentiation (>= 0); default 0
  int decimation = 1;  // MATLAB decimate factor r (Chebyshev I 8th order, zero phase); 1 = off
  // Sample period for the derivatives [s]; 0 = the median spacing of the time channel.
  double sample_period_s = 0.0;
  // The force is a digital controller's output held constant over each sample period (zero-order
  // hold): replace tau_k by (tau_{k-1} + tau_k) / 2, the force the central-difference acceleration
  // at t_k averages over [t_{k-1}, t_{k+1}]. Removes the half-sample lag between force and
  // acceleration that biases viscous friction by about inertia * Ts / 2 * omega^2. Default false.
  bool zoh_force_average = false;
  // |q'| at or below this is treated as standstill, sign(q') = 0 [m/s or rad/s]; default 0.
  double sign_deadband = 0.0;
  // Irregular time axes (identify/regrid.h), applied first, in this order, to the used channels:
  // drop every sample equal to the previous one in all used channels except time (a stale
  // repeat); round the timestamps to the nearest multiple of snap_time_s [s] (the logger's tick;
  // 0 = off), dropping a sample whose tick is already taken; interpolate linearly onto the
  // uniform grid t_0 + k resample_s [s] on those timestamps (0 = off). With resample_s > 0 the
  // filters and derivatives run on that grid and sample_period_s must be 0 or equal to it.
  bool drop_repeated_samples = false;
  double snap_time_s = 0.0;
  double resample_s = 0.0;

  // True if every field is in its domain; otherwise false with e.g.
  // "preprocessing.decimate = 0; expected >= 1" in *why.
  bool IsValid(std::string* why) const;
};

// Per-run selection and weight.
struct RunSelection {
  double window_start_s = -std::numeric_limits<double>::infinity();  // keep t >= start [s]
  double window_end_s = std::numeric_limits<double>::infinity();     // keep t <= end [s]
  double weight = 1.0;  // weight of this run's rows in the joint least squares (> 0)
};

// A regressor known only at run time (e.g. a serial chain read from a file): Y(q, q', q'') with
// Axes() rows and Params() columns, row-major, for the identification form q_r = q.
class RuntimeRegressor {
 public:
  virtual ~RuntimeRegressor() = default;
  virtual int Axes() const = 0;
  virtual int Params() const = 0;
  // Thread-safe (const): regressions of several runs are built in parallel.
  virtual void Compute(const double* q, const double* qd, const double* qdd, double* Y) const = 0;
};

// The model identified by inverse dynamics: its regressor and display units.
struct IdentifyModel {
  std::string name;          // as given: "emps", "emps_asymmetric", "rt_robot", "xy_table", ...
  std::string regressor;     // the regressor (models/regressor_registry.h) implementing it
  ParameterList parameters;  // names, units, nominal values
  int axes = 0;              // number of axes
  std::vector<std::string> axis_units;  // default unit of each axis's force/torque
  // Set for a model built at run time (identify/serial_chain_identify.h); `regressor` then only
  // names it in reports.
  std::shared_ptr<const RuntimeRegressor> runtime;
};

// Looks up a model: "xy_table" (mass_coulomb_2 with kg/N units), "emps", "emps_asymmetric",
// "rt_robot" or any regressor name. Throws std::invalid_argument naming `field` and the known
// names for an unknown one.
IdentifyModel FindIdentifyModel(const std::string& name, const std::string& field);

// Names accepted by FindIdentifyModel.
std::vector<std::string> IdentifyModelNames();

// y = X theta over the selected samples of one or several runs. Rows are grouped by run, then by
// axis; `row_run` / `row_axis` say where each row came from.
struct Regression {
  Eigen::MatrixXd X;       // rows x parameters
  Eigen::VectorXd y;       // force/torque [axis unit]
  Eigen::VectorXd weight;  // row weights (the run's weight), > 0
  std::vector<int> row_run;
  std::vector<int> row_axis;
  std::vector<double> row_time_s;  // time of each row's sample [s] (the time channel, else k dt)
  std::vector<double> sample_period_s;  // per run, the period used for the derivatives
  std::vector<std::string> warnings;    // e.g. an axis that never moves
};

// Builds the regression of one run. `run_index` is stored in row_run. Throws
// std::invalid_argument naming the run's file for a missing channel or scalar, a bad time axis
// (non-monotonic, non-finite), non-finite samples, a run too short for the filters, trims and
// decimation, or a channel map whose axis count differs from the model's.
Regression BuildRegression(const LoggedRun& run, const IdentifyModel& model,
                           const ChannelMap& channels, const PreprocessOptions& preprocess,
                           const RunSelection& selection, int run_index = 0);

// Stacks regressions (rows of all, in order; warnings concatenated).
Regression StackRegressions(const std::vector<Regression>& parts);

}  // namespace adaptune

#endif  // ADAPTUNE_IDENTIFY_REGRESSION_H_
