// Generated scenarios: seeded multivariate-normal draws (determinism, sample statistics against
// the given mean and covariance, semidefinite and bad matrices), the ±x % corner patterns,
// reading `adaptune identify` output, and the problem reader's corners/samples entries.
#include "design/design_scenarios.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "data/sim_config.h"
#include "data/yaml_reader.h"
#include "design/design_problem.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

std::string Examples() { return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/"; }

std::filesystem::path TempDir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("adaptune_design_scenarios_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ::adaptune::test_cleanup::RemoveWhenTestEnds(dir);
  return dir;
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = (TempDir() / name).string();
  std::ofstream(path) << text;
  return path;
}

// The layouts `adaptune identify` writes (docs/identify.md): a fitted-parameter YAML and a report
// JSON (only the keys the generator reads, plus one it ignores). P3 is fixed in the report.
std::string FittedYaml() {
  return Write("fitted.yaml",
               "method: idim\nmodel: xy_table\nparameters:\n"
               "  P1: {value: 46.0, sigma: 0.5, unit: \"kg\", fixed: false}\n"
               "  P2: {value: 4.5, sigma: 0.1, unit: \"kg\", fixed: false}\n"
               "  P3: {value: 50.0, sigma: .nan, unit: \"N\", fixed: false}\n");
}
std::string ReportJson() {
  return Write("report.json",
               "{\"method\": \"idim\", \"parameters\": [\n"
               "  {\"name\": \"P1\", \"unit\": \"kg\", \"value\": 46.0, \"sigma\": 0.5},\n"
               "  {\"name\": \"P2\", \"unit\": \"kg\", \"value\": 4.5, \"sigma\": 0.1},\n"
               "  {\"name\": \"P3\", \"unit\": \"N\", \"value\": 50.0, \"sigma\": null}],\n"
               " \"free_parameters\": [\"P1\", \"P2\"],\n"
               " \"covariance\": [[0.25, 0.04], [0.04, 0.01]],\n"
               " \"rank\": 2}\n");
}

Eigen::MatrixXd Correlated3() {
  Eigen::MatrixXd S(3, 3);
  S << 4.0, 1.2, -0.6, 1.2, 1.0, 0.1, -0.6, 0.1, 0.25;  // eigenvalues 0.029, 0.73, 4.49
  return S;
}

TEST(DrawNormalSamples, SameSeedSameDrawsOtherSeedOtherDraws) {
  const Eigen::Vector3d mean(1.0, -2.0, 3.0);
  const auto a = DrawNormalSamples(mean, Correlated3(), 5, 7);
  const auto b = DrawNormalSamples(mean, Correlated3(), 5, 7);
  const auto c = DrawNormalSamples(mean, Correlated3(), 5, 8);
  ASSERT_EQ(a.size(), 5u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k], b[k]);
    EXPECT_NE(a[k], c[k]);
  }
  EXPECT_NE(a[0], a[1]);
}

TEST(DrawNormalSamples, SampleMeanAndCovarianceMatchTheGivenOnes) {
  const Eigen::Vector3d mean(1.0, -2.0, 3.0);
  const Eigen::MatrixXd S = Correlated3();
  const int n = 40000;
  const auto x = DrawNormalSamples(mean, S, n, 1);
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const auto& v : x) m += v;
  m /= n;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& v : x) C += (v - m) * (v - m).transpose();
  C /= n - 1;
  // Five standard errors: var(mean_i) = S_ii / n, var(C_ij) = (S_ii S_jj + S_ij^2) / n.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m(i), mean(i), 5 * std::sqrt(S(i, i) / n)) << i;
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(C(i, j), S(i, j), 5 * std::sqrt((S(i, i) * S(j, j) + S(i, j) * S(i, j)) / n))
          << i << "," << j;
  }
}

TEST(DrawNormalSamples, SemidefiniteCovarianceKeepsItsZeroDirections) {
  // Parameter 1 fixed (zero row), parameter 2 = 2 x parameter 0 exactly (rank 1 otherwise).
  Eigen::MatrixXd S(3, 3);
  S << 1.0, 0.0, 2.0, 0.0, 0.0, 0.0, 2.0, 0.0, 4.0;
  const Eigen::Vector3d mean(10.0, 20.0, 30.0);
  for (const auto& v : DrawNormalSamples(mean, S, 50, 3)) {
    EXPECT_NEAR(v(1), 20.0, 1e-12);
    EXPECT_NEAR(v(2) - 30.0, 2.0 * (v(0) - 10.0), 1e-9);
  }
}

