// Scenario generators of design problems (docs/design.md, "Generated scenarios"): parameter
// uncertainty read from `adaptune identify` output, seeded multivariate-normal draws from it, and
// the ±x % corner patterns. The problem reader (design_problem.cc) turns them into scenarios.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

namespace adaptune {

// Fitted parameters with their uncertainty, from `adaptune identify` (docs/identify.md).
struct ParameterUncertainty {
  std::string source;              // the file read
  std::vector<std::string> names;  // parameter names, in file order
  std::vector<std::string> units;  // their units (SI)
  Eigen::VectorXd value;           // fitted values [unit_i]
  // Covariance [unit_i unit_j]: the report's matrix over the free parameters (fixed ones get
  // zero rows and columns), or diag(sigma^2) from a fitted-parameter YAML. NaN entries mark
  // unidentifiable parameters.
  Eigen::MatrixXd covariance;
  bool full_covariance = false;              // true: from the report JSON's `covariance`
  int Index(const std::string& name) const;  // -1 when absent
};

// Reads a report JSON (`identify --report`; `parameters`, `free_parameters`, `covariance`) or a
// fitted-parameter YAML (`identify -o`; `parameters: {NAME: {value, sigma}}`), told apart by the
// extension (.json). Throws ConfigError naming the file, the entry and what was expected.
ParameterUncertainty LoadParameterUncertainty(const std::string& path);

// `count` draws x_k = mean + L z_k with L Lᵀ = covariance (Cholesky; for a positive semidefinite
// matrix with zero directions, L = V sqrt(max(Λ, 0)) from its eigen decomposition) and z_k
// standard normal by Box–Muller on std::mt19937_64(seed), so the draws are the same on every
// platform. Throws std::invalid_argument for sizes that do not match, non-finite entries, a
// non-symmetric matrix or one with a negative eigenvalue, or count < 1.
std::vector<Eigen::VectorXd> DrawNormalSamples(const Eigen::VectorXd& mean,
                                               const Eigen::MatrixXd& covariance, int count,
                                               std::uint64_t seed);

// Sign patterns of the ±x % corners of n parameters: all 2^n patterns (the first parameter's sign
// varying slowest, + before −), or with `all_corners` false the two patterns "all +" and "all −".
// Throws std::invalid_argument for n < 1 or, with all_corners, n > 16.
std::vector<std::vector<int>> CornerSigns(int n, bool all_corners);

}  // namespace adaptune
