// Tests of models/emps_cascade_controller.h: the law in closed form, saturation, derivatives
// through ceres::Jet, and the measured EMPS run (the logged command is reproduced from the
// logged position and reference; skips when the data are absent).
#include "models/emps_cascade_controller.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace adaptune {
namespace {

TEST(EmpsCascadeController, ClosedForm) {
  EmpsCascadeOptions o;
  o.saturation_V = 0.0;
  EmpsCascadeController<double> c(o, 0.0);
  // A ramp q(k) = a k after q(-1) = q(-2) = 0: dq_hat(0) = 0, dq_hat(1) = a / (2 dt),
  // dq_hat(k >= 2) = a / dt.
  const double a = 1e-6, qr = 2e-5;
  const double dt = o.sample_period_s;
  const double expected_dq[] = {0.0, a / (2 * dt), a / dt, a / dt};
  for (int k = 0; k < 4; ++k) {
    const double q = a * k;
    const double tau = c.Update(qr, q);
    const double v = o.kp * o.kv * (qr - q) - o.kv * expected_dq[k];
    EXPECT_NEAR(c.Voltage(), v, 1e-12) << k;
    EXPECT_NEAR(tau, o.gtau * v, 1e-10) << k;
  }
}

TEST(EmpsCascadeController, Saturates) {
  EmpsCascadeOptions o;  // ±10 V
  EmpsCascadeController<double> c(o, 0.0);
  EXPECT_DOUBLE_EQ(c.Update(1e-3, 0.0), 10.0 * o.gtau);  // kp kv 1e-3 = 39 V
  EmpsCascadeController<double> d(o, 0.0);
  EXPECT_DOUBLE_EQ(d.Update(-1e-3, 0.0), -10.0 * o.gtau);
}

TEST(EmpsCascadeController, JetDerivatives) {
  using J = ceres::Jet<double, 1>;
  EmpsCascadeOptions o;
  // Unsaturated: d tau / d qm(k) = -gtau (kp kv + kv / (2 dt)) at the current sample.
  EmpsCascadeController<J> c(o, J(0.0));
  const J tau = c.Update(J(1e-5), J(0.0, 0));
  EXPECT_NEAR(tau.v[0], -o.gtau * (o.kp * o.kv + o.kv / (2 * o.sample_period_s)), 1e-6);
  // Two samples later the same qm(k) enters through dq_hat only: + gtau kv / (2 dt).
  EmpsCascadeController<J> d(o, J(0.0));
  d.Update(J(0.0), J(0.0, 0));
  d.Update(J(0.0), J(0.0));
  const J later = d.Update(J(0.0), J(0.0));
  EXPECT_NEAR(later.v[0], o.gtau * o.kv / (2 * o.sample_period_s), 1e-6);
  // Saturated: no derivative.
  EmpsCascadeController<J> s(o, J(0.0));
  EXPECT_EQ(s.Update(J(1e-3), J(0.0, 0)).v[0], 0.0);
}

TEST(EmpsCascadeController, InvalidOptions) {
  EmpsCascadeOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.kv = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "cascade.kv = 0; expected > 0 and finite");
  o = EmpsCascadeOptions{};
  o.saturation_V = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "cascade.saturation_V = -1; expected >= 0 and finite (0 = none)");
}

// The logged drive command vir of the benchmark run follows from the logged qm and qg through
// the controller (README of the data set), apart from the first samples (unknown filter state).
TEST(EmpsCascadeController, ReproducesLoggedCommand) {
  const std::string path = std::string(ADAPTUNE_SHARED_DATA_DIR) + "/emps/DATA_EMPS.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "EMPS data not found at " << path;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line.rfind("t,qm,qg,vir", 0), 0u) << line;
  std::vector<double> qm, qg, vir;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell[4];
    for (auto& c : cell) std::getline(row, c, ',');
    qm.push_back(std::stod(cell[1]));
    qg.push_back(std::stod(cell[2]));
    vir.push_back(std::stod(cell[3]));
  }
  ASSERT_EQ(qm.size(), 24841u);
  EmpsCascadeController<double> c(EmpsCascadeOptions{}, qm[0]);
  double sum_sq = 0, sum_ref = 0;
  for (std::size_t k = 0; k < qm.size(); ++k) {
    c.Update(qg[k], qm[k]);
    if (k < 2) continue;
    const double e = c.Voltage() - vir[k];
    sum_sq += e * e;
    sum_ref += vir[k] * vir[k];
  }
  const double n = static_cast<double>(qm.size() - 2);
  const double rms = std::sqrt(sum_sq / n);
  // Measured: 0.0105 V against an RMS command of 1.54 V.
  EXPECT_LT(rms, 0.015);
  EXPECT_GT(std::sqrt(sum_ref / n), 1.5);
}

}  // namespace
}  // namespace adaptune
