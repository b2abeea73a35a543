// Logged runs as MATLAB .mat files.
//
// Reading (MAT 4, MAT 5/7 and MAT 7.3):
// - every real numeric variable (double, single, int8..int64, uint8..uint64, logical; all
//   converted to double) of shape N×1 or 1×N with N > 1 becomes a channel, in file order;
// - every real numeric 1×1 variable becomes a scalar;
// - a char row variable named `units` (kMatUnitsVariable) holding `name=unit;name=unit;...` gives
//   the channels' units (blanks around names and units are trimmed; entries for names that are
//   not channels are ignored). Channels listed there come first, in the listed order, then the
//   others in file order (MAT 7.3 files do not keep the write order by themselves);
// - everything else (complex, sparse, char, cell, struct, object, empty, N-d or M×N matrices) is
//   skipped; two used variables with the same name are an error.
// int64/uint64 values beyond 2^53 lose precision in the conversion to double.
//
// Writing: MAT 5 by default (uncompressed), every channel as an N×1 double column vector, every
// scalar as a 1×1 double, plus the `units` char variable (UTF-16, as MATLAB stores chars) listing
// every channel in order, `name=unit;` with an empty unit allowed, e.g. `t=s;qm=m;vir=V;`.
// Since a 1×1 variable reads back as a scalar, a run with channels must have at least 2 samples.
// The MAT 5 header carries no creation time: the same run gives the same bytes.
//
// MAT 5 files (MATLAB's default `-v7` and `-v6`, compressed or not, either byte order) are read
// and written by the project's own code with zlib (data/mat5.cc). MAT 4 and MAT 7.3 (HDF5) files
// go through matio, which is loaded at run time on first use (data/matio_backend.cc): linking it
// would load HDF5 and its network stack into every process. Both paths may be used from several
// threads (matio calls are serialized). matio's log output goes into the exception messages.
// MAT 5 files are mapped into memory while read: a file that another process truncates meanwhile
// ends the process with SIGBUS, as with any mapped file.
#ifndef ADAPTUNE_DATA_MAT_H_
#define ADAPTUNE_DATA_MAT_H_

#include <string>
#include <vector>

#include "data/logged_run.h"

namespace adaptune {

// Name of the char variable holding the channel units.
inline constexpr char kMatUnitsVariable[] = "units";

// MAT file version to write.
enum class MatVersion {
  kMat5,   // MATLAB 5 / 7 format (MAT_FT_MAT5); MATLAB `-v7` when compressed.
  kMat73,  // MATLAB 7.3 (HDF5) format (MAT_FT_MAT73).
};

// Which code reads or writes a file.
enum class MatBackend {
  kAuto,   // MAT 5 by the own reader/writer, every other version by matio.
  kMatio,  // matio for every version (for cross-checks between the two).
};

// Options for ReadMat.
struct MatReadOptions {
  MatBackend backend = MatBackend::kAuto;
  // Read only these channels (empty = all); the other vectors are skipped unread. Scalars and
  // the units variable are always read; a listed name the file lacks is not an error here.
  std::vector<std::string> channels;
};

// Options for WriteMat.
struct MatWriteOptions {
  MatVersion version = MatVersion::kMat5;
  bool compress = false;  // zlib compression of every variable.
  MatBackend backend = MatBackend::kAuto;
};

// Reads the .mat file at `path` (rules above); the result has `source` = `path`. Throws
// std::runtime_error if the file cannot be opened, std::invalid_argument naming the file and the
// variable if it is not a MAT file, a variable cannot be read, channel vectors differ in length,
// or the `units` variable is malformed. Throws std::runtime_error naming the file if a MAT 4/7.3
// file is to be read and matio cannot be loaded. Does not call Validate().
LoggedRun ReadMat(const std::string& path, const MatReadOptions& options = {});

// Writes `run` atomically to `path` (data/atomic_write.h). Throws std::invalid_argument if a
// channel or scalar name is not a valid MATLAB variable name (letter first, then letters, digits,
// `_`, at most 63 characters), is `units`, or is used twice; if a unit contains `=` or `;`, has
// leading/trailing blanks or is not UTF-8; if the channels differ in length or have fewer than 2
// samples. Throws std::runtime_error naming `path` and the errno/matio error text on I/O failure
// (or if matio is needed and cannot be loaded); no file is left behind then.
void WriteMat(const LoggedRun& run, const std::string& path, const MatWriteOptions& options = {});

}  // namespace adaptune

#endif  // ADAPTUNE_DATA_MAT_H_
