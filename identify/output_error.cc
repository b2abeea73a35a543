#include "identify/output_error.h"

#include <ceres/ceres.h>
#include <ceres/covariance.h>
#include <ceres/jet.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "models/fixed_step.h"
#include "models/plant_registry.h"

namespace adaptune {
namespace {

constexpr int kMaxJetDimension = 32;

double ValueOf(double v) { return v; }
template <int N>
double ValueOf(const ceres::Jet<double, N>& v) {
  return v.a;
}

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

[[noreturn]] void Throw(const std::string& message) { throw std::invalid_argument(message); }

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The checked, index-resolved problem shared by the cost functions and the reports.
struct Prepared {
  std::shared_ptr<const Plant> plant;
  std::vector<double> base;  // full plant parameter vector (fixed values, starting values)
  std::vector<int> free;     // plant parameter index of each estimated parameter
  std::vector<double> scale, lower, upper;  // per free parameter [unit]; theta = p / scale
  std::vector<int> outputs;                 // plant output index of each matched output
  struct Run {
    std::vector<int> estimated_states;  // state indices of the estimated initial values
    std::vector<char> use;              // per sample: a residual sample
    int num_residual_samples = 0;
    bool use_command = false;
    int num_residuals = 0;
  };
  std::vector<Run> runs;
};

Prepared Prepare(const OutputErrorProblem& pr, const OutputErrorOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) Throw("output error options: " + why);
  Prepared P;
  if (pr.plant)
    P.plant = pr.plant;
  else
    P.plant = MakePlant(pr.plant_model, pr.plant_options, "plant_model");
  const Plant& plant = *P.plant;
  const ParameterList& params = plant.Parameters();
  P.base = plant.NominalParameters();
  for (const auto& [name, value] : pr.parameter_values) {
    const int i = FindParameter(params, name);
    if (i < 0)
      Throw("parameter_values." + name + ": unknown parameter of plant " + plant.Name() +
            "; expected one of " + ParameterNames(params));
    if (!std::isfinite(value))
      Throw("parameter_values." + name + " = " + Num(value) + "; expected a finite value");
    P.base[i] = value;
  }
  if (pr.estimate.empty()) Throw("estimate: empty; expected at least one parameter to fit");
  std::set<std::string> seen;
  for (const auto& e : pr.estimate) {
    const int i = FindParameter(params, e.name);
    if (i < 0)
      Throw("estimate." + e.name + ": unknown parameter of plant " + plant.Name() +
            "; expected one of " + ParameterNames(params));
    if (!seen.insert(e.name).second) Throw("estimate." + e.name + ": listed twice");
    const double init = std::isnan(e.initial) ? P.base[i] : e.initial;
    const double lo = std::isnan(e.lower) ? params[i].lower : e.lower;
    const double hi = std::isnan(e.upper) ? params[i].upper : e.upper;
    if (!std::isfinite(init))
      Throw("estimate." + e.name + ".initial = " + Num(init) + "; expected a finite value");
    if (!(lo <= hi))
      Throw("estimate." + e.name + ".lower = " + Num(lo) + "; expected <= upper = " + Num(hi));
    if (!(init >= lo && init <= hi))
      Throw("estimate." + e.name + ".initial = " + Num(init) + "; expected within the bounds [" +
            Num(lo) + ", " + Num(hi) + "]");
    P.base[i] = init;
    P.free.push_back(i);
    P.scale.push_back(init != 0.0 ? std::abs(init) : 1.0);
    P.lower.push_back(lo);
    P.upper.push_back(hi);
  }
  std::vector<std::string> output_names;
  for (const auto& out : plant.Outputs()) output_names.push_back(out.name);
  if (pr.outputs.empty()) Throw("outputs: empty; expected one or more of " + Join(output_names));
  for (const auto& name : pr.outputs) {
    const auto it = std::find(output_names.begin(), output_names.end(), name);
    if (it == output_names.end())
      Throw("outputs: '" + name + "' is not an output of plant " + plant.Name() +
            "; expected one of " + Join(output_names));
    P.outputs.push_back(static_cast<int>(it - output_names.begin()));
  }
  const bool cascade = pr.excitation == OeExcitation::kEmpsCascade;
  const bool joint_pd = pr.excitation == OeExcitation::kJointPd;
  const bool closed = cascade || joint_pd;
  if (cascade) {
    if (!pr.cascade.IsValid(&why)) Throw(why);
    if (plant.NumInputs() != 1)
      Throw("excitation = emps_cascade needs a single-input plant; " + plant.Name() + " has " +
            std::to_string(plant.NumInputs()));
  }
  if (joint_pd) {
    if (plant.NumInputs() != plant.NumDof())
      Throw("excitation = joint_pd needs one input per coordinate; " + plant.Name() + " has " +
            std::to_string(plant.NumInputs()) + " inputs and " + std::to_string(plant.NumDof()) +
            " coordinates");
    if (!pr.pd.IsValid(plant.NumInputs(), &why)) Throw(why);
  }
  if (pr.runs.empty()) Throw("runs: empty; expected at least one logged run");
  const int nu = plant.NumInputs(), nx = plant.NumStates();
  const int nf = static_cast<int>(P.free.size());
  for (std::size_t r = 0; r < pr.runs.size(); ++r) {
    const OutputErrorRun& run = pr.runs[r];
    const std::string f = "runs[" + std::to_string(r) + "]" +
                          (run.name.empty() ? std::string() : " (" + run.name + ")");
    if (!(run.sample_period_s > 0) || !std::isfinite(run.sample_period_s))
      Throw(f + ".sample_period_s = " + Num(run.sample_period_s) + "; expected > 0");
    if (run.measured.size() != pr.outputs.size())
      Throw(f + ".measured: " + std::to_string(run.measured.size()) +
            " channels; expected one per output (" + std::to_string(pr.outputs.size()) + ")");
    const std::size_t N = run.measured[0].size();
    if (N < 2) Throw(f + ".measured: " + std::to_string(N) + " samples; expected >= 2");
    auto check_channels = [&](const std::vector<std::vector<double>>& ch, const char* field,
                              std::size_t expected) {
      if (ch.size() != expected)
        Throw(f + "." + field + ": " + std::to_string(ch.size()) + " channels; expected " +
              std::to_string(expected));
      for (std::size_t c = 0; c < ch.size(); ++c) {
        if (ch[c].size() != N)
          Throw(f + "." + field + "[" + std::to_string(c) + "]: " + std::to_string(ch[c].size()) +
                " samples; expected " + std::to_string(N) + " (as measured)");
        for (std::size_t k = 0; k < N; ++k)
          if (!std::isfinite(ch[c][k]))
            Throw(f + "." + field + "[" + std::to_string(c) + "] at sample " + std::to_string(k) +
                  " = " + Num(ch[c][k]) + "; expected a finite value");
      }
    };
    check_channels(run.measured, "measured", pr.outputs.size());
    if (joint_pd) {
      check_channels(run.reference, "reference", static_cast<std::size_t>(nu));
      check_channels(run.reference_rate, "reference_rate", static_cast<std::size_t>(nu));
    } else if (cascade) {
      check_channels(run.reference, "reference", 1);
      if (std::abs(pr.cascade.sample_period_s - run.sample_period_s) > 1e-9 * run.sample_period_s)
        Throw(f + ".sample_period_s = " + Num(run.sample_period_s) +
              "; expected the controller period cascade.sample_period_s = " +
              Num(pr.cascade.sample_period_s));
    } else {
      check_channels(run.inputs, "inputs", nu);
    }
    Prepared::Run pre;
    pre.use_command = closed && o.command_weight > 0;
    if (pre.use_command) check_channels(run.command, "command", nu);
    if (static_cast<int>(run.initial_state.size()) != nx)
      Throw(f + ".initial_state: " + std::to_string(run.initial_state.size()) +
            " values; expected " + std::to_string(nx) + " (" + Join(plant.StateNames()) + ")");
    for (double v : run.initial_state)
      if (!std::isfinite(v)) Throw(f + ".initial_state: " + Num(v) + "; expected finite values");
    for (const auto& s : run.estimate_initial_state) {
      const auto& names = plant.StateNames();
      const auto it = std::find(names.begin(), names.end(), s);
      if (it == names.end())
        Throw(f + ".estimate_initial_state: '" + s + "' is not a state of plant " + plant.Name() +
              "; expected one of " + Join(names));
      const int idx = static_cast<int>(it - names.begin());
      if (std::find(pre.estimated_states.begin(), pre.estimated_states.end(), idx) !=
          pre.estimated_states.end())
        Throw(f + ".estimate_initial_state: '" + s + "' listed twice");
      pre.estimated_states.push_back(idx);
    }
    if (nf + static_cast<int>(pre.estimated_states.size()) > kMaxJetDimension)
      Throw(f + ": " + std::to_string(nf) + " parameters + " +
            std::to_string(pre.estimated_states.size()) +
            " initial states to estimate; expected at most " + std::to_string(kMaxJetDimension));
    if (!(run.weight > 0) || !std::isfinite(run.weight))
      Throw(f + ".weight = " + Num(run.weight) + "; expected > 0");
    if (!(run.window_end_s >= run.window_start_s))
      Throw(f + ".window_end_s = " + Num(run.window_end_s) +
            "; expected >= window_start_s = " + Num(run.window_start_s));
    pre.use.assign(N, 0);
    int in_window = 0;
    for (std::size_t k = 0; k < N; ++k) {
      const double t = static_cast<double>(k) * run.sample_period_s;
      if (t < run.window_start_s - 1e-9 * run.sample_period_s ||
          t > run.window_end_s + 1e-9 * run.sample_period_s)
        continue;
      if (in_window++ % o.residual_stride == 0) {
        pre.use[k] = 1;
        ++pre.num_residual_samples;
      }
    }
    if (pre.num_residual_samples == 0)
      Throw(f + ": the window [" + Num(run.window_start_s) + ", " + Num(run.window_end_s) +
            "] s holds no sample of the run (0 .. " +
            Num(static_cast<double>(N - 1) * run.sample_period_s) + " s)");
    pre.num_residuals = pre.num_residual_samples *
                        (static_cast<int>(pr.outputs.size()) + (pre.use_command ? nu : 0));
    P.runs.push_back(std::move(pre));
  }
  return P;
}

// Simulates run r with parameters p and initial state x0 (both full vectors of T). Writes the
// run's residuals (when non-null) and the per-sample record (when non-null, T = double only).
// Returns false when the state becomes non-finite.
template <typename T, class PlantT>
bool SimulateRun(const PlantT& plant, const Prepared& P, const OutputErrorProblem& pr,
                 const OutputErrorOptions& o, int r, const T* p, const T* x0, T* residuals,
                 OutputErrorRunResult* rec) {
  constexpr int n = PlantT::kDof;
  const OutputErrorRun& run = pr.runs[r];
  const Prepared::Run& pre = P.runs[r];
  const int nx = plant.NumStates(), nu = plant.NumInputs();
  const int ny = static_cast<int>(P.outputs.size());
  const std::size_t N = run.measured[0].size();
  const bool cascade_loop = pr.excitation == OeExcitation::kEmpsCascade;
  const bool pd_loop = pr.excitation == OeExcitation::kJointPd;
  const double sw = std::sqrt(run.weight);
  const double swc = sw * std::sqrt(o.command_weight);
  std::vector<T> x(x0, x0 + nx), u(nu, T(0)), y(plant.NumOutputs());
  FixedStepRk4<T> rk4(nx);
  EmpsCascadeController<T> cascade(pr.cascade, x[0]);
  const double h = run.sample_period_s / o.substeps;
  auto f = [&](const T* xx, T* dx) { plant.template DerivativesT<T>(T(0), xx, u.data(), p, dx); };
  int idx = 0;
  for (std::size_t k = 0; k < N; ++k) {
    for (int i = 0; i < nx; ++i) {
      if (!std::isfinite(ValueOf(x[i]))) {
        if (rec) {
          rec->ok = false;
          rec->message = "non-finite state " + plant.StateNames()[i] +
                         " at t = " + Num(static_cast<double>(k) * run.sample_period_s) + " s";
        }
        return false;
      }
    }
    plant.model().EvalOutputs(x.data(), x.data() + n, p, y.data());
    if (cascade_loop || pd_loop) {
      T qc[n] = {}, qcd[n] = {};
      plant.model().Feedback(x.data(), x.data() + n, FeedbackOptions{}, qc, qcd);
      if (cascade_loop) {
        u[0] = cascade.Update(T(run.reference[0][k]), qc[0]);
      } else {
        for (int i = 0; i < std::min(nu, n); ++i)  // nu == n (checked in Prepare)
          u[i] = pr.pd.kp[i] * (run.reference[i][k] - qc[i]) +
                 pr.pd.kd[i] * (run.reference_rate[i][k] - qcd[i]);
      }
    } else {
      for (int i = 0; i < nu; ++i) u[i] = T(run.inputs[i][k]);
    }
    if (residuals && pre.use[k]) {
      for (int j = 0; j < ny; ++j) residuals[idx++] = sw * (y[P.outputs[j]] - run.measured[j][k]);
      if (pre.use_command)
        for (int i = 0; i < nu; ++i) residuals[idx++] = swc * (u[i] - run.command[i][k]);
    }
    if constexpr (std::is_same_v<T, double>) {
      if (rec) {
        rec->t.push_back(static_cast<double>(k) * run.sample_period_s);
        for (int j = 0; j < ny; ++j) rec->simulated[j].push_back(y[P.outputs[j]]);
        for (int i = 0; i < nu; ++i) rec->command[i].push_back(u[i]);
      }
    }
    if (k + 1 < N) rk4.Steps(f, h, o.substeps, x.data());
  }
  return true;
}

// The residuals of one run as a Ceres cost: parameter blocks [theta (free parameters / scale)]
// and, when the run estimates initial states, [their offsets from initial_state].
template <class PlantT>
class RunCost final : public ceres::CostFunction {
 public:
  RunCost(const PlantT& plant, const Prepared& P, const OutputErrorProblem& pr,
          const OutputErrorOptions& o, int r)
      : plant_(plant), P_(P), pr_(pr), o_(o), r_(r) {
    set_num_residuals(P.runs[r].num_residuals);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(P.free.size()));
    if (!P.runs[r].estimated_states.empty())
      mutable_parameter_block_sizes()->push_back(
          static_cast<int>(P.runs[r].estimated_states.size()));
  }

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    if (!jacobians) return Eval<double>(params, residuals, nullptr);
    const int dim = static_cast<int>(P_.free.size() + P_.runs[r_].estimated_states.size());
    // A few Jet sizes keep the number of instantiations (and the build time) down; unused
    // derivative slots stay zero.
    if (dim <= 1) return EvalJet<1>(params, residuals, jacobians);
    if (dim <= 4) return EvalJet<4>(params, residuals, jacobians);
    if (dim <= 8) return EvalJet<8>(params, residuals, jacobians);
    if (dim <= 16) return EvalJet<16>(params, residuals, jacobians);
    return EvalJet<kMaxJetDimension>(params, residuals, jacobians);
  }

 private:
  // Values (T = double) or values with derivatives seeded by the caller (T = Jet).
  template <typename T>
  bool Eval(double const* const* params, T* residuals, const int* seed) const {
    const int nf = static_cast<int>(P_.free.size());
    const auto& est = P_.runs[r_].estimated_states;
    std::vector<T> p(P_.base.begin(), P_.base.end());
    for (int j = 0; j < nf; ++j) p[P_.free[j]] = Seed<T>(params[0][j], seed ? j : -1) * P_.scale[j];
    const auto& init = pr_.runs[r_].initial_state;
    std::vector<T> x0(init.begin(), init.end());
    for (std::size_t j = 0; j < est.size(); ++j)
      x0[est[j]] = T(init[est[j]]) + Seed<T>(params[1][j], seed ? nf + static_cast<int>(j) : -1);
    return SimulateRun<T>(plant_, P_, pr_, o_, r_, p.data(), x0.data(), residuals, nullptr);
  }

  template <typename T>
  static T Seed(double value, int index) {
    if constexpr (std::is_same_v<T, double>) {
      return value;
    } else {
      return index >= 0 ? T(value, index) : T(value);
    }
  }

  template <int N>
  bool EvalJet(double const* const* params, double* residuals, double** jacobians) const {
    using J = ceres::Jet<double, N>;
    const int m = num_residuals();
    std::vector<J> res(m);
    const int seed = 1;
    if (!Eval<J>(params, res.data(), &seed)) return false;
    const int nf = static_cast<int>(P_.free.size());
    const int ne = static_cast<int>(P_.runs[r_].estimated_states.size());
    for (int i = 0; i < m; ++i) {
      residuals[i] = res[i].a;
      if (jacobians[0])
        for (int j = 0; j < nf; ++j) jacobians[0][i * nf + j] = res[i].v[j];
      if (ne > 0 && jacobians[1])
        for (int j = 0; j < ne; ++j) jacobians[1][i * ne + j] = res[i].v[nf + j];
    }
    return true;
  }

  const PlantT& plant_;
  const Prepared& P_;
  const OutputErrorProblem& pr_;
  const OutputErrorOptions& o_;
  int r_;
};

