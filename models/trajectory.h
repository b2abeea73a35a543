// Desired trajectories q_d(t), q_d'(t), q_d''(t) in task coordinates: the thesis trajectories of
// slotine-li.md (3.10), (4.8), (4.12), (5.18), generic sine/circle, quintic point-to-point,
// piecewise concatenation, cycle repetition and sampled tables (natural cubic spline or cubic
// Hermite).
//
// Units: SI per axis (m or rad, m/s or rad/s, m/s^2 or rad/s^2), time in s. The thesis prints the
// actual XY-table (ch. 5) in mm; here it is in m.
//
// Conventions shared by every implementation unless its comment says otherwise:
//  - Evaluate() is valid for every finite t; it writes NumAxes() values into each output array and
//    never allocates.
//  - Non-periodic trajectories hold their start point at rest for t < 0 and their end point at
//    rest after Duration().
//  - Invalid options throw std::invalid_argument whose message names the field, the value and the
//    rule, e.g. "circle.period_s = -1; expected > 0".
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace adaptune {

// A desired trajectory in task coordinates (SI units: m or rad per axis), q_d(t), q_d'(t),
// q_d''(t).
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual int NumAxes() const = 0;
  // Length of one cycle in s (the whole trajectory for non-repeating ones).
  virtual double Duration() const = 0;
  // Writes NumAxes() values into each of q, qd, qdd (no allocation: this runs 10^5 times per
  // simulation).
  virtual void Evaluate(double t, double* q, double* qd, double* qdd) const = 0;
  // One line, e.g. "rt_robot_3_10 (thesis eq. 3.10), 2 axes (r m, phi rad), 1 s motion + hold,
  // duration 1.4 s".
  virtual std::string Describe() const = 0;
};

// ---------------------------------------------------------------------------------------------
// Named thesis trajectories.

// RT-robot trajectory (3.10), axes (r [m], phi [rad]). For 0 <= t <= 1 s (t = 1 included):
//   r_d = 3t/4 - (3/(8 pi)) sin 2 pi t + 1/4,   phi_d = (pi/2) t - (1/4) sin 2 pi t,
// with exact derivatives; for t > 1 s hold r_d = 1 m, phi_d = pi/2 rad at rest; for t < 0 the start
// point (0.25 m, 0 rad) at rest. Duration() = duration_s: the thesis simulates 1.4 s (the motion
// plus 0.4 s hold); duration_s must be >= 1 ("rt_robot.duration_s").
std::unique_ptr<Trajectory> RtRobotTrajectory(double duration_s = 1.4);

// Simulated flexible XY-table trajectory (4.8), axes (x [m], y [m]):
//   x_d = y_d = t - sin(2 pi t) / (2 pi) for 0 <= t <= 1 s,
// holding 1 m at rest after 1 s and 0 m at rest before 0. Duration() = duration_s (default 1 s,
// must be >= 1, "xy_table_4_8.duration_s").
std::unique_ptr<Trajectory> XyTable48Trajectory(double duration_s = 1.0);

// ---------------------------------------------------------------------------------------------
// Circle and sine (periodic: evaluated by their formula for every t, including t < 0 and
// t > Duration()).

// A two-axis circle (x [m], y [m]) with angle theta = 2 pi t / period_s + phase_rad:
//   x_d = center_x - radius cos theta,   y_d = center_y + radius sin theta   (clockwise), or
//   y_d = center_y - radius sin theta                                        (counterclockwise).
// The defaults reproduce the thesis circle (4.12): x_d = 0.5 - 0.25 cos 2 pi t,
// y_d = 0.5 + 0.25 sin 2 pi t.
struct CircleOptions {
  double center_x = 0.5;          // circle centre, x [m]; default 0.5 (4.12); finite
  double center_y = 0.5;          // circle centre, y [m]; default 0.5 (4.12); finite
  double radius = 0.25;           // radius [m]; default 0.25 (4.12); > 0
  double period_s = 1.0;          // time for one revolution [s]; default 1 (4.12); > 0
  double phase_rad = 0.0;         // angle theta at t = 0 [rad]; default 0 (4.12); finite
  bool counterclockwise = false;  // direction; default false = clockwise, as (4.12)
  // Duration() = one cycle [s]; default 0 = period_s; otherwise > 0 (use a multiple of period_s
  // to keep the circle periodic under RepeatedTrajectory).
  double duration_s = 0.0;
  // Name used by Describe(); default "circle".
  std::string name = "circle";
};
std::unique_ptr<Trajectory> CircleTrajectory(const CircleOptions& options = {});

