#include "data/logged_run.h"

#include <array>
#include <charconv>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "data/csv.h"
#include "data/mat.h"

namespace adaptune {
namespace {

// Lower-cased extension of `path` including the dot (".csv"), or "" if the file name has none.
std::string LowerExtension(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& c : ext) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return ext;
}

// Throws the error for an unsupported extension of `path`.
[[noreturn]] void ThrowUnknownExtension(const std::string& path) {
  const std::string ext = LowerExtension(path);
  throw std::invalid_argument(path + ": unknown logged-run file extension " +
                              (ext.empty() ? std::string("(none)") : "`" + ext + "`") +
                              "; expected .csv or .mat");
}

// Comma-separated list of the channel names of `run` ("(none)" if there are none).
std::string ListChannels(const LoggedRun& run) {
  if (run.channels.empty()) return "(none)";
  std::string list;
  for (const Channel& c : run.channels) {
    if (!list.empty()) list += ", ";
    list += c.name;
  }
  return list;
}

}  // namespace

std::string FormatShortest(double value) {
  std::array<char, 64> buf;
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return std::string(buf.data(), res.ptr);
}

std::string LoggedRun::DisplayName() const {
  return source.empty() ? std::string("<in-memory run>") : source;
}

std::size_t LoggedRun::NumSamples() const {
  return channels.empty() ? 0 : channels.front().values.size();
}

std::vector<std::string> LoggedRun::ChannelNames() const {
  std::vector<std::string> names;
  names.reserve(channels.size());
  for (const Channel& c : channels) names.push_back(c.name);
  return names;
}

const Channel* LoggedRun::Find(std::string_view name) const {
  for (const Channel& c : channels) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

Channel* LoggedRun::Find(std::string_view name) {
  for (Channel& c : channels) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

const Channel& LoggedRun::Get(std::string_view name) const {
  if (const Channel* c = Find(name)) return *c;
  throw std::invalid_argument(DisplayName() + ": no channel `" + std::string(name) +
                              "`; available channels: " + ListChannels(*this));
}

void LoggedRun::Add(std::string name, std::string unit, std::vector<double> values) {
  if (name.empty()) {
    throw std::invalid_argument(DisplayName() + ": cannot add a channel with an empty name");
  }
  if (Find(name) != nullptr) {
    throw std::invalid_argument(DisplayName() + ": cannot add channel `" + name +
                                "`: a channel of that name already exists");
  }
  if (!channels.empty() && values.size() != NumSamples()) {
    throw std::invalid_argument(DisplayName() + ": cannot add channel `" + name + "` with " +
                                std::to_string(values.size()) + " samples; expected " +
                                std::to_string(NumSamples()) + " like channel `" +
                                channels.front().name + "`");
  }
  channels.push_back(Channel{std::move(name), std::move(unit), std::move(values)});
}

void LoggedRun::Validate(std::string_view time_channel) const {
  const std::string file = DisplayName();
  const bool have_lines = !source_lines.empty() && source_lines.size() == NumSamples();
  // "channel `x` at sample k (line L)" for the 0-based sample index i.
  auto where = [&](const Channel& c, std::size_t i) {
    std::string s = file + ": channel `" + c.name + "` at sample " + std::to_string(i + 1);
    if (have_lines) s += " (line " + std::to_string(source_lines[i]) + ")";
    return s;
  };

  const Channel* time = Find(time_channel);
  if (time == nullptr) {
    throw std::invalid_argument(file + ": no time channel `" + std::string(time_channel) +
                                "`; available channels: " + ListChannels(*this));
  }
  if (time->values.empty()) {
    throw std::invalid_argument(file + ": time channel `" + time->name +
                                "` has no samples; expected at least one");
  }
  for (const Channel& c : channels) {
    if (c.values.size() != time->values.size()) {
      throw std::invalid_argument(file + ": channel `" + c.name + "` has " +
                                  std::to_string(c.values.size()) + " samples; expected " +
                                  std::to_string(time->values.size()) + " like time channel `" +
                                  time->name + "`");
    }
  }
  const std::vector<double>& t = time->values;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) {
      throw std::invalid_argument(where(*time, i) + ": " + FormatShortest(t[i]) +
                                  "; expected a finite time");
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      throw std::invalid_argument(where(*time, i) + ": " + FormatShortest(t[i]) + " <= previous " +
                                  FormatShortest(t[i - 1]) + "; expected strictly increasing time");
    }
  }
  for (const Channel& c : channels) {
    for (std::size_t i = 0; i < c.values.size(); ++i) {
      if (!std::isfinite(c.values[i])) {
        throw std::invalid_argument(where(c, i) + ": " + FormatShortest(c.values[i]) +
                                    "; expected a finite value");
      }
    }
  }
}

LoggedRun ReadLoggedRun(const std::string& path, const std::vector<std::string>& channels) {
  const std::string ext = LowerExtension(path);
  if (ext == ".csv") return ReadCsv(path);
  if (ext == ".mat") {
    MatReadOptions options;
    options.channels = channels;
    return ReadMat(path, options);
  }
  ThrowUnknownExtension(path);
}

void WriteLoggedRun(const LoggedRun& run, const std::string& path) {
  const std::string ext = LowerExtension(path);
  if (ext == ".csv") return WriteCsv(run, path);
  if (ext == ".mat") return WriteMat(run, path);
  ThrowUnknownExtension(path);
}

}  // namespace adaptune
