#include "models/sim_recorder.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace adaptune {

void EvaluateDisturbances(const std::vector<DisturbanceSpec>& specs, double t, int num_inputs,
                          double* d) {
  for (int i = 0; i < num_inputs; ++i) d[i] = 0.0;
  for (const auto& ds : specs) d[ds.input] += ds.Evaluate(t);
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
  column_.resize(log.columns.size());
}

namespace {
constexpr std::size_t kRowBlock = 64;  // rows added to the columns at a time
}  // namespace

void SimulationRecorder::GrowRows() {
  auto& cols = sum_->log.columns;
  // Within the reserved capacity first (no reallocation), then in blocks.
  const std::size_t capacity = cols.empty() ? 0 : cols[0].capacity();
  sized_rows_ = capacity > sized_rows_ ? std::min(capacity, sized_rows_ + kRowBlock)
                                       : sized_rows_ + kRowBlock;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    cols[c].resize(sized_rows_);
    column_[c] = cols[c].data();
  }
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

bool SimulationRecorder::SignalsFinite() const {
  bool finite = true;
  for (const auto* v : {s_.tau, s_.xc, s_.xd, s_.diagnostics})
    for (double value : *v) finite &= std::isfinite(value);
  return finite;
}

bool SimulationRecorder::WriteRow(double t) {
  if (rows_ == sized_rows_) GrowRows();
  const std::vector<double>& qd_task = *s_.q_task;
  const auto& outs = plant_.Outputs();
  double* const* col = column_.data();
  const std::size_t r = rows_;
  std::size_t c = 0;
  bool finite = true;
  auto put = [&](double value) { col[c++][r] = value; };
  auto put_checked = [&](double value) {
    col[c++][r] = value;
    finite &= std::isfinite(value);
  };
  put(t);
  for (int i = 0; i < na_; ++i) put(qd_task[i]);
  for (int j = 0; j < ny_; ++j) put(y_[j]);
  for (int j = 0; j < ny_; ++j) put(y_[j] - qd_task[outs[j].axis]);
  for (double value : *s_.tau) put_checked(value);
  if (has_dist_) {
    EvaluateDisturbances(o_.disturbances, t, nu_, dist_.data());
    for (int i = 0; i < nu_; ++i)
      if (dist_on_[i]) put(dist_[i]);
  }
  if (has_sensors_)
    for (int j = 0; j < n_; ++j) put((*s_.qm)[j]);
  for (const auto* v : {s_.xc, s_.xd, s_.diagnostics})
    for (double value : *v) put_checked(value);
  if (s_.observer)
    for (int i = 0; i < s_.observer->NumAxes(); ++i) {
      put(s_.observer->Fed(i)(0));
      put(s_.observer->Fed(i)(1));
    }
  return finite;
}

bool SimulationRecorder::Record(double t) {
  const std::vector<double>& x = *s_.x;
  const std::vector<double>& qd_task = *s_.q_task;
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
  // The log holds every log_every-th sample whose errors and signals are all finite (counted
  // over those samples), and the sample at divergence. The row is written into its slot and
  // kept when the signals turn out finite.
  if (finite) {
    if (!ok || sample_index_ % o_.log_every == 0) {
      if (WriteRow(t)) {
        ++rows_;
        ++sample_index_;
      }
    } else if (SignalsFinite()) {
      ++sample_index_;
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
  for (auto& col : sum_->log.columns) col.resize(rows_);
  const auto& outs = plant_.Outputs();
  for (int j = 0; j < ny_; ++j)
    sum_->metrics.push_back({outs[j].name, outs[j].unit, acc_whole_[j].Get(), acc_window_[j].Get(),
                             fine_ ? fine_whole_[j].Get() : ErrorMetrics{},
                             fine_ ? fine_window_[j].Get() : ErrorMetrics{}});
}

}  // namespace adaptune
