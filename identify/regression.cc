#include "identify/regression.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "identify/filters.h"
#include "identify/regrid.h"
#include "models/controller_model.h"
#include "models/regressor_registry.h"

namespace adaptune {
namespace {

std::string Num(double v) { return FormatShortest(v); }

double ResolveScale(const LoggedRun& run, double value, const std::string& scalar,
                    const std::string& field) {
  if (scalar.empty()) return value;
  const auto it = run.scalars.find(scalar);
  if (it == run.scalars.end()) {
    std::string have;
    for (const auto& [name, v] : run.scalars) have += (have.empty() ? "" : ", ") + name;
    throw std::invalid_argument(
        run.DisplayName() + ": " + field + " = '" + scalar +
        "': no such scalar in the run (scalars: " + (have.empty() ? "none" : have) + ")");
  }
  return it->second;
}

const Channel& GetChannel(const LoggedRun& run, const std::string& name, const std::string& field) {
  if (name.empty())
    throw std::invalid_argument(field + " is not set; expected the name of a channel of " +
                                run.DisplayName());
  const Channel* c = run.Find(name);
  if (c == nullptr) {
    std::string have;
    for (const auto& n : run.ChannelNames()) have += (have.empty() ? "" : ", ") + n;
    throw std::invalid_argument(run.DisplayName() + ": " + field + " = '" + name +
                                "': no such channel (channels: " + have + ")");
  }
  return *c;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// True if LoggedRun::Validate would accept a run of just these channels (and the time channel,
// or a sample index when there is none): equal non-zero lengths, finite samples, strictly
// increasing time.
bool UsedChannelsValid(const LoggedRun& run, const Channel* time,
                       const std::vector<const Channel*>& pos,
                       const std::vector<const Channel*>& force) {
  const std::size_t n = time != nullptr ? time->values.size() : run.NumSamples();
  if (n == 0) return false;
  auto finite = [n](const Channel* c) {
    if (c->values.size() != n) return false;
    for (double v : c->values)
      if (!std::isfinite(v)) return false;
    return true;
  };
  if (time != nullptr) {
    if (!finite(time)) return false;
    for (std::size_t k = 1; k < n; ++k)
      if (!(time->values[k] > time->values[k - 1])) return false;
  }
  for (std::size_t j = 0; j < pos.size(); ++j)
    if (!finite(pos[j]) || !finite(force[j])) return false;
  return true;
}

// Peak |q'| and |q''| over samples [k0, k1) of one axis, and the size of the round-off of its
// position differences: eps * max|q| / dt and / dt^2 (`gradient` is the central difference).
struct DerivativePeaks {
  double velocity = 0.0, acceleration = 0.0;
  double velocity_round_off = 0.0, acceleration_round_off = 0.0;
};
// A derivative within this many times the round-off of the differences is taken to be round-off
// (the low-pass filter's own rounding adds a few times eps on top of the differences).
constexpr double kRoundOffMargin = 1e4;

template <class Gradient>
DerivativePeaks PeakDerivatives(const double* q, std::size_t n, std::size_t k0, std::size_t k1,
                                const Gradient& gradient, double dt) {
  std::vector<double> dq(n);
  double qmax = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    dq[k] = gradient([q](std::size_t t) { return q[t]; }, k);
    qmax = std::max(qmax, std::abs(q[k]));
  }
  DerivativePeaks p;
  for (std::size_t k = k0; k < k1; ++k) {
    p.velocity = std::max(p.velocity, std::abs(dq[k]));
    p.acceleration =
        std::max(p.acceleration, std::abs(gradient([&dq](std::size_t t) { return dq[t]; }, k)));
  }
  const double eps = std::numeric_limits<double>::epsilon();
  p.velocity_round_off = eps * qmax / dt;
  p.acceleration_round_off = eps * qmax / (dt * dt);
  return p;
}

}  // namespace

bool PreprocessOptions::IsValid(std::string* why) const {
  std::string r;
  if (lowpass_order < 1 || lowpass_order > 20)
    r = "preprocessing.lowpass.order = " + std::to_string(lowpass_order) + "; expected 1..20";
  else if (!std::isnan(lowpass_cutoff_hz) &&
           !(lowpass_cutoff_hz > 0.0 && std::isfinite(lowpass_cutoff_hz)))
    r = "preprocessing.lowpass.cutoff_hz = " + Num(lowpass_cutoff_hz) + "; expected > 0";
  else if (!(lowpass_cutoff_normalised > 0.0 && lowpass_cutoff_normalised < 1.0))
    r = "preprocessing.lowpass.cutoff_normalised = " + Num(lowpass_cutoff_normalised) +
        "; expected in (0, 1)";
  else if (force_lowpass_order < 1 || force_lowpass_order > 20)
    r = "preprocessing.force_lowpass.order = " + std::to_string(force_lowpass_order) +
        "; expected 1..20";
  else if (!std::isnan(force_lowpass_cutoff_hz) &&
           !(force_lowpass_cutoff_hz > 0.0 && std::isfinite(force_lowpass_cutoff_hz)))
    r = "preprocessing.force_lowpass.cutoff_hz = " + Num(force_lowpass_cutoff_hz) +
        "; expected > 0";
  else if (!(force_lowpass_cutoff_normalised > 0.0 && force_lowpass_cutoff_normalised < 1.0))
    r = "preprocessing.force_lowpass.cutoff_normalised = " + Num(force_lowpass_cutoff_normalised) +
        "; expected in (0, 1)";
  else if (trim_start < 0)
    r = "preprocessing.trim.start_samples = " + std::to_string(trim_start) + "; expected >= 0";
  else if (trim_end < 0)
    r = "preprocessing.trim.end_samples = " + std::to_string(trim_end) + "; expected >= 0";
  else if (decimation < 1)
    r = "preprocessing.decimate = " + std::to_string(decimation) + "; expected >= 1";
  else if (!(sample_period_s >= 0.0) || !std::isfinite(sample_period_s))
    r = "sample_period_s = " + Num(sample_period_s) + "; expected >= 0 (0 = from the time channel)";
  else if (!(sign_deadband >= 0.0) || !std::isfinite(sign_deadband))
    r = "preprocessing.sign_deadband = " + Num(sign_deadband) + "; expected >= 0";
  else if (!(snap_time_s >= 0.0) || !std::isfinite(snap_time_s))
    r = "preprocessing.snap_time_s = " + Num(snap_time_s) + "; expected >= 0 (0 = off)";
  else if (!(resample_s >= 0.0) || !std::isfinite(resample_s))
    r = "preprocessing.resample_s = " + Num(resample_s) + "; expected >= 0 (0 = off)";
  else if (resample_s > 0.0 && sample_period_s > 0.0 && sample_period_s != resample_s)
    r = "preprocessing.sample_period_s = " + Num(sample_period_s) +
        "; expected 0 or resample_s = " + Num(resample_s);
  if (why != nullptr) *why = r;
  return r.empty();
}

std::vector<std::string> IdentifyModelNames() {
  std::vector<std::string> names = {"emps", "emps_asymmetric", "rt_robot", "xy_table"};
  for (const auto& n : RegressorNames())
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  return names;
}

IdentifyModel FindIdentifyModel(const std::string& name, const std::string& field) {
  IdentifyModel m;
  m.name = name;
  m.regressor = name == "xy_table" ? "mass_coulomb_2" : name;
  const auto names = IdentifyModelNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument(field + " = '" + name + "'; expected one of " + known);
  }
  VisitRegressor(m.regressor, field, [&](auto r) {
    using R = decltype(r);
    m.parameters = R::Parameters();
    m.axes = R::kAxes;
    return 0;
  });
  if (name == "xy_table") {
    for (int i = 0; i < 2; ++i) {
      m.parameters[i].unit = "kg";
      m.parameters[2 + i].unit = "N";
    }
    m.axis_units = {"N", "N"};
  } else if (m.regressor == "rt_robot" || m.regressor == "rt_robot_rigid") {
    m.axis_units = {"N", "N m"};
  } else if (m.regressor == "emps" || m.regressor == "emps_asymmetric") {
    m.axis_units = {"N"};
  } else if (m.regressor == "cart_two_pendulums") {
    m.axis_units = {"N m", "N m", "N"};
  } else {
    m.axis_units.assign(static_cast<std::size_t>(m.axes), "N (or N m)");
  }
  return m;
}

