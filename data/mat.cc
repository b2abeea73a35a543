#include "data/mat.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "data/atomic_write.h"
#include "data/mat_internal.h"

namespace adaptune {
namespace mat_internal {
namespace {

std::string_view TrimBlanks(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Parses `name=unit;name=unit;...` into (name, unit) pairs in order.
std::vector<std::pair<std::string, std::string>> ParseUnits(const std::string& path,
                                                            std::string_view text) {
  std::vector<std::pair<std::string, std::string>> units;
  std::set<std::string, std::less<>> seen;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(';', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view entry = TrimBlanks(text.substr(start, end - start));
    start = end + 1;
    if (entry.empty()) continue;
    const std::size_t eq = entry.find('=');
    const std::string_view name = TrimBlanks(entry.substr(0, eq));
    if (eq == std::string_view::npos || name.empty()) {
      throw std::invalid_argument(path + ": variable `" + kMatUnitsVariable + "`: entry `" +
                                  std::string(entry) +
                                  "` is not NAME=UNIT; expected `name=unit;name=unit;...`");
    }
    if (!seen.emplace(name).second) {
      throw std::invalid_argument(path + ": variable `" + kMatUnitsVariable + "`: channel `" +
                                  std::string(name) +
                                  "` is listed twice; expected one NAME=UNIT entry per channel");
    }
    units.emplace_back(std::string(name), std::string(TrimBlanks(entry.substr(eq + 1))));
  }
  return units;
}

// UTF-8 `s` to UTF-16; false if `s` is not valid UTF-8.
bool Utf8ToUtf16(std::string_view s, std::u16string* out) {
  out->clear();
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char b = static_cast<unsigned char>(s[i]);
    char32_t cp = 0;
    std::size_t len = 0;
    if (b < 0x80) {
      cp = b;
      len = 1;
    } else if ((b & 0xE0) == 0xC0) {
      cp = b & 0x1F;
      len = 2;
    } else if ((b & 0xF0) == 0xE0) {
      cp = b & 0x0F;
      len = 3;
    } else if ((b & 0xF8) == 0xF0) {
      cp = b & 0x07;
      len = 4;
    } else {
      return false;
    }
    if (i + len > s.size()) return false;
    for (std::size_t k = 1; k < len; ++k) {
      const unsigned char c = static_cast<unsigned char>(s[i + k]);
      if ((c & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (c & 0x3F);
    }
    static constexpr char32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp < 0xE000)) return false;
    if (cp >= 0x10000) {
      out->push_back(static_cast<char16_t>(0xD800 + ((cp - 0x10000) >> 10)));
      out->push_back(static_cast<char16_t>(0xDC00 + ((cp - 0x10000) & 0x3FF)));
    } else {
      out->push_back(static_cast<char16_t>(cp));
    }
    i += len;
  }
  return true;
}

// True if `name` is a valid MATLAB variable name.
bool IsMatlabName(std::string_view name) {
  constexpr std::size_t kMaxLength = 63;  // MATLAB's namelengthmax.
  if (name.empty() || name.size() > kMaxLength) return false;
  auto is_alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (!is_alpha(name.front())) return false;
  for (char c : name) {
    if (!is_alpha(c) && !(c >= '0' && c <= '9') && c != '_') return false;
  }
  return true;
}

}  // namespace

// Appends code point `cp` to `out` as UTF-8.
void AppendUtf8(char32_t cp, std::string* out) {
  if (cp < 0x80) {
    *out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    *out += static_cast<char>(0xC0 | (cp >> 6));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    *out += static_cast<char>(0xE0 | (cp >> 12));
    *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    *out += static_cast<char>(0xF0 | (cp >> 18));
    *out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// UTF-16 `units` (possibly with unpaired surrogates, which become U+FFFD) to UTF-8.
std::string Utf16ToUtf8(const std::uint16_t* s, std::size_t n) {
  std::string out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const char32_t u = s[i];
    if (u >= 0xD800 && u < 0xDC00 && i + 1 < n && s[i + 1] >= 0xDC00 && s[i + 1] < 0xE000) {
      AppendUtf8(0x10000 + ((u - 0xD800) << 10) + (s[i + 1] - 0xDC00), &out);
      ++i;
    } else if (u >= 0xD800 && u < 0xE000) {
      AppendUtf8(0xFFFD, &out);
    } else {
      AppendUtf8(u, &out);
    }
  }
  return out;
}

Role Classify(std::string_view name, Kind kind, bool complex,
              const std::vector<std::size_t>& dims) {
  if (dims.size() != 2) return Role::kSkip;
  const std::size_t rows = dims[0];
  const std::size_t cols = dims[1];
  const std::size_t count = rows * cols;
  if (kind == Kind::kChar) {
    return name == kMatUnitsVariable && rows == 1 && count > 0 ? Role::kUnits : Role::kSkip;
  }
  if (kind != Kind::kNumeric || complex) return Role::kSkip;
  if (count == 1) return Role::kScalar;
  if ((rows == 1 || cols == 1) && count > 1) return Role::kChannel;
  return Role::kSkip;
}

bool IsWanted(const std::vector<std::string>& wanted, std::string_view name) {
  if (wanted.empty()) return true;
  for (const std::string& w : wanted) {
    if (w == name) return true;
  }
  return false;
}

LoggedRun Assemble(const std::string& path, std::vector<Item> items) {
  LoggedRun run;
  run.source = path;
  std::set<std::string, std::less<>> names;
  const Item* units = nullptr;
  for (Item& item : items) {
    if (item.role == Role::kSkip) continue;
    if (!names.insert(item.name).second) {
      throw std::invalid_argument(path + ": variable `" + item.name +
                                  "` appears twice; expected unique variable names");
    }
    switch (item.role) {
      case Role::kUnits:
        units = &item;
        break;
      case Role::kScalar:
        run.scalars[item.name] = item.values.front();
        break;
      case Role::kChannel:
        if (!run.channels.empty() && item.values.size() != run.NumSamples()) {
          throw std::invalid_argument(
              path + ": vector `" + item.name + "` has " + std::to_string(item.values.size()) +
              " elements; expected " + std::to_string(run.NumSamples()) + " like vector `" +
              run.channels.front().name + "` (all channel vectors must be equally long)");
        }
        run.channels.push_back(Channel{item.name, "", std::move(item.values)});
        break;
      case Role::kSkip:
        break;
    }
  }
  if (units != nullptr) {
    // Units, and the channel order they list.
    std::vector<Channel> ordered;
    ordered.reserve(run.channels.size());
    std::vector<bool> taken(run.channels.size(), false);
    for (auto& [name, unit] : ParseUnits(path, units->text)) {
      for (std::size_t i = 0; i < run.channels.size(); ++i) {
        if (!taken[i] && run.channels[i].name == name) {
          run.channels[i].unit = std::move(unit);
          ordered.push_back(std::move(run.channels[i]));
          taken[i] = true;
          break;
        }
      }
    }
    for (std::size_t i = 0; i < run.channels.size(); ++i) {
      if (!taken[i]) ordered.push_back(std::move(run.channels[i]));
    }
    run.channels = std::move(ordered);
  }
  return run;
}

std::u16string CheckWritable(const LoggedRun& run) {
  const std::string file = run.DisplayName();
  std::set<std::string, std::less<>> names;
  auto check_name = [&](const std::string& name, const char* kind) {
    if (!IsMatlabName(name)) {
      throw std::invalid_argument(file + ": cannot write " + kind + " `" + name +
                                  "` to a .mat file: not a valid MATLAB variable name (expected a "
                                  "letter, then letters, digits or `_`, at most 63 characters)");
    }
    if (name == kMatUnitsVariable) {
      throw std::invalid_argument(file + ": cannot write " + kind + " `" + name +
                                  "` to a .mat file: the name is reserved for the units variable");
    }
    if (!names.insert(name).second) {
      throw std::invalid_argument(file + ": cannot write " + kind + " `" + name +
                                  "` to a .mat file: the name is already used by another channel "
                                  "or scalar");
    }
  };
  const std::size_t n = run.NumSamples();
  if (!run.channels.empty() && n < 2) {
    throw std::invalid_argument(file + ": cannot write a run with " + std::to_string(n) +
                                " sample(s) to a .mat file: expected at least 2 (a 1x1 variable "
                                "reads back as a scalar)");
  }
  std::string units;
  for (const Channel& c : run.channels) {
    check_name(c.name, "channel");
    if (c.values.size() != n) {
      throw std::invalid_argument(file + ": cannot write channel `" + c.name + "` with " +
                                  std::to_string(c.values.size()) +
                                  " samples to a .mat file; expected " + std::to_string(n) +
                                  " like channel `" + run.channels.front().name + "`");
    }
    if (c.unit.find_first_of(std::string_view("=;\0", 3)) != std::string::npos ||
        c.unit != TrimBlanks(c.unit)) {
      throw std::invalid_argument(file + ": cannot write unit `" + c.unit + "` of channel `" +
                                  c.name +
                                  "` to a .mat file: a unit must not contain `=`, `;` or NUL or "
                                  "have leading/trailing blanks");
    }
    units += c.name + "=" + c.unit + ";";
  }
  for (const auto& [name, value] : run.scalars) check_name(name, "scalar");
  std::u16string units16;
  if (!Utf8ToUtf16(units, &units16)) {
    throw std::invalid_argument(file +
                                ": cannot write the channel units to a .mat file: not valid "
                                "UTF-8");
  }
  return units16;
}

}  // namespace mat_internal

namespace {

// An open file descriptor, closed on scope exit.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// Reads up to `n` bytes at the current offset of `fd` into `out`; returns the count read.
std::size_t ReadFully(const std::string& path, int fd, unsigned char* out, std::size_t n) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t got = ::read(fd, out + done, n - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw std::runtime_error(path + ": cannot read: " + std::strerror(errno));
    if (got == 0) break;
    done += static_cast<std::size_t>(got);
  }
  return done;
}

// The MAT file version from the first 128 bytes: 0x0100 for MAT 5, 0x0200 for MAT 7.3, 0 when
// the header is not a Level 5 header (MAT 4 files have none).
int HeaderVersion(const unsigned char* header, std::size_t n) {
  if (n < 128) return 0;
  if (header[126] == 'I' && header[127] == 'M') return header[124] | header[125] << 8;
  if (header[126] == 'M' && header[127] == 'I') return header[124] << 8 | header[125];
  return 0;
}

}  // namespace

LoggedRun ReadMat(const std::string& path, const MatReadOptions& options) {
  const Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) {
    throw std::runtime_error(path + ": cannot open for reading: " + std::strerror(errno));
  }
  struct stat st;
  if (::fstat(fd.get(), &st) != 0) {
    throw std::runtime_error(path + ": cannot read: " + std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) {
    throw std::runtime_error(path + ": cannot read: " + std::strerror(EISDIR));
  }
  if (st.st_size == 0) {
    throw std::invalid_argument(path + ": empty file; expected a MATLAB .mat file");
  }
  std::vector<unsigned char> bytes(128);
  bytes.resize(ReadFully(path, fd.get(), bytes.data(), bytes.size()));
  const bool own = options.backend == MatBackend::kAuto &&
                   HeaderVersion(bytes.data(), bytes.size()) == 0x0100 && S_ISREG(st.st_mode);
  if (!own)
    return mat_internal::Assemble(path, mat_internal::ReadWithMatio(path, options.channels));
  // The whole file, mapped: no copy, and the page cache fills the mapping in large batches.
  const std::size_t size = static_cast<std::size_t>(st.st_size);
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd.get(), 0);
  if (map == MAP_FAILED) {
    throw std::runtime_error(path + ": cannot map for reading: " + std::strerror(errno));
  }
  const std::unique_ptr<void, std::function<void(void*)>> unmap(
      map, [size](void* p) { ::munmap(p, size); });
  return mat_internal::Assemble(
      path,
      mat_internal::ReadMat5(path, static_cast<const unsigned char*>(map), size, options.channels));
}

void WriteMat(const LoggedRun& run, const std::string& path, const MatWriteOptions& options) {
  const std::u16string units = mat_internal::CheckWritable(run);
  AtomicWrite(path, [&](const std::string& tmp) {
    if (options.version == MatVersion::kMat5 && options.backend == MatBackend::kAuto) {
      mat_internal::WriteMat5(run, units, options.compress, path, tmp);
    } else {
      mat_internal::WriteWithMatio(run, units, options.version, options.compress, path, tmp);
    }
  });
}

}  // namespace adaptune