// Runs every run once in double precision and fills the records and quality figures.
std::vector<OutputErrorRunResult> SimulateAll(const Prepared& P, const OutputErrorProblem& pr,
                                              const OutputErrorOptions& o,
                                              const std::vector<double>& p,
                                              const std::vector<std::vector<double>>& x0) {
  std::vector<OutputErrorRunResult> out;
  VisitPlant(*P.plant, [&](const auto& plant) {
    for (std::size_t r = 0; r < pr.runs.size(); ++r) {
      OutputErrorRunResult rec;
      rec.name = pr.runs[r].name;
      for (int j : P.outputs) {
        rec.outputs.push_back(plant.Outputs()[j].name);
        rec.units.push_back(plant.Outputs()[j].unit);
      }
      rec.measured = pr.runs[r].measured;
      rec.simulated.resize(P.outputs.size());
      rec.command.resize(plant.NumInputs());
      rec.initial_state = x0[r];
      SimulateRun<double>(plant, P, pr, o, static_cast<int>(r), p.data(), x0[r].data(), nullptr,
                          &rec);
      out.push_back(std::move(rec));
    }
  });
  return out;
}

FitQuality Quality(const std::string& signal, const std::string& unit, const std::vector<double>& y,
                   const std::vector<double>& yhat, const OutputErrorRun& run) {
  FitQuality q;
  q.signal = signal;
  q.unit = unit;
  double mean = 0.0;
  std::vector<std::size_t> ks;
  for (std::size_t k = 0; k < yhat.size(); ++k) {
    const double t = static_cast<double>(k) * run.sample_period_s;
    if (t < run.window_start_s - 1e-9 * run.sample_period_s ||
        t > run.window_end_s + 1e-9 * run.sample_period_s)
      continue;
    ks.push_back(k);
    mean += y[k];
  }
  if (ks.empty()) return q;
  mean /= static_cast<double>(ks.size());
  double se = 0, sy = 0, sd = 0;
  for (std::size_t k : ks) {
    const double e = y[k] - yhat[k];
    se += e * e;
    sy += y[k] * y[k];
    sd += (y[k] - mean) * (y[k] - mean);
  }
  q.num_samples = static_cast<int>(ks.size());
  q.residual_rms = std::sqrt(se / static_cast<double>(ks.size()));
  q.relative_error_pct = sy > 0 ? 100.0 * std::sqrt(se / sy) : std::nan("");
  q.fit_pct = sd > 0 ? 100.0 * (1.0 - std::sqrt(se / sd)) : std::nan("");
  return q;
}

