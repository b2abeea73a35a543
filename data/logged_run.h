// Logged runs: measured or simulated time series (named channels of equal length, one of them
// the time channel) plus named scalars, read from and written to CSV (data/csv.h) or MATLAB .mat
// (data/mat.h) files.
#ifndef ADAPTUNE_DATA_LOGGED_RUN_H_
#define ADAPTUNE_DATA_LOGGED_RUN_H_

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace adaptune {

// One logged signal: a name (e.g. "qm"), its unit as free text (e.g. "m"; "" when unknown) and
// one value per sample, in that unit.
struct Channel {
  std::string name;
  std::string unit;
  std::vector<double> values;
};

// A logged run: equally long named channels (one is the time channel, normally "t" in s) plus
// named scalars (e.g. controller gains stored beside the vectors in a .mat file).
//
// The readers (ReadLoggedRun, ReadCsv, ReadMat) only check the file's structure; call Validate()
// to check the time axis and that every value is finite.
struct LoggedRun {
  std::vector<Channel> channels;
  std::map<std::string, double> scalars;
  // File the run was read from ("" if built in memory). Used to prefix error messages.
  std::string source;
  // When read from a text file: the 1-based line of `source` holding each sample (so
  // source_lines[k] is the line of sample k + 1). Empty otherwise. Only used for error messages,
  // and ignored unless it has exactly NumSamples() entries (clear it after editing samples).
  std::vector<std::size_t> source_lines;

  // Number of samples (length of every channel); 0 when there are no channels.
  std::size_t NumSamples() const;

  // Names of the channels, in order.
  std::vector<std::string> ChannelNames() const;

  // The channel called `name`, or nullptr if absent.
  const Channel* Find(std::string_view name) const;
  Channel* Find(std::string_view name);

  // The channel called `name`. Throws std::invalid_argument naming the file, the channel and
  // listing the available channels if absent.
  const Channel& Get(std::string_view name) const;

  // Appends a channel. Throws std::invalid_argument if `name` is empty or already used, or if
  // `values` differs in length from the existing channels.
  void Add(std::string name, std::string unit, std::vector<double> values);

  // Checks that the channel `time_channel` exists, is finite and strictly increasing, that all
  // channels have the same length, and that every value of every channel is finite. An empty run
  // (no samples) is rejected. Throws std::invalid_argument whose message names the file, the
  // channel, the 1-based sample index (and the file's line when known) and the value, e.g.
  // "run.csv: channel `t` at sample 12 (line 13): 0.011 <= previous 0.012; expected strictly
  // increasing time".
  void Validate(std::string_view time_channel = "t") const;

  // Name used in messages: `source`, or "<in-memory run>" when `source` is empty.
  std::string DisplayName() const;
};

// Reads a logged run, choosing the format by the extension of `path` (case-insensitive): ".csv"
// (ReadCsv) or ".mat" (ReadMat). Throws std::invalid_argument for any other extension or for
// malformed content, std::runtime_error when the file cannot be opened or read. A non-empty
// `channels` limits the channels of a .mat file to those names (the others are not even
// decompressed or checked, so a ragged unused vector is no error then; scalars are always read);
// CSV files are read whole.
LoggedRun ReadLoggedRun(const std::string& path, const std::vector<std::string>& channels = {});

// Writes `run` atomically to `path`, choosing the format by extension like ReadLoggedRun
// (".mat" is written as MAT 5). Throws std::invalid_argument for an unknown extension or a run
// the format cannot represent, std::runtime_error on I/O failure (no file is left behind).
void WriteLoggedRun(const LoggedRun& run, const std::string& path);

// Formats `value` in the shortest form that reads back to the same double (e.g. "0.011", "nan",
// "-inf"). Used in error messages.
std::string FormatShortest(double value);

}  // namespace adaptune

#endif  // ADAPTUNE_DATA_LOGGED_RUN_H_
