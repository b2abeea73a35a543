// The matio back end of data/mat.h: MAT 4 and MAT 7.3 (HDF5) files, and MAT 5 files on request.
//
// libmatio is loaded with dlopen on first use rather than linked: Debian's matio is built with
// HDF5, which pulls libcurl, gnutls, Kerberos, LDAP and some thirty more shared libraries into
// every process that links it, about 15 ms of start-up for each run of the command line
// (docs/benchmarks.md). Only this file includes <matio.h>, for the types; the functions come from
// the library found by the dynamic loader under its soname (ADAPTUNE_MATIO_SONAME).
//
// All matio calls are serialized by a process-wide mutex (matio and serial HDF5 keep global
// state). matio's log output is captured into the exception messages instead of being printed.
#include <dlfcn.h>
#include <matio.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "data/atomic_write.h"
#include "data/mat_internal.h"

#ifndef ADAPTUNE_MATIO_SONAME
#define ADAPTUNE_MATIO_SONAME "libmatio.so"
#endif

namespace adaptune::mat_internal {
namespace {

// The matio functions used here, resolved from the loaded library.
struct MatioApi {
  decltype(&Mat_LogInitFunc) LogInitFunc = nullptr;
  decltype(&Mat_SizeOf) SizeOf = nullptr;
  decltype(&Mat_CreateVer) CreateVer = nullptr;
  decltype(&Mat_Close) Close = nullptr;
  decltype(&Mat_Open) Open = nullptr;
  decltype(&Mat_GetVersion) GetVersion = nullptr;
  decltype(&Mat_VarCreate) VarCreate = nullptr;
  decltype(&Mat_VarFree) VarFree = nullptr;
  decltype(&Mat_VarRead) VarRead = nullptr;
  decltype(&Mat_VarReadNextInfo) VarReadNextInfo = nullptr;
  decltype(&Mat_VarWrite) VarWrite = nullptr;
  std::string error;  // Why loading failed; empty when it worked.
};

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

MatioApi LoadMatio() {
  MatioApi api;
  void* handle = ::dlopen(ADAPTUNE_MATIO_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = ::dlerror();
    api.error = std::string("cannot load ") + ADAPTUNE_MATIO_SONAME + " (" +
                (why != nullptr ? why : "unknown error") + "); install matio (Debian: libmatio11)";
    return api;
  }
  // Never unloaded: HDF5 keeps process-wide state until exit.
  auto resolve = [&](auto* slot, const char* name) {
    void* f = ::dlsym(handle, name);
    if (f == nullptr && api.error.empty()) {
      api.error =
          std::string(ADAPTUNE_MATIO_SONAME) + " has no symbol " + name + "; expected matio 1.5";
    }
    *slot = reinterpret_cast<std::remove_pointer_t<decltype(slot)>>(f);
  };
  resolve(&api.LogInitFunc, "Mat_LogInitFunc");
  resolve(&api.SizeOf, "Mat_SizeOf");
  resolve(&api.CreateVer, "Mat_CreateVer");
  resolve(&api.Close, "Mat_Close");
  resolve(&api.Open, "Mat_Open");
  resolve(&api.GetVersion, "Mat_GetVersion");
  resolve(&api.VarCreate, "Mat_VarCreate");
  resolve(&api.VarFree, "Mat_VarFree");
  resolve(&api.VarRead, "Mat_VarRead");
  resolve(&api.VarReadNextInfo, "Mat_VarReadNextInfo");
  resolve(&api.VarWrite, "Mat_VarWrite");
  if (api.error.empty()) api.LogInitFunc("adaptune", &MatioLogSink);
  return api;
}

// The loaded library; throws std::runtime_error naming `path` if it cannot be loaded.
const MatioApi& Matio(const std::string& path, const char* purpose) {
  static const MatioApi api = LoadMatio();
  if (!api.error.empty())
    throw std::runtime_error(path + ": " + purpose + " needs matio: " + api.error);
  return api;
}

// Serializes all matio calls: matio and the serial HDF5 library keep global state.
std::mutex& MatioMutex() {
  static std::mutex mutex;
  return mutex;
}

void ClearMatioMessages() { matio_messages.clear(); }

// " (matio: ...)" with the messages logged since ClearMatioMessages(), or "".
std::string MatioDetail() {
  return matio_messages.empty() ? std::string() : " (matio: " + matio_messages + ")";
}

// std::runtime_error "<path>: <what>: <errno text><matio detail>".
std::runtime_error IoError(const std::string& path, const std::string& what, int err) {
  return std::runtime_error(path + ": " + what + ": " +
                            (err != 0 ? std::strerror(err) : "unknown error") + MatioDetail());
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
bool ToDoubles(const MatioApi& matio, const matvar_t& var, std::size_t n,
               std::vector<double>* out) {
  if (var.data == nullptr) return false;
  const std::size_t size = matio.SizeOf(var.data_type);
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

// The text of char variable `var` (already read) as UTF-8; false for unsupported storage.
bool CharText(const MatioApi& matio, const matvar_t& var, std::string* out) {
  if (var.data == nullptr) return var.nbytes == 0;
  const std::size_t size = matio.SizeOf(var.data_type);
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

}  // namespace

std::vector<Item> ReadWithMatio(const std::string& path, const std::vector<std::string>& wanted) {
  const MatioApi& matio = Matio(path, "reading this .mat version");
  auto close = [&matio](mat_t* mat) { matio.Close(mat); };
  auto free_var = [&matio](matvar_t* var) { matio.VarFree(var); };
  const std::lock_guard<std::mutex> lock(MatioMutex());
  ClearMatioMessages();
  std::unique_ptr<mat_t, decltype(close)> mat(matio.Open(path.c_str(), MAT_ACC_RDONLY), close);
  if (mat == nullptr) {
    throw std::invalid_argument(path + ": not a MATLAB .mat file (or an unsupported version)" +
                                MatioDetail() + "; expected a MAT 4, 5/7 or 7.3 file");
  }
  // Pass 1: variable headers, in file order.
  std::vector<Item> items;
  std::vector<std::size_t> counts;  // Number of elements of each item.
  for (;;) {
    std::unique_ptr<matvar_t, decltype(free_var)> info(matio.VarReadNextInfo(mat.get()), free_var);
    if (info == nullptr) break;
    Item item;
    std::size_t count = 1;
    if (info->name != nullptr && info->dims != nullptr) {
      item.name = info->name;
      std::vector<std::size_t> dims(info->dims, info->dims + info->rank);
      const Kind kind = info->class_type == MAT_C_CHAR     ? Kind::kChar
                        : IsNumericClass(info->class_type) ? Kind::kNumeric
                                                           : Kind::kOther;
      item.role = Classify(item.name, kind, info->isComplex != 0, dims);
      if (item.role == Role::kChannel && !IsWanted(wanted, item.name)) item.role = Role::kSkip;
      for (std::size_t d : dims) count *= d;
    }
    items.push_back(std::move(item));
    counts.push_back(count);
  }
  if (!matio_messages.empty()) {
    throw std::invalid_argument(path + ": cannot read the list of variables (read " +
                                std::to_string(items.size()) + ")" + MatioDetail() +
                                "; expected a well-formed .mat file");
  }
  // Pass 2: data of the variables that are used.
  for (std::size_t i = 0; i < items.size(); ++i) {
    Item& item = items[i];
    if (item.role == Role::kSkip) continue;
    ClearMatioMessages();
    std::unique_ptr<matvar_t, decltype(free_var)> var(matio.VarRead(mat.get(), item.name.c_str()),
                                                      free_var);
    if (var == nullptr) {
      throw std::invalid_argument(path + ": cannot read variable `" + item.name + "`" +
                                  MatioDetail());
    }
    if (item.role == Role::kUnits) {
      if (!CharText(matio, *var, &item.text)) {
        throw std::invalid_argument(path + ": cannot decode the text of char variable `" +
                                    item.name + "`; expected a UTF-8/UTF-16 char row");
      }
      continue;
    }
    if (!ToDoubles(matio, *var, counts[i], &item.values)) {
      throw std::invalid_argument(path + ": cannot convert numeric variable `" + item.name +
                                  "` to double" + MatioDetail());
    }
  }
  return items;
}

void WriteWithMatio(const LoggedRun& run, const std::u16string& units, MatVersion version,
                    bool compress, const std::string& path, const std::string& tmp) {
  const MatioApi& matio = Matio(path, "writing a MAT 7.3 file");
  const mat_ft file_version = version == MatVersion::kMat73 ? MAT_FT_MAT73 : MAT_FT_MAT5;
  const matio_compression compression = compress ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE;
  auto close = [&matio](mat_t* mat) { matio.Close(mat); };
  auto free_var = [&matio](matvar_t* var) { matio.VarFree(var); };
  const std::lock_guard<std::mutex> lock(MatioMutex());
  ClearMatioMessages();
  errno = 0;
  std::unique_ptr<mat_t, decltype(close)> mat(matio.CreateVer(tmp.c_str(), nullptr, file_version),
                                              close);
  if (mat == nullptr) throw IoError(path, "cannot create temporary file `" + tmp + "`", errno);
  auto write_var = [&](const std::string& name, matio_classes class_type, matio_types data_type,
                       std::size_t rows, std::size_t cols, void* data) {
    std::size_t dims[2] = {rows, cols};
    ClearMatioMessages();
    std::unique_ptr<matvar_t, decltype(free_var)> var(
        matio.VarCreate(name.c_str(), class_type, data_type, 2, dims, data, MAT_F_DONT_COPY_DATA),
        free_var);
    if (var == nullptr) throw IoError(path, "cannot create variable `" + name + "`", EINVAL);
    errno = 0;
    if (matio.VarWrite(mat.get(), var.get(), compression) != 0) {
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
  std::u16string text = units;
  if (!text.empty()) {
    write_var(kMatUnitsVariable, MAT_C_CHAR, MAT_T_UINT16, 1, text.size(), text.data());
  }
  ClearMatioMessages();
  errno = 0;
  if (matio.Close(mat.release()) != 0) {
    throw IoError(path, "cannot finish temporary file `" + tmp + "`", errno);
  }
}

}  // namespace adaptune::mat_internal
