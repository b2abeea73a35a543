// Helpers shared by the tests/cli tests: run `adaptune` in-process, locate the examples, write
// temporary configs.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli/app.h"
#include "tests/temp_cleanup.h"

namespace adaptune::cli::testing {

struct CliResult {
  int code = -1;
  std::string out;
  std::string err;
};

// Runs `adaptune ARGS...` in-process.
inline CliResult RunCli(const std::vector<std::string>& args) {
  std::vector<const char*> argv{"adaptune"};
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  CliResult r;
  r.code = Run(static_cast<int>(argv.size()), argv.data(), out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

// Absolute path of data/examples/NAME.
inline std::string Example(const std::string& name) {
  return std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/" + name;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A fresh, empty directory for the current test (unique per test and process, so that ctest -j
// does not mix files), removed with its contents when the test ends.
inline std::filesystem::path TestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("adaptune_cli_" + std::string(info->test_suite_name()) + "_" +
                               info->name() + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  adaptune::test_cleanup::RemoveWhenTestEnds(dir);
  return dir;
}

inline void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// "LINE:COL" (1-based) of the first occurrence of `needle` in `text`, moved `skip` characters
// on; "" when absent.
inline std::string LineCol(const std::string& text, const std::string& needle,
                           std::size_t skip = 0) {
  auto pos = text.find(needle);
  if (pos == std::string::npos) return "";
  pos += skip;
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n');
  const auto bol = text.rfind('\n', pos);
  const auto col = pos - (bol == std::string::npos ? 0 : bol + 1) + 1;
  return std::to_string(line) + ":" + std::to_string(col);
}

// Runs `simulate CONFIG... EXTRA... --json` and parses stdout (null JSON when it is not JSON).
inline nlohmann::json SimulateJson(const std::vector<std::string>& args,
                                   CliResult* result = nullptr) {
  std::vector<std::string> a{"simulate"};
  a.insert(a.end(), args.begin(), args.end());
  a.push_back("--json");
  CliResult r = RunCli(a);
  if (result) *result = r;
  return nlohmann::json::parse(r.out, nullptr, /*allow_exceptions=*/false);
}

// EXPECT_TRUE(Has(text, "needle")): prints the text when it lacks the needle.
inline ::testing::AssertionResult Has(const std::string& text, const std::string& needle) {
  if (text.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << needle << "\" not found in:\n" << text;
}

// EXPECT_TRUE(HasRegex(text, "re")): std::regex (ECMAScript) search.
inline ::testing::AssertionResult HasRegex(const std::string& text, const std::string& re) {
  if (std::regex_search(text, std::regex(re))) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "/" << re << "/ not found in:\n" << text;
}

inline double MaxError(const nlohmann::json& j, const std::string& output) {
  return j.at("metrics").at(output).at("max_abs_error").get<double>();
}

}  // namespace adaptune::cli::testing
