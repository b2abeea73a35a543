#include "models/sim_recorder.h"

#include <cmath>
#include <sstream>

namespace adaptune {

void EvaluateDisturbances(const std::vector<DisturbanceSpec>& specs, double t, int num_inputs,
                          double* d) {
  for (int i = 0; i < num_inputs; ++i) d[i] = 0.0;
  for (const auto& ds : specs) d[ds.input] += ds.Evaluate(t);
}

void Accumulator::Add(double e) {
  const double a = std::abs(e);
  if (a > max_abs) max_abs = a;
  sum_abs += a;
  sum_sq += e * e;
  ++n;
}

ErrorMetrics Accumulator::Get() const {
  ErrorMetrics m;
  m.samples = n;
  if (n == 0) return m;
  m.max_abs = max_abs;
  m.mean_abs = sum_abs / n;
  m.rms = std::sqrt(sum_sq / n);
  return m;
}

SimulationRecorder::SimulationRecorder(const Plant& plant, const std::vector<double>& p,
                                       const Controller& ctrl, const SimulationOptions& o,
                                       const RecordedSignals& signals, SimulationSummary* summary)
    : plant_(plant),
      p_(p),
      o_(o),
      s_(signals),
      sum_(summary),
      na_(plant.NumAxes()),
      ny_(plant.NumOutputs()),
      nu_(plant.NumInputs()),
      n_(plant.NumDof()),
      has_dist_(!o.disturbances.empty()),
      has_sensors_(!o.sensors.empty()),
      window_(o.window_end_s > o.window_start_s),
      dist_on_(plant.NumInputs(), false),
      y_(plant.NumOutputs()),
      dist_(plant.NumInputs(), 0.0),
      acc_whole_(plant.NumOutputs()),
      acc_window_(plant.NumOutputs()),
      fine_(o.inter_sample_metrics && o.mode == ControlMode::kSampled),
      fine_whole_(fine_ ? plant.NumOutputs() : 0),
      fine_window_(fine_ ? plant.NumOutputs() : 0),
      y_between_(fine_ ? plant.NumOutputs() : 0) {
  for (const auto& d : o.disturbances) dist_on_[d.input] = true;
  AddChannel("t", "s");
  const auto& outs = plant.Outputs();
  // Desired value per axis, in the unit of the first output compared with it.
  for (int i = 0; i < na_; ++i) {
    std::string unit;
    for (const auto& out : outs)
      if (out.axis == i) {
        unit = out.unit;
        break;
      }
    AddChannel("axis" + std::to_string(i) + "_desired", unit);
  }
  for (const auto& out : outs) AddChannel(out.name, out.unit);
  for (const auto& out : outs) AddChannel("e_" + out.name, out.unit);
  for (const auto& in : plant.Inputs()) AddChannel(in.name + "_cmd", in.unit);
  for (int i = 0; i < nu_; ++i)
    if (dist_on_[i]) AddChannel("d_" + plant.Inputs()[i].name, plant.Inputs()[i].unit);
  if (has_sensors_)
    for (const auto& c : plant.Coordinates()) AddChannel(c.name + "_measured", c.unit);
  for (const auto* list : {&ctrl.ContinuousStates(), &ctrl.DiscreteStates(), &ctrl.Diagnostics()})
    for (const auto& info : *list) AddChannel(info.LogName(), info.unit);
  for (const auto& ax : o.observer.axes) {
    const auto& c = plant.Coordinates()[ax.dof];
    AddChannel(c.name + "_obs", c.unit);
    AddChannel(c.name + "_dot_obs", c.velocity_unit);
  }
  SimulationLog& log = sum_->log;
  log.columns.resize(log.names.size());
  const double step = o.mode == ControlMode::kSampled ? o.sample_period_s : o.step_s;
  const auto expected = static_cast<std::size_t>(o.duration_s / step / o.log_every) + 2;
  for (auto& col : log.columns) col.reserve(expected);
}

void SimulationRecorder::AddChannel(std::string name, std::string unit) {
  sum_->log.names.push_back(std::move(name));
  sum_->log.units.push_back(std::move(unit));
}

bool SimulationRecorder::StateOk(const std::vector<double>& v) const {
  for (double s : v)
    if (!std::isfinite(s) || std::abs(s) > o_.state_bound) return false;
  return true;
}

bool SimulationRecorder::Record(double t) {
  const std::vector<double>& x = *s_.x;
  const std::vector<double>& qd_task = *s_.q_task;
  const std::vector<double>& tau = *s_.tau;
  const auto& outs = plant_.Outputs();
  plant_.EvalOutputs(x.data(), p_.data(), y_.data());
  bool ok = StateOk(x);
  bool finite = true;
  const bool in_window = InWindow(t);
  for (int j = 0; j < ny_; ++j) {
    const double e = y_[j] - qd_task[outs[j].axis];
    if (!std::isfinite(e)) {
      finite = ok = false;
      continue;  // metrics and log hold finite samples only
    }
    if (std::abs(e) > o_.error_bound) ok = false;
    acc_whole_[j].Add(e);
    if (in_window) acc_window_[j].Add(e);
    if (fine_) {
      fine_whole_[j].Add(e);
      if (in_window) fine_window_[j].Add(e);
    }
  }
  for (int i = 0; i < nu_ && finite; ++i) finite = std::isfinite(tau[i]);
  for (const auto* v : {s_.xc, s_.xd, s_.diagnostics})
    for (std::size_t j = 0; j < v->size() && finite; ++j) finite = std::isfinite((*v)[j]);
  if (finite && (sample_index_++ % o_.log_every == 0 || !ok)) {
    auto& cols = sum_->log.columns;
    std::size_t c = 0;
    cols[c++].push_back(t);
    for (int i = 0; i < na_; ++i) cols[c++].push_back(qd_task[i]);
    for (int j = 0; j < ny_; ++j) cols[c++].push_back(y_[j]);
    for (int j = 0; j < ny_; ++j) cols[c++].push_back(y_[j] - qd_task[outs[j].axis]);
    for (int i = 0; i < nu_; ++i) cols[c++].push_back(tau[i]);
    if (has_dist_) {
      EvaluateDisturbances(o_.disturbances, t, nu_, dist_.data());
      for (int i = 0; i < nu_; ++i)
        if (dist_on_[i]) cols[c++].push_back(dist_[i]);
    }
    if (has_sensors_)
      for (int j = 0; j < n_; ++j) cols[c++].push_back((*s_.qm)[j]);
    for (const auto* v : {s_.xc, s_.xd, s_.diagnostics})
      for (double value : *v) cols[c++].push_back(value);
    if (s_.observer)
      for (int i = 0; i < s_.observer->NumAxes(); ++i) {
        cols[c++].push_back(s_.observer->Fed(i)(0));
        cols[c++].push_back(s_.observer->Fed(i)(1));
      }
  }
  if (!ok) DivergenceMessage(t);
  return ok;
}

void SimulationRecorder::DivergenceMessage(double t) {
  const auto& outs = plant_.Outputs();
  const std::vector<double>& qd_task = *s_.q_task;
  sum_->status = SimulationStatus::kDiverged;
  sum_->diverged_at_s = t;
  std::ostringstream os;
  os << "closed loop unstable: diverged at t = " << t << " s (";
  bool first = true;
  for (int j = 0; j < ny_; ++j) {
    const double e = y_[j] - qd_task[outs[j].axis];
    if (!std::isfinite(e) || std::abs(e) > o_.error_bound) {
      os << (first ? "" : ", ") << "|e_" << outs[j].name << "| = " << std::abs(e) << " "
         << outs[j].unit;
      first = false;
    }
  }
  if (first) os << "state non-finite or beyond " << o_.state_bound;
  os << "; bound " << o_.error_bound << ")";
  sum_->message = os.str();
}

bool SimulationRecorder::InWindow(double t) const {
  return window_ && t >= o_.window_start_s - 1e-12 && t <= o_.window_end_s + 1e-12;
}

void SimulationRecorder::RecordBetween(double t, const double* x, const double* q_task) {
  const auto& outs = plant_.Outputs();
  plant_.EvalOutputs(x, p_.data(), y_between_.data());
  const bool in_window = InWindow(t);
  for (int j = 0; j < ny_; ++j) {
    const double e = y_between_[j] - q_task[outs[j].axis];
    if (!std::isfinite(e)) continue;
    fine_whole_[j].Add(e);
    if (in_window) fine_window_[j].Add(e);
  }
}

void SimulationRecorder::Finish() {
  const auto& outs = plant_.Outputs();
  for (int j = 0; j < ny_; ++j)
    sum_->metrics.push_back({outs[j].name, outs[j].unit, acc_whole_[j].Get(), acc_window_[j].Get(),
                             fine_ ? fine_whole_[j].Get() : ErrorMetrics{},
                             fine_ ? fine_window_[j].Get() : ErrorMetrics{}});
}

}  // namespace adaptune
