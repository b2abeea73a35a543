#include "data/csv.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "data/atomic_write.h"

namespace adaptune {
namespace {

constexpr std::string_view kHeaderExample = "`t [s],y [m]`";
constexpr std::string_view kScalarSyntax = "`# scalar NAME = VALUE`";

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

// `s` without leading and trailing spaces/tabs.
std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlank(s.back())) s.remove_suffix(1);
  return s;
}

// `s` in backquotes for a message, shortened to about 60 characters.
std::string Quote(std::string_view s) {
  constexpr std::size_t kMax = 60;
  if (s.size() <= kMax) return "`" + std::string(s) + "`";
  return "`" + std::string(s.substr(0, kMax - 3)) + "...`";
}

// "<source>: line <n>".
std::string AtLine(const std::string& source, std::size_t line) {
  return source + ": line " + std::to_string(line);
}

enum class NumberStatus { kOk, kEmpty, kBad, kOutOfRange };

// Parses the whole of `field` (already trimmed) as a double: std::from_chars syntax plus an
// optional leading `+`.
NumberStatus ParseNumber(std::string_view field, double* out) {
  if (field.empty()) return NumberStatus::kEmpty;
  const char* first = field.data();
  const char* const last = first + field.size();
  if (*first == '+') {
    ++first;
    if (first == last || *first == '+' || *first == '-') return NumberStatus::kBad;
  }
  const std::from_chars_result res = std::from_chars(first, last, *out);
  if (res.ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (res.ec != std::errc() || res.ptr != last) return NumberStatus::kBad;
  return NumberStatus::kOk;
}

// Appends `value` formatted like printf("%.17g").
void AppendNumber(std::string* out, double value) {
  std::array<char, 40> buf;
  const std::to_chars_result res =
      std::to_chars(buf.data(), buf.data() + buf.size(), value, std::chars_format::general, 17);
  out->append(buf.data(), res.ptr);
}

// Reads the whole file at `path`; throws std::runtime_error naming it and the errno text.
std::string ReadWholeFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw std::runtime_error(path + ": cannot open for reading: " + std::strerror(errno));
  }
  struct stat st;
  const bool stat_ok = ::fstat(fd, &st) == 0;
  if (stat_ok && S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw std::runtime_error(path + ": cannot read: " + std::strerror(EISDIR));
  }
  std::string data;
  if (stat_ok && st.st_size > 0) data.reserve(static_cast<std::size_t>(st.st_size));
  std::array<char, 1 << 16> buf;
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw std::runtime_error(path + ": cannot read: " + std::strerror(err));
    }
    data.append(buf.data(), static_cast<std::size_t>(n));
  }
  ::close(fd);
  return data;
}

