#include "data/mat.h"

#include <fcntl.h>
#include <matio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "data/atomic_write.h"

namespace adaptune {
namespace {

// Error/critical messages matio logged on this thread since the last ClearMatioMessages().
thread_local std::string matio_messages;

// matio log sink: keeps errors for our exception messages, drops everything else (library code
// must not print).
void MatioLogSink(int log_level, char* message) {
  if ((log_level & (MATIO_LOG_LEVEL_ERROR | MATIO_LOG_LEVEL_CRITICAL)) == 0 || message == nullptr) {
    return;
  }
  constexpr std::size_t kMaxLength = 400;
  if (matio_messages.size() >= kMaxLength) return;
  if (!matio_messages.empty()) matio_messages += "; ";
  std::string_view text(message);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.remove_suffix(1);
  matio_messages += text.substr(0, kMaxLength);
}

// Serializes all matio calls: matio and the serial HDF5 library keep global state.
std::mutex& MatioMutex() {
  static std::mutex mutex;
  return mutex;
}

// Routes matio's (and its HDF5 layer's) log output to MatioLogSink, once per process.
void InstallMatioLogSink() {
  static std::once_flag once;
  std::call_once(once, [] { Mat_LogInitFunc("adaptune", &MatioLogSink); });
}

void ClearMatioMessages() { matio_messages.clear(); }

// " (matio: ...)" with the messages logged since ClearMatioMessages(), or "".
std::string MatioDetail() {
  return matio_messages.empty() ? std::string() : " (matio: " + matio_messages + ")";
}

struct MatCloser {
  void operator()(mat_t* mat) const { Mat_Close(mat); }
};
struct VarFreer {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};
using MatPtr = std::unique_ptr<mat_t, MatCloser>;
using VarPtr = std::unique_ptr<matvar_t, VarFreer>;

// std::runtime_error "<path>: <what>: <errno text><matio detail>".
std::runtime_error IoError(const std::string& path, const std::string& what, int err) {
  return std::runtime_error(path + ": " + what + ": " +
                            (err != 0 ? std::strerror(err) : "unknown error") + MatioDetail());
}

// Throws std::runtime_error unless `path` can be opened for reading as a regular file, and
// std::invalid_argument if it is empty; returns its size in bytes.
std::size_t CheckReadable(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw std::runtime_error(path + ": cannot open for reading: " + std::strerror(errno));
  }
  struct stat st;
  const bool stat_ok = ::fstat(fd, &st) == 0;
  ::close(fd);
  if (stat_ok && S_ISDIR(st.st_mode)) {
    throw std::runtime_error(path + ": cannot read: " + std::strerror(EISDIR));
  }
  if (stat_ok && st.st_size == 0) {
    throw std::invalid_argument(path + ": empty file; expected a MATLAB .mat file");
  }
  return stat_ok ? static_cast<std::size_t>(st.st_size) : 0;
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// Walks the top-level data elements of the MAT 5 file `path` (`size` bytes): a 128-byte header,
// then tagged elements (type, byte count, payload) to the end of the file. Returns the number of
// variables (elements other than the subsystem-data element), or throws std::invalid_argument if
// an element runs past the end of the file (a truncated copy) or its tag is not a variable's.
std::size_t CountMat5Variables(const std::string& path, std::size_t size) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (f == nullptr) {
    throw std::runtime_error(path + ": cannot open for reading: " + std::strerror(errno));
  }
  unsigned char header[128];
  if (size < sizeof(header) || std::fread(header, 1, sizeof(header), f.get()) != sizeof(header)) {
    throw std::invalid_argument(path + ": truncated MAT 5 header; expected at least 128 bytes");
  }
  const bool little = header[126] == 'I' && header[127] == 'M';
  auto u32 = [little](const unsigned char* p) {
    return little ? (std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 |
                     std::uint32_t{p[3]} << 24)
                  : (std::uint32_t{p[3]} | std::uint32_t{p[2]} << 8 | std::uint32_t{p[1]} << 16 |
                     std::uint32_t{p[0]} << 24);
  };
  // Offset of the subsystem-data element (MATLAB objects), 0 when there is none.
  std::uint64_t subsys = 0;
  bool subsys_blank = true;
  for (int i = 0; i < 8; ++i) {
    const unsigned char b = header[116 + i];
    if (b != 0 && b != ' ') subsys_blank = false;
    subsys |= std::uint64_t{b} << (8 * (little ? i : 7 - i));
  }
  if (subsys_blank) subsys = 0;