Eigen::MatrixXd ToDense(const ceres::CRSMatrix& crs) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int i = 0; i < crs.num_rows; ++i)
    for (int k = crs.rows[i]; k < crs.rows[i + 1]; ++k) J(i, crs.cols[k]) = crs.values[k];
  return J;
}

// The HAC sandwich of the scaled free parameters: bread = their block of (J^T J)^-1 (`bread`,
// the initial states already marginalised), scores h_s = sum of Jp_i^T e_i over the residual rows
// i of residual sample s (outputs and command errors of one instant share it), each run an
// independent segment. `Jp` holds the parameter columns with the initial-state directions
// projected out; `residuals` the rows in BuildProblem's order (run by run, sample-major).
HacCovariance OeHacCovariance(const Prepared& P, const Eigen::MatrixXd& Jp,
                              const std::vector<double>& residuals, const Eigen::MatrixXd& bread,
                              const HacOptions& hac) {
  const Eigen::Index nf = Jp.cols();
  Eigen::Index samples = 0;
  for (const auto& run : P.runs) samples += run.num_residual_samples;
  Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(samples, nf);
  std::vector<Segment> segments;
  Eigen::Index row = 0, sample = 0;
  for (const auto& run : P.runs) {
    const int per_sample = run.num_residuals / run.num_residual_samples;
    segments.push_back({sample, sample + run.num_residual_samples});
    for (int s = 0; s < run.num_residual_samples; ++s, ++sample)
      for (int i = 0; i < per_sample; ++i, ++row)
        scores.row(sample) += residuals[static_cast<std::size_t>(row)] * Jp.row(row);
  }
  return HacSandwich(bread, scores, segments, hac);
}