// Parser state for one CSV text.
class CsvParser {
 public:
  CsvParser(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  LoggedRun Parse() {
    constexpr std::string_view kBom = "\xEF\xBB\xBF";
    if (text_.substr(0, kBom.size()) == kBom) text_.remove_prefix(kBom.size());
    if (text_.find_first_not_of(" \t\r\n") == std::string_view::npos) {
      throw std::invalid_argument(source_ + ": empty file; expected a header line such as " +
                                  std::string(kHeaderExample));
    }
    // Rough row count, for reserving.
    const std::size_t line_estimate =
        static_cast<std::size_t>(std::count(text_.begin(), text_.end(), '\n')) + 1;

    std::size_t pos = 0;
    std::size_t line_no = 0;
    bool have_header = false;
    while (pos < text_.size()) {
      std::size_t end = text_.find('\n', pos);
      if (end == std::string_view::npos) end = text_.size();
      std::string_view line = text_.substr(pos, end - pos);
      pos = end + 1;
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      const std::string_view trimmed = Trim(line);
      if (trimmed.empty()) continue;
      if (trimmed.front() == '#') {
        ParseComment(trimmed, line_no);
      } else if (!have_header) {
        ParseHeader(trimmed, line_no);
        have_header = true;
        for (std::vector<double>& c : columns_) c.reserve(line_estimate);
        lines_.reserve(line_estimate);
      } else {
        ParseRow(line, line_no);
      }
    }
    if (!have_header) {
      throw std::invalid_argument(source_ +
                                  ": missing header (the file holds only comments); expected a "
                                  "header line such as " +
                                  std::string(kHeaderExample));
    }

    LoggedRun run;
    run.source = source_;
    run.scalars = std::move(scalars_);
    run.channels.reserve(names_.size());
    for (std::size_t c = 0; c < names_.size(); ++c) {
      run.channels.push_back(
          Channel{std::move(names_[c]), std::move(units_[c]), std::move(columns_[c])});
    }
    run.source_lines = std::move(lines_);
    return run;
  }

 private:
  // Handles a comment line (`trimmed` starts with '#'): `# scalar NAME = VALUE` or ignored.
  void ParseComment(std::string_view trimmed, std::size_t line_no) {
    const std::string_view rest = Trim(trimmed.substr(1));
    constexpr std::string_view kKeyword = "scalar";
    if (rest.substr(0, kKeyword.size()) != kKeyword ||
        (rest.size() > kKeyword.size() && !IsBlank(rest[kKeyword.size()]))) {
      return;  // An ordinary comment.
    }
    const std::string_view body = Trim(rest.substr(kKeyword.size()));
    const std::size_t eq = body.find('=');
    const std::string_view name = eq == std::string_view::npos ? "" : Trim(body.substr(0, eq));
    if (name.empty() || name.find_first_of(" \t") != std::string_view::npos) {
      throw std::invalid_argument(AtLine(source_, line_no) + ": malformed scalar comment " +
                                  Quote(trimmed) + "; expected " + std::string(kScalarSyntax));
    }
    const std::string_view text = Trim(body.substr(eq + 1));
    double value = 0.0;
    const NumberStatus status = ParseNumber(text, &value);
    if (status != NumberStatus::kOk) {
      throw std::invalid_argument(
          AtLine(source_, line_no) + ": scalar `" + std::string(name) + "`: " +
          (status == NumberStatus::kEmpty        ? std::string("missing value")
           : status == NumberStatus::kOutOfRange ? Quote(text) + " is out of the range of a double"
                                                 : "cannot parse " + Quote(text) + " as a number") +
          "; expected " + std::string(kScalarSyntax) + " with a decimal VALUE");
    }
    if (!scalars_.emplace(std::string(name), value).second) {
      throw std::invalid_argument(AtLine(source_, line_no) + ": scalar `" + std::string(name) +
                                  "` is defined twice; expected one " + std::string(kScalarSyntax) +
                                  " comment per scalar");
    }
  }

  // Parses the header line: `name [unit],name,...`.
  void ParseHeader(std::string_view line, std::size_t line_no) {
    std::size_t start = 0;
    std::size_t column = 0;
    bool all_numeric = true;
    for (;;) {
      ++column;
      const std::size_t comma = line.find(',', start);
      const std::string_view field =
          Trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start));
      const std::string where = AtLine(source_, line_no) + ", column " + std::to_string(column);
      std::string_view name = field;
      std::string_view unit;
      const std::size_t open = field.find('[');
      if (open != std::string_view::npos) {
        name = Trim(field.substr(0, open));
        if (field.back() != ']' || field.find('[', open + 1) != std::string_view::npos) {
          throw std::invalid_argument(where + ": malformed header field " + Quote(field) +
                                      "; expected NAME or NAME [UNIT]");
        }
        unit = Trim(field.substr(open + 1, field.size() - open - 2));
      }
      if (name.find(']') != std::string_view::npos || unit.find(']') != std::string_view::npos) {
        throw std::invalid_argument(where + ": malformed header field " + Quote(field) +
                                    "; expected NAME or NAME [UNIT]");
      }
      if (name.empty()) {
        throw std::invalid_argument(where + ": empty channel name in header " + Quote(line) +
                                    "; expected NAME or NAME [UNIT]");
      }
      if (std::find(names_.begin(), names_.end(), name) != names_.end()) {
        throw std::invalid_argument(where + ": duplicate channel name `" + std::string(name) +
                                    "` in header; expected distinct names");
      }
      double ignored = 0.0;
      if (!unit.empty() || ParseNumber(name, &ignored) != NumberStatus::kOk) all_numeric = false;
      names_.emplace_back(name);
      units_.emplace_back(unit);
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (all_numeric) {
      throw std::invalid_argument(AtLine(source_, line_no) + ": missing header: " + Quote(line) +
                                  " looks like data; expected a header line of channel names "
                                  "such as " +
                                  std::string(kHeaderExample) + " first");
    }
    columns_.resize(names_.size());
  }

  // Parses one data line with one number per channel.
  void ParseRow(std::string_view line, std::size_t line_no) {
    const std::size_t num_fields =
        static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
    if (num_fields != names_.size()) {
      std::string list;
      for (const std::string& n : names_) list += (list.empty() ? "" : ", ") + n;
      throw std::invalid_argument(AtLine(source_, line_no) + ": " + std::to_string(num_fields) +
                                  (num_fields == 1 ? " field" : " fields") + " in " + Quote(line) +
                                  ", expected " + std::to_string(names_.size()) +
                                  " (one per channel: " + list + ")");
    }
    const char* p = line.data();
    const char* const end = p + line.size();
    for (std::size_t c = 0; c < names_.size(); ++c) {
      const char* comma = static_cast<const char*>(std::memchr(p, ',', end - p));
      const char* field_end = comma != nullptr ? comma : end;
      const std::string_view field = Trim(std::string_view(p, field_end - p));
      double value = 0.0;
      const NumberStatus status = ParseNumber(field, &value);
      if (status != NumberStatus::kOk) ThrowBadNumber(status, field, line_no, c);
      columns_[c].push_back(value);
      p = comma != nullptr ? comma + 1 : end;
    }
    lines_.push_back(line_no);
  }