  constexpr std::uint32_t kMiMatrix = 14;
  constexpr std::uint32_t kMiCompressed = 15;
  std::size_t count = 0;
  std::uint64_t pos = sizeof(header);
  while (pos < size) {
    unsigned char tag[8];
    if (size - pos < sizeof(tag) || std::fseek(f.get(), static_cast<long>(pos), SEEK_SET) != 0 ||
        std::fread(tag, 1, sizeof(tag), f.get()) != sizeof(tag)) {
      throw std::invalid_argument(
          path + ": truncated or corrupt MAT 5 file: " + std::to_string(size - pos) +
          " stray byte(s) at offset " + std::to_string(pos) + " after variable " +
          std::to_string(count) + "; expected another variable");
    }
    const std::uint32_t type = u32(tag);
    const std::uint64_t nbytes = u32(tag + 4);
    if (type != kMiMatrix && type != kMiCompressed) {
      throw std::invalid_argument(path + ": corrupt MAT 5 file: element " +
                                  std::to_string(count + 1) + " at offset " + std::to_string(pos) +
                                  " has data type " + std::to_string(type) +
                                  "; expected a variable (miMATRIX or miCOMPRESSED)");
    }
    std::uint64_t next = pos + sizeof(tag) + nbytes;
    if (type == kMiMatrix) next = (next + 7) / 8 * 8;
    if (pos + sizeof(tag) + nbytes > size) {
      throw std::invalid_argument(
          path + ": truncated MAT 5 file: variable " + std::to_string(count + 1) + " at offset " +
          std::to_string(pos) + " needs " + std::to_string(nbytes) + " bytes but only " +
          std::to_string(size - pos - sizeof(tag)) + " remain; expected the complete file");
    }
    if (pos != subsys) ++count;
    pos = next;
  }
  return count;
}

bool IsNumericClass(matio_classes c) {
  switch (c) {
    case MAT_C_DOUBLE:
    case MAT_C_SINGLE:
    case MAT_C_INT8:
    case MAT_C_UINT8:
    case MAT_C_INT16:
    case MAT_C_UINT16:
    case MAT_C_INT32:
    case MAT_C_UINT32:
    case MAT_C_INT64:
    case MAT_C_UINT64:
      return true;
    default:
      return false;
  }
}

template <typename T>
void CopyAs(const void* data, std::size_t n, std::vector<double>* out) {
  const T* p = static_cast<const T*>(data);
  out->resize(n);
  for (std::size_t i = 0; i < n; ++i) (*out)[i] = static_cast<double>(p[i]);
}

// Converts the `n` numeric elements of `var` (already read) to doubles; false if its data type is
// not numeric or it holds fewer than `n` elements.
bool ToDoubles(const matvar_t& var, std::size_t n, std::vector<double>* out) {
  if (var.data == nullptr) return false;
  const std::size_t size = Mat_SizeOf(var.data_type);
  if (size == 0 || var.nbytes < n * size) return false;
  switch (var.data_type) {
    case MAT_T_DOUBLE:
      CopyAs<double>(var.data, n, out);
      return true;
    case MAT_T_SINGLE:
      CopyAs<float>(var.data, n, out);
      return true;
    case MAT_T_INT8:
      CopyAs<std::int8_t>(var.data, n, out);
      return true;
    case MAT_T_UINT8:
      CopyAs<std::uint8_t>(var.data, n, out);
      return true;
    case MAT_T_INT16:
      CopyAs<std::int16_t>(var.data, n, out);
      return true;
    case MAT_T_UINT16:
      CopyAs<std::uint16_t>(var.data, n, out);
      return true;
    case MAT_T_INT32:
      CopyAs<std::int32_t>(var.data, n, out);
      return true;
    case MAT_T_UINT32:
      CopyAs<std::uint32_t>(var.data, n, out);
      return true;
    case MAT_T_INT64:
      CopyAs<std::int64_t>(var.data, n, out);
      return true;
    case MAT_T_UINT64:
      CopyAs<std::uint64_t>(var.data, n, out);
      return true;
    default:
      return false;
  }
}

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

// The text of char variable `var` (already read) as UTF-8; false for unsupported storage.
bool CharText(const matvar_t& var, std::string* out) {
  if (var.data == nullptr) return var.nbytes == 0;
  const std::size_t size = Mat_SizeOf(var.data_type);
  if (size == 0) return false;
  const std::size_t n = var.nbytes / size;
  switch (var.data_type) {
    case MAT_T_UINT8:
    case MAT_T_INT8:
    case MAT_T_UTF8:
      out->assign(static_cast<const char*>(var.data), n);
      return true;
    case MAT_T_UINT16:
    case MAT_T_INT16:
    case MAT_T_UTF16:
      *out = Utf16ToUtf8(static_cast<const std::uint16_t*>(var.data), n);
      return true;
    case MAT_T_UINT32:
    case MAT_T_INT32:
    case MAT_T_UTF32: {
      const auto* p = static_cast<const std::uint32_t*>(var.data);
      out->clear();
      for (std::size_t i = 0; i < n; ++i) {
        AppendUtf8(p[i] <= 0x10FFFF ? static_cast<char32_t>(p[i]) : char32_t{0xFFFD}, out);
      }
      return true;
    }
    default:
      return false;
  }
}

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

// What a variable of the file becomes.
enum class VarRole { kChannel, kScalar, kUnits };

struct VarEntry {
  std::string name;
  VarRole role;
  std::size_t count;  // Number of elements.
};

// Classifies the variable header `info`; false if it is to be skipped.
bool Classify(const matvar_t& info, VarEntry* entry) {
  if (info.name == nullptr || info.rank != 2 || info.dims == nullptr) return false;
  const std::size_t rows = info.dims[0];
  const std::size_t cols = info.dims[1];
  const std::size_t count = rows * cols;
  entry->name = info.name;
  entry->count = count;
  if (info.class_type == MAT_C_CHAR) {
    if (entry->name != kMatUnitsVariable || rows != 1 || count == 0) return false;
    entry->role = VarRole::kUnits;
    return true;
  }
  if (!IsNumericClass(info.class_type) || info.isComplex) return false;
  if (count == 1) {
    entry->role = VarRole::kScalar;
    return true;
  }
  if ((rows == 1 || cols == 1) && count > 1) {
    entry->role = VarRole::kChannel;
    return true;
  }
  return false;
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

// Checks that `run` can be written to a .mat file and returns its `units` text as UTF-16.
std::u16string CheckMatWritable(const LoggedRun& run) {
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

}  // namespace

LoggedRun ReadMat(const std::string& path) {
  InstallMatioLogSink();
  const std::size_t size = CheckReadable(path);
  const std::lock_guard<std::mutex> lock(MatioMutex());
  ClearMatioMessages();
  MatPtr mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (mat == nullptr) {
    throw std::invalid_argument(path + ": not a MATLAB .mat file (or an unsupported version)" +
                                MatioDetail() + "; expected a MAT 4, 5/7 or 7.3 file");
  }

  // matio stops listing variables at the first one it cannot parse, without an error; so for
  // MAT 5 files count the variables independently (this also catches truncated files).
  const bool is_mat5 = Mat_GetVersion(mat.get()) == MAT_FT_MAT5;
  const std::size_t expected = is_mat5 ? CountMat5Variables(path, size) : 0;

  // Pass 1: variable headers, in file order.
  std::vector<VarEntry> entries;
  std::size_t listed = 0;
  for (;;) {
    VarPtr info(Mat_VarReadNextInfo(mat.get()));
    if (info == nullptr) break;
    ++listed;
    VarEntry entry;
    if (Classify(*info, &entry)) entries.push_back(std::move(entry));
  }
  if (!matio_messages.empty() || listed < expected) {
    throw std::invalid_argument(path + ": cannot read the list of variables (read " +
                                std::to_string(listed) +
                                (is_mat5 ? " of " + std::to_string(expected) : std::string()) +
                                ")" + MatioDetail() + "; expected a well-formed .mat file");
  }

  // Pass 2: data.
  LoggedRun run;
  run.source = path;
  std::string units_text;
  bool has_units = false;
  for (const VarEntry& entry : entries) {
    ClearMatioMessages();
    VarPtr var(Mat_VarRead(mat.get(), entry.name.c_str()));
    if (var == nullptr) {
      throw std::invalid_argument(path + ": cannot read variable `" + entry.name + "`" +
                                  MatioDetail());
    }
    if (entry.role == VarRole::kUnits) {
      if (!CharText(*var, &units_text)) {
        throw std::invalid_argument(path + ": cannot decode the text of char variable `" +
                                    entry.name + "`; expected a UTF-8/UTF-16 char row");
      }
      has_units = true;
      continue;
    }
    std::vector<double> values;
    if (!ToDoubles(*var, entry.count, &values)) {
      throw std::invalid_argument(path + ": cannot convert numeric variable `" + entry.name +
                                  "` to double" + MatioDetail());
    }
    if (entry.role == VarRole::kScalar) {
      run.scalars[entry.name] = values.front();
      continue;
    }
    if (!run.channels.empty() && values.size() != run.NumSamples()) {
      throw std::invalid_argument(
          path + ": vector `" + entry.name + "` has " + std::to_string(values.size()) +
          " elements; expected " + std::to_string(run.NumSamples()) + " like vector `" +
          run.channels.front().name + "` (all channel vectors must be equally long)");
    }
    run.channels.push_back(Channel{entry.name, "", std::move(values)});
  }

  if (has_units) {
    // Units, and the channel order they list.
    std::vector<Channel> ordered;
    ordered.reserve(run.channels.size());
    std::vector<bool> taken(run.channels.size(), false);
    for (auto& [name, unit] : ParseUnits(path, units_text)) {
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

void WriteMat(const LoggedRun& run, const std::string& path, const MatWriteOptions& options) {
  std::u16string units = CheckMatWritable(run);
  InstallMatioLogSink();
  const mat_ft version = options.version == MatVersion::kMat73 ? MAT_FT_MAT73 : MAT_FT_MAT5;
  const matio_compression compression =
      options.compress ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE;
  AtomicWrite(path, [&](const std::string& tmp) {
    const std::lock_guard<std::mutex> lock(MatioMutex());
    ClearMatioMessages();
    errno = 0;
    MatPtr mat(Mat_CreateVer(tmp.c_str(), nullptr, version));
    if (mat == nullptr) throw IoError(path, "cannot create temporary file `" + tmp + "`", errno);
    auto write_var = [&](const std::string& name, matio_classes class_type, matio_types data_type,
                         std::size_t rows, std::size_t cols, void* data) {
      std::size_t dims[2] = {rows, cols};
      ClearMatioMessages();
      VarPtr var(
          Mat_VarCreate(name.c_str(), class_type, data_type, 2, dims, data, MAT_F_DONT_COPY_DATA));
      if (var == nullptr) throw IoError(path, "cannot create variable `" + name + "`", EINVAL);
      errno = 0;
      if (Mat_VarWrite(mat.get(), var.get(), compression) != 0) {
        throw IoError(path, "cannot write variable `" + name + "` to `" + tmp + "`", errno);
      }
    };
    for (const Channel& c : run.channels) {
      // matio only reads through the pointer when writing (MAT_F_DONT_COPY_DATA).
      write_var(c.name, MAT_C_DOUBLE, MAT_T_DOUBLE, c.values.size(), 1,
                const_cast<double*>(c.values.data()));
    }
    for (const auto& [name, value] : run.scalars) {
      double v = value;
      write_var(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 1, 1, &v);
    }
    if (!units.empty()) {
      write_var(kMatUnitsVariable, MAT_C_CHAR, MAT_T_UINT16, 1, units.size(), units.data());
    }
    ClearMatioMessages();
    errno = 0;
    if (Mat_Close(mat.release()) != 0) {
      throw IoError(path, "cannot finish temporary file `" + tmp + "`", errno);
    }
  });
}

}  // namespace adaptune
