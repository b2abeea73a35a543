// The result of fitting plant parameters, shared by every identification method (inverse model
// least squares, output error): estimates with uncertainty, the unidentifiable directions and
// the quality figures that the fitted-parameter YAML and the report JSON are written from.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "identify/residual_analysis.h"

namespace adaptune {

// One estimated (or fixed) parameter.
struct FittedParameter {
  std::string name;  // the plant/regressor parameter name, e.g. "M", "Fc", "k"
  std::string unit;  // e.g. "kg", "N", "N/m"
  double value = 0.0;
  // Standard deviation [unit]; NaN when the parameter lies in an unidentifiable direction (then
  // `identifiable` is false) and 0 for fixed parameters.
  double sigma = std::numeric_limits<double>::quiet_NaN();
  double initial = 0.0;                                     // the starting value of the fit [unit]
  double lower = -std::numeric_limits<double>::infinity();  // bound [unit]
  double upper = std::numeric_limits<double>::infinity();   // bound [unit]
  bool fixed = false;                                       // held at `value`, not estimated
  bool at_bound = false;                                    // the estimate sits on lower or upper
  bool identifiable = true;  // false when its σ could not be computed (rank deficiency)
  // Both standard deviations where the method computes them (idim) [unit], NaN otherwise:
  // classical s^2 (A^T A)^-1, which assumes white residuals, and the HAC sandwich
  // (identify/covariance.h), which stays honest when they are coloured. `sigma` is one of them
  // (ParameterFit::sigma_method).
  double sigma_classical = std::numeric_limits<double>::quiet_NaN();
  double sigma_hac = std::numeric_limits<double>::quiet_NaN();
  // 95 % confidence interval value -+ 1.96 sigma_hac [unit] (ParameterFit::ci_method); NaN
  // when sigma_hac is.
  double ci95_low = std::numeric_limits<double>::quiet_NaN();
  double ci95_high = std::numeric_limits<double>::quiet_NaN();
  // 100 σ / |value| [%]; NaN when value = 0 or σ is NaN.
  double SigmaPercent() const {
    return value == 0.0 ? std::numeric_limits<double>::quiet_NaN()
                        : 100.0 * sigma / std::abs(value);
  }
};

// A parameter combination the data cannot determine: a null-space direction of the Jacobian
// (or the regressor), normalised to unit length over the free parameters.
struct UnidentifiableDirection {
  std::vector<std::string> parameters;  // free parameters with |coefficient| >= 0.05
  std::vector<double> coefficients;     // the direction's coefficients for those parameters
  double singular_value = 0.0;          // relative to the largest, in [0, 1)
  // e.g. "0.707 Fc - 0.707 Fv (relative singular value 3e-14)"
  std::string Describe() const {
    std::ostringstream out;
    out << std::setprecision(3) << std::fixed;
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      const double c = coefficients[i];
      if (i > 0)
        out << (c < 0 ? " - " : " + ");
      else if (c < 0)
        out << "-";
      out << std::abs(c) << " " << parameters[i];
    }
    out << std::defaultfloat << std::setprecision(2) << " (relative singular value "
        << singular_value << ")";
    return out.str();
  }
};

// Goodness-of-fit figures of one signal (the inverse model's force/torque prediction, or a
// simulated output), over the samples used.
struct FitQuality {
  std::string signal;  // e.g. "tau", "q"
  std::string unit;    // the signal's unit
  int num_samples = 0;
  double residual_rms = 0.0;  // sqrt(mean (y - yhat)^2) [unit]
  // 100 ||y - yhat|| / ||y|| [%] (the EMPS benchmark's relative error).
  double relative_error_pct = 0.0;
  // 100 (1 - ||y - yhat|| / ||y - mean(y)||) [%] (MATLAB compare's NRMSE fit).
  double fit_pct = 0.0;
  // Whiteness of the residual and its independence from the inputs (idim: the regressor
  // columns), when analysed (`analysed`).
  bool analysed = false;
  ResidualAnalysis residuals;
};

// Everything a fit produces. The covariance and correlation are over the free parameters, in
// the order of `free_indices` (indices into `parameters`).
struct ParameterFit {
  std::string method;  // "idim" or "oe"
  std::vector<FittedParameter> parameters;
  std::vector<int> free_indices;
  Eigen::MatrixXd covariance;     // [unit_i unit_j]; NaN rows/cols for unidentifiable parameters
  Eigen::MatrixXd correlation;    // [-]; NaN rows/cols likewise
  double condition_number = 0.0;  // of the (column-scaled) regressor or Jacobian
  double noise_variance = 0.0;    // residual variance estimate used to scale the covariance
  // Which covariance `covariance` and every parameter's `sigma` are: "classical" or "hac".
  std::string sigma_method = "classical";
  // Both covariances when the method computes them (idim), else empty; NaN rows/cols likewise.
  Eigen::MatrixXd covariance_classical;
  Eigen::MatrixXd covariance_hac;
  double hac_bandwidth = std::numeric_limits<double>::quiet_NaN();  // Bartlett S [samples]
  std::string ci_method;  // how ci95_low/high were formed ("" = not computed)
  std::vector<UnidentifiableDirection> unidentifiable;
  std::vector<FitQuality> quality;  // one per fitted signal (and per run, when several)
  std::vector<std::string> warnings;
};

}  // namespace adaptune
