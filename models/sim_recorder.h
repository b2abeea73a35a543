// The simulator's record phase: tracking-error metrics, divergence detection and the column log
// of one closed-loop run. Channels, in order: t, axis<i>_desired, outputs, e_<output>,
// <input>_cmd, d_<input> (disturbed inputs), <coordinate>_measured (with sensors), the
// controller's continuous states, discrete states and diagnostics (their log names), and
// <coordinate>_obs, <coordinate>_dot_obs per observed coordinate.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "models/controller.h"
#include "models/loop_observer.h"
#include "models/plant.h"
#include "models/simulator.h"

namespace adaptune {

// Sums the disturbance specs per input at t into d (num_inputs values).
void EvaluateDisturbances(const std::vector<DisturbanceSpec>& specs, double t, int num_inputs,
                          double* d);

// Accumulates |e| statistics.
struct Accumulator {
  double max_abs = 0, sum_abs = 0, sum_sq = 0;
  int n = 0;
  void Add(double e) {
    const double a = std::abs(e);
    if (a > max_abs) max_abs = a;
    sum_abs += a;
    sum_sq += e * e;
    ++n;
  }
  ErrorMetrics Get() const;
};

// The signals of one recorded sample; the pointers stay valid for the recorder's lifetime.
struct RecordedSignals {
  const std::vector<double>* x = nullptr;            // plant state
  const std::vector<double>* q_task = nullptr;       // desired task positions at t (NumAxes)
  const std::vector<double>* tau = nullptr;          // command held from t (NumInputs)
  const std::vector<double>* qm = nullptr;           // measured positions (NumDof; with sensors)
  const std::vector<double>* xc = nullptr;           // controller continuous states
  const std::vector<double>* xd = nullptr;           // controller discrete states (after instant k)
  const std::vector<double>* diagnostics = nullptr;  // controller diagnostics at instant k
  const LoopObserver* observer = nullptr;            // estimates fed back (sampled mode)
};

class SimulationRecorder {
 public:
  // Lays out the log of `summary` (which must outlive the recorder) and reserves its columns.
  SimulationRecorder(const Plant& plant, const std::vector<double>& p, const Controller& ctrl,
                     const SimulationOptions& o, const RecordedSignals& signals,
                     SimulationSummary* summary);
  // Records the sample at t: metrics, and the log row every log_every-th finite sample (and at
  // divergence). Returns false and sets the summary's status and message when the run diverged
  // (an error beyond the bound or non-finite, a state beyond its bound or non-finite).
  bool Record(double t);
  // Sampled mode, SimulationOptions::inter_sample_metrics: the tracking error at an integration
  // point t between control instants, plant state x, desired task positions q_task (NumAxes).
  // Enters the inter-sample metrics only (no log row, no divergence check).
  void RecordBetween(double t, const double* x, const double* q_task);
  // True when every entry of v is finite and within the state bound.
  bool StateOk(const std::vector<double>& v) const;
  // Writes the per-output metrics into the summary and trims the log to the recorded rows.
  void Finish();

 private:
  void AddChannel(std::string name, std::string unit);
  void DivergenceMessage(double t);
  // True when the command and the controller's signals of the sample are all finite.
  bool SignalsFinite() const;
  // Writes the sample at t into the log's row slot rows_ (the slot is taken only when the row
  // is kept); returns SignalsFinite().
  bool WriteRow(double t);
  // Makes room for row rows_: the columns grow by a block of rows, zero-filled while the block
  // is about to be written.
  void GrowRows();

  const Plant& plant_;
  const std::vector<double>& p_;
  const SimulationOptions& o_;
  RecordedSignals s_;
  SimulationSummary* sum_;
  int na_, ny_, nu_, n_;
  bool has_dist_, has_sensors_, window_;
  std::vector<bool> dist_on_;
  std::vector<double> y_, dist_;
  bool InWindow(double t) const {
    return window_ && t >= o_.window_start_s - 1e-12 && t <= o_.window_end_s + 1e-12;
  }

  std::vector<Accumulator> acc_whole_, acc_window_;
  bool fine_ = false;                                  // inter-sample metrics on
  std::vector<Accumulator> fine_whole_, fine_window_;  // control instants + points between
  std::vector<double> y_between_;
  int sample_index_ = 0;
  std::vector<double*> column_;  // the log's columns' storage (GrowRows)
  std::size_t rows_ = 0;         // rows recorded
  std::size_t sized_rows_ = 0;   // the columns' current size (>= rows_; Finish trims)
};

}  // namespace adaptune
