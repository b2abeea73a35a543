#include "identify/regression.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "identify/filters.h"
#include "models/controller.h"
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
  // Resolve every channel first, so a missing one is reported before the data are checked.
  const Channel* time = nullptr;
  if (!channels.time.empty()) time = &GetChannel(run, channels.time, "channels.time");
  const int axes = model.axes;
  std::vector<const Channel*> pos(axes), force(axes);
  std::vector<double> pos_scale(axes), force_scale(axes);
  for (int j = 0; j < axes; ++j) {
    const AxisChannels& a = channels.axes[static_cast<std::size_t>(j)];
    const std::string f = "channels.axes." + std::to_string(j);
    pos[j] = &GetChannel(run, a.position, f + ".position");
    force[j] = &GetChannel(run, a.force, f + ".force");
    pos_scale[j] =
        ResolveScale(run, a.position_scale, a.position_scale_scalar, f + ".position_scale");
    force_scale[j] = ResolveScale(run, a.force_scale, a.force_scale_scalar, f + ".force_scale");
    if (!std::isfinite(pos_scale[j]) || !std::isfinite(force_scale[j]) || force_scale[j] == 0.0 ||
        pos_scale[j] == 0.0)
      throw std::invalid_argument(run.DisplayName() + ": " + f + " scale factors " +
                                  Num(pos_scale[j]) + " (position), " + Num(force_scale[j]) +
                                  " (force); expected finite and non-zero");
  }
  // Time axis and finiteness of the used channels (messages name file, channel, sample, line).
  {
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
  // Positions, velocities, accelerations per axis.
  std::vector<std::vector<double>> q(axes), dq(axes), ddq(axes), tau(axes);
  double fs = 1.0 / dt;
  double wn = pre.lowpass_cutoff_normalised;
  if (!std::isnan(pre.lowpass_cutoff_hz)) {
    wn = pre.lowpass_cutoff_hz / (fs / 2.0);
    if (!(wn > 0.0 && wn < 1.0))
      throw std::invalid_argument(
          "preprocessing.lowpass.cutoff_hz = " + Num(pre.lowpass_cutoff_hz) +
          "; expected below the Nyquist "
          "frequency " +
          Num(fs / 2.0) + " Hz of " + run.DisplayName());
  }
  TransferFunction butter;
  if (pre.lowpass) butter = ButterLowPass(pre.lowpass_order, wn);
  for (int j = 0; j < axes; ++j) {
    std::vector<double> raw(pos[j]->values.begin() + static_cast<std::ptrdiff_t>(first),
                            pos[j]->values.begin() + static_cast<std::ptrdiff_t>(last));
    const auto [lo, hi] = std::minmax_element(raw.begin(), raw.end());
    const bool moves = *hi > *lo;
    for (double& v : raw) v *= pos_scale[j];
    tau[j].assign(force[j]->values.begin() + static_cast<std::ptrdiff_t>(first),
                  force[j]->values.begin() + static_cast<std::ptrdiff_t>(last));
    for (double& v : tau[j]) v *= force_scale[j];
    if (pre.zoh_force_average)
      for (std::size_t k = tau[j].size() - 1; k >= 1; --k)
        tau[j][k] = 0.5 * (tau[j][k] + tau[j][k - 1]);
    if (!moves) {
      // Exactly zero derivatives (the filter's rounding would otherwise make sign(q') random).
      q[j] = raw;
      dq[j].assign(n, 0.0);
      ddq[j].assign(n, 0.0);
      reg.warnings.push_back(run.DisplayName() + ": axis " + std::to_string(j) + " (channel `" +
                             pos[j]->name + "`) never moves; its velocity and acceleration are 0");
      continue;
    }
    q[j] = pre.lowpass ? FiltFilt(butter.b, butter.a, raw) : raw;
    dq[j] = Gradient(q[j], dt);
    ddq[j] = Gradient(dq[j], dt);
    if (pre.sign_deadband > 0.0)
      for (double& v : dq[j])
        if (std::abs(v) <= pre.sign_deadband) v = 0.0;
  }
  const std::size_t k0 = static_cast<std::size_t>(pre.trim_start);
  const std::size_t k1 = n - static_cast<std::size_t>(pre.trim_end);
  const std::size_t rows = k1 - k0;
  const int p = static_cast<int>(model.parameters.size());
  // Per-axis blocks X_j (rows x p), y_j.
  std::vector<Eigen::MatrixXd> xa(axes, Eigen::MatrixXd(static_cast<Eigen::Index>(rows), p));
  std::vector<Eigen::VectorXd> ya(axes, Eigen::VectorXd(static_cast<Eigen::Index>(rows)));
  VisitRegressor(model.regressor, "model", [&](auto r) {
    using R = decltype(r);
    double qk[R::kAxes], dqk[R::kAxes], ddqk[R::kAxes], Y[R::kAxes * R::kParams];
    for (std::size_t k = k0; k < k1; ++k) {
      for (int j = 0; j < R::kAxes; ++j) {
        qk[j] = q[j][k];
        dqk[j] = dq[j][k];
        ddqk[j] = ddq[j][k];
      }
      // With q_r = q the regressor gives the inverse dynamics H q'' + C q' + g + friction.
      R::Compute(qk, dqk, dqk, ddqk, Y);
      const Eigen::Index i = static_cast<Eigen::Index>(k - k0);
      for (int j = 0; j < R::kAxes; ++j) {
        for (int c = 0; c < R::kParams; ++c) xa[j](i, c) = Y[j * R::kParams + c];
        ya[j](i) = tau[j][k];
      }
    }
    return 0;
  });
  if (pre.decimation > 1) {
    auto dec = [&](const Eigen::VectorXd& v) {
      const std::vector<double> d =
          Decimate(std::vector<double>(v.data(), v.data() + v.size()), pre.decimation);
      return Eigen::VectorXd(
          Eigen::Map<const Eigen::VectorXd>(d.data(), static_cast<Eigen::Index>(d.size())));
    };
    for (int j = 0; j < axes; ++j) {
      Eigen::VectorXd yd = dec(ya[j]);
      Eigen::MatrixXd xd(yd.size(), p);
      for (int c = 0; c < p; ++c) {
        // An all-zero column stays exactly zero (a never-moving axis stays unidentifiable).
        if (xa[j].col(c).cwiseAbs().maxCoeff() == 0.0)
          xd.col(c).setZero();
        else
          xd.col(c) = dec(xa[j].col(c));
      }
      xa[j] = std::move(xd);
      ya[j] = std::move(yd);
    }
  }
  Eigen::Index total = 0;
  for (int j = 0; j < axes; ++j) total += ya[j].size();
  reg.X.resize(total, p);
  reg.y.resize(total);
  reg.weight = Eigen::VectorXd::Constant(total, sel.weight);
  Eigen::Index at = 0;
  for (int j = 0; j < axes; ++j) {
    reg.X.middleRows(at, ya[j].size()) = xa[j];
    reg.y.segment(at, ya[j].size()) = ya[j];
    at += ya[j].size();
    reg.row_axis.insert(reg.row_axis.end(), static_cast<std::size_t>(ya[j].size()), j);
  }
  reg.row_run.assign(static_cast<std::size_t>(total), run_index);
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
    out.sample_period_s.insert(out.sample_period_s.end(), r.sample_period_s.begin(),
                               r.sample_period_s.end());
    out.warnings.insert(out.warnings.end(), r.warnings.begin(), r.warnings.end());
  }
  return out;
}

}  // namespace adaptune