// Builds the Ceres problem over theta (scaled free parameters) and the per-run initial-state
// offsets. `theta` and `offsets` must outlive the problem.
void BuildProblem(const Prepared& P, const OutputErrorProblem& pr, const OutputErrorOptions& o,
                  ceres::Problem* problem, std::vector<double>* theta,
                  std::vector<std::vector<double>>* offsets, bool bounds) {
  const int nf = static_cast<int>(P.free.size());
  theta->resize(nf);
  for (int j = 0; j < nf; ++j) (*theta)[j] = P.base[P.free[j]] / P.scale[j];
  offsets->assign(pr.runs.size(), {});
  for (std::size_t r = 0; r < pr.runs.size(); ++r)
    (*offsets)[r].assign(P.runs[r].estimated_states.size(), 0.0);
  VisitPlant(*P.plant, [&](const auto& plant) {
    using PlantT = std::decay_t<decltype(plant)>;
    for (std::size_t r = 0; r < pr.runs.size(); ++r) {
      auto* cost = new RunCost<PlantT>(plant, P, pr, o, static_cast<int>(r));
      std::vector<double*> blocks{theta->data()};
      if (!(*offsets)[r].empty()) blocks.push_back((*offsets)[r].data());
      problem->AddResidualBlock(cost, nullptr, blocks);
    }
  });
  if (bounds) {
    for (int j = 0; j < nf; ++j) {
      if (std::isfinite(P.lower[j]))
        problem->SetParameterLowerBound(theta->data(), j, P.lower[j] / P.scale[j]);
      if (std::isfinite(P.upper[j]))
        problem->SetParameterUpperBound(theta->data(), j, P.upper[j] / P.scale[j]);
    }
  }
}

