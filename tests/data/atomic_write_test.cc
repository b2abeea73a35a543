// Tests of the atomic file output (data/atomic_write.h).
#include "data/atomic_write.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace adaptune {
namespace {

namespace fs = std::filesystem;

class AtomicWriteTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           (std::string("adaptune_atomic_") +
            ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string File(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<std::string> List() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    return names;
  }
  static std::string Read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  fs::path dir_;
};

TEST_F(AtomicWriteTest, TempPathIsBesideTheTarget) {
  EXPECT_EQ(AtomicTempPath("/a/b/out.yaml"), "/a/b/out.yaml.tmp." + std::to_string(::getpid()));
}

TEST_F(AtomicWriteTest, WritesAndReplacesText) {
  const std::string path = File("out.txt");
  AtomicWriteText(path, "first\n");
  EXPECT_EQ(Read(path), "first\n");
  const std::string binary("a\0b\n", 4);
  AtomicWriteText(path, binary);
  EXPECT_EQ(Read(path), binary);
  AtomicWriteText(path, "");
  EXPECT_EQ(Read(path), "");
  EXPECT_EQ(List(), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicWriteTest, GenericWriterGetsTheTempPath) {
  const std::string path = File("out.json");
  std::string seen;
  AtomicWrite(path, [&](const std::string& tmp) {
    seen = tmp;
    std::ofstream(tmp) << "{}";
    EXPECT_FALSE(fs::exists(path));
  });
  EXPECT_EQ(seen, AtomicTempPath(path));
  EXPECT_EQ(Read(path), "{}");
  EXPECT_EQ(List(), std::vector<std::string>{"out.json"});
}

TEST_F(AtomicWriteTest, ThrowingWriterLeavesOldFileAndNoTemp) {
  const std::string path = File("out.yaml");
  AtomicWriteText(path, "old");
  EXPECT_THROW(AtomicWrite(path,
                           [&](const std::string& tmp) {
                             std::ofstream(tmp) << "half-writ";
                             throw std::logic_error("writer failed");
                           }),
               std::logic_error);
  EXPECT_EQ(Read(path), "old");
  EXPECT_EQ(List(), std::vector<std::string>{"out.yaml"});
}

TEST_F(AtomicWriteTest, WriterThatWritesNothingIsAnError) {
  const std::string path = File("nothing.txt");
  try {
    AtomicWrite(path, [](const std::string&) {});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ": the writer did not create temporary file", 0), 0u) << message;
    EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
  }
  EXPECT_TRUE(List().empty());
}

TEST_F(AtomicWriteTest, MissingFolderNamesPathAndErrno) {
  const std::string path = File("no/such/folder/out.txt");
  try {
    AtomicWriteText(path, "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot create temporary file `" +
                                         AtomicTempPath(path) + "`: No such file or directory");
  }
  EXPECT_TRUE(List().empty());
}

TEST_F(AtomicWriteTest, FailedRenameRemovesTemp) {
  const std::string path = File("a_folder");
  fs::create_directories(fs::path(path) / "child");
  try {
    AtomicWriteText(path, "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path + ": cannot rename temporary file"), std::string::npos);
    EXPECT_NE(message.find("Is a directory"), std::string::npos) << message;
  }
  EXPECT_EQ(List(), std::vector<std::string>{"a_folder"});
}

}  // namespace
}  // namespace adaptune