namespace {

// BuildRegression on the run's used channels after RegridRun (identify/regrid.h).
Regression BuildRegridded(const LoggedRun& run, const IdentifyModel& model,
                          const ChannelMap& channels, const PreprocessOptions& pre,
                          const RunSelection& sel, int run_index) {
  if (channels.time.empty())
    throw std::invalid_argument(run.DisplayName() +
                                ": preprocessing drop_repeated_samples / snap_time_s / resample_s "
                                "need channels.time; expected a time channel");
  GetChannel(run, channels.time, "channels.time");
  std::vector<std::string> used;
  for (std::size_t j = 0; j < channels.axes.size(); ++j) {
    const AxisChannels& a = channels.axes[j];
    const std::string f = "channels.axes." + std::to_string(j);
    used.push_back(GetChannel(run, a.position, f + ".position").name);
    used.push_back(GetChannel(run, a.force, f + ".force").name);
    if (!a.velocity.empty()) used.push_back(GetChannel(run, a.velocity, f + ".velocity").name);
  }
  RegridOptions o;
  o.drop_repeated_samples = pre.drop_repeated_samples;
  o.snap_time_s = pre.snap_time_s;
  o.resample_s = pre.resample_s;
  const RegridResult g = RegridRun(run, channels.time, used, o);
  PreprocessOptions rest = pre;
  rest.drop_repeated_samples = false;
  rest.snap_time_s = 0.0;
  rest.resample_s = 0.0;
  if (pre.resample_s > 0.0) rest.sample_period_s = pre.resample_s;
  Regression reg = BuildRegression(g.run, model, channels, rest, sel, run_index);
  std::string what;
  if (g.repeated_dropped > 0)
    what += std::to_string(g.repeated_dropped) + " repeated sample(s) dropped";
  if (g.ticks_dropped > 0)
    what += (what.empty() ? "" : ", ") + std::to_string(g.ticks_dropped) +
            " sample(s) on an already used tick dropped";
  if (g.gaps > 0)
    what += (what.empty() ? "" : ", ") + std::to_string(g.gaps) +
            " gap(s) above 1.5 periods (largest " + Num(g.max_gap_s) + " s) interpolated";
  if (!what.empty()) reg.warnings.insert(reg.warnings.begin(), run.DisplayName() + ": " + what);
  return reg;
}

}  // namespace

