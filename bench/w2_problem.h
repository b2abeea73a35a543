// Benchmark W2 'rt-design' (shared spec benchmarks.md): the objective of a W1 controller design
// over x = [omega0, beta, log10 g_m, log10 g_f]. Shared by adaptune-bench and the tests.
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "bench/w1_problem.h"

namespace adaptune::bench {

// J(x) = max|r - r_d| + max|phi - phi_d| of the W1 adaptive simulation with
// Kd = diag(2 beta omega0 15, 2 beta omega0 I1), Kp = diag(omega0^2 15, omega0^2 I1),
// Lambda = Kd^-1 Kp, Gamma^-1 = diag(g_m, g_m, g_m, g_f, g_f), I1 = P3 - 2 P2 / 3 + P1 / 9,
// plus 1e3 (omega0 - 12) when omega0 > 12; a blown-up run scores 1e3 (plus that penalty).
struct W2Problem {
  static constexpr double kP1 = 15.0, kP2 = 5.0, kP3 = 25.0 / 3.0;
  static constexpr double kBlownUp = 1e3;  // [m + rad]
  W1Problem w1;
  SimulationOptions options;
  std::vector<double> x0{10.0, 1.0, std::log10(3.0), std::log10(500.0)};
  // Evaluations whose gains the controller rejects (Kd <= 0, i.e. omega0 or beta <= 0); they are
  // scored as blown up (the reference implementations would simulate an unstable loop instead).
  mutable int rejected = 0;

  W2Problem() {
    options = w1.options;
    options.log_every = 1 << 30;  // only the metrics are needed
    // Blown up exactly as the spec says: an error non-finite or > 1e3, or a non-finite state.
    options.state_bound = std::numeric_limits<double>::infinity();
  }

  double Objective(const std::vector<double>& x) const {
    const double w0 = x[0], beta = x[1];
    const double penalty = w0 > 12.0 ? 1e3 * (w0 - 12.0) : 0.0;
    const double I1 = kP3 - 2.0 * kP2 / 3.0 + kP1 / 9.0;
    SlotineLiOptions c;
    c.model = "rt_robot";
    for (double inertia : {kP1, I1}) {
      c.gains.Kp.push_back(w0 * w0 * inertia);
      c.gains.Kd.push_back(2.0 * beta * w0 * inertia);
      c.gains.Lambda.push_back(c.gains.Kp.back() / c.gains.Kd.back());
    }
    const double gm = std::pow(10.0, x[2]), gf = std::pow(10.0, x[3]);
    c.gamma_inv = {gm, gm, gm, gf, gf};
    c.a_hat0 = {0.0, 0.0, 0.0, 10.0, 0.0};
    c.adapt = true;
    std::unique_ptr<Controller> controller;
    try {
      controller = MakeSlotineLi(c);
    } catch (const std::invalid_argument&) {
      ++rejected;
      return kBlownUp + penalty;
    }
    const SimulationSummary s =
        Simulate({w1.plant.get(), {}, controller.get(), w1.trajectory.get()}, options);
    if (!s.IsUsable()) return kBlownUp + penalty;
    return s.metrics[0].whole.max_abs + s.metrics[1].whole.max_abs + penalty;
  }
};

}  // namespace adaptune::bench