std::vector<double*> BlockOrder(std::vector<double>* theta,
                                std::vector<std::vector<double>>* offsets) {
  std::vector<double*> order{theta->data()};
  for (auto& off : *offsets)
    if (!off.empty()) order.push_back(off.data());
  return order;
}

}  // namespace

const char* OeExcitationName(OeExcitation excitation) {
  switch (excitation) {
    case OeExcitation::kOpenLoop:
      return "open_loop";
    case OeExcitation::kEmpsCascade:
      return "emps_cascade";
    case OeExcitation::kJointPd:
      return "joint_pd";
  }
  return "?";
}

bool JointPdOptions::IsValid(int inputs, std::string* why) const {
  for (const auto* gains : {&kp, &kd}) {
    const std::string field = gains == &kp ? "pd.kp" : "pd.kd";
    std::ostringstream os;
    if (static_cast<int>(gains->size()) != inputs) {
      os << field << ": " << gains->size() << " values; expected " << inputs << " (one per input)";
    } else {
      for (std::size_t i = 0; i < gains->size() && os.tellp() == 0; ++i)
        if (!((*gains)[i] >= 0) || !std::isfinite((*gains)[i]))
          os << field << "[" << i << "] = " << (*gains)[i] << "; expected >= 0 and finite";
    }
    if (os.tellp() > 0) {
      if (why) *why = os.str();
      return false;
    }
  }
  return true;
}

bool OutputErrorOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* field, double value, const char* rule) {
    if (why) {
      std::ostringstream os;
      os << field << " = " << value << "; expected " << rule;
      *why = os.str();
    }
    return false;
  };
  if (substeps < 1) return fail("substeps", substeps, ">= 1");
  if (residual_stride < 1) return fail("residual_stride", residual_stride, ">= 1");
  if (!(command_weight >= 0) || !std::isfinite(command_weight))
    return fail("command_weight", command_weight, ">= 0 and finite");
  if (max_iterations < 1) return fail("max_iterations", max_iterations, ">= 1");
  if (!(function_tolerance > 0)) return fail("function_tolerance", function_tolerance, "> 0");
  if (!(gradient_tolerance > 0)) return fail("gradient_tolerance", gradient_tolerance, "> 0");
  if (!(parameter_tolerance > 0)) return fail("parameter_tolerance", parameter_tolerance, "> 0");
  if (num_threads < 1) return fail("num_threads", num_threads, ">= 1");
  if (!(null_space_tolerance > 0 && null_space_tolerance < 1))
    return fail("null_space_tolerance", null_space_tolerance, "in (0, 1)");
  if (!(max_steps > 0)) return fail("max_steps", max_steps, "> 0");
  if (!residual_analysis.IsValid(why)) {
    *why = "residual_analysis." + *why;
    return false;
  }
  return true;
}

