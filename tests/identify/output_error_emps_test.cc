// Output-error fit of the EMPS axis on the measured benchmark run: the closed loop with the
// logged cascade P/P controller, driven by the logged reference, from the idim estimate of the
// decimated recipe (M 95.109 kg, Fv 203.50 N s/m, Fc 20.393 N, offset -3.165 N). Skips when the
// data are absent. The numbers asserted are those measured (docs/output_error.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "data/logged_run.h"
#include "identify/oe_emps.h"
#include "identify/output_error.h"

namespace adaptune {
namespace {

const std::string kEmpsPath = std::string(ADAPTUNE_SHARED_DATA_DIR) + "/emps/DATA_EMPS.mat";

#define SKIP_IF_MISSING(path)                            \
  if (!std::filesystem::exists(path)) {                  \
    GTEST_SKIP() << "EMPS data not found at " << (path); \
  }

const FittedParameter& Param(const OutputErrorSummary& s, const std::string& name) {
  for (const auto& p : s.fit.parameters)
    if (p.name == name) return p;
  throw std::runtime_error("no parameter " + name);
}

double Rms(const OutputErrorRunResult& r) {
  double se = 0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const double e = r.measured[0][k] - r.simulated[0][k];
    se += e * e;
  }
  return std::sqrt(se / static_cast<double>(r.t.size()));
}

class OutputErrorEmps : public ::testing::Test {
 protected:
  void SetUp() override {
    SKIP_IF_MISSING(kEmpsPath);
    run_ = ReadLoggedRun(kEmpsPath);
  }
  LoggedRun run_;
};

TEST_F(OutputErrorEmps, ClosedLoopFitFromIdim) {
  const OutputErrorProblem problem = MakeEmpsOutputErrorProblem(run_);
  const OutputErrorOptions options;
  const auto at_idim = SimulateOutputErrorRuns(problem, options, {});
  ASSERT_TRUE(at_idim[0].ok);
  const double rms_idim = Rms(at_idim[0]);
  const OutputErrorSummary s = FitOutputError(problem, options);
  std::printf("%sposition rms at the idim estimate %.6g m\n", s.BriefReport().c_str(), rms_idim);
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  EXPECT_EQ(s.termination, ceres::CONVERGENCE);
  EXPECT_EQ(s.num_residuals, 24841);
  EXPECT_LT(s.final_cost, s.initial_cost);
  // Measured: 1.769 um at idim, 1.764 um after the fit; 99.9979 % fit.
  ASSERT_EQ(s.fit.quality.size(), 1u);
  const FitQuality& q = s.fit.quality[0];
  EXPECT_EQ(q.signal, "q");
  EXPECT_EQ(q.num_samples, 24841);
  EXPECT_LT(q.residual_rms, rms_idim);
  EXPECT_LT(q.residual_rms, 1.8e-6);
  EXPECT_GT(q.fit_pct, 99.99);
  // Physically sensible and close to idim (measured: M 95.03, Fv 206.6, Fc 20.17, offset -3.174).
  const double idim[] = {95.109, 203.50, 20.393};
  const char* names[] = {"M", "Fv", "Fc"};
  for (int i = 0; i < 3; ++i) {
    const FittedParameter& p = Param(s, names[i]);
    EXPECT_GT(p.value, 0.0) << names[i];
    EXPECT_LT(p.value, 2.0 * idim[i]) << names[i];
    EXPECT_GT(p.value, 0.5 * idim[i]) << names[i];
    EXPECT_NEAR(p.value, idim[i], 0.03 * idim[i]) << names[i];
    EXPECT_TRUE(p.identifiable);
    EXPECT_GT(p.sigma_classical, 0.0);
    EXPECT_LT(p.sigma_classical, 0.01 * p.value) << names[i];
    EXPECT_EQ(p.sigma, p.sigma_hac) << names[i];
    EXPECT_GT(p.sigma_hac, p.sigma_classical) << names[i] << ": coloured position residuals";
  }
  EXPECT_NEAR(Param(s, "offset").value, -3.165, 0.2);
  EXPECT_TRUE(s.fit.unidentifiable.empty());
  EXPECT_LT(s.fit.condition_number, 10.0);  // measured 4.3
  EXPECT_EQ(s.fit.method, "oe");
}

TEST_F(OutputErrorEmps, ConvergesFromAPerturbedStart) {
  EmpsOutputErrorOptions eo;
  eo.M *= 0.6;
  eo.Fv *= 1.5;
  eo.Fc *= 0.5;
  eo.offset = 0.0;
  const OutputErrorSummary s = FitOutputError(MakeEmpsOutputErrorProblem(run_, eo), {});
  std::printf("%s", s.BriefReport().c_str());
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  // Measured: M 95.01, Fv 208.4, Fc 20.02, offset -3.178; rms 1.771 um. The cost has small
  // ripples (the Coulomb sign switches), so nearby starts end a little apart.
  EXPECT_NEAR(Param(s, "M").value, 95.03, 0.01 * 95.03);
  EXPECT_NEAR(Param(s, "Fv").value, 206.6, 0.02 * 206.6);
  EXPECT_NEAR(Param(s, "Fc").value, 20.17, 0.02 * 20.17);
  EXPECT_LT(s.fit.quality[0].residual_rms, 1.8e-6);
}

TEST_F(OutputErrorEmps, PositionAndForceJointly) {
  OutputErrorOptions o;
  o.command_weight = 1e-12;  // (m/N)^2: 1 N of force error weighs as 1 um of position error
  const OutputErrorSummary s = FitOutputError(MakeEmpsOutputErrorProblem(run_), o);
  std::printf("%s", s.BriefReport().c_str());
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  EXPECT_EQ(s.num_residuals, 2 * 24841);
  ASSERT_EQ(s.fit.quality.size(), 2u);
  EXPECT_EQ(s.fit.quality[1].signal, "tau");
  EXPECT_EQ(s.fit.quality[1].unit, "N");
  // Measured: M 95.11, Fv 209.4, Fc 19.93; force relative error printed in the report.
  EXPECT_NEAR(Param(s, "M").value, 95.1, 0.01 * 95.1);
  EXPECT_NEAR(Param(s, "Fv").value, 209.4, 0.02 * 209.4);
  EXPECT_NEAR(Param(s, "Fc").value, 19.93, 0.02 * 19.93);
  EXPECT_LT(s.fit.quality[1].relative_error_pct, 10.0);
}

TEST_F(OutputErrorEmps, DecimatedResidualsGiveTheSameEstimate) {
  OutputErrorOptions o;
  o.residual_stride = 10;
  const OutputErrorSummary s = FitOutputError(MakeEmpsOutputErrorProblem(run_), o);
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  EXPECT_EQ(s.num_residuals, 2485);
  EXPECT_NEAR(Param(s, "M").value, 95.03, 0.005 * 95.03);
  EXPECT_NEAR(Param(s, "Fv").value, 206.6, 0.01 * 206.6);
  EXPECT_NEAR(Param(s, "Fc").value, 20.17, 0.01 * 20.17);
  // The fit is still reported over every sample.
  EXPECT_EQ(s.fit.quality[0].num_samples, 24841);
}

TEST_F(OutputErrorEmps, AsymmetricFriction) {
  EmpsOutputErrorOptions eo;
  eo.asymmetric = true;
  const OutputErrorSummary s = FitOutputError(MakeEmpsOutputErrorProblem(run_, eo), {});
  std::printf("%s", s.BriefReport().c_str());
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  for (const char* n : {"M", "Fvp", "Fcp", "Fvn", "Fcn"}) {
    EXPECT_GT(Param(s, n).value, 0.0) << n;
    EXPECT_TRUE(Param(s, n).fixed == false) << n;
  }
  EXPECT_TRUE(Param(s, "offset").fixed);
  EXPECT_NEAR(Param(s, "M").value, 95.1, 0.02 * 95.1);
  EXPECT_LT(s.fit.quality[0].residual_rms, 1.8e-6);
}

// LuGre friction (rfpt.md §5.5 form): the bristle stiffness sigma0 and the Stribeck excess Fs are
// fitted with the rigid-body parameters. Measured: sigma0 = 8.2e5 N/m, Fs -> 0 (on its bound, so
// the data show no Stribeck dip), M 95.29, Fv 208.1, Fc 20.05, position RMS 1.7445 um (1.1 %
// below Coulomb + viscous). sigma0 makes the bristle state stiff: 1 RK4 step per ms diverges at
// the estimate, 2 are converged (the same RMS with 8).
TEST_F(OutputErrorEmps, LuGreFriction) {
  OutputErrorProblem pr = MakeEmpsOutputErrorProblem(run_);
  FrictionSpec f;
  f.kind = FrictionKind::kLuGre;
  f.sigma0 = 1e5;  // N/m
  f.sigma1 = 300;  // N s/m (fixed)
  f.Fv = 203.5;
  f.Fc = 20.393;
  f.Fs = 5;
  f.vs = 0.01;  // m/s (fixed)
  pr.plant_options.friction = {f};
  pr.runs[0].initial_state = {pr.runs[0].initial_state[0], 0.0, 0.0};  // q, q_dot, z_q
  pr.estimate = {{"M"}, {"Fv_q"}, {"Fc_q"}, {"offset"}, {"sigma0_q"}, {"Fs_q"}};
  OutputErrorOptions o;
  o.substeps = 2;
  const OutputErrorSummary s = FitOutputError(pr, o);
  std::printf("%s", s.BriefReport().c_str());
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  EXPECT_EQ(s.termination, ceres::CONVERGENCE);
  const double sigma0 = Param(s, "sigma0_q").value;
  EXPECT_GT(sigma0, 3e5);
  EXPECT_LT(sigma0, 3e6);
  EXPECT_TRUE(Param(s, "sigma0_q").identifiable);
  EXPECT_LT(Param(s, "Fs_q").value, 0.5);
  EXPECT_NEAR(Param(s, "M").value, 95.1, 0.01 * 95.1);
  EXPECT_NEAR(Param(s, "Fv_q").value, 206.6, 0.03 * 206.6);
  EXPECT_NEAR(Param(s, "Fc_q").value, 20.17, 0.03 * 20.17);
  const double rms = s.fit.quality[0].residual_rms;
  EXPECT_LT(rms, 1.76e-6);
  // The integration is converged at the estimate: 8 substeps give the same RMS.
  std::vector<double> p;
  for (const auto& fp : s.fit.parameters) p.push_back(fp.value);
  OutputErrorOptions fine = o;
  fine.substeps = 8;
  const auto runs = SimulateOutputErrorRuns(pr, fine, p);
  ASSERT_TRUE(runs[0].ok);
  EXPECT_NEAR(Rms(runs[0]), rms, 1e-3 * rms);
}

}  // namespace
}  // namespace adaptune
