// Google Benchmark suite of the serial-chain dynamics (models/serial_chain.h) on the 7-joint
// Panda (modified DH table of ../shared/data/franka-panda-gaz2019/README.md, built in code so the
// benchmark needs no file): one RNEA, one regressor row block (7 x 91: 70 rigid-body + 21
// friction columns), the base regressor row block (7 x 64), the mass matrix (CRBA), the Coriolis
// matrix and forward dynamics. Real time, nanoseconds. The states cycle through 64 random ones
// drawn once before timing.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <numbers>
#include <random>
#include <vector>

#include "models/base_parameters.h"
#include "models/serial_chain.h"

namespace adaptune::bench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kStates = 64;

struct PandaProblem {
  PandaProblem() : chain(Description()) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    pi.resize(70);
    for (int i = 0; i < 7; ++i) {
      const Eigen::Vector3d c(0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng));
      pi.segment<10>(10 * i) = InertialFromCom(2.0 + u(rng), c, 0.02 * Eigen::Matrix3d::Identity());
    }
    for (int s = 0; s < kStates; ++s) {
      Eigen::VectorXd q(7), qd(7), qdd(7);
      for (int j = 0; j < 7; ++j) {
        q[j] = 2.0 * u(rng);
        qd[j] = 2.0 * u(rng);
        qdd[j] = 5.0 * u(rng);
      }
      this->q.push_back(q);
      this->qd.push_back(qd);
      this->qdd.push_back(qdd);
    }
  }
  static SerialChainDescription Description() {
    const double dh[8][3] = {{0, 0.333, 0},
                             {0, 0, -kPi / 2},
                             {0, 0.316, kPi / 2},
                             {0.0825, 0, kPi / 2},
                             {-0.0825, 0.384, -kPi / 2},
                             {0, 0, kPi / 2},
                             {0.088, 0, kPi / 2},
                             {0, 0.107, 0}};
    SerialChainBuilder b("panda", "bench", "panda_link0");
    for (int i = 0; i < 7; ++i) {
      SerialJoint j;
      j.name = "panda_joint" + std::to_string(i + 1);
      SetModifiedDh(dh[i][0], dh[i][2], dh[i][1], 0.0, &j);
      b.AddJoint(j);
    }
    SerialJoint flange;
    SetModifiedDh(dh[7][0], dh[7][2], dh[7][1], 0.0, &flange);
    b.AddFixed(flange.rotation, flange.translation, InertialParameters::Zero());
    return b.Finish();
  }
  SerialChain chain;
  Eigen::VectorXd pi;
  std::vector<Eigen::VectorXd> q, qd, qdd;
};

const PandaProblem& Panda() {
  static const PandaProblem problem;
  return problem;
}

void BM_PandaRnea(benchmark::State& state) {
  const PandaProblem& p = Panda();
  Eigen::VectorXd tau(7);
  int s = 0;
  for (auto _ : state) {
    p.chain.InverseDynamics(p.q[s].data(), p.qd[s].data(), p.qdd[s].data(), p.pi.data(),
                            tau.data());
    benchmark::DoNotOptimize(tau.data());
    s = (s + 1) % kStates;
  }
}
BENCHMARK(BM_PandaRnea)->Unit(benchmark::kNanosecond)->UseRealTime();

void BM_PandaRegressor(benchmark::State& state) {
  const PandaProblem& p = Panda();
  Eigen::MatrixXd Y(7, 91);
  int s = 0;
  for (auto _ : state) {
    p.chain.Regressor(p.q[s].data(), p.qd[s].data(), p.qdd[s].data(), &Y);
    benchmark::DoNotOptimize(Y.data());
    s = (s + 1) % kStates;
  }
}
BENCHMARK(BM_PandaRegressor)->Unit(benchmark::kNanosecond)->UseRealTime();

// The base regressor row block (7 x 64: 43 base dynamic + 21 friction columns): the full block
// and the column selection of ComputeBaseParameters (computed once, untimed).
void BM_PandaBaseRegressor(benchmark::State& state) {
  const PandaProblem& p = Panda();
  static const BaseParameters base = ComputeBaseParameters(p.chain);
  Eigen::MatrixXd Y(7, 91), Yb(7, base.rank);
  int s = 0;
  for (auto _ : state) {
    p.chain.Regressor(p.q[s].data(), p.qd[s].data(), p.qdd[s].data(), &Y);
    for (int i = 0; i < base.rank; ++i) Yb.col(i) = Y.col(base.independent[i]);
    benchmark::DoNotOptimize(Yb.data());
    s = (s + 1) % kStates;
  }
  state.counters["base_columns"] = base.rank;
}
BENCHMARK(BM_PandaBaseRegressor)->Unit(benchmark::kNanosecond)->UseRealTime();

void BM_PandaMassMatrix(benchmark::State& state) {
  const PandaProblem& p = Panda();
  Eigen::MatrixXd M(7, 7);
  int s = 0;
  for (auto _ : state) {
    p.chain.MassMatrix(p.q[s].data(), p.pi.data(), &M);
    benchmark::DoNotOptimize(M.data());
    s = (s + 1) % kStates;
  }
}
BENCHMARK(BM_PandaMassMatrix)->Unit(benchmark::kNanosecond)->UseRealTime();

void BM_PandaCoriolisMatrix(benchmark::State& state) {
  const PandaProblem& p = Panda();
  Eigen::MatrixXd C(7, 7);
  int s = 0;
  for (auto _ : state) {
    p.chain.CoriolisMatrix(p.q[s].data(), p.qd[s].data(), p.pi.data(), &C);
    benchmark::DoNotOptimize(C.data());
    s = (s + 1) % kStates;
  }
}
BENCHMARK(BM_PandaCoriolisMatrix)->Unit(benchmark::kNanosecond)->UseRealTime();

void BM_PandaForwardDynamics(benchmark::State& state) {
  const PandaProblem& p = Panda();
  Eigen::VectorXd qdd(7);
  int s = 0;
  for (auto _ : state) {
    // tau = qdd of the state, as any torque vector.
    p.chain.ForwardDynamics(p.q[s].data(), p.qd[s].data(), p.qdd[s].data(), p.pi.data(),
                            qdd.data());
    benchmark::DoNotOptimize(qdd.data());
    s = (s + 1) % kStates;
  }
}
BENCHMARK(BM_PandaForwardDynamics)->Unit(benchmark::kNanosecond)->UseRealTime();

}  // namespace
}  // namespace adaptune::bench

BENCHMARK_MAIN();
