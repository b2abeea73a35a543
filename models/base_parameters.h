// Numerical base parameters of a serial chain (Gautier 1990; ../shared/spec/serial-robots.md,
// "Base parameters"): the regressor is stacked over random states, W (S n x P), and factored by
// QR with column pivoting, W Pi = Q R. Its numerical rank r counts the identifiable combinations;
// the first r pivot columns are the independent standard parameters pi_1, the others pi_2 with
// W_2 = W_1 B, B = R11^-1 R12. Then
//   W pi = W_1 (pi_1 + B pi_2) = W_1 beta,   beta = K pi,   K = [I B] Pi^T   (r x P),
// and the base regressor is Y_b = Y(:, independent).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "models/parameters.h"
#include "models/serial_chain.h"

namespace adaptune {

struct BaseParameterOptions {
  int num_samples = 100;  // random states stacked (rows = num_samples * n); >= 1
  // Column |R_kk| <= rank_tolerance * |R_00| counts as dependent. Relative, dimensionless; the
  // gap around it is reported (BaseParameters::gap) so a marginal rank is visible. In (0, 1).
  double rank_tolerance = 1e-8;
  // Entries of B with |B_ij| <= zero_tolerance are set to 0 (they are round-off of structural
  // zeros). >= 0.
  double zero_tolerance = 1e-10;
  bool include_friction = true;  // the 3 n friction columns take part (P = 13 n, else 10 n)
  unsigned seed = 1;             // of the random states (std::mt19937)
  // Ranges of the random states: q uniform within the joint limits (within +-pi, or +-1 m for a
  // prismatic joint, where a limit is infinite); qd, qdd uniform in +-velocity_scale,
  // +-acceleration_scale [rad/s, rad/s^2 or m/s, m/s^2].
  double velocity_scale = 1.0;
  double acceleration_scale = 1.0;

  // False with the reason (field, value, rule) for bad options.
  bool IsValid(std::string* why) const;
};

struct BaseParameters {
  int num_standard = 0;            // P: columns of the standard regressor
  int rank = 0;                    // r: number of base parameters
  std::vector<int> independent;    // r standard indices (pivot order), the base columns
  std::vector<int> dependent;      // P - r standard indices, regrouped into the base ones
  Eigen::MatrixXd K;               // r x P: beta = K pi
  std::vector<std::string> names;  // r expressions, e.g. "Izz_1 + Iyy_2 + 0.1089 m_3"
  // The r base parameters as a ParameterList: name = the independent column's name, with "R"
  // appended when others are regrouped into it (Khalil's convention, "Izz_1R"); its unit; the
  // prior K * (the chain's nominal parameters); description = the expression. Unbounded.
  ParameterList parameters;
  Eigen::VectorXd r_diagonal;  // |R_kk| of the pivoted QR, decreasing, P entries
  double gap = 0.0;  // |R_{r-1,r-1}| / |R_{r,r}| (infinity when r = P): margin of the rank
  double condition_number = 0.0;  // |R_00| / |R_{r-1,r-1}| of the stacked W (estimate)

  // Base regressor from a standard regressor Y (n x P): Y(:, independent).
  Eigen::MatrixXd BaseRegressor(const Eigen::MatrixXd& Y) const;
};

// Throws std::invalid_argument naming the field of `options` for bad options.
BaseParameters ComputeBaseParameters(const SerialChain& chain,
                                     const BaseParameterOptions& options = {});

// A standard parameter vector (P entries) with base parameters `beta` (r): the prior `nominal`
// (P) corrected by the minimum-norm step, pi = nominal + K^T (K K^T)^-1 (beta - K nominal), so
// K pi = beta to round-off. Every pi with K pi = beta gives the same torques, hence the same
// M(q), C and g; this one is the nearest to the prior (docs/serial_chain.md, "Base parameters as
// plant parameters"). Throws std::invalid_argument on size mismatch.
Eigen::VectorXd StandardFromBase(const BaseParameters& base, const Eigen::VectorXd& beta,
                                 const Eigen::VectorXd& nominal);

// The stacked standard regressor (num_samples n x P) on the random states of `options`, the
// matrix ComputeBaseParameters factors (exposed for cross-checks).
Eigen::MatrixXd StackedRandomRegressor(const SerialChain& chain,
                                       const BaseParameterOptions& options);

}  // namespace adaptune
