// Temporary files and folders of a test, removed when the test ends (passed or failed), so that a
// test run leaves nothing behind in /tmp.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <system_error>
#include <vector>

namespace adaptune::test_cleanup {

// A gtest listener that removes the registered paths at the end of each test. gtest owns the
// instance once it is appended; it lives until the end of the program.
class TempCleanupListener : public ::testing::EmptyTestEventListener {
 public:
  void Add(const std::filesystem::path& path) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (std::find(paths_.begin(), paths_.end(), path) == paths_.end()) paths_.push_back(path);
  }
  void OnTestEnd(const ::testing::TestInfo&) override { RemoveAll(); }
  void OnTestProgramEnd(const ::testing::UnitTest&) override { RemoveAll(); }

 private:
  void RemoveAll() {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& p : paths_) {
      std::error_code ec;
      std::filesystem::remove_all(p, ec);
    }
    paths_.clear();
  }
  std::mutex mutex_;
  std::vector<std::filesystem::path> paths_;
};

// Removes `path` (a file or a whole folder) when the current test ends. Returns `path`.
inline const std::filesystem::path& RemoveWhenTestEnds(const std::filesystem::path& path) {
  static TempCleanupListener* const listener = [] {
    auto* l = new TempCleanupListener;
    ::testing::UnitTest::GetInstance()->listeners().Append(l);  // gtest takes ownership
    return l;
  }();
  listener->Add(path);
  return path;
}

}  // namespace adaptune::test_cleanup