// The thesis circle (4.12): CircleTrajectory with default options (named "xy_table_4_12").
std::unique_ptr<Trajectory> XyTable412Trajectory();

// Waveform of one SineTrajectory axis.
enum class Waveform {
  kSine,    // q = offset + amplitude sin(2 pi f t + phase)
  kCosine,  // q = offset + amplitude cos(2 pi f t + phase)
};

// One axis of a SineTrajectory.
struct SineAxis {
  double offset = 0.0;                  // constant part c [m or rad]; default 0; finite
  double amplitude = 1.0;               // a [m or rad], may be negative; default 1; finite
  double frequency_hz = 1.0;            // f [Hz]; default 1; >= 0 (0 = constant)
  double phase_rad = 0.0;               // phase at t = 0 [rad]; default 0; finite
  Waveform waveform = Waveform::kSine;  // sin or cos; default sin
};

// Per-axis sine/cosine: q_i(t) = offset_i + amplitude_i sin|cos(2 pi frequency_hz_i t + phase_i).
struct SineOptions {
  std::vector<SineAxis> axes;  // one entry per axis; default empty; at least one required
  // Duration() = one cycle [s]; default 0 = 1 / (smallest nonzero frequency_hz), which needs at
  // least one axis with frequency_hz > 0; otherwise > 0. The trajectory is periodic with this
  // cycle when every frequency times duration_s is an integer.
  double duration_s = 0.0;
  // Name used by Describe(); default "sine".
  std::string name = "sine";
};
std::unique_ptr<Trajectory> SineTrajectory(const SineOptions& options);

// Actual XY-table trajectory (5.18), one 4 s control cycle, in metres (the thesis prints mm):
//   x_d = y_d = M - R cos(2 pi f t),  M = 0.8 m, R = 0.15 m, f = 0.5 Hz, duration_s = 4 s,
// as a SineOptions (two kCosine axes, offset 0.8, amplitude -0.15, frequency 0.5 Hz).
SineOptions XyTable518SineOptions();
// (5.18) repeated in `cycles` control cycles of 4 s (RepeatedTrajectory of the sine above):
// Duration() = 4 s * cycles, end point (0.65 m, 0.65 m) held at rest afterwards. cycles >= 1
// ("xy_table_5_18.cycles").
std::unique_ptr<Trajectory> XyTable518Trajectory(int cycles = 1);

// ---------------------------------------------------------------------------------------------
// Point to point, constant, composition.

// Quintic point-to-point motion per axis with zero velocity and acceleration at both ends:
//   q = q0 + (q1 - q0) (10 s^3 - 15 s^4 + 6 s^5),  s = t / duration_s,
// q0 at rest for t < 0, q1 at rest for t > duration_s. Duration() = duration_s.
struct QuinticOptions {
  std::vector<double> q0;   // start point per axis [m or rad]; default empty; >= 1 axis, finite
  std::vector<double> q1;   // end point per axis [m or rad]; default empty; same size as q0
  double duration_s = 1.0;  // motion time [s]; default 1; > 0
};
std::unique_ptr<Trajectory> QuinticTrajectory(const QuinticOptions& options);

// Constant point q [m or rad per axis] at rest for every t; Duration() = duration_s [s] (> 0).
// Useful as a hold segment of a PiecewiseTrajectory.
std::unique_ptr<Trajectory> ConstantTrajectory(std::vector<double> q, double duration_s);

// Concatenation of segments: segment i occupies [T_i, T_i + D_i) with T_0 = 0,
// T_{i+1} = T_i + D_i, D_i = segments[i]->Duration() (> 0), and is evaluated at local time
// t - T_i. Before 0 the start point of segment 0 (its value at local time 0) is held at rest,
// from the total duration on the end point of the last segment (its value at local time D) at
// rest. Continuity between segments is the caller's business (not checked). Throws if the list is
// empty, holds a null segment, or the axis counts differ.
std::unique_ptr<Trajectory> PiecewiseTrajectory(std::vector<std::unique_ptr<Trajectory>> segments);