Regression BuildRegression(const LoggedRun& run, const IdentifyModel& model,
                           const ChannelMap& channels, const PreprocessOptions& pre,
                           const RunSelection& sel, int run_index) {
  std::string why;
  if (!pre.IsValid(&why)) throw std::invalid_argument(why);
  if (!(sel.weight > 0.0) || !std::isfinite(sel.weight))
    throw std::invalid_argument(run.DisplayName() + ": weight = " + Num(sel.weight) +
                                "; expected finite and > 0");
  if (static_cast<int>(channels.axes.size()) != model.axes)
    throw std::invalid_argument("channels.axes has " + std::to_string(channels.axes.size()) +
                                " entries; expected " + std::to_string(model.axes) +
                                " (one per axis of model " + model.name + ")");
  if (pre.drop_repeated_samples || pre.snap_time_s > 0.0 || pre.resample_s > 0.0)
    return BuildRegridded(run, model, channels, pre, sel, run_index);
  // Resolve every channel first, so a missing one is reported before the data are checked.
  const Channel* time = nullptr;
  if (!channels.time.empty()) time = &GetChannel(run, channels.time, "channels.time");
  const int axes = model.axes;
  std::vector<const Channel*> pos(axes), force(axes), vel(axes, nullptr);
  std::vector<double> pos_scale(axes), force_scale(axes);
  for (int j = 0; j < axes; ++j) {
    const AxisChannels& a = channels.axes[static_cast<std::size_t>(j)];
    const std::string f = "channels.axes." + std::to_string(j);
    pos[j] = &GetChannel(run, a.position, f + ".position");
    force[j] = &GetChannel(run, a.force, f + ".force");
    pos_scale[j] =
        ResolveScale(run, a.position_scale, a.position_scale_scalar, f + ".position_scale");
    force_scale[j] = ResolveScale(run, a.force_scale, a.force_scale_scalar, f + ".force_scale");
    if (!a.velocity.empty()) {
      vel[j] = &GetChannel(run, a.velocity, f + ".velocity");
      if (!std::isfinite(a.velocity_scale) || a.velocity_scale == 0.0)
        throw std::invalid_argument(run.DisplayName() + ": " + f + ".velocity_scale = " +
                                    Num(a.velocity_scale) + "; expected finite and non-zero");
      for (std::size_t k = 0; k < vel[j]->values.size(); ++k)
        if (!std::isfinite(vel[j]->values[k]))
          throw std::invalid_argument(run.DisplayName() + ": channel `" + vel[j]->name +
                                      "` at sample " + std::to_string(k + 1) + ": " +
                                      Num(vel[j]->values[k]) + "; expected finite");
    }
    if (!std::isfinite(pos_scale[j]) || !std::isfinite(force_scale[j]) || force_scale[j] == 0.0 ||
        pos_scale[j] == 0.0)
      throw std::invalid_argument(run.DisplayName() + ": " + f + " scale factors " +
                                  Num(pos_scale[j]) + " (position), " + Num(force_scale[j]) +
                                  " (force); expected finite and non-zero");
  }
  // Time axis and finiteness of the used channels (messages name file, channel, sample, line).
  // The checks run on the run's own samples; only a run that fails them is copied into a
  // LoggedRun of the used channels, whose Validate() gives the message.
  if (!UsedChannelsValid(run, time, pos, force)) {
    LoggedRun used;
    used.source = run.source;
    used.source_lines = run.source_lines;
    if (time != nullptr) used.Add(time->name, time->unit, time->values);
    for (int j = 0; j < axes; ++j) {
      if (used.Find(pos[j]->name) == nullptr) used.Add(pos[j]->name, pos[j]->unit, pos[j]->values);
      if (used.Find(force[j]->name) == nullptr)
        used.Add(force[j]->name, force[j]->unit, force[j]->values);
    }
    if (time != nullptr) {
      used.Validate(time->name);
    } else {
      used.Add("__sample_index", "", std::vector<double>(run.NumSamples(), 0.0));
      for (std::size_t k = 0; k < run.NumSamples(); ++k)
        used.Find("__sample_index")->values[k] = static_cast<double>(k);
      used.Validate("__sample_index");
    }
  }
  const std::size_t n_all = run.NumSamples();
  double dt = pre.sample_period_s;
  if (dt == 0.0) {
    if (time == nullptr)
      throw std::invalid_argument(run.DisplayName() +
                                  ": sample_period_s = 0 and no channels.time; expected one of "
                                  "them to give the sample period");
    if (n_all < 2)
      throw std::invalid_argument(run.DisplayName() + ": " + std::to_string(n_all) +
                                  " sample(s); expected at least 2 to find the sample period");
    std::vector<double> d(n_all - 1);
    for (std::size_t k = 0; k + 1 < n_all; ++k) d[k] = time->values[k + 1] - time->values[k];
    dt = Median(std::move(d));
  }
  // Time window.
  std::size_t first = 0, last = n_all;  // [first, last)
  if (std::isfinite(sel.window_start_s) || std::isfinite(sel.window_end_s)) {
    auto t_of = [&](std::size_t k) {
      return time != nullptr ? time->values[k] : static_cast<double>(k) * dt;
    };
    while (first < n_all && t_of(first) < sel.window_start_s) ++first;
    last = first;
    while (last < n_all && t_of(last) <= sel.window_end_s) ++last;
  }
  const std::size_t n = last - first;
  // Length needed: filtfilt padding, trims, and a decimated record above decimate's padding.
  const std::size_t trims = static_cast<std::size_t>(pre.trim_start + pre.trim_end);
  std::size_t need = trims + 3;
  if (pre.lowpass) need = std::max(need, static_cast<std::size_t>(3 * pre.lowpass_order + 1));
  if (pre.force_lowpass)
    need = std::max(need, static_cast<std::size_t>(3 * pre.force_lowpass_order + 1));
  if (pre.decimation > 1) need = std::max(need, trims + 25);
  need = std::max(need, trims + static_cast<std::size_t>(model.parameters.size()) + 1);
  if (n < need) {
    std::string w =
        std::isfinite(sel.window_start_s) || std::isfinite(sel.window_end_s)
            ? " in the window [" + Num(sel.window_start_s) + ", " + Num(sel.window_end_s) + "] s"
            : "";
    throw std::invalid_argument(
        run.DisplayName() + ": " + std::to_string(n) + " samples" + w + "; expected at least " +
        std::to_string(need) + " for the low-pass filter, the trims (" + std::to_string(trims) +
        "), the decimation and the " + std::to_string(model.parameters.size()) + " parameters");
  }

  Regression reg;
  reg.sample_period_s.push_back(dt);
  const double fs = 1.0 / dt;
  // The normalised cut-off of a low-pass given in Hz (or normalised when hz is NaN).
  auto normalised_cutoff = [&](double hz, double normalised, const std::string& field) {
    if (std::isnan(hz)) return normalised;
    const double w = hz / (fs / 2.0);
    if (!(w > 0.0 && w < 1.0))
      throw std::invalid_argument(field + " = " + Num(hz) + "; expected below the Nyquist " +
                                  "frequency " + Num(fs / 2.0) + " Hz of " + run.DisplayName());
    return w;
  };
  const double wn = normalised_cutoff(pre.lowpass_cutoff_hz, pre.lowpass_cutoff_normalised,
                                      "preprocessing.lowpass.cutoff_hz");
  // Forces/torques (scaled), low-passed when asked; empty otherwise (then read in place).
  std::vector<std::vector<double>> filtered_force;
  if (pre.force_lowpass) {
    const TransferFunction fb = ButterLowPass(
        pre.force_lowpass_order,
        normalised_cutoff(pre.force_lowpass_cutoff_hz, pre.force_lowpass_cutoff_normalised,
                          "preprocessing.force_lowpass.cutoff_hz"));
    for (int j = 0; j < axes; ++j) {
      std::vector<double> f(n);
      for (std::size_t k = 0; k < n; ++k) f[k] = force[j]->values[first + k] * force_scale[j];
      filtered_force.push_back(FiltFilt(fb.b, fb.a, f));
    }
  }
  // Positions q (low-passed), one column of n samples per axis; velocities and accelerations are
  // formed from them row by row below.
  std::vector<double> q(n * static_cast<std::size_t>(axes));
  std::vector<bool> moves(static_cast<std::size_t>(axes));
  std::vector<int> moving;  // axes whose position changes, which are the ones low-passed
  for (int j = 0; j < axes; ++j) {
    const auto b = pos[j]->values.begin() + static_cast<std::ptrdiff_t>(first);
    const auto [lo, hi] = std::minmax_element(b, b + static_cast<std::ptrdiff_t>(n));
    moves[static_cast<std::size_t>(j)] = *hi > *lo;
    if (moves[static_cast<std::size_t>(j)] && pre.lowpass) {
      moving.push_back(j);
      continue;
    }
    double* qj = q.data() + static_cast<std::size_t>(j) * n;
    for (std::size_t k = 0; k < n; ++k) qj[k] = pos[j]->values[first + k] * pos_scale[j];
    if (!moves[static_cast<std::size_t>(j)])
      // Exactly zero derivatives (the filter's rounding would otherwise make sign(q') random).
      reg.warnings.push_back(run.DisplayName() + ": axis " + std::to_string(j) + " (channel `" +
                             pos[j]->name + "`) never moves; its velocity and acceleration are 0");
  }
  // Zero-phase low-pass of the channels src[j] (times scale[j]) of the axes `which` into column j
  // of `dst` (n samples per axis).
  auto lowpass_into = [&](const std::vector<int>& which, const std::vector<const Channel*>& src,
                          const std::vector<double>& scale, std::vector<double>* dst) {
    if (which.empty()) return;
    const TransferFunction butter = ButterLowPass(pre.lowpass_order, wn);
    std::vector<double*> out;
    for (int j : which) out.push_back(dst->data() + static_cast<std::size_t>(j) * n);
    const std::size_t m = which.size();
    FiltFiltPick(
        butter.b, butter.a, n, static_cast<int>(m),
        [&](std::size_t s, std::size_t e, double* d) {
          for (std::size_t k = s; k < e; ++k)
            for (std::size_t i = 0; i < m; ++i) {
              const int j = which[i];
              *d++ = src[j]->values[first + k] * scale[j];
            }
        },
        0, 1, out.data());
  };
  lowpass_into(moving, pos, pos_scale, &q);
  // Measured velocities (axes with channels.axes.J.velocity), low-passed like the positions.
  std::vector<double> v;
  std::vector<int> with_velocity;
  std::vector<double> vel_scale(static_cast<std::size_t>(axes), 1.0);
  for (int j = 0; j < axes; ++j)
    if (vel[j] != nullptr && moves[static_cast<std::size_t>(j)]) {
      with_velocity.push_back(j);
      vel_scale[static_cast<std::size_t>(j)] =
          channels.axes[static_cast<std::size_t>(j)].velocity_scale;
    }
  if (!with_velocity.empty()) {
    v.assign(n * static_cast<std::size_t>(axes), 0.0);
    if (pre.lowpass) {
      lowpass_into(with_velocity, vel, vel_scale, &v);
    } else {
      for (int j : with_velocity)
        for (std::size_t k = 0; k < n; ++k)
          v[static_cast<std::size_t>(j) * n + k] = vel[j]->values[first + k] * vel_scale[j];
    }
  }
  // MATLAB gradient(x, dt) at sample k of an n-sample record (n >= 3 here).
  auto gradient = [n, dt](auto&& x, std::size_t k) {
    if (k == 0) return (x(1) - x(0)) / dt;
    if (k + 1 == n) return (x(n - 1) - x(n - 2)) / dt;
    return (x(k + 1) - x(k - 1)) / (2.0 * dt);
  };

  const std::size_t k0 = static_cast<std::size_t>(pre.trim_start);
  const std::size_t k1 = n - static_cast<std::size_t>(pre.trim_end);
  // An axis whose velocity or acceleration over the fitted samples is no larger than the
  // round-off of its position differences carries no information on its mass (nor, for the
  // velocity, its friction): those derivatives are set to exactly 0, as for an axis at rest, so
  // that the fit reports the parameters unidentifiable. Otherwise column scaling blows the
  // round-off column up to full size and the fit reports full rank and a meaningless mass.
  std::vector<bool> accelerates(moves);
  for (int j = 0; j < axes; ++j) {
    if (!moves[static_cast<std::size_t>(j)]) continue;
    const double* qj = q.data() + static_cast<std::size_t>(j) * n;
    const DerivativePeaks peaks = PeakDerivatives(qj, n, k0, k1, gradient, dt);
    const std::string axis =
        run.DisplayName() + ": axis " + std::to_string(j) + " (channel `" + pos[j]->name + "`) ";
    if (peaks.velocity <= kRoundOffMargin * peaks.velocity_round_off) {
      moves[static_cast<std::size_t>(j)] = accelerates[static_cast<std::size_t>(j)] = false;
      reg.warnings.push_back(axis + "moves only by round-off (peak velocity " +
                             Num(peaks.velocity) + "); its velocity and acceleration are 0");
    } else if (peaks.acceleration <= kRoundOffMargin * peaks.acceleration_round_off) {
      accelerates[static_cast<std::size_t>(j)] = false;
      reg.warnings.push_back(axis + "moves at constant velocity (peak acceleration " +
                             Num(peaks.acceleration) +
                             ", round-off of the position differences); "
                             "its acceleration is 0");
    }
  }
  const std::size_t rows = k1 - k0;
  const int p = static_cast<int>(model.parameters.size());
  const std::size_t xcols = static_cast<std::size_t>(axes * p);
  const std::size_t cols = xcols + static_cast<std::size_t>(axes);  // X of every axis, then tau
  const std::size_t r = static_cast<std::size_t>(pre.decimation);
  const std::size_t per_axis = (rows + r - 1) / r;  // rows of each axis after decimation
  const Eigen::Index total = static_cast<Eigen::Index>(per_axis) * axes;
  reg.X.resize(total, p);
  reg.y.resize(total);
  std::vector<char> nonzero(xcols, 0);  // columns of X with a non-zero sample before decimation
  // Fills X and y with the regressor `compute(q, q', q'', Y)` (row-major, axes x p).
  auto build = [&](auto&& compute) {
    // Writes rows [s, e) of the trimmed record, row-major with `cols` values: the regressor
    // Y(q, q', q'') of every axis (row j of Y at columns j * p ..), then tau of every axis.
    std::vector<double> dqs;  // q' of every axis at the samples a call to fill needs
    std::vector<double> qk(static_cast<std::size_t>(axes)), dqk(qk.size()), ddqk(qk.size());
    std::vector<double> Y(xcols);
    auto fill = [&](std::size_t s, std::size_t e, double* d) {
      // Samples k0 + s .. k0 + e - 1, whose q'' needs q' on [lo, hi).
      const std::size_t lo = k0 + s > 0 ? k0 + s - 1 : 0, hi = std::min(k0 + e + 1, n);
      const std::size_t w = hi - lo;
      dqs.resize(static_cast<std::size_t>(axes) * w);
      for (int j = 0; j < axes; ++j) {
        if (!moves[static_cast<std::size_t>(j)]) continue;
        const double* qj = q.data() + static_cast<std::size_t>(j) * n;
        double* dqj = dqs.data() + static_cast<std::size_t>(j) * w;
        if (vel[j] != nullptr) {
          const double* vj = v.data() + static_cast<std::size_t>(j) * n;
          std::copy(vj + lo, vj + hi, dqj);
          continue;
        }
        for (std::size_t k = lo; k < hi; ++k)
          dqj[k - lo] = gradient([qj](std::size_t t) { return qj[t]; }, k);
      }
      for (std::size_t i = s; i < e; ++i, d += cols) {
        const std::size_t k = k0 + i;
        for (int j = 0; j < axes; ++j) {
          qk[j] = q[static_cast<std::size_t>(j) * n + k];
          if (!moves[static_cast<std::size_t>(j)]) {
            dqk[j] = ddqk[j] = 0.0;
            continue;
          }
          const double* dqj = dqs.data() + static_cast<std::size_t>(j) * w;
          dqk[j] = dqj[k - lo];
          ddqk[j] = accelerates[static_cast<std::size_t>(j)]
                        ? gradient([dqj, lo](std::size_t t) { return dqj[t - lo]; }, k)
                        : 0.0;
          if (pre.sign_deadband > 0.0 && std::abs(dqk[j]) <= pre.sign_deadband) dqk[j] = 0.0;
        }
        // With q_r = q the regressor gives the inverse dynamics H q'' + C q' + g + friction.
        compute(qk.data(), dqk.data(), ddqk.data(), Y.data());
        for (std::size_t c = 0; c < xcols; ++c) {
          d[c] = Y[c];
          if (Y[c] != 0.0) nonzero[c] = 1;
        }
        for (int j = 0; j < axes; ++j) {
          double t = 0.0;
          if (filtered_force.empty()) {
            const std::vector<double>& f = force[j]->values;
            t = f[first + k] * force_scale[j];
            // Zero-order-hold average with the previous (scaled) sample.
            if (pre.zoh_force_average && k >= 1) t = 0.5 * (t + f[first + k - 1] * force_scale[j]);
          } else {
            const std::vector<double>& f = filtered_force[static_cast<std::size_t>(j)];
            t = f[k];
            if (pre.zoh_force_average && k >= 1) t = 0.5 * (t + f[k - 1]);
          }
          d[xcols + static_cast<std::size_t>(j)] = t;
        }
      }
    };
    // Column c of the block of axis j: X rows [j * per_axis, (j + 1) * per_axis).
    std::vector<double*> out(cols);
    for (int j = 0; j < axes; ++j) {
      const std::size_t row0 = static_cast<std::size_t>(j) * per_axis;
      for (int c = 0; c < p; ++c)
        out[static_cast<std::size_t>(j * p + c)] = reg.X.col(c).data() + row0;
      out[xcols + static_cast<std::size_t>(j)] = reg.y.data() + row0;
    }
    if (r == 1) {
      constexpr std::size_t kBlock = 256;
      std::vector<double> block(kBlock * cols);
      for (std::size_t s = 0; s < rows; s += kBlock) {
        const std::size_t e = std::min(rows, s + kBlock);
        fill(s, e, block.data());
        for (std::size_t i = s; i < e; ++i)
          for (std::size_t c = 0; c < cols; ++c) out[c][i] = block[(i - s) * cols + c];
      }
    } else {
      const TransferFunction cheby = DecimationFilter(pre.decimation);
      FiltFiltPick(cheby.b, cheby.a, rows, static_cast<int>(cols), fill,
                   DecimationFirst(rows, pre.decimation), r, out.data());
      // An all-zero column stays exactly zero (a never-moving axis stays unidentifiable).
      for (std::size_t c = 0; c < xcols; ++c)
        if (!nonzero[c]) std::fill(out[c], out[c] + per_axis, 0.0);
    }
  };
  if (model.runtime != nullptr) {
    if (model.runtime->Axes() != axes || model.runtime->Params() != p)
      throw std::invalid_argument("model " + model.name + ": the run-time regressor has " +
                                  std::to_string(model.runtime->Axes()) + " axes and " +
                                  std::to_string(model.runtime->Params()) +
                                  " parameters; expected " + std::to_string(axes) + " and " +
                                  std::to_string(p));
    build([&model](const double* qq, const double* dq, const double* ddq, double* Y) {
      model.runtime->Compute(qq, dq, ddq, Y);
    });
  } else {
    VisitRegressor(model.regressor, "model", [&](auto regressor) {
      using R = decltype(regressor);
      build([](const double* qq, const double* dq, const double* ddq, double* Y) {
        R::Compute(qq, dq, dq, ddq, Y);
      });
      return 0;
    });
  }
  reg.weight = Eigen::VectorXd::Constant(total, sel.weight);
  for (int j = 0; j < axes; ++j) reg.row_axis.insert(reg.row_axis.end(), per_axis, j);
  reg.row_run.assign(static_cast<std::size_t>(total), run_index);
  // Row times: the kept samples k0 + DecimationFirst + i r of the window, for every axis.
  const std::size_t kept0 = k0 + (r == 1 ? 0 : DecimationFirst(rows, pre.decimation));
  for (int j = 0; j < axes; ++j)
    for (std::size_t i = 0; i < per_axis; ++i) {
      const std::size_t k = first + kept0 + i * r;
      reg.row_time_s.push_back(time != nullptr ? time->values[k] : static_cast<double>(k) * dt);
    }
  return reg;
}