  [[noreturn]] void ThrowBadNumber(NumberStatus status, std::string_view field, std::size_t line_no,
                                   std::size_t column) const {
    const std::string where = AtLine(source_, line_no) + ", column " + std::to_string(column + 1) +
                              " (channel `" + names_[column] + "`)";
    switch (status) {
      case NumberStatus::kEmpty:
        throw std::invalid_argument(where + ": empty field; expected a number");
      case NumberStatus::kOutOfRange:
        throw std::invalid_argument(where + ": " + Quote(field) +
                                    " is out of the range of a double; expected a number "
                                    "between about 1e-308 and 1e308 in magnitude, or 0");
      default:
        throw std::invalid_argument(where + ": cannot parse " + Quote(field) +
                                    " as a number; expected a decimal number such as 0.001 or "
                                    "-1.5e-3");
    }
  }

  std::string_view text_;
  const std::string& source_;
  std::vector<std::string> names_;
  std::vector<std::string> units_;
  std::vector<std::vector<double>> columns_;
  std::vector<std::size_t> lines_;
  std::map<std::string, double> scalars_;
};

// Throws unless `text` can be written as a CSV channel name (`is_name`) or unit.
void CheckCsvField(const LoggedRun& run, const std::string& channel, std::string_view text,
                   bool is_name) {
  const std::string what = is_name
                               ? "channel name `" + std::string(text) + "`"
                               : "unit `" + std::string(text) + "` of channel `" + channel + "`";
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument(run.DisplayName() + ": cannot write " + what + " to CSV: " + why);
  };
  if (is_name && text.empty()) fail("empty name");
  if (text.find_first_of(",[]\r\n") != std::string_view::npos) {
    fail("contains one of `,` `[` `]` or a line break");
  }
  if (!text.empty() && (IsBlank(text.front()) || IsBlank(text.back()))) {
    fail("leading or trailing blanks");
  }
  if (is_name && text.front() == '#') fail("starts with `#`");
}

}  // namespace

LoggedRun ParseCsv(std::string_view text, const std::string& source) {
  return CsvParser(text, source).Parse();
}

LoggedRun ReadCsv(const std::string& path) { return ParseCsv(ReadWholeFile(path), path); }

std::string FormatCsv(const LoggedRun& run) {
  if (run.channels.empty()) {
    throw std::invalid_argument(run.DisplayName() +
                                ": cannot write a run without channels to CSV; expected at least "
                                "one channel");
  }
  const std::size_t n = run.NumSamples();
  bool all_numeric = true;
  for (const Channel& c : run.channels) {
    CheckCsvField(run, c.name, c.name, /*is_name=*/true);
    CheckCsvField(run, c.name, c.unit, /*is_name=*/false);
    if (c.values.size() != n) {
      throw std::invalid_argument(run.DisplayName() + ": cannot write channel `" + c.name +
                                  "` with " + std::to_string(c.values.size()) +
                                  " samples to CSV; expected " + std::to_string(n) +
                                  " like channel `" + run.channels.front().name + "`");
    }
    double ignored = 0.0;
    if (!c.unit.empty() || ParseNumber(c.name, &ignored) != NumberStatus::kOk) {
      all_numeric = false;
    }
  }
  if (all_numeric) {
    throw std::invalid_argument(run.DisplayName() +
                                ": cannot write to CSV: every channel name is a number, so the "
                                "header would read back as data");
  }
  for (std::size_t i = 0; i < run.channels.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (run.channels[i].name == run.channels[j].name) {
        throw std::invalid_argument(run.DisplayName() +
                                    ": cannot write to CSV: duplicate channel `" +
                                    run.channels[i].name + "`");
      }
    }
  }

  std::string out;
  out.reserve(64 + 64 * run.scalars.size() + (n + 1) * run.channels.size() * 25);
  out += "# adaptune logged run\n";
  for (const auto& [name, value] : run.scalars) {
    if (name.empty() || name.find_first_of(" \t=\r\n") != std::string::npos) {
      throw std::invalid_argument(run.DisplayName() + ": cannot write scalar `" + name +
                                  "` to CSV: a scalar name must be non-empty without blanks, `=` "
                                  "or line breaks");
    }
    out += "# scalar ";
    out += name;
    out += " = ";
    AppendNumber(&out, value);
    out += '\n';
  }
  for (std::size_t c = 0; c < run.channels.size(); ++c) {
    if (c > 0) out += ',';
    out += run.channels[c].name;
    if (!run.channels[c].unit.empty()) {
      out += " [";
      out += run.channels[c].unit;
      out += ']';
    }
  }
  out += '\n';
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < run.channels.size(); ++c) {
      if (c > 0) out += ',';
      AppendNumber(&out, run.channels[c].values[i]);
    }
    out += '\n';
  }
  return out;
}

void WriteCsv(const LoggedRun& run, const std::string& path) {
  AtomicWriteText(path, FormatCsv(run));
}

}  // namespace adaptune
