// Helpers shared by the data/ tests: a per-test temporary folder, message checks and a
// bit-for-bit comparison of two logged runs.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "data/logged_run.h"

namespace adaptune::data_testing {

// A fresh folder under ::testing::TempDir() for the current test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("adaptune_data_") + info->test_suite_name() + "_" +
                       info->name() + "_" + std::to_string(::getpid());
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    path_ = std::filesystem::path(::testing::TempDir()) / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  // Names of the entries of the folder.
  std::vector<std::string> List() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path_)) {
      names.push_back(e.path().filename());
    }
    return names;
  }

 private:
  std::filesystem::path path_;
};

// The whole file at `path` (binary).
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline ::testing::AssertionResult Contains(const std::string& haystack, const std::string& needle) {
  if (haystack.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "`" << haystack << "` does not contain `" << needle << "`";
}

// Runs `f`, expecting it to throw E; returns what().
template <typename E, typename F>
std::string MessageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "unexpected exception type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no exception thrown";
  return "";
}

inline bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

// Expects `a` and `b` to hold the same channels (names, units, values bit for bit) and scalars.
inline void ExpectSameRun(const LoggedRun& a, const LoggedRun& b) {
  ASSERT_EQ(a.ChannelNames(), b.ChannelNames());
  for (std::size_t c = 0; c < a.channels.size(); ++c) {
    const Channel& x = a.channels[c];
    const Channel& y = b.channels[c];
    EXPECT_EQ(x.unit, y.unit) << x.name;
    ASSERT_EQ(x.values.size(), y.values.size()) << x.name;
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < x.values.size(); ++i) {
      if (!SameBits(x.values[i], y.values[i]) && mismatches++ < 5) {
        ADD_FAILURE() << "channel " << x.name << " sample " << i + 1 << ": " << x.values[i]
                      << " vs " << y.values[i];
      }
    }
    EXPECT_EQ(mismatches, 0u) << x.name;
  }
  ASSERT_EQ(a.scalars.size(), b.scalars.size());
  for (const auto& [name, value] : a.scalars) {
    const auto it = b.scalars.find(name);
    ASSERT_NE(it, b.scalars.end()) << name;
    EXPECT_TRUE(SameBits(value, it->second)) << name << ": " << value << " vs " << it->second;
  }
}

}  // namespace adaptune::data_testing
