// `mpirun -n N adaptune design` on localhost against the same design in one process: the same
// designed config byte for byte and the same report (but for its wall time and where the
// evaluations ran), for uneven blocks (3 ranks, 3 tasks per point) and multistart batches; a rank
// that dies ends the run with no output; an error is printed once. Skipped without mpirun or
// without a build with MPI (ADAPTUNE_MPI).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/run_binary.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

namespace fs = std::filesystem;

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class MpiDesignTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string(ADAPTUNE_MPIRUN).empty() || !fs::exists(ADAPTUNE_MPIRUN))
      GTEST_SKIP() << "mpirun not found (openmpi-bin) or adaptune built without ADAPTUNE_MPI";
    dir_ = fs::temp_directory_path() /
           ("adaptune_mpi_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    test_cleanup::RemoveWhenTestEnds(dir_);
  }

  // Runs the design with `ranks` MPI ranks (0: without mpirun), writing NAME.yaml and NAME.json.
  test::ProcessResult Design(int ranks, const std::string& problem, const std::string& args,
                             const std::string& name, const std::string& env = "") {
    std::string launcher;
    if (ranks > 0)
      launcher = "'" + std::string(ADAPTUNE_MPIRUN) + "' -n " + std::to_string(ranks) +
                 " --oversubscribe --allow-run-as-root ";
    const std::string command = env + " " + launcher + "'" + ADAPTUNE_CLI_PATH + "' design '" +
                                ADAPTUNE_SOURCE_DIR + "/data/examples/" + problem + "' -q " + args +
                                " -o '" + (dir_ / (name + ".yaml")).string() + "' --report '" +
                                (dir_ / (name + ".json")).string() + "' 2>&1";
    return test::RunShell(command);
  }

  // The report without what differs between runs of the same design: the wall time and where
  // the evaluations ran (returned in *execution).
  nlohmann::json Report(const std::string& name, std::string* execution) {
    nlohmann::json j = nlohmann::json::parse(ReadFile(dir_ / (name + ".json")));
    *execution = j.at("optimizer").at("execution").get<std::string>();
    j["optimizer"].erase("time_s");
    j["optimizer"].erase("execution");
    return j;
  }

  // Every rank count gives the one-process design.
  void ExpectSameAsOneProcess(const std::string& problem, const std::string& args) {
    const auto plain = Design(0, problem, args, "plain");
    ASSERT_EQ(plain.code, 0) << plain.out;
    std::string where;
    const nlohmann::json expected = Report("plain", &where);
    EXPECT_EQ(where.find("MPI"), std::string::npos) << where;
    for (int ranks : {1, 2, 3}) {
      const std::string name = "ranks" + std::to_string(ranks);
      const auto r = Design(ranks, problem, args, name);
      ASSERT_EQ(r.code, 0) << r.out;
      EXPECT_EQ(ReadFile(dir_ / (name + ".yaml")), ReadFile(dir_ / "plain.yaml")) << name;
      EXPECT_EQ(Report(name, &where), expected) << name;
      if (ranks > 1) {
        EXPECT_NE(where.find(std::to_string(ranks) + " MPI ranks"), std::string::npos) << where;
      }
      // Only rank 0 prints: the report's table once.
      std::size_t count = 0;
      for (std::size_t at = 0; (at = r.out.find("  objective: ", at)) != std::string::npos; ++at)
        ++count;
      EXPECT_EQ(count, 1u) << r.out;
    }
  }

  fs::path dir_;
};

TEST_F(MpiDesignTest, ScenariosAndPoleChecksOverRanksMatchOneProcess) {
  // Two scenarios and one pole check per point (sbplx: one point per batch).
  // (One thread per rank: two ranks share this machine's two cores.)
  ExpectSameAsOneProcess("design_pipeline_xy_table.yaml",
                         "--set optimizer.max_evaluations=25 --set optimizer.threads=1");
}

TEST_F(MpiDesignTest, MultistartBatchesOverRanksMatchOneProcess) {
  // Eight starts evaluated as one batch of 8 points x (6 scenarios + pole checks).
  ExpectSameAsOneProcess("design_rt_robot_w1.yaml",
                         "--set optimizer.max_evaluations=24 --set optimizer.threads=1");
}

TEST_F(MpiDesignTest, ARankThatDiesEndsTheRunWithoutOutput) {
  const auto r = Design(2, "design_pipeline_xy_table.yaml", "--set optimizer.max_evaluations=25",
                        "killed", "ADAPTUNE_TEST_MPI_KILL_RANK=1");
  EXPECT_NE(r.code, 0) << r.out;
  // mpirun names the rank and the signal.
  EXPECT_NE(r.out.find("rank 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("signal 9"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "killed.yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "killed.json"));
  for (const auto& entry : fs::directory_iterator(dir_)) ADD_FAILURE() << entry.path();
}

TEST_F(MpiDesignTest, BadInputIsReportedOnceWithExitTwo) {
  const auto r =
      Design(2, "design_pipeline_xy_table.yaml", "--set optimizer.max_evaluations=-3", "bad");
  EXPECT_EQ(r.code, 2) << r.out;
  std::size_t count = 0;
  for (std::size_t at = 0; (at = r.out.find("error: ", at)) != std::string::npos; ++at) ++count;
  EXPECT_EQ(count, 1u) << r.out;
  EXPECT_NE(r.out.find("max_evaluations"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "bad.yaml"));
}

}  // namespace
}  // namespace adaptune
