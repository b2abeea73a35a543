#include "models/rfpt_mimo.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "models/regressor_registry.h"

namespace adaptune {
namespace {

[[noreturn]] void Fail(const std::string& msg) { throw std::invalid_argument(msg); }

// Discrete state: [cycle, filter weight N, then per axis kPerAxis]; diagnostics: [alpha, lambda,
// G_est, then per axis kDiagPerAxis].
enum AxisState { kEInt, kQdPrev, kR, kRPrev, kFilterSum, kPerAxis };
enum AxisDiag { kQddDes, kQdd, kQProp, kDiagPerAxis };
constexpr int kHead = 2, kDiagHead = 3;

void CheckOptions(const RfptMimoOptions& o, int n, const std::string& field) {
  ValidateKinematicBlock(o.kinematic, n, field);
  auto positive = [&](const char* name, double v) {
    if (!(v > 0) || !std::isfinite(v))
      Fail(field + "." + name + " = " + FormatValue(v) + "; expected > 0");
  };
  positive("K", o.K);
  positive("C_cut", o.C_cut);
  positive("alpha_max", o.alpha_max);
  positive("gamma", o.gamma);
  positive("eps1", o.eps1);
  if (!(o.eps2 > 0 && o.eps2 <= 1))
    Fail(field + ".eps2 = " + FormatValue(o.eps2) + "; expected in (0, 1]");
  if (!(o.xi_a_shape >= 0) || !std::isfinite(o.xi_a_shape))
    Fail(field + ".xi_a_shape = " + FormatValue(o.xi_a_shape) + "; expected >= 0 (0 = off)");
  if (!(o.beta >= 0 && o.beta < 1))
    Fail(field + ".beta = " + FormatValue(o.beta) + "; expected in [0, 1)");
  if (o.grid_nodes < 2)
    Fail(field + ".grid.nodes = " + std::to_string(o.grid_nodes) + "; expected >= 2");
  if (!(o.grid_max > o.grid_min))
    Fail(field + ".grid.range: [" + FormatValue(o.grid_min) + ", " + FormatValue(o.grid_max) +
         "]; expected max > min");
  if (o.grid_axes.size() != 2 || o.grid_axes[0] == o.grid_axes[1])
    Fail(field + ".grid.axes: expected two different axis indices");
  for (int a : o.grid_axes)
    if (a < 0 || a >= n)
      Fail(field + ".grid.axes: " + std::to_string(a) + "; expected an axis index in [0, " +
           std::to_string(n) + ")");
  for (const auto* names : {&o.axis_names, &o.axis_units, &o.axis_force_units})
    if (!names->empty() && static_cast<int>(names->size()) != n)
      Fail(field + ": " + std::to_string(names->size()) + " axis names/units; expected " +
           std::to_string(n));
  if (!o.rough_inertia.empty()) {
    if (static_cast<int>(o.rough_inertia.size()) != n)
      Fail(field + ".rough_inertia: " + std::to_string(o.rough_inertia.size()) +
           " entries; expected " + std::to_string(n));
    for (double v : o.rough_inertia) positive("rough_inertia", v);
  }
}

template <class Regressor>
class RfptMimoController final : public Controller {
 public:
  static constexpr int n = Regressor::kAxes, m = Regressor::kParams;
  using Mat = Eigen::Matrix<double, n, n>;
  using Vec = Eigen::Matrix<double, n, 1>;

  RfptMimoController(const RfptMimoOptions& o, const std::string& field) : o_(o) {
    CheckOptions(o, n, field);
    if (static_cast<int>(o.model_parameters.size()) != m)
      Fail(field + ".model_parameters = " + FormatValues(o.model_parameters) + " has " +
           std::to_string(o.model_parameters.size()) + " entries; expected " + std::to_string(m) +
           " for model " + Regressor::Name());
    const Vec zero = Vec::Zero();
    const Mat m0 = ModelInertia(zero);
    for (int i = 0; i < n; ++i) rough_[i] = o.rough_inertia.empty() ? m0(i, i) : o.rough_inertia[i];
    for (int i = 0; i < n; ++i)
      if (!(rough_[i] > 0))
        Fail(field + ".rough_inertia: the model's M^(0)(" + std::to_string(i) + ", " +
             std::to_string(i) + ") = " + FormatValue(rough_[i]) +
             "; expected > 0 (give rough_inertia)");
    PrecomputeGrid(field);
    Declare();
  }

