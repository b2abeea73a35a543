// Poles of a frozen-time linearisation (slotine-li.md §0): eigenvalues of A with natural
// frequency, damping, time constant and what each pole belongs to (control, adaptation or
// unmodelled dynamics), plus the sampling-rate advice of thesis §4.6.
#pragma once

#include <string>
#include <vector>

#include "design/linearise.h"

namespace adaptune {

struct PoleAnalysisOptions {
  // A pole with |lambda| < zero_tol_rel * max(1, ||A||_inf) is a structural zero [-]; > 0.
  double zero_tol_rel = 1e-9;
  // Sampling advice: f_s >= with_observer_factor * f_max with a one-step-ahead observer, and
  // f_s >= without_observer_factor * f_max without (thesis §4.6: 2-4x and 10x) [-]; > 0.
  double with_observer_factor = 4.0;
  double without_observer_factor = 10.0;
  // true (default): an adaptive loop's kinds by continuation in the adaptation gain (Pole::kind);
  // false: by participation alone, without the continuation and its dozens of eigensolves. The
  // eigenvalues, their order and every figure except kind, share and note are the same either way.
  bool kinds_by_branch = true;
  bool IsValid(std::string* why) const;
};

struct Pole {
  double re = 0.0;                       // [rad/s]
  double im = 0.0;                       // [rad/s]
  double natural_frequency_rad_s = 0.0;  // |lambda|
  double natural_frequency_hz = 0.0;     // |lambda| / 2 pi
  // -re / |lambda| (1 for a real negative pole, -1 for a real positive one); 1 by definition for
  // a zero pole (real, not oscillating).
  double damping_ratio = 1.0;
  // -1 / re [s]: the decay time of the envelope; negative for a growing mode; +inf for re = 0.
  double time_constant_s = 0.0;
  // What the pole belongs to. PD and adaptation-off loops: the kind with the largest
  // participation share (unit-invariant participation factors |w_k v_k| of the right and left
  // eigenvectors in the Linearisation's basis) among control, adaptation and unmodelled
  // coordinates. Adaptive loops: the kind of the branch the pole lies on when the adaptation
  // gain is scaled from 0 (adaptation-off poles, classified as above, plus one pole at the origin
  // per estimate, "adaptation") up to the configured Gamma^-1; a conjugate pair formed by two
  // branches of different kinds takes the kind with the larger participation share (see note).
  // Invariant under changes of units and of the order of states.
  StateKind kind = StateKind::kControl;
  double share = 0.0;               // the participation share of that kind, in [0, 1]
  std::string dominant_coordinate;  // the basis coordinate with the largest participation
  bool structural_zero = false;     // |lambda| below the zero tolerance
  std::string note;                 // explanation for structural zeros and merged pairs, else empty
};

struct PoleAnalysis {
  double t_s = 0.0;
  LinearisationOptions::Mode mode = LinearisationOptions::kAdaptive;
  // Sorted by real part (most negative first), then by imaginary part (positive first); values
  // within 1e-9 relative are treated as equal so the order is reproducible.
  std::vector<Pole> poles;
  // Every pole that is not a structural zero has re < 0 (structural zeros are parameter
  // directions the regressor cannot see and do not grow).
  bool stable = false;
  int num_structural_zeros = 0;
  // Largest |lambda| of the control poles / 2 pi [Hz] (thesis "maximum response frequency").
  double max_response_frequency_hz = 0.0;
  // Largest |lambda| of all poles / 2 pi [Hz] (App. D's "maximum response frequency" of about
  // 3.4 Hz is this one: there the largest PD pole is the spring mode).
  double max_pole_frequency_hz = 0.0;
  double recommended_sampling_hz_with_observer = 0.0;     // with_observer_factor x the above
  double recommended_sampling_hz_without_observer = 0.0;  // without_observer_factor x the above
  // The control pole that sets max_response_frequency_hz (index into poles; -1 without one).
  int response_pole = -1;
  // Poles faster than max_response_frequency_hz that are not control poles (unmodelled modes such
  // as a spring, fast adaptation poles): the sampling advice does not cover them. Indices into
  // poles, one per conjugate pair (the member with im > 0), fastest first.
  std::vector<int> uncovered_poles;
  double with_observer_factor = 4.0;  // the options' factors, for advice on other poles [-]
  double without_observer_factor = 10.0;
  std::string BriefReport() const;  // one line
};

// Eigen-decomposition and classification of lin.A. Throws std::invalid_argument for invalid
// options or a non-finite A.
PoleAnalysis AnalysePoles(const Linearisation& lin, const PoleAnalysisOptions& options = {});

// Participation shares of the eigenvalues of a square M: shares(k, i) = |w_k,i v_i,k|
// normalised per row (right and left eigenvectors; |v|^2 for a nearly defective M), the
// eigenvalues in the same order. Throws std::runtime_error if the eigensolver fails.
Eigen::MatrixXd ParticipationShares(const Eigen::MatrixXd& M, Eigen::VectorXcd* eigenvalues);

// One pole of the sampled closed loop: z (eigenvalue of the one-period map) and its equivalent
// continuous pole s = ln(z) / T (principal logarithm).
struct SampledPole {
  double z_re = 0.0, z_im = 0.0;
  double z_abs = 0.0;                    // |z|; the loop is stable when every |z| < 1
  double s_re = 0.0, s_im = 0.0;         // ln(z) / T [rad/s] (NaN for z = 0: deadbeat)
  double natural_frequency_hz = 0.0;     // |s| / 2 pi
  double damping_ratio = 1.0;            // -Re s / |s| (1 for s = 0)
  StateKind kind = StateKind::kControl;  // as Pole::kind, from the eigenvectors of the map
  double share = 0.0;
  std::string dominant_coordinate;
  bool structural_zero = false;  // z = 1 within the zero tolerance (the continuous zero pole)
};

// Poles of the sampled closed loop of models/simulator.h (zero-order hold, forward-Euler
// adaptation), linearised at the Linearisation's frozen point, sample period T:
//   x_{k+1} = e^{A_p T} x_k + S(T) B_p tau_k,   S(T) = ∫_0^T e^{A_p s} ds,
//   a_{k+1} = a_k + T a_hat'(x_k, a_k),          tau_k = tau(x_k, a_k),
// i.e. the one-period map  Phi = [[e^{A_p T} + S (A_xx − A_p), S A_xa], [T A_ax, I + T A_aa]]
// with A_p = lin.plant_A and the blocks of lin.A (A_xx − A_p = B_p dtau/dx, A_xa = B_p dtau/da).
// As T -> 0, Phi = I + T A + O(T^2) and ln(z)/T tends to the continuous poles.
struct SampledPoleAnalysis {
  double t_s = 0.0;
  double sample_period_s = 0.0;
  std::vector<SampledPole> poles;  // sorted as the continuous poles of (Phi − I)/T
  bool stable = false;             // every pole that is not a structural zero has |z| < 1
  double max_abs = 0.0;            // largest |z| among the non-structural poles
  Eigen::MatrixXd Phi;             // the one-period map
  std::string BriefReport() const;
};
// Throws std::invalid_argument for sample_period_s <= 0 (or non-finite), a Linearisation without
// plant_A of matching size, or invalid options.
SampledPoleAnalysis AnalyseSampledPoles(const Linearisation& lin, double sample_period_s,
                                        const PoleAnalysisOptions& options = {});

}  // namespace adaptune