std::vector<OutputErrorRunResult> SimulateOutputErrorRuns(const OutputErrorProblem& problem,
                                                          const OutputErrorOptions& options,
                                                          const std::vector<double>& parameters) {
  const Prepared P = Prepare(problem, options);
  std::vector<double> p = parameters.empty() ? P.base : parameters;
  if (static_cast<int>(p.size()) != P.plant->NumParams())
    Throw("parameters: " + std::to_string(p.size()) + " values; expected " +
          std::to_string(P.plant->NumParams()) + " (" + ParameterNames(P.plant->Parameters()) +
          ")");
  std::vector<std::vector<double>> x0;
  for (const auto& run : problem.runs) x0.push_back(run.initial_state);
  return SimulateAll(P, problem, options, p, x0);
}

OutputErrorJacobian EvaluateOutputError(const OutputErrorProblem& problem,
                                        const OutputErrorOptions& options,
                                        const std::vector<double>& values) {
  OutputErrorProblem pr = problem;
  if (values.size() != pr.estimate.size())
    Throw("values: " + std::to_string(values.size()) +
          " entries; expected one per estimated "
          "parameter (" +
          std::to_string(pr.estimate.size()) + ")");
  for (std::size_t j = 0; j < values.size(); ++j) {
    pr.estimate[j].initial = values[j];
    pr.estimate[j].lower = -std::numeric_limits<double>::infinity();
    pr.estimate[j].upper = std::numeric_limits<double>::infinity();
  }
  for (auto& run : pr.runs) run.estimate_initial_state.clear();
  const Prepared P = Prepare(pr, options);
  ceres::Problem problem_c;
  std::vector<double> theta;
  std::vector<std::vector<double>> offsets;
  BuildProblem(P, pr, options, &problem_c, &theta, &offsets, false);
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = BlockOrder(&theta, &offsets);
  double cost = 0;
  std::vector<double> res;
  ceres::CRSMatrix crs;
  OutputErrorJacobian out;
  out.ok = problem_c.Evaluate(eo, &cost, &res, nullptr, &crs);
  if (!out.ok) return out;
  out.residuals = Eigen::Map<Eigen::VectorXd>(res.data(), static_cast<Eigen::Index>(res.size()));
  out.jacobian = ToDense(crs);
  for (std::size_t j = 0; j < P.free.size(); ++j) out.jacobian.col(j) /= P.scale[j];
  return out;
}