Regression StackRegressions(const std::vector<Regression>& parts) {
  Regression out;
  if (parts.empty()) return out;
  Eigen::Index rows = 0;
  const Eigen::Index p = parts[0].X.cols();
  for (const auto& r : parts) {
    if (r.X.cols() != p)
      throw std::invalid_argument("StackRegressions: " + std::to_string(r.X.cols()) +
                                  " columns; expected " + std::to_string(p));
    rows += r.X.rows();
  }
  out.X.resize(rows, p);
  out.y.resize(rows);
  out.weight.resize(rows);
  Eigen::Index at = 0;
  for (const auto& r : parts) {
    out.X.middleRows(at, r.X.rows()) = r.X;
    out.y.segment(at, r.y.size()) = r.y;
    out.weight.segment(at, r.weight.size()) = r.weight;
    at += r.X.rows();
    out.row_run.insert(out.row_run.end(), r.row_run.begin(), r.row_run.end());
    out.row_axis.insert(out.row_axis.end(), r.row_axis.begin(), r.row_axis.end());
    out.row_time_s.insert(out.row_time_s.end(), r.row_time_s.begin(), r.row_time_s.end());
    out.sample_period_s.insert(out.sample_period_s.end(), r.sample_period_s.begin(),
                               r.sample_period_s.end());
    out.warnings.insert(out.warnings.end(), r.warnings.begin(), r.warnings.end());
  }
  return out;
}

}  // namespace adaptune
