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

void WriteAllOrNothing(const std::vector<OutputFile>& files) {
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

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string Nearest(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& k : known) {
    const std::size_t d = EditDistance(word, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  // A typo: at most a third of the longer name, and at least one character, differs.
  const std::size_t limit = std::max<std::size_t>(2, std::max(word.size(), best.size()) / 3);
  return best_d > 0 && best_d <= limit ? best : std::string();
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
