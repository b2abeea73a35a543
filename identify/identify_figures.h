// Figures of an identification (identify/identify_spec.h): measured vs predicted signal per run
// (estimation and cross-test), residuals, their autocorrelation with its confidence band, and the
// parameters with their standard deviations. Plain data (data/figure.h); drawn by the caller.
#pragma once

#include <vector>

#include "data/figure.h"
#include "identify/identify_spec.h"

namespace adaptune {

// Normalised autocorrelation r(k) / r(0), k = 0..max_lag, of the mean-removed residual `e`
// (the biased estimate r(k) = 1/N sum_t e_t e_{t+k}). Empty for fewer than 2 samples.
std::vector<double> ResidualAutocorrelation(const std::vector<double>& e, int max_lag);

// Figures `identify_fit`, `identify_residuals`, `identify_autocorrelation` (95 % band
// ±1.96/sqrt(N) of a white residual) and `identify_parameters`.
std::vector<plot::Figure> IdentificationFigures(const IdentificationResult& result);

}  // namespace adaptune