// Repeats `cycle` `cycles` times (>= 1): q_d(t) = cycle(t mod D), D = cycle->Duration() (> 0), so
// q_d is periodic with period D on [0, cycles D). Duration() = cycles * D. Before 0 the cycle's
// start point (local time 0) and from cycles * D on its end point (local time D) are held at rest.
std::unique_ptr<Trajectory> RepeatedTrajectory(std::unique_ptr<Trajectory> cycle, int cycles);

// ---------------------------------------------------------------------------------------------
// Finite Fourier series (excitation trajectories of serial arms).

// Meaning of FourierOptions::q0.
enum class FourierOffset {
  // The spec formula as written (serial-robots.md, Swevers et al. 1997): q0 is the constant term,
  // the mean of q over one period 2 pi / omega_f.
  kMean,
  // q0 is the start point q(0): the constant term is q0_j + sum_l b_lj / (l omega_f). This is how
  // the Panda log of gen_params.txt / gen_q0.txt was commanded (the log starts at q0).
  kStart,
};

// Per joint j (axis) with L harmonics of the fundamental omega_f [rad/s]:
//   q_j(t)   = c_j + sum_{l=1..L} [ a_lj / (l w) sin(l w t) - b_lj / (l w) cos(l w t) ],
//   q_j'(t)  = sum_l [ a_lj cos(l w t) + b_lj sin(l w t) ],
//   q_j''(t) = sum_l l w [ -a_lj sin(l w t) + b_lj cos(l w t) ],
// with c_j = q0_j (kMean) or q0_j + sum_l b_lj / (l w) (kStart). Periodic: evaluated by the
// formula for every t (like `sine`); Duration() = duration_s.
// Units: q0 in rad (m for a prismatic joint); a, b in rad/s (m/s); w in rad/s.
struct FourierOptions {
  std::vector<double> q0;              // one per joint [rad or m]; >= 1 joint, finite
  std::vector<std::vector<double>> a;  // a[j][l-1], joint j, harmonic l [rad/s]; n x L, finite
  std::vector<std::vector<double>> b;  // b[j][l-1] [rad/s]; same shape as a
  double omega_f_rad_s = 0.0;          // fundamental angular frequency [rad/s]; > 0
  double duration_s = 0.0;             // Duration() [s]; 0 = one period 2 pi / omega_f; else > 0
  FourierOffset offset = FourierOffset::kMean;  // what q0 means; default the spec formula
  std::string name = "fourier";                 // used by Describe()
};

// The finite Fourier trajectory of FourierOptions (exact derivatives).
class FourierTrajectory final : public Trajectory {
 public:
  // Throws std::invalid_argument naming the field ("fourier.a[2].size() = 4; expected 5 (L, as
  // a[0])").
  explicit FourierTrajectory(FourierOptions options);
  int NumAxes() const override { return static_cast<int>(o_.q0.size()); }
  double Duration() const override { return duration_s_; }
  void Evaluate(double t, double* q, double* qd, double* qdd) const override;
  std::string Describe() const override;

  const FourierOptions& Options() const { return o_; }
  int NumHarmonics() const { return static_cast<int>(o_.a[0].size()); }
  // The constant term c_j of q_j (see the class comment) [rad or m].
  double Constant(int joint) const { return constant_[static_cast<size_t>(joint)]; }

 private:
  FourierOptions o_;
  double duration_s_;
  std::vector<double> constant_;
};

// ---------------------------------------------------------------------------------------------
// Sampled table.

// Trajectory through samples (t[k], q_per_axis[i][k]), t in s, positions in m or rad:
//  - qd_per_axis empty: natural cubic spline through the positions (C^2, zero second derivative
//    at both ends), q' and q'' from the spline; qdd_per_axis must then be empty too.
//  - qd_per_axis given: cubic Hermite on (q, q') per interval; q'' linear between the given
//    qdd_per_axis samples if given, else the Hermite second derivative.
// Times are absolute: before t[0] the first sample and after t.back() the last sample are held at
// rest. Duration() = t.back().
// Validation (messages name the field, sample index and value): >= 2 samples, t[0] >= 0, every t
// finite and strictly increasing, >= 1 axis, every array as long as t, every value finite, qd and
// qdd (when given) with one array per axis.
std::unique_ptr<Trajectory> TableTrajectory(std::vector<double> t,
                                            std::vector<std::vector<double>> q_per_axis,
                                            std::vector<std::vector<double>> qd_per_axis = {},
                                            std::vector<std::vector<double>> qdd_per_axis = {});

}  // namespace adaptune
