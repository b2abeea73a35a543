// Uses the installed adaptune libraries as a C++ user would: loads the W1 config
// (data/examples/w1_rt_sim.yaml, given as the argument), simulates it (adaptune::models), and
// minimises a one-variable quadratic through the optimiser module (adaptune::design), which the
// program finds through the RUNPATH the package config gives it. Exit 0 when the numbers match.
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "data/sim_config.h"
#include "design/optimizer.h"
#include "models/simulator.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer w1_rt_sim.yaml\n");
    return 2;
  }
  try {
    const adaptune::SimulationConfig c = adaptune::LoadSimulationConfig(argv[1]);
    const adaptune::SimulationSummary s = adaptune::Simulate(c.Problem(), c.options);
    // W1's reference max |e_r| (shared benchmarks.md, docs/cli.md): 0.03287 m.
    const double max_e_r = s.metrics.at(0).whole.max_abs;
    std::printf("W1 %s: max|e_%s| = %.6g %s\n", s.IsUsable() ? "ok" : "diverged",
                s.metrics.at(0).name.c_str(), max_e_r, s.metrics.at(0).unit.c_str());
    if (!s.IsUsable() || std::abs(max_e_r - 0.03287) > 5e-5) return 1;

    adaptune::OptimizationProblem p;
    p.num_variables = 1;
    p.lower = {-2.0};
    p.upper = {2.0};
    p.x0 = {1.5};
    p.evaluate_batch = [](const std::vector<std::vector<double>>& points,
                          std::vector<adaptune::Evaluation>* out) {
      out->clear();
      for (const auto& x : points) out->push_back({(x[0] - 0.5) * (x[0] - 0.5), {}, true});
    };
    adaptune::OptimizerOptions o;
    o.algorithm = "bobyqa";
    const adaptune::OptimizerSummary m = adaptune::Minimize(p, o);
    std::printf("%s\n", m.BriefReport().c_str());
    if (!m.IsSolutionUsable() || std::abs(m.x_best.at(0) - 0.5) > 1e-3) return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
