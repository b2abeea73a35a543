#include "cli/checks.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "data/atomic_write.h"
#include "data/interrupt.h"

namespace adaptune::cli {
namespace {

namespace fs = std::filesystem;

std::string NumText(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// "a finite number >= 0", "a finite number within (0, 1]", ...
std::string Rule(double lo, double hi, bool lo_open, bool hi_open) {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  std::string r = "a finite number";
  if (has_lo && has_hi)
    return r + " within " + (lo_open ? "(" : "[") + NumText(lo) + ", " + NumText(hi) +
           (hi_open ? ")" : "]");
  if (has_lo) return r + (lo_open ? " > " : " >= ") + NumText(lo);
  if (has_hi) return r + (hi_open ? " < " : " <= ") + NumText(hi);
  return r;
}

}  // namespace

CLI::Validator FiniteNumber(double lo, double hi, bool lo_open, bool hi_open) {
  const std::string rule = Rule(lo, hi, lo_open, hi_open);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(begin, &end);
        if (text.empty() || end == begin || *end != '\0')
          return "value '" + text + "' is not a number; expected " + rule;
        if (!std::isfinite(v) || errno == ERANGE)
          return "value '" + text + "' is not a finite number; expected " + rule;
        const bool below = lo_open ? !(v > lo) : !(v >= lo);
        const bool above = hi_open ? !(v < hi) : !(v <= hi);
        if (below || above) return "value '" + text + "' is out of range; expected " + rule;
        return std::string();
      },
      rule, "FINITE");
}

void CheckOutputPath(const std::string& flag, const std::string& path) {
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument(flag + " " + path + ": cannot write the file there: " + why);
  };
  if (path.empty()) fail("empty file name");
  const fs::path p(path);
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    fail(ec.message());  // e.g. "Too many levels of symbolic links"
  if (fs::is_directory(st)) fail("it is a folder");
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const fs::file_status ps = fs::status(parent, ec);
  if (ec) fail("the folder " + parent.string() + ": " + ec.message());
  if (!fs::is_directory(ps)) fail(parent.string() + " is not a folder");
}

void AddMaxStepsOption(CLI::App& app, double& max_steps) {
  app.add_option("--max-steps", max_steps,
                 "refuse a run estimated to take more integrator steps than this, in total "
                 "(docs/cli.md, Limits)")
      ->default_val(kDefaultMaxSteps)
      ->check(FiniteNumber(1));
}

void AddWorkLimitOptions(CLI::App& app, WorkLimits& limits) {
  AddMaxStepsOption(app, limits.max_steps);
  app.add_option("--max-log-rows", limits.max_log_rows,
                 "refuse a simulation whose log would hold more rows in memory than this")
      ->default_val(kDefaultMaxLogRows)
      ->check(FiniteNumber(1));
}

void WriteAllOrNothing(const std::vector<OutputFile>& files) {
  const InterruptScope hold_signals(/*reraise=*/true);
  std::vector<std::string> staged;
  const auto discard = [&] {
    std::error_code ec;
    for (const auto& s : staged) fs::remove(s, ec);
  };
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string stage = files[i].path + ".staged";
    try {
      AtomicWriteText(stage, files[i].contents);
    } catch (const std::exception& e) {
      discard();
      throw std::invalid_argument("cannot write " + files[i].path + ": " + e.what() +
                                  (files.size() > 1 ? "; no output written" : ""));
    }
    staged.push_back(stage);
  }
  // The contents are all on disk; renaming within a folder does not fail for lack of space.
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    fs::rename(staged[i], files[i].path, ec);
    if (ec) {
      const std::string what = "cannot write " + files[i].path + ": " + ec.message();
      // The files renamed so far are this call's outputs: remove them too.
      for (std::size_t k = 0; k < i; ++k) fs::remove(files[k].path, ec);
      staged.erase(staged.begin(), staged.begin() + static_cast<long>(i));
      discard();
      throw std::invalid_argument(what + "; no output written");
    }
  }
}

std::string DidYouMean(const CLI::App& app, int argc, const char* const* argv) {
  std::vector<std::string> subcommands;
  const std::vector<const CLI::App*> apps = app.get_subcommands({});
  for (const CLI::App* sub : apps) subcommands.push_back(sub->get_name());
  int i = 1;
  while (i < argc && argv[i][0] == '-') ++i;
  if (i >= argc) return "";
  const std::string word = argv[i];
  if (std::find(subcommands.begin(), subcommands.end(), word) == subcommands.end()) {
    const std::string near = Nearest(word, subcommands);
    return near.empty() ? ""
                        : "error: unknown subcommand '" + word + "'; did you mean " + near + "?\n";
  }
  const CLI::App* sub = nullptr;
  for (const CLI::App* a : apps)
    if (a->get_name() == word) sub = a;
  if (!sub) return "";
  std::vector<std::string> names = {"--help"};
  for (const CLI::Option* opt : sub->get_options({})) {
    for (const auto& l : opt->get_lnames()) names.push_back("--" + l);
    for (const auto& s : opt->get_snames()) names.push_back("-" + s);
  }
  std::string hints;
  for (int k = i + 1; k < argc; ++k) {
    std::string arg = argv[k];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-') continue;
    // A negative number is a value, not an option.
    if (std::isdigit(static_cast<unsigned char>(arg[1])) || arg[1] == '.') continue;
    arg = arg.substr(0, arg.find('='));
    if (arg.rfind("--", 0) != 0 && arg.size() > 2) continue;  // -abc: grouped short flags
    if (std::find(names.begin(), names.end(), arg) != names.end() || arg == "-h") continue;
    const std::string near = Nearest(arg, names);
    if (!near.empty())
      hints += "error: unknown option " + arg + " of " + word + "; did you mean " + near + "?\n";
  }
  return hints;
}

}  // namespace adaptune::cli