  std::string Family() const override { return "rfpt"; }
  std::string Name() const override { return Regressor::Name(); }
  int NumAxes() const override { return n; }
  bool IsDiscreteTime() const override { return true; }
  const ControllerSignalList& DiscreteStates() const override { return states_; }
  std::vector<double> InitialDiscreteState() const override {
    return std::vector<double>(kHead + n * kPerAxis, 0.0);
  }
  const ControllerSignalList& Diagnostics() const override { return diagnostics_; }

  void Step(const ControllerSignals& s, const ControlInstant& in, const double*, double* xd,
            double* tau, double*, double* diag) const override {
    const double Ts = in.period_s;
    const long cycle = std::lround(xd[0]);
    Vec des, prev, r_prev, r_prev2;
    for (int i = 0; i < n; ++i) {
      double* st = xd + kHead + i * kPerAxis;
      prev[i] = cycle == 0 ? 0.0 : (s.qd[i] - st[kQdPrev]) / Ts;
      const double e = s.q_d[i] - s.q[i], ed = s.qd_d[i] - s.qd[i];
      st[kEInt] += Ts * e;
      des[i] = KinematicDesiredAcceleration(o_.kinematic, i, e, ed, st[kEInt], s.qdd_d[i]);
      r_prev[i] = st[kR];
      r_prev2[i] = st[kRPrev];
    }
    Vec r = des;
    double alpha = 0.0, lambda = 1.0;
    if (o_.adaptive && cycle >= 1) {
      const Vec miss = des - prev;
      if (o_.xi_a_shape > 0) {
        const double rho = miss.norm() / (prev.norm() + o_.eps1);
        lambda = std::max(o_.eps2, 1.0 / (1.0 + o_.xi_a_shape * rho));
      }
      const Vec red = lambda * des + (1.0 - lambda) * prev;
      double sigma_max = 0.0;
      const Mat W = Interpolate(s.q, &sigma_max);
      const double a_max =
          o_.step == RfptMimoOptions::Step::kNewton ? o_.alpha_max : 2.0 * o_.C_cut / sigma_max;
      alpha = a_max * std::tanh(miss.norm() / o_.K);
      r = r_prev + alpha * W * (red - prev);
    }
    double g_est = diag[2];  // holds its last value
    if (o_.adaptive && cycle >= 2) {
      const double den = (r_prev - r_prev2).norm();
      if (den > 1e-12 * (r_prev.norm() + 1.0)) g_est = (r - r_prev).norm() / den;
    }
    // The rough model and the forgetting filter.
    double& weight = xd[1];
    weight = o_.beta * weight + 1.0;
    for (int i = 0; i < n; ++i) {
      double* st = xd + kHead + i * kPerAxis;
      const double q_prop = rough_[i] * r[i];
      st[kFilterSum] = o_.beta * st[kFilterSum] + q_prop;
      tau[i] = st[kFilterSum] / weight;
      st[kRPrev] = st[kR];
      st[kR] = r[i];
      st[kQdPrev] = s.qd[i];
      double* dg = diag + kDiagHead + i * kDiagPerAxis;
      dg[kQddDes] = des[i];
      dg[kQdd] = prev[i];
      dg[kQProp] = q_prop;
    }
    diag[0] = alpha;
    diag[1] = lambda;
    diag[2] = g_est;
    xd[0] = static_cast<double>(cycle + 1);
  }

 private:
  // M^(q) of the approximate model: column j = Y(q, 0, 0, e_j) a - Y(q, 0, 0, 0) a.
  Mat ModelInertia(const Vec& q) const {
    const double* a = o_.model_parameters.data();
    auto force = [&](const Vec& acc) {
      const Vec zero = Vec::Zero();
      double Y[n * m];
      Regressor::Compute(q.data(), zero.data(), zero.data(), acc.data(), Y);
      Vec f;
      for (int i = 0; i < n; ++i) {
        f[i] = 0.0;
        for (int j = 0; j < m; ++j) f[i] += Y[i * m + j] * a[j];
      }
      return f;
    };
    const Vec bias = force(Vec::Zero());
    Mat M;
    for (int j = 0; j < n; ++j) M.col(j) = force(Vec::Unit(j)) - bias;
    return M;
  }

