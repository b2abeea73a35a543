#include "identify/residual_analysis.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "data/logged_run.h"
#include "identify/distributions.h"

namespace adaptune {
namespace {

Eigen::VectorXd Centred(const Eigen::VectorXd& x) { return x.array() - x.mean(); }

// Normalised autocorrelation r(k), k = 0..m, of a centred x (r(0) = 1; all 0 for x = 0).
Eigen::VectorXd AutoCorrelation(const Eigen::VectorXd& x, int m) {
  const Eigen::Index n = x.size();
  Eigen::VectorXd r = Eigen::VectorXd::Zero(m + 1);
  const double c0 = x.squaredNorm();
  if (c0 == 0.0) return r;
  for (int k = 0; k <= m && k < n; ++k) r(k) = x.head(n - k).dot(x.tail(n - k)) / c0;
  return r;
}

double BandZ(const ResidualAnalysisOptions& o) {
  return NormalQuantile(0.5 * (1.0 + o.confidence));
}

void Verdict(CorrelationTest* t, const ResidualAnalysisOptions& o) {
  t->p_value = ChiSquareSurvival(t->statistic, t->dof);
  t->passes = !(t->p_value < 1.0 - o.confidence);
}

void CheckOptions(const ResidualAnalysisOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
}

}  // namespace

bool ResidualAnalysisOptions::IsValid(std::string* why) const {
  std::string r;
  if (max_lags < 1)
    r = "residual_analysis.max_lags = " + std::to_string(max_lags) + "; expected >= 1";
  else if (!(confidence > 0.0 && confidence < 1.0))
    r = "residual_analysis.confidence = " + FormatShortest(confidence) + "; expected in (0, 1)";
  if (why != nullptr) *why = r;
  return r.empty();
}

CorrelationTest AutocorrelationTest(const Eigen::VectorXd& e, const ResidualAnalysisOptions& o) {
  CheckOptions(o);
  CorrelationTest t;
  const Eigen::Index n = e.size();
  const int m = o.max_lags;
  if (n < m + 2) return t;
  const Eigen::VectorXd r = AutoCorrelation(Centred(e), m);
  const double nd = static_cast<double>(n);
  t.band = BandZ(o) / std::sqrt(nd);
  t.dof = m;
  t.statistic = 0.0;
  for (int k = 1; k <= m; ++k) {
    t.values.push_back(r(k));
    if (std::abs(r(k)) > t.band) ++t.lags_outside;
    t.statistic += r(k) * r(k) / (nd - k);
  }
  t.statistic *= nd * (nd + 2.0);
  Verdict(&t, o);
  return t;
}

CorrelationTest CrossCorrelationTest(const Eigen::VectorXd& e, const Eigen::VectorXd& u,
                                     const std::string& name, const ResidualAnalysisOptions& o) {
  CheckOptions(o);
  if (u.size() != e.size())
    throw std::invalid_argument("CrossCorrelationTest: input " + name + " has " +
                                std::to_string(u.size()) + " samples; expected " +
                                std::to_string(e.size()));
  CorrelationTest t;
  t.input = name;
  const Eigen::Index n = e.size();
  const int m = o.max_lags;
  t.first_lag = -m;
  if (n < m + 2) return t;
  const Eigen::VectorXd ec = Centred(e), uc = Centred(u);
  const double norm = std::sqrt(ec.squaredNorm() * uc.squaredNorm());
  if (norm == 0.0) return t;
  // Bartlett's variance of r(k) under independence, from both autocorrelations.
  const Eigen::VectorXd ree = AutoCorrelation(ec, m), ruu = AutoCorrelation(uc, m);
  double s = ree(0) * ruu(0);
  for (int k = 1; k <= m; ++k) s += 2.0 * ree(k) * ruu(k);
  const double var = std::max(s, 1e-300) / static_cast<double>(n);
  t.band = BandZ(o) * std::sqrt(var);
  t.dof = 2 * m + 1;
  t.statistic = 0.0;
  for (int k = -m; k <= m; ++k) {
    const Eigen::Index a = std::abs(k), len = n - a;
    // k >= 0: sum_t e_{t+k} u_t; k < 0: sum_t e_t u_{t+|k|}.
    const double c = k >= 0 ? ec.tail(len).dot(uc.head(len)) : ec.head(len).dot(uc.tail(len));
    const double r = c / norm;
    t.values.push_back(r);
    if (std::abs(r) > t.band) ++t.lags_outside;
    t.statistic += r * r / var;
  }
  Verdict(&t, o);
  return t;
}

ResidualAnalysis AnalyseResiduals(const Eigen::VectorXd& e, const Eigen::MatrixXd& inputs,
                                  const std::vector<std::string>& input_names,
                                  const ResidualAnalysisOptions& o) {
  CheckOptions(o);
  if (inputs.rows() != e.size() || static_cast<Eigen::Index>(input_names.size()) != inputs.cols())
    throw std::invalid_argument("AnalyseResiduals: inputs " + std::to_string(inputs.rows()) +
                                " x " + std::to_string(inputs.cols()) + " with " +
                                std::to_string(input_names.size()) + " names for " +
                                std::to_string(e.size()) + " residuals");
  ResidualAnalysis a;
  a.confidence = o.confidence;
  a.samples = static_cast<int>(e.size());
  a.whiteness = AutocorrelationTest(e, o);
  // A column is constant (an offset's, also after the decimation filter's rounding) when its
  // spread is below 1e-9 of its size.
  std::vector<bool> constant(static_cast<std::size_t>(inputs.cols()));
  for (Eigen::Index c = 0; c < inputs.cols(); ++c)
    constant[static_cast<std::size_t>(c)] =
        !(Centred(inputs.col(c)).norm() > 1e-9 * inputs.col(c).norm());
  double p_min = 1.0;
  for (Eigen::Index c = 0; c < inputs.cols(); ++c) {
    if (constant[static_cast<std::size_t>(c)]) continue;
    CorrelationTest t =
        CrossCorrelationTest(e, inputs.col(c), input_names[static_cast<std::size_t>(c)], o);
    if (t.Lags() == 0) continue;
    if (a.worst_input < 0 || t.p_value < p_min) {
      p_min = t.p_value;
      a.worst_input = static_cast<int>(a.independence.size());
    }
    a.independence.push_back(std::move(t));
  }
  if (!a.independence.empty()) {
    a.independence_p = std::min(1.0, p_min * static_cast<double>(a.independence.size()));
    a.independent = !(a.independence_p < 1.0 - o.confidence);
  }
  return a;
}

}  // namespace adaptune