TEST(DrawNormalSamples, BadInputNamesTheRule) {
  const Eigen::Vector2d mean(0.0, 0.0);
  Eigen::Matrix2d neg;
  neg << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and -1
  Eigen::Matrix2d asym;
  asym << 1.0, 0.5, 0.0, 1.0;
  const auto expect = [&](const Eigen::MatrixXd& S, int count, const std::string& needle) {
    try {
      DrawNormalSamples(mean, S, count, 1);
      ADD_FAILURE() << "no exception, expected " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect(neg, 3, "negative eigenvalue");
  expect(asym, 3, "not symmetric");
  expect(Eigen::Matrix3d::Identity(), 3, "covariance is 3 x 3; expected 2 x 2");
  expect(Eigen::Matrix2d::Identity(), 0, "count = 0; expected >= 1");
}

TEST(CornerSigns, AllCornersAndUniform) {
  const auto all = CornerSigns(2, true);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0], (std::vector<int>{1, 1}));
  EXPECT_EQ(all[1], (std::vector<int>{1, -1}));
  EXPECT_EQ(all[2], (std::vector<int>{-1, 1}));
  EXPECT_EQ(all[3], (std::vector<int>{-1, -1}));
  EXPECT_EQ(CornerSigns(10, true).size(), 1024u);
  const auto uni = CornerSigns(3, false);
  ASSERT_EQ(uni.size(), 2u);
  EXPECT_EQ(uni[0], (std::vector<int>{1, 1, 1}));
  EXPECT_EQ(uni[1], (std::vector<int>{-1, -1, -1}));
  EXPECT_THROW(CornerSigns(0, true), std::invalid_argument);
  EXPECT_THROW(CornerSigns(17, true), std::invalid_argument);
}

TEST(LoadParameterUncertainty, ReportJsonGivesTheFullCovarianceFittedYamlTheDiagonal) {
  const ParameterUncertainty r = LoadParameterUncertainty(ReportJson());
  EXPECT_TRUE(r.full_covariance);
  ASSERT_EQ(r.names, (std::vector<std::string>{"P1", "P2", "P3"}));
  EXPECT_EQ(r.units[0], "kg");
  EXPECT_EQ(r.value(1), 4.5);
  EXPECT_EQ(r.covariance(0, 1), 0.04);
  EXPECT_EQ(r.covariance(1, 1), 0.01);
  EXPECT_EQ(r.covariance(2, 2), 0.0);  // not free: no spread
  const ParameterUncertainty y = LoadParameterUncertainty(FittedYaml());
  EXPECT_FALSE(y.full_covariance);
  EXPECT_EQ(y.covariance(0, 0), 0.25);
  EXPECT_EQ(y.covariance(0, 1), 0.0);
  EXPECT_TRUE(std::isnan(y.covariance(2, 2)));
  try {
    LoadParameterUncertainty(Write("bad.json", "{\"parameters\": [{\"name\": \"P1\"}]}"));
    ADD_FAILURE() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("value"), std::string::npos) << e.what();
  }
}

// A one-variable problem on the XY-table PD base, with the given scenarios.
DesignProblem Problem(const std::string& scenarios) {
  return ParseDesignProblem(LoadYamlText(
      "base: " + Examples() + "xy_table_5_18_pd.yaml\n" + scenarios +
          "variables:\n"
          "  - {name: w0, path: controller.gains.omega0_rad_s, lower: 6.3, upper: 31.4}\n"
          "objective:\n"
          "  terms: [{output: x, metric: max_abs}]\n"
          "optimizer: {algorithm: bobyqa, max_evaluations: 5}\n",
      (TempDir() / "problem.yaml").string(), {}));
}

