// Derivatives of the frozen-time pole figures that the design's pole constraints bound (largest
// |lambda|, smallest damping, largest Re lambda, adaptation fraction; design/design_evaluator.h
// PoleCheck) along directions of the law's parameters, by eigenvalue sensitivities: for a simple
// eigenvalue lambda of A with right and left eigenvectors v and w,
//   d lambda = w^H dA v / (w^H v),
// with dA from the linearisation's nested automatic differentiation (design/linearise.h,
// LineariseWithGainDerivatives). Each figure is differentiated through its active eigenvalue (the
// one attaining the max or min; where two eigenvalues tie, the first: a subgradient). An active
// eigenvalue that is (near-)repeated has no derivative to trust: then the result says so and the
// caller falls back to differences (docs/design.md, "Exact gradients").
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "design/linearise.h"
#include "design/poles.h"

namespace adaptune {

// An active eigenvalue lambda_k counts as (near-)repeated when another eigenvalue lies within
// kRepeatedEigenvalueTolRel x max(1, ||A||_inf) of it (the scale of the structural-zero
// tolerance, design/poles.h), or when its eigenvalue condition |w||v| / |w^H v| exceeds
// kMaxEigenvalueCondition (nearly defective) [-].
inline constexpr double kRepeatedEigenvalueTolRel = 1e-6;
inline constexpr double kMaxEigenvalueCondition = 1e8;

// One eigenvalue with its derivatives along the directions.
struct EigenvalueSensitivity {
  bool ok = false;  // simple and well-conditioned (else d is empty)
  std::string why;  // why not
  std::complex<double> lambda;
  std::vector<std::complex<double>> d;  // d lambda / d direction j
  double separation = 0.0;              // distance to the nearest other eigenvalue
  double condition = 0.0;               // |w| |v| / |w^H v|
};

// The sensitivity of eigenvalue k of `eigenvalues` (the eigenvalues of M, as Eigen's
// EigenSolver returns them) to dM[j], j = 0 .. dM.size() - 1; `repeated_tol` is the absolute
// separation below which it counts as repeated.
EigenvalueSensitivity EigenvalueDerivative(const Eigen::MatrixXd& M,
                                           const Eigen::VectorXcd& eigenvalues, Eigen::Index k,
                                           const std::vector<Eigen::MatrixXd>& dM,
                                           double repeated_tol);

// The pole figures of PoleCheck and their derivatives along the directions of
// lin.A_gain_derivatives.
struct PoleFigureDerivatives {
  bool ok = false;  // false: an active eigenvalue is (near-)repeated (or A is empty of them)
  std::string why;  // why not
  // Values as design/design_evaluator.cc computes them (structural zeros excluded) and their
  // derivatives, one per direction.
  double max_abs_rad_s = 0.0, min_damping = 1.0, max_real_rad_s = 0.0, adaptation_fraction = 0.0;
  std::vector<double> d_max_abs, d_min_damping, d_max_real, d_adaptation_fraction;
};

// The figures of the linearisation `lin` (with A_gain_derivatives) and their derivatives.
// `analysis` (AnalysePoles(lin, options)) gives the poles' kinds for the adaptation fraction;
// nullptr when the fraction is not wanted (its derivative is then zero and not checked).
PoleFigureDerivatives DifferentiatePoleFigures(const Linearisation& lin,
                                               const PoleAnalysis* analysis,
                                               const PoleAnalysisOptions& options = {});

}  // namespace adaptune
