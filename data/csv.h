// Logged runs as CSV text.
//
// Format (UTF-8 text, "\n" or "\r\n" line ends):
//   # adaptune logged run
//   # scalar gtau = 35.150651882485471
//   t [s],qm [m],qg [m],vir [V]
//   0,7.4499999999999998e-06,0.00010782208000001829,2.5386280888756465
//   ...
// - Lines whose first non-blank character is `#` are comments and may appear anywhere. A comment
//   of the form `# scalar NAME = VALUE` defines the scalar NAME (NAME has no blanks and no `=`);
//   any other comment is ignored. A malformed or repeated `# scalar` comment is an error.
// - Blank lines (empty or only spaces/tabs) are ignored.
// - The first other line is the header: comma-separated channel names, each optionally followed
//   by a unit in square brackets (`t [s]` or `t[s]`); a name without brackets has unit "". Names
//   and units are trimmed of spaces/tabs; there is no quoting, so names and units cannot contain
//   `,`, `[` or `]`.
// - Each further line is one sample: exactly one decimal number per channel, in header order.
//   Fields are trimmed of spaces/tabs; a leading `+` is accepted. Numbers are parsed with
//   std::from_chars, so `nan`, `inf`, `-inf` and `infinity` (any case) are accepted as values:
//   reading keeps them and LoggedRun::Validate() rejects them with the line number. Numbers
//   beyond the double range (e.g. `1e999`) are errors.
// Writing emits the `# adaptune logged run` comment, one `# scalar` comment per scalar (sorted by
// name), the header (units in brackets when non-empty) and one line per sample, numbers printed
// like printf("%.17g") so that every finite double reads back bit for bit.
#ifndef ADAPTUNE_DATA_CSV_H_
#define ADAPTUNE_DATA_CSV_H_

#include <string>
#include <string_view>

#include "data/logged_run.h"

namespace adaptune {

// Reads the CSV file at `path` (format above). The result has `source` = `path` and
// `source_lines` set. Throws std::runtime_error if the file cannot be opened or read, and
// std::invalid_argument naming the file, the line, the column/channel, the offending text and
// what was expected for an empty file, a missing header, a wrong number of fields, an unparsable
// number or a malformed scalar comment. Does not call Validate().
LoggedRun ReadCsv(const std::string& path);

// Parses CSV `text` like ReadCsv; `source` names it in error messages and in the result.
LoggedRun ParseCsv(std::string_view text, const std::string& source);

// Formats `run` as CSV text (format above). Throws std::invalid_argument if the run has no
// channels, channels of different lengths, or a channel name, unit or scalar name that the format
// cannot represent (empty name, `,` `[` `]` or line breaks, leading/trailing blanks, ...).
std::string FormatCsv(const LoggedRun& run);

// Writes FormatCsv(run) atomically to `path` (data/atomic_write.h). Throws std::invalid_argument
// as FormatCsv, std::runtime_error on I/O failure (no file is left behind).
void WriteCsv(const LoggedRun& run, const std::string& path);

}  // namespace adaptune

#endif  // ADAPTUNE_DATA_CSV_H_
