// Steady-state Kalman filter design (MATLAB `dlqe` semantics) and the one-step-ahead observer of
// the actual XY-table (slotine-li.md §3, thesis §5.3 / App. E). See docs/observer.md.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "data/sim_config.h"
#include "models/simulator.h"

namespace adaptune {

struct KalmanOptions {
  enum class Method {
    kDoubling,   // structured doubling algorithm (quadratic convergence; default)
    kRecursion,  // plain Riccati recursion from P = 0 (the time-varying filter run to rest)
  };
  Method method = Method::kDoubling;
  // Converged when the relative change of M between steps is <= tolerance AND the relative
  // residual of the fixed-point equation M = A P Aᵀ + G Q Gᵀ is <= residual_tolerance.
  double tolerance = 1e-13;
  double residual_tolerance = 1e-8;
  int max_iterations = 100000;  // doubling stops far earlier (each step doubles the horizon)
};

// x(n+1) = A x(n) + B u(n) + G w(n),  y(n) = C x(n) + v(n),  E[w wᵀ] = Q,  E[v vᵀ] = R.
struct KalmanDesign {
  Eigen::MatrixXd L;  // measurement-update gain  x̂(n|n) = x̂(n|n-1) + L (y − C x̂(n|n-1))
  Eigen::MatrixXd K;  // one-step-ahead predictor gain K = A L
  Eigen::MatrixXd M;  // a-priori error covariance (dlqe's M)
  Eigen::MatrixXd P;  // a-posteriori error covariance P = M − L C M
  int iterations = 0;
  bool converged = false;
  double residual = 0.0;     // relative residual ||M − (A P Aᵀ + G Q Gᵀ)||_F / ||M||_F
  bool stabilizing = false;  // all eigenvalues of A − K C strictly inside the unit circle
};

// dlqe(A, G, C, Q, R). Never throws for non-convergence (see `converged`; then the matrices hold
// the last iterate, possibly non-finite). Throws std::invalid_argument naming the argument for
// size mismatches, non-finite entries, a non-symmetric or indefinite Q, or R not symmetric
// positive definite.
KalmanDesign DesignSteadyStateKalman(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G,
                                     const Eigen::MatrixXd& C, const Eigen::MatrixXd& Q,
                                     const Eigen::MatrixXd& R, const KalmanOptions& options = {});

// Eigenvalues of the predictor error dynamics A − K C (x̂(n+1) = A x̂ + B u + K (y − C x̂)).
std::vector<std::complex<double>> ObserverPoles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                                                const Eigen::MatrixXd& K);

// Per-axis model of thesis (5.1) sampled with zero-order hold, force noise on the input:
// A = [[1, Ts], [0, 1]], B = G = [Ts²/2; Ts] / P_m, C = [1 0].
struct AxisModel {
  Eigen::Matrix2d A;
  Eigen::Vector2d B;
  Eigen::Vector2d G;
  Eigen::RowVector2d C;
};
// Throws std::invalid_argument for mass_kg <= 0 or Ts <= 0 (or non-finite).
AxisModel AxisObserverModel(double mass_kg, double Ts);

// Process-noise estimate from a logged run (thesis method, slotine-li.md §3).
//   v(k) = (x(k+1) − x(k)) / Ts,  a(k) = (v(k+1) − v(k)) / Ts,
//   u(k) = F(k) − F_c sign(v(k))  (friction-compensated applied force),
//   e(k) = P_m a(k) − (u(k) + u(k+1)) / 2,   k = 0 .. N−3.
// e is "the force that makes the model follow the measured speed exactly, minus the applied
// force". Under the ZOH model (AxisObserverModel) with white force noise w of variance Q held over
// each sample, e(k) = (w(k) + w(k+1)) / 2 exactly, whose variance is Q/2: so Q = 2 var(e).
struct ProcessNoiseEstimate {
  double Q = 0.0;                  // ZOH-consistent estimate: 2 var(e)
  double residual_variance = 0.0;  // var(e): the thesis's literal "its variance"
  double residual_mean = 0.0;      // mean(e) (unmodelled bias; removed before the variance)
  std::vector<double> residual;    // e(k)
};
// Throws std::invalid_argument for fewer than 4 samples, unequal lengths, non-finite values,
// mass_kg <= 0, Ts <= 0 or coulomb < 0.
ProcessNoiseEstimate EstimateProcessNoise(const std::vector<double>& position,
                                          const std::vector<double>& force, double mass_kg,
                                          double coulomb, double Ts);

// R from the encoder resolution q: the uniform quantisation variance q²/12 times 2 for safety
// (the thesis: "encoder resolution, times 2 for safety"). Throws for resolution <= 0.
double MeasurementNoiseFromResolution(double resolution);

// The observer in the simulated loop (`simulate` with an `observer:` section): the ZOH model
// (5.1) per observed coordinate, AxisObserverModel(mass, Ts), with gains designed by
// DesignSteadyStateKalman (type kalman_one_step, G = B) or given (type gains; K = A L when L is).
struct LoopObserverDesign {
  ObserverSpec spec;                 // ready for SimulationOptions::observer
  std::vector<KalmanDesign> kalman;  // per axis (type kalman_one_step only)
  // Per axis: eigenvalues of A − K C (predictor error dynamics).
  std::vector<std::vector<std::complex<double>>> poles;
  bool usable = true;   // every Riccati solve converged and every predictor is stable
  std::string message;  // "ok" or what failed (axis, reason)
};
// Throws std::invalid_argument for sample_period_s <= 0 or a config without axes.
LoopObserverDesign DesignLoopObserver(const ObserverConfig& config, double sample_period_s,
                                      const KalmanOptions& options = {});

}  // namespace adaptune
