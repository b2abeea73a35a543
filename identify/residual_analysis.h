// Residual analysis of a fitted model, as MATLAB's `resid`: the normalised autocorrelation of the
// residual (whiteness) and its cross-correlation with each input (independence), each with the
// confidence band and a portmanteau test that turns the lags outside the band into a verdict.
#ifndef ADAPTUNE_IDENTIFY_RESIDUAL_ANALYSIS_H_
#define ADAPTUNE_IDENTIFY_RESIDUAL_ANALYSIS_H_

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace adaptune {

struct ResidualAnalysisOptions {
  int max_lags = 25;         // M: lags 1..M (autocorrelation), -M..M (cross-correlation); >= 1
  double confidence = 0.99;  // of the band and of the test verdicts, in (0, 1); MATLAB's 99 %

  bool IsValid(std::string* why) const;
};

// One correlation function with its band and test.
//
// Autocorrelation of e (mean removed, N samples): r(k) = sum_t e_t e_{t+k} / sum_t e_t^2 for
// k = 1..M. Under white e each r(k) is about N(0, 1/N): band = z / sqrt(N) with
// z = NormalQuantile((1 + confidence) / 2). Test: Ljung-Box Q = N (N + 2) sum_k r(k)^2 / (N - k),
// chi-square with M degrees of freedom.
//
// Cross-correlation of e with an input u (both mean removed): r(k) = sum_t e_{t+k} u_t /
// sqrt(sum e^2 sum u^2) for k = -M..M (k > 0: u leads e). Under independence of e and u the
// variance of r(k) is about (1/N) sum_{m=-M..M} r_ee(m) r_uu(m) (Bartlett's formula, which MATLAB
// resid uses too; 1/N when e is white): band = z times its square root. Test:
// S = sum_k r(k)^2 / that variance, chi-square with 2M + 1 degrees of freedom.
struct CorrelationTest {
  std::string input;           // "" for the autocorrelation, else the input's name
  int first_lag = 1;           // lag of values[0] (1, or -M for a cross-correlation)
  std::vector<double> values;  // r(k) [-]
  double band = std::numeric_limits<double>::quiet_NaN();       // half-width of the band [-]
  int lags_outside = 0;                                         // |r(k)| > band
  double statistic = std::numeric_limits<double>::quiet_NaN();  // Q or S [-]
  int dof = 0;
  double p_value = std::numeric_limits<double>::quiet_NaN();
  bool passes = true;  // p_value >= 1 - confidence (or too few samples to test)
  int Lags() const { return static_cast<int>(values.size()); }
};

// Residual analysis of one output.
struct ResidualAnalysis {
  double confidence = 0.99;
  int samples = 0;
  CorrelationTest whiteness;                  // autocorrelation
  std::vector<CorrelationTest> independence;  // one per input (non-constant inputs only)
  // Cross-correlation verdict over all inputs: the smallest p-value times the number of inputs
  // (Bonferroni, capped at 1) against 1 - confidence; true when there is no input.
  bool independent = true;
  double independence_p = std::numeric_limits<double>::quiet_NaN();
  int worst_input = -1;  // index into `independence` of the smallest p-value (-1: none)
};

// The autocorrelation test of e. Fewer than max_lags + 2 samples: no lags, passes.
CorrelationTest AutocorrelationTest(const Eigen::VectorXd& e, const ResidualAnalysisOptions& o);

// The cross-correlation test of e with u (same length). A constant u gives no lags and passes.
CorrelationTest CrossCorrelationTest(const Eigen::VectorXd& e, const Eigen::VectorXd& u,
                                     const std::string& name, const ResidualAnalysisOptions& o);

// Both tests: e against every column of `inputs` (rows = samples) that is not constant (its
// spread |u - mean(u)| at most 1e-9 |u|; such a column is skipped).
// Throws std::invalid_argument for invalid options or mismatched sizes.
ResidualAnalysis AnalyseResiduals(const Eigen::VectorXd& e, const Eigen::MatrixXd& inputs,
                                  const std::vector<std::string>& input_names,
                                  const ResidualAnalysisOptions& o);

}  // namespace adaptune

#endif  // ADAPTUNE_IDENTIFY_RESIDUAL_ANALYSIS_H_
