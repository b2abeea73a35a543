// SIGINT / SIGTERM during a long `design`: the optimiser stops at its next evaluation and the best
// point so far is written, labelled interrupted, with exit 128 + the signal and no partial or
// staged file left behind. The built program runs as a child process that is signalled once it
// is busy optimising.
#include <gtest/gtest.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/cli_test_util.h"

namespace adaptune::cli::testing {
namespace {

namespace fs = std::filesystem;

// CPU time (user + system, clock ticks) of process `pid` so far; -1 when it cannot be read.
long CpuTicks(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream fields(text.substr(close + 2));
  std::string f;
  long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14) utime = std::stol(f);
    if (i == 15) stime = std::stol(f);
  }
  return utime + stime;
}

struct Interrupted {
  int exit_code = -1;  // -1: did not exit normally (e.g. killed by the signal)
  bool exited_before_signal = false;
};

// Runs `adaptune ARGS` with stdout/stderr to files in `dir`, sends `signal` once the child has
// used a second of CPU time (it is then evaluating designs, long past start-up) and waits.
Interrupted RunAndSignal(const std::vector<std::string>& args, const fs::path& dir, int signal) {
  Interrupted r;
  const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* o = std::freopen(out.c_str(), "w", stdout);
    std::FILE* e = std::freopen(err.c_str(), "w", stderr);
    (void)o;
    (void)e;
    std::vector<char*> argv{const_cast<char*>(ADAPTUNE_CLI_PATH)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(ADAPTUNE_CLI_PATH, argv.data());
    ::_exit(127);
  }
  const long ticks_per_s = ::sysconf(_SC_CLK_TCK);
  int status = 0;
  for (;;) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      r.exited_before_signal = true;
      break;
    }
    if (CpuTicks(pid) >= ticks_per_s) {
      ::kill(pid, signal);
      ::waitpid(pid, &status, 0);
      break;
    }
    ::usleep(20000);
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

void ExpectInterruptedDesign(int signal, int expected_code, const std::string& name) {
  const fs::path dir = TestDir();
  const std::string config = (dir / "c.yaml").string(), report = (dir / "r.json").string(),
                    md = (dir / "r.md").string();
  // W1 design: 1600 evaluations of 6 scenarios, far longer than the second before the signal.
  const Interrupted r = RunAndSignal({"design", Example("design_rt_robot_w1.yaml"), "-q", "-o",
                                      config, "--report", report, "--markdown", md},
                                     dir, signal);
  ASSERT_FALSE(r.exited_before_signal) << ReadText((dir / "stderr.txt").string());
  EXPECT_EQ(r.exit_code, expected_code) << ReadText((dir / "stderr.txt").string());
  EXPECT_TRUE(Has(ReadText((dir / "stderr.txt").string()), "design: interrupted by " + name));
  // The three outputs and the two captured streams; nothing staged or half written.
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"c.yaml", "r.json", "r.md", "stderr.txt", "stdout.txt"}));
  const std::string yaml = ReadText(config);
  EXPECT_EQ(
      yaml.rfind(
          "# INTERRUPTED: the best point so far, not a finished design (interrupted by " + name, 0),
      0u)
      << yaml.substr(0, 200);
  EXPECT_TRUE(HasRegex(yaml, "\n    interrupted: \"?interrupted by " + name));
  const nlohmann::json j = nlohmann::json::parse(ReadText(report));
  EXPECT_TRUE(j.at("optimizer").at("interrupted").get<bool>());
  const int evaluations = j.at("optimizer").at("evaluations").get<int>();
  EXPECT_GE(evaluations, 8);  // the starts are always evaluated
  EXPECT_LT(evaluations, 1600);
  // The best point so far loads and runs as a controller config.
  const CliResult sim = RunCli({"simulate", config});
  EXPECT_EQ(sim.code, kExitOk) << sim.err;
}

TEST(InterruptedDesign, SigintWritesTheBestPointSoFarLabelledInterrupted) {
  ExpectInterruptedDesign(SIGINT, kExitInterrupted, "SIGINT");
}

TEST(InterruptedDesign, SigtermLikewiseWithExit143) {
  ExpectInterruptedDesign(SIGTERM, kExitTerminated, "SIGTERM");
}

}  // namespace
}  // namespace adaptune::cli::testing