std::string ProblemError(const std::string& scenarios) {
  try {
    Problem(scenarios);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(GeneratedScenarios, CornersScaleTheBaseValues) {
  const DesignProblem p = Problem(
      "scenarios:\n"
      "  - {name: nominal}\n"
      "  - {corners: {parameters: [P1, P2], percent: 10}}\n"
      "  - {name: fc, corners: {parameters: {Fx: plant.friction.x.Fc}, percent: 20, "
      "mode: uniform}, weight: 2}\n");
  ASSERT_EQ(p.scenarios.size(), 7u);
  EXPECT_EQ(p.scenarios[1].name, "P1+P2+");
  EXPECT_EQ(p.scenarios[2].name, "P1+P2-");
  EXPECT_EQ(p.scenarios[4].name, "P1-P2-");
  EXPECT_EQ(p.scenarios[5].name, "fc:all+20%");
  EXPECT_EQ(p.scenarios[6].name, "fc:all-20%");
  EXPECT_EQ(p.scenarios[6].weight, 2.0);
  const SimulationConfig base = BuildConfig(p, p.BaselineValues(), nullptr);
  const SimulationConfig c = BuildConfig(p, p.BaselineValues(), &p.scenarios[2]);
  EXPECT_EQ(c.plant_parameters[0], base.plant_parameters[0] * 1.1);
  EXPECT_EQ(c.plant_parameters[1], base.plant_parameters[1] * 0.9);
  ASSERT_EQ(p.scenarios[6].assignments.size(), 1u);
  EXPECT_EQ(p.scenarios[6].assignments[0], "plant.friction.x.Fc=40");  // 50 N x 0.8
}

TEST(GeneratedScenarios, SamplesAreTheSeededDrawsFromTheIdentification) {
  const std::string report = ReportJson();
  const std::string scen = "scenarios:\n  - {samples: {from: " + report +
                           ", parameters: [P1, P2], count: 4, seed: 9}}\n";
  const DesignProblem p = Problem(scen);
  ASSERT_EQ(p.scenarios.size(), 4u);
  EXPECT_EQ(p.scenarios[0].name, "sample0");
  EXPECT_EQ(p.scenarios[3].name, "sample3");
  // The full covariance (not its diagonal) is used.
  const ParameterUncertainty u = LoadParameterUncertainty(report);
  const auto draws = DrawNormalSamples(u.value.head(2), u.covariance.topLeftCorner(2, 2), 4, 9);
  for (std::size_t k = 0; k < 4; ++k) {
    const SimulationConfig c = BuildConfig(p, p.BaselineValues(), &p.scenarios[k]);
    EXPECT_EQ(c.plant_parameters[0], draws[k](0)) << k;
    EXPECT_EQ(c.plant_parameters[1], draws[k](1)) << k;
  }
  // Deterministic: the same problem gives the same scenarios.
  const DesignProblem q = Problem(scen);
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_EQ(q.scenarios[k].assignments, p.scenarios[k].assignments);
  // center: base adds the deviation from the fit to the base's values.
  const DesignProblem b = Problem("scenarios:\n  - {name: d, samples: {from: " + report +
                                  ", parameters: [P1], count: 2, seed: 9, center: base}}\n");
  const SimulationConfig base = BuildConfig(b, b.BaselineValues(), nullptr);
  const auto d1 = DrawNormalSamples(u.value.head(1), u.covariance.topLeftCorner(1, 1), 2, 9);
  const SimulationConfig c1 = BuildConfig(b, b.BaselineValues(), &b.scenarios[1]);
  EXPECT_EQ(b.scenarios[1].name, "d:1");
  EXPECT_NEAR(c1.plant_parameters[0], base.plant_parameters[0] + d1[1](0) - 46.0, 1e-12);
}

TEST(GeneratedScenarios, BadEntriesAreReportedWithTheRule) {
  const std::string report = ReportJson();
  // The plant's parameters are the masses and the Coulomb levels (P3, P4); it has no Q9.
  std::string e = ProblemError("scenarios:\n  - {samples: {from: " + report +
                               ", parameters: [P1, Q9], count: 2}}\n");
  EXPECT_NE(e.find("plant xy_table has no parameter Q9 (its parameters: P1, P2, P3, P4)"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("problem.yaml:"), std::string::npos) << e;
  e = ProblemError("scenarios:\n  - {samples: {from: " + report +
                   ", parameters: {P9: plant.friction.x.Fc}, count: 2}}\n");
  EXPECT_NE(e.find("has no parameter P9 (it has P1, P2, P3)"), std::string::npos) << e;
  e = ProblemError("scenarios:\n  - {samples: {from: " + FittedYaml() +
                   ", parameters: [P3], count: 2}}\n");
  EXPECT_NE(e.find("P3 has no variance"), std::string::npos) << e;
  e = ProblemError("scenarios:\n  - {samples: {from: missing.json, parameters: [P1], count: 2}}\n");
  EXPECT_NE(e.find("missing.json: no such file"), std::string::npos) << e;
  e = ProblemError("scenarios:\n  - {corners: {parameters: [P1], percent: 150}}\n");
  EXPECT_NE(e.find("percent = 150; expected within (0, 100) %"), std::string::npos) << e;
  e = ProblemError(
      "scenarios:\n  - {corners: {parameters: [P1], percent: 5}, samples: {from: x.json}}\n");
  EXPECT_NE(e.find("either corners or samples"), std::string::npos) << e;
  e = ProblemError(
      "scenarios:\n  - {corners: {parameters: {G: plant.friction.x.Gx}, "
      "percent: 5}}\n");
  EXPECT_NE(e.find("no number at plant.friction.x.Gx"), std::string::npos) << e;
}

}  // namespace
}  // namespace adaptune
