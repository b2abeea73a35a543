// Logged runs stored as plain text files of numbers, several channels interleaved in one file:
// the values are read in file order (any whitespace, normally one per line) and dealt out to the
// file's channels in turn, channel fastest (values 1..c are sample 1 of channels 1..c, and so
// on). A run may be spread over several such files (e.g. one for the time, one for the joint
// positions); they must hold the same number of samples.
#pragma once

#include <string>
#include <vector>

#include "data/logged_run.h"

namespace adaptune {

struct InterleavedTextFile {
  std::string path;                   // the file
  std::vector<std::string> channels;  // its channels, in interleaving order (>= 1)
  std::string unit;                   // unit of every channel of this file, e.g. "rad"
};

// Reads the files into one run (channels in the order given; `source` is the first file's path
// and `source_lines[k]` the line of sample k + 1's first value in the first file). Throws
// std::invalid_argument naming the file, the 1-based line and the text for a value that is not a
// number, a count that is no multiple of the file's channels, files of different sample counts,
// duplicate channel names or no files; std::runtime_error when a file cannot be read.
LoggedRun ReadInterleavedText(const std::vector<InterleavedTextFile>& files);

}  // namespace adaptune
