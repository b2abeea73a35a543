// Internals shared by the .mat readers/writers of data/mat.cc: the project's own MAT 5 reader and
// writer (data/mat5.cc, zlib) and the matio back end for the other versions (data/matio_backend.cc,
// matio loaded at run time). Not part of the public interface; see data/mat.h for the rules.
#ifndef ADAPTUNE_DATA_MAT_INTERNAL_H_
#define ADAPTUNE_DATA_MAT_INTERNAL_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "data/logged_run.h"
#include "data/mat.h"

namespace adaptune::mat_internal {

// What a variable of a .mat file becomes.
enum class Role { kSkip, kChannel, kScalar, kUnits };

// The storage class of a variable, as far as the rules care.
enum class Kind { kNumeric, kChar, kOther };

// The role of a variable from its header (data/mat.h: real numeric N×1/1×N with N > 1 →
// channel, real numeric 1×1 → scalar, a non-empty char row named `units` → units, else skip).
Role Classify(std::string_view name, Kind kind, bool complex, const std::vector<std::size_t>& dims);

// One variable read from a file: numeric ones carry `values`, the units variable `text` (UTF-8).
struct Item {
  std::string name;
  Role role = Role::kSkip;
  std::vector<double> values;
  std::string text;
};

// The run made of `items` (in file order; skipped ones are ignored): checks equal channel lengths
// and unique names, applies the units variable (units and channel order). `path` names the file.
LoggedRun Assemble(const std::string& path, std::vector<Item> items);

// Code point `cp` appended to `out` as UTF-8.
void AppendUtf8(char32_t cp, std::string* out);
// UTF-16 (unpaired surrogates become U+FFFD) to UTF-8.
std::string Utf16ToUtf8(const std::uint16_t* s, std::size_t n);

// Checks that `run` can be written to a .mat file and returns its `units` text as UTF-16 (empty
// when the run has no channels).
std::u16string CheckWritable(const LoggedRun& run);

// The own MAT 5 (MATLAB 5/7, `-v7`) reader: `bytes` are the whole file at `path`, starting with
// its 128-byte header. Little- and big-endian files, compressed (miCOMPRESSED) or not.
// Channels not in `wanted` (when it is not empty) are skipped without being decompressed.
std::vector<Item> ReadMat5(const std::string& path, const unsigned char* bytes, std::size_t size,
                           const std::vector<std::string>& wanted);

// Writes `run` as a MAT 5 file to `tmp_path` (whose final name is `path`, used in messages),
// every variable zlib-compressed when `compress`. `units` from CheckWritable.
void WriteMat5(const LoggedRun& run, const std::u16string& units, bool compress,
               const std::string& path, const std::string& tmp_path);

// The matio back end (MAT 4, MAT 7.3 and, on request, MAT 5), with libmatio loaded on first use.
std::vector<Item> ReadWithMatio(const std::string& path, const std::vector<std::string>& wanted);

// True unless `wanted` is non-empty and lacks `name`.
bool IsWanted(const std::vector<std::string>& wanted, std::string_view name);
void WriteWithMatio(const LoggedRun& run, const std::u16string& units, MatVersion version,
                    bool compress, const std::string& path, const std::string& tmp_path);

}  // namespace adaptune::mat_internal

#endif  // ADAPTUNE_DATA_MAT_INTERNAL_H_