namespace {

// Forwards Ceres' per-iteration summary to OutputErrorOptions::progress.
class ProgressCallback : public ceres::IterationCallback {
 public:
  ProgressCallback(const OutputErrorOptions& o, std::chrono::steady_clock::time_point start)
      : options_(o), start_(start) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    FitProgress p;
    p.iterations = s.iteration;
    p.max_iterations = options_.max_iterations;
    p.cost = s.cost;
    p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    options_.progress(p);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const OutputErrorOptions& options_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

namespace {
// Refuses a fit whose estimated integrator steps (OutputErrorOptions::max_steps) pass the limit.
void CheckWork(const OutputErrorProblem& pr, const OutputErrorOptions& o) {
  double samples = 0.0;
  for (const auto& r : pr.runs)
    if (!r.measured.empty()) samples += static_cast<double>(r.measured[0].size());
  const double evaluations = o.max_iterations + 2.0;
  const double steps = samples * o.substeps * evaluations;
  if (steps <= o.max_steps) return;
  Throw("options: the fit takes about " + Num(steps) + " integrator steps (" + Num(samples) +
        " samples in " + std::to_string(pr.runs.size()) + " run(s) x substeps " +
        std::to_string(o.substeps) + " x (max_iterations " + std::to_string(o.max_iterations) +
        " + 2) cost evaluations); expected at most " + Num(o.max_steps) +
        " (raise the limit with --max-steps N, or lower oe.options.max_iterations or substeps)");
}
}  // namespace

OutputErrorSummary FitOutputError(const OutputErrorProblem& pr, const OutputErrorOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const Prepared P = Prepare(pr, o);
  CheckWork(pr, o);
  const Plant& plant = *P.plant;
  const int nf = static_cast<int>(P.free.size());
  OutputErrorSummary sum;

  ceres::Problem::Options po;
  ceres::Problem problem(po);
  std::vector<double> theta;
  std::vector<std::vector<double>> offsets;
  BuildProblem(P, pr, o, &problem, &theta, &offsets, true);

  ceres::Solver::Options so;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  so.num_threads = o.num_threads;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ProgressCallback callback(o, start);
  if (o.progress) so.callbacks.push_back(&callback);
  ceres::Solver::Summary cs;
  ceres::Solve(so, &problem, &cs);
  sum.termination = cs.termination_type;
  sum.message = cs.message;
  sum.iterations = static_cast<int>(cs.iterations.size()) - 1;
  if (sum.iterations < 0) sum.iterations = 0;
  sum.initial_cost = cs.initial_cost;
  sum.final_cost = cs.final_cost;
  sum.num_residuals = cs.num_residuals;

  // Estimates and the fitted initial states.
  std::vector<double> p = P.base;
  for (int j = 0; j < nf; ++j) p[P.free[j]] = theta[j] * P.scale[j];
  std::vector<std::vector<double>> x0;
  for (std::size_t r = 0; r < pr.runs.size(); ++r) {
    x0.push_back(pr.runs[r].initial_state);
    for (std::size_t j = 0; j < P.runs[r].estimated_states.size(); ++j)
      x0[r][P.runs[r].estimated_states[j]] += offsets[r][j];
  }

  ParameterFit& fit = sum.fit;
  fit.method = "oe";
  const ParameterList& info = plant.Parameters();
  for (int i = 0; i < plant.NumParams(); ++i) {
    FittedParameter fp;
    fp.name = info[i].name;
    fp.unit = info[i].unit;
    fp.value = p[i];
    fp.initial = P.base[i];
    fp.lower = info[i].lower;
    fp.upper = info[i].upper;
    fp.fixed = true;
    fp.sigma = 0.0;
    fit.parameters.push_back(fp);
  }
  for (int j = 0; j < nf; ++j) {
    FittedParameter& fp = fit.parameters[P.free[j]];
    fp.fixed = false;
    fp.lower = P.lower[j];
    fp.upper = P.upper[j];
    const double tol = 1e-9 * std::max(1.0, std::abs(fp.value));
    fp.at_bound = (std::isfinite(fp.lower) && fp.value - fp.lower <= tol) ||
                  (std::isfinite(fp.upper) && fp.upper - fp.value <= tol);
    if (fp.at_bound)
      fit.warnings.push_back(fp.name + " = " + Num(fp.value) + " " + fp.unit +
                             " sits on its bound");
    fit.free_indices.push_back(P.free[j]);
  }
  const int num_estimated = static_cast<int>(cs.num_parameters);
  const double dof = static_cast<double>(cs.num_residuals - num_estimated);
  fit.noise_variance = dof > 0 ? 2.0 * cs.final_cost / dof : std::nan("");

  const bool solved =
      cs.termination_type == ceres::CONVERGENCE || cs.termination_type == ceres::NO_CONVERGENCE;
  if (cs.termination_type == ceres::NO_CONVERGENCE)
    fit.warnings.push_back("no convergence within " + std::to_string(o.max_iterations) +
                           " iterations");
  fit.covariance = Eigen::MatrixXd::Constant(nf, nf, std::nan(""));
  fit.correlation = Eigen::MatrixXd::Constant(nf, nf, std::nan(""));
  for (int j = 0; j < nf; ++j) fit.parameters[P.free[j]].sigma = std::nan("");
  if (solved && o.compute_covariance) {
    // The Jacobian at the estimate; the initial-state columns are projected out so that the
    // condition number and the null directions are those of the plant parameters alone.
    ceres::Problem::EvaluateOptions eo;
    eo.parameter_blocks = BlockOrder(&theta, &offsets);
    double cost = 0;
    std::vector<double> residuals;
    ceres::CRSMatrix crs;
    if (problem.Evaluate(eo, &cost, &residuals, nullptr, &crs)) {
      const Eigen::MatrixXd J = ToDense(crs);
      Eigen::MatrixXd Jp = J.leftCols(nf);
      if (J.cols() > nf) {
        const Eigen::MatrixXd Jx = J.rightCols(J.cols() - nf);
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Jx);
        const Eigen::Index rank = qr.rank();
        if (rank > 0) {
          const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(Jx.rows(), rank);
          Jp -= Q * (Q.transpose() * Jp);
        }
      }
      Eigen::VectorXd norms = Jp.colwise().norm().transpose();
      for (int j = 0; j < nf; ++j)
        if (norms[j] == 0) norms[j] = 1.0;
      const Eigen::MatrixXd Js = Jp * norms.cwiseInverse().asDiagonal();
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeFullV);
      // Fewer residual rows than free parameters: the missing singular values are zero (the
      // problem is underdetermined in those directions of the full V).
      Eigen::VectorXd sv = Eigen::VectorXd::Zero(nf);
      sv.head(svd.singularValues().size()) = svd.singularValues();
      fit.condition_number =
          sv[nf - 1] > 0 ? sv[0] / sv[nf - 1] : std::numeric_limits<double>::infinity();
      std::vector<char> unident(nf, 0);
      for (int c = 0; c < nf; ++c) {
        const double rel = sv[0] > 0 ? sv[c] / sv[0] : 0.0;
        if (rel >= o.null_space_tolerance) continue;
        UnidentifiableDirection d;
        d.singular_value = rel;
        for (int j = 0; j < nf; ++j) {
          const double coef = svd.matrixV()(j, c);
          if (std::abs(coef) < 0.05) continue;
          d.parameters.push_back(info[P.free[j]].name);
          d.coefficients.push_back(coef);
          unident[j] = 1;
        }
        fit.unidentifiable.push_back(d);
      }
      ceres::Covariance::Options co;
      co.algorithm_type = ceres::DENSE_SVD;
      co.null_space_rank = -1;
      co.min_reciprocal_condition_number = o.null_space_tolerance * o.null_space_tolerance;
      co.num_threads = o.num_threads;
      ceres::Covariance cov(co);
      std::vector<std::pair<const double*, const double*>> blocks{{theta.data(), theta.data()}};
      Eigen::MatrixXd C(nf, nf);
      if (cov.Compute(blocks, &problem) &&
          cov.GetCovarianceBlock(theta.data(), theta.data(), C.data())) {
        // C is row-major from Ceres; it is symmetric, so the column-major read is the same.
        for (int a = 0; a < nf; ++a)
          for (int b = 0; b < nf; ++b) {
            if (unident[a] || unident[b]) continue;
            fit.covariance(a, b) = fit.noise_variance * P.scale[a] * P.scale[b] * C(a, b);
          }
        fit.covariance_classical = fit.covariance;
        const HacCovariance hac = OeHacCovariance(P, Jp, residuals, C, o.hac);
        fit.hac_bandwidth = hac.bandwidth;
        fit.covariance_hac = Eigen::MatrixXd::Constant(nf, nf, std::nan(""));
        for (int a = 0; a < nf; ++a)
          for (int b = 0; b < nf; ++b)
            if (!unident[a] && !unident[b])
              fit.covariance_hac(a, b) = P.scale[a] * P.scale[b] * hac.covariance(a, b);
        const bool use_hac = o.covariance == SigmaCovariance::kHac;
        fit.sigma_method = use_hac ? "hac" : "classical";
        fit.ci_method = "value -+ 1.959964 sigma_hac (normal, 95 %)";
        if (use_hac) fit.covariance = fit.covariance_hac;
        for (int a = 0; a < nf; ++a) {
          FittedParameter& fp = fit.parameters[P.free[a]];
          fp.identifiable = !unident[a];
          fp.sigma_classical =
              unident[a] ? std::nan("") : std::sqrt(fit.covariance_classical(a, a));
          fp.sigma_hac = unident[a] ? std::nan("") : std::sqrt(fit.covariance_hac(a, a));
          fp.sigma = use_hac ? fp.sigma_hac : fp.sigma_classical;
          const double half = ConfidenceHalfWidth(fp.sigma_hac);
          fp.ci95_low = fp.value - half;
          fp.ci95_high = fp.value + half;
        }
        for (int a = 0; a < nf; ++a)
          for (int b = 0; b < nf; ++b)
            if (!unident[a] && !unident[b])
              fit.correlation(a, b) =
                  fit.covariance(a, b) / std::sqrt(fit.covariance(a, a) * fit.covariance(b, b));
      } else {
        fit.warnings.push_back("covariance could not be computed (ceres::Covariance failed)");
      }
      for (const auto& d : fit.unidentifiable)
        fit.warnings.push_back("unidentifiable: " + d.Describe());
    } else {
      fit.warnings.push_back("Jacobian evaluation at the estimate failed; no covariance");
    }
  }

