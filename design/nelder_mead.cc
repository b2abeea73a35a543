#include "design/nelder_mead.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

namespace adaptune {
namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// Thrown by the counting wrapper when the budget is used up (the reference's
// "maximum function calls" exit, which may interrupt a shrink); caught in NelderMead.
struct BudgetReached {};

// a < b with NaN sorting last (numpy's argsort order).
bool Less(double a, double b) { return !std::isnan(a) && (std::isnan(b) || a < b); }

}  // namespace

bool NelderMeadOptions::IsValid(std::string* why) const {
  auto bad = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (max_evaluations <= 0)
    return bad("max_evaluations = " + std::to_string(max_evaluations) + "; expected > 0");
  if (!(reflection > 0)) return bad("reflection = " + Num(reflection) + "; expected > 0");
  if (!(expansion > 1) || !(expansion > reflection))
    return bad("expansion = " + Num(expansion) +
               "; expected > 1 and > reflection = " + Num(reflection));
  if (!(contraction > 0 && contraction < 1))
    return bad("contraction = " + Num(contraction) + "; expected in (0, 1)");
  if (!(shrink > 0 && shrink < 1)) return bad("shrink = " + Num(shrink) + "; expected in (0, 1)");
  if (!(initial_step_rel != 0) || !std::isfinite(initial_step_rel))
    return bad("initial_step_rel = " + Num(initial_step_rel) + "; expected finite and != 0");
  if (!(zero_step != 0) || !std::isfinite(zero_step))
    return bad("zero_step = " + Num(zero_step) + "; expected finite and != 0");
  if (!(x_tol >= 0)) return bad("x_tol = " + Num(x_tol) + "; expected >= 0");
  if (!(f_tol >= 0)) return bad("f_tol = " + Num(f_tol) + "; expected >= 0");
  return true;
}

std::string NelderMeadSummary::BriefReport() const {
  return std::string("nelder-mead (reference): ") +
         (status == kConverged ? "CONVERGED" : "BUDGET_EXHAUSTED") + ", f(x0) = " + Num(f_x0) +
         ", f_best = " + Num(f_best) + ", " + std::to_string(num_evaluations) + " evaluations, " +
         std::to_string(iterations) + " iterations, " + std::to_string(num_shrinks) + " shrinks";
}

NelderMeadSummary NelderMead(const std::function<double(const std::vector<double>&)>& f,
                             const std::vector<double>& x0, const NelderMeadOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("nelder-mead options: " + why);
  if (x0.empty()) throw std::invalid_argument("nelder-mead: x0 is empty; expected >= 1 entry");
  if (!f) throw std::invalid_argument("nelder-mead: the objective is empty; expected a function");
  const std::size_t n = x0.size();
  const double rho = options.reflection, chi = options.expansion, psi = options.contraction,
               sigma = options.shrink;

  NelderMeadSummary summary;
  summary.x_best = x0;
  bool have_best = false;
  auto eval = [&](const std::vector<double>& x) {
    if (summary.num_evaluations >= options.max_evaluations) throw BudgetReached{};
    const double v = f(x);
    ++summary.num_evaluations;
    summary.history.push_back(v);
    if (summary.num_evaluations == 1) summary.f_x0 = v;
    if (!std::isnan(v) && (!have_best || v < summary.f_best)) {
      have_best = true;
      summary.f_best = v;
      summary.x_best = x;
    }
    return v;
  };

  // sim[0..n] are the vertices, fsim their values; kept sorted by value (stable, NaN last).
  std::vector<std::vector<double>> sim(n + 1, x0);
  for (std::size_t i = 0; i < n; ++i)
    sim[i + 1][i] = x0[i] != 0 ? (1 + options.initial_step_rel) * x0[i] : options.zero_step;
  std::vector<double> fsim(n + 1, std::nan(""));
  auto sort_simplex = [&] {
    std::vector<std::size_t> ind(n + 1);
    std::iota(ind.begin(), ind.end(), 0);
    std::stable_sort(ind.begin(), ind.end(),
                     [&](std::size_t a, std::size_t b) { return Less(fsim[a], fsim[b]); });
    std::vector<std::vector<double>> s2(n + 1);
    std::vector<double> f2(n + 1);
    for (std::size_t k = 0; k <= n; ++k) s2[k] = sim[ind[k]], f2[k] = fsim[ind[k]];
    sim.swap(s2);
    fsim.swap(f2);
  };
  std::vector<double> xbar(n), xr(n), xe(n), xc(n);
  try {
    for (std::size_t k = 0; k <= n; ++k) fsim[k] = eval(sim[k]);
    sort_simplex();
    for (;;) {
      if (options.stop_on_tolerances) {
        double dx = 0, df = 0;
        for (std::size_t k = 1; k <= n; ++k) {
          for (std::size_t i = 0; i < n; ++i) dx = std::max(dx, std::abs(sim[k][i] - sim[0][i]));
          df = std::max(df, std::abs(fsim[0] - fsim[k]));
        }
        if (dx <= options.x_tol && df <= options.f_tol) {
          summary.status = NelderMeadSummary::kConverged;
          break;
        }
      }
      ++summary.iterations;
      // Centroid of all vertices but the worst, summed in vertex order.
      std::fill(xbar.begin(), xbar.end(), 0.0);
      for (std::size_t k = 0; k < n; ++k)
        for (std::size_t i = 0; i < n; ++i) xbar[i] += sim[k][i];
      for (std::size_t i = 0; i < n; ++i) xbar[i] /= static_cast<double>(n);
      const std::vector<double>& worst = sim[n];
      for (std::size_t i = 0; i < n; ++i) xr[i] = (1 + rho) * xbar[i] - rho * worst[i];
      const double fxr = eval(xr);
      bool do_shrink = false;
      if (fxr < fsim[0]) {
        for (std::size_t i = 0; i < n; ++i)
          xe[i] = (1 + rho * chi) * xbar[i] - rho * chi * worst[i];
        const double fxe = eval(xe);
        if (fxe < fxr) {
          sim[n] = xe;
          fsim[n] = fxe;
        } else {
          sim[n] = xr;
          fsim[n] = fxr;
        }
      } else if (fxr < fsim[n - 1]) {
        sim[n] = xr;
        fsim[n] = fxr;
      } else if (fxr < fsim[n]) {  // outside contraction
        for (std::size_t i = 0; i < n; ++i)
          xc[i] = (1 + psi * rho) * xbar[i] - psi * rho * worst[i];
        const double fxc = eval(xc);
        if (fxc <= fxr) {
          sim[n] = xc;
          fsim[n] = fxc;
        } else {
          do_shrink = true;
        }
      } else {  // inside contraction
        for (std::size_t i = 0; i < n; ++i) xc[i] = (1 - psi) * xbar[i] + psi * worst[i];
        const double fxcc = eval(xc);
        if (fxcc < fsim[n]) {
          sim[n] = xc;
          fsim[n] = fxcc;
        } else {
          do_shrink = true;
        }
      }
      if (do_shrink) {
        ++summary.num_shrinks;
        for (std::size_t k = 1; k <= n; ++k) {
          for (std::size_t i = 0; i < n; ++i)
            sim[k][i] = sim[0][i] + sigma * (sim[k][i] - sim[0][i]);
          fsim[k] = eval(sim[k]);
        }
      }
      sort_simplex();
    }
  } catch (const BudgetReached&) {
    summary.status = NelderMeadSummary::kBudgetExhausted;
  }
  return summary;
}

}  // namespace adaptune
