// The NLopt and Ipopt backends as the module adaptune_solvers, loaded on first use
// (design/optimizer_backend.h, docs/optimizer.md "How the backends are loaded"): the built
// program links neither library, `adaptune design` loads the module through the program's
// RUNPATH from any current directory, `simulate` and `poles` never try to load it, and a module
// that cannot be loaded is an error naming the file and the loader's reason.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/run_binary.h"

namespace {

using adaptune::test::RunBinary;

std::string Example(const std::string& name) {
  return "'" + std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/" + name + "'";
}

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A fresh folder of this test, made the current directory for its lifetime.
class InTempDir {
 public:
  InTempDir() : previous_(std::filesystem::current_path()) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("adaptune_solvers_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    std::filesystem::current_path(dir_);
  }
  ~InTempDir() {
    std::filesystem::current_path(previous_);
    std::filesystem::remove_all(dir_);
  }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path previous_, dir_;
};

// Sets ADAPTUNE_SOLVERS_MODULE for the programs this test starts.
class ModuleOverride {
 public:
  explicit ModuleOverride(const std::string& path) {
    ::setenv("ADAPTUNE_SOLVERS_MODULE", path.c_str(), 1);
  }
  ~ModuleOverride() { ::unsetenv("ADAPTUNE_SOLVERS_MODULE"); }
};

TEST(SolversModule, ProgramDoesNotLinkNloptOrIpopt) {
  FILE* pipe = ::popen(("ldd '" + std::string(ADAPTUNE_CLI_PATH) + "' 2>&1").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0;) out.append(buffer, n);
  const int status = ::pclose(pipe);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) GTEST_SKIP() << "ldd failed: " << out;
  ASSERT_TRUE(Has(out, "libc.so")) << out;
  for (const char* lib : {"libnlopt", "libipopt", "mumps", "libscotch", "adaptune_solvers"})
    EXPECT_FALSE(Has(out, lib)) << lib << " is linked into the program:\n" << out;
}

TEST(SolversModule, DesignLoadsTheModuleFromAnyCurrentDirectory) {
  InTempDir tmp;
  // cobyla (NLopt) on a one-variable problem, then Ipopt on a small budget.
  const auto r =
      RunBinary("design " + Example("design_xy_flex_weighting.yaml") + " -o a.yaml", true);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Has(r.out, "cobyla: CONVERGED")) << r.out;
  EXPECT_TRUE(std::filesystem::exists(tmp.dir() / "a.yaml"));
  const auto ipopt = RunBinary("design " + Example("design_xy_flex_weighting.yaml") +
                                   " -o b.yaml --set optimizer.algorithm=ipopt"
                                   " --set optimizer.max_evaluations=8",
                               true);
  ASSERT_EQ(ipopt.code, 0) << ipopt.out;
  EXPECT_TRUE(Has(ipopt.out, "optimiser ipopt: ipopt:")) << ipopt.out;
}

TEST(SolversModule, AModuleThatCannotBeLoadedIsAnErrorNamingTheFile) {
  InTempDir tmp;
  const std::string missing = (tmp.dir() / "no_such_dir" / "libadaptune_solvers.so").string();
  const ModuleOverride override_module(missing);
  const auto r =
      RunBinary("design " + Example("design_xy_flex_weighting.yaml") + " -o a.yaml", true);
  EXPECT_EQ(r.code, 4) << r.out;  // a setup error (docs/cli.md)
  EXPECT_TRUE(Has(r.out, "error: setup: cannot load the optimiser module " + missing)) << r.out;
  EXPECT_TRUE(Has(r.out, "cannot open shared object file")) << r.out;  // dlerror()
  EXPECT_FALSE(std::filesystem::exists(tmp.dir() / "a.yaml"));
}

// simulate, poles and --version run with the module unloadable (the library check above shows
// that the binary does not link the solvers at all).
TEST(SolversModule, SimulateAndPolesRunWithoutTheModule) {
  InTempDir tmp;
  // A module path that cannot load: any attempt to load it would fail the command.
  const ModuleOverride override_module((tmp.dir() / "missing.so").string());
  EXPECT_EQ(RunBinary("simulate " + Example("w1_rt_sim.yaml") + " --json").code, 0);
  EXPECT_EQ(RunBinary("poles " + Example("emps_quintic_pd.yaml") + " --at 0.5").code, 0);
  EXPECT_EQ(RunBinary("--version").code, 0);
}

}  // namespace