  sum.runs = SimulateAll(P, pr, o, p, x0);
  for (std::size_t r = 0; r < sum.runs.size(); ++r) {
    const auto& rec = sum.runs[r];
    if (!rec.ok) {
      fit.warnings.push_back("run " + rec.name + ": " + rec.message);
      continue;
    }
    for (std::size_t j = 0; j < rec.outputs.size(); ++j) {
      const std::string signal =
          pr.runs.size() > 1
              ? (rec.name.empty() ? "run" + std::to_string(r) : rec.name) + "/" + rec.outputs[j]
              : rec.outputs[j];
      fit.quality.push_back(
          Quality(signal, rec.units[j], rec.measured[j], rec.simulated[j], pr.runs[r]));
    }
    if (P.runs[r].use_command) {
      for (int i = 0; i < plant.NumInputs(); ++i) {
        const auto& in = plant.Inputs()[i];
        const std::string signal =
            pr.runs.size() > 1
                ? (rec.name.empty() ? "run" + std::to_string(r) : rec.name) + "/" + in.name
                : in.name;
        fit.quality.push_back(
            Quality(signal, in.unit, pr.runs[r].command[i], rec.command[i], pr.runs[r]));
      }
    }
  }
  sum.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sum;
}

bool OutputErrorSummary::IsSolutionUsable() const {
  if (termination != ceres::CONVERGENCE && termination != ceres::NO_CONVERGENCE) return false;
  for (const auto& p : fit.parameters)
    if (!std::isfinite(p.value)) return false;
  for (const auto& r : runs)
    if (!r.ok) return false;
  return true;
}

std::string OutputErrorSummary::BriefReport() const {
  std::ostringstream os;
  os << "output error: " << ceres::TerminationTypeToString(termination) << " after " << iterations
     << " iterations (" << message << ")\n";
  os << std::setprecision(6) << "  cost " << initial_cost << " -> " << final_cost << " over "
     << num_residuals << " residuals, " << std::setprecision(3) << time_s << " s\n";
  os << std::setprecision(6);
  for (int i : fit.free_indices) {
    const FittedParameter& p = fit.parameters[i];
    os << "  " << std::left << std::setw(10) << p.name << std::right << std::setw(14) << p.value
       << " +- " << std::setw(11) << p.sigma << " " << p.unit << "  (initial " << p.initial
       << (p.at_bound ? ", at bound" : "") << ")\n";
  }
  for (const auto& q : fit.quality)
    os << "  " << q.signal << ": rms " << q.residual_rms << " " << q.unit << ", fit "
       << std::setprecision(6) << q.fit_pct << " %, relative error " << q.relative_error_pct
       << " %\n";
  for (const auto& w : fit.warnings) os << "  warning: " << w << "\n";
  return os.str();
}

}  // namespace adaptune