  void PrecomputeGrid(const std::string& field) {
    const int k = o_.grid_nodes;
    const double step = (o_.grid_max - o_.grid_min) / (k - 1);
    Mat Mr = Mat::Zero();
    for (int i = 0; i < n; ++i) Mr(i, i) = rough_[i];
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) {
        Node node;
        node.g0 = o_.grid_min + a * step;
        node.g1 = o_.grid_min + b * step;
        Vec q = Vec::Zero();
        q[o_.grid_axes[0]] = node.g0;
        q[o_.grid_axes[1]] = node.g1;
        const Mat Mq = ModelInertia(q);
        Eigen::FullPivLU<Mat> lu(Mq);
        if (!lu.isInvertible())
          Fail(field + ".model: the approximate model's M^(q) is singular at grid node (" +
               FormatValues({node.g0, node.g1}) + ")");
        const Mat J = lu.solve(Mr);
        Eigen::JacobiSVD<Mat> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
        Vec inv_sigma;
        for (int i = 0; i < n; ++i)
          inv_sigma[i] = 1.0 / std::max(svd.singularValues()[i], o_.C_cut);
        node.sigma_max = svd.singularValues()[0];
        node.W = o_.step == RfptMimoOptions::Step::kNewton
                     ? Mat(svd.matrixV() * inv_sigma.asDiagonal() * svd.matrixU().transpose())
                     : Mat(svd.matrixV() * svd.matrixU().transpose());
        nodes_.push_back(node);
      }
  }

  double Wrap(double v) const {
    if (!o_.grid_periodic) return v;
    const double span = o_.grid_max - o_.grid_min;
    return v - span * std::floor((v - o_.grid_min) / span);
  }

  // The Gaussian-weighted average of the nodes' W at q (and of sigma_max).
  Mat Interpolate(const double* q, double* sigma_max) const {
    const double x0 = Wrap(q[o_.grid_axes[0]]), x1 = Wrap(q[o_.grid_axes[1]]);
    Mat W = Mat::Zero();
    double sum = 0.0, smax = 0.0;
    for (const Node& nd : nodes_) {
      const double d0 = nd.g0 - x0, d1 = nd.g1 - x1;
      const double w = std::exp(-o_.gamma * (d0 * d0 + d1 * d1));
      W += w * nd.W;
      smax += w * nd.sigma_max;
      sum += w;
    }
    *sigma_max = smax / sum;
    return W / sum;
  }

  void Declare() {
    states_.push_back({"cycle", "1", "rfpt_cycle", "control cycles done"});
    states_.push_back({"filter_weight", "1", "rfpt_filter_weight", "sum of beta^l (A.8.8)"});
    diagnostics_.push_back({"alpha", "1", "rfpt_alpha", "step factor alpha(t) (A.8.7)"});
    diagnostics_.push_back({"lambda", "1", "rfpt_lambda", "reduction factor lambda(t) (A.8.6)"});
    diagnostics_.push_back(
        {"G_est", "1", "rfpt_G_est", "contraction estimate |r(n)-r(n-1)| / |r(n-1)-r(n-2)|"});
    for (int i = 0; i < n; ++i) {
      const std::string ax = o_.axis_names.empty() ? "axis" + std::to_string(i) : o_.axis_names[i];
      const std::string u = o_.axis_units.empty() ? "" : o_.axis_units[i];
      const std::string acc = u.empty() ? "1/s^2" : u + "/s^2";
      const std::string force = o_.axis_force_units.empty() ? "" : o_.axis_force_units[i];
      states_.push_back({"e_int_" + ax, u.empty() ? "s" : u + " s", "", "integral of q_N - q"});
      states_.push_back({"qd_prev_" + ax, u.empty() ? "1/s" : u + "/s", "",
                         "measured rate of the previous cycle"});
      states_.push_back({"r_" + ax, acc, "", "deformed input r(n)"});
      states_.push_back({"r_prev_" + ax, acc, "", "deformed input r(n-1)"});
      states_.push_back({"filter_sum_" + ax, force, "", "sum of beta^l Q_Prop(n-l) (A.8.8)"});
      diagnostics_.push_back({"qdd_des_" + ax, acc, "", "desired acceleration (kinematic block)"});
      diagnostics_.push_back({"qdd_" + ax, acc, "", "response of the previous cycle"});
      diagnostics_.push_back({"Q_prop_" + ax, force, "", "proposed force M_r r (A.8.4)"});
    }
  }

  struct Node {
    double g0 = 0, g1 = 0, sigma_max = 0;
    Mat W;
  };
  RfptMimoOptions o_;
  double rough_[n];
  std::vector<Node> nodes_;
  ControllerSignalList states_, diagnostics_;
};

}  // namespace

std::unique_ptr<Controller> MakeRfptMimo(const RfptMimoOptions& options, const std::string& field) {
  return VisitRegressor(options.model, field + ".model",
                        [&](auto r) -> std::unique_ptr<Controller> {
                          return std::make_unique<RfptMimoController<decltype(r)>>(options, field);
                        });
}

}  // namespace adaptune
