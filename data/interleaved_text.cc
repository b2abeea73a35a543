#include "data/interleaved_text.h"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace adaptune {
namespace {

struct Values {
  std::vector<double> v;
  std::vector<std::size_t> line;  // 1-based line of each value
};

Values ReadNumbers(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path + ": read error");
  Values out;
  std::size_t line = 1;
  const char* p = text.c_str();
  const char* end = p + text.size();
  while (p < end) {
    if (*p == '\n') {
      ++line;
      ++p;
      continue;
    }
    if (*p == ' ' || *p == '\t' || *p == '\r') {
      ++p;
      continue;
    }
    char* stop = nullptr;
    errno = 0;
    const double x = std::strtod(p, &stop);
    const bool delimited = stop != p && (stop == end || *stop == ' ' || *stop == '\t' ||
                                         *stop == '\r' || *stop == '\n');
    if (!delimited || errno == ERANGE) {
      const char* e = p;
      while (e < end && *e != '\n' && *e != ' ' && *e != '\t' && *e != '\r') ++e;
      throw std::invalid_argument(path + ":" + std::to_string(line) + ": '" + std::string(p, e) +
                                  "'; expected a number");
    }
    out.v.push_back(x);
    out.line.push_back(line);
    p = stop;
  }
  return out;
}

}  // namespace

LoggedRun ReadInterleavedText(const std::vector<InterleavedTextFile>& files) {
  if (files.empty()) throw std::invalid_argument("interleaved text run: no files; expected >= 1");
  LoggedRun run;
  run.source = files[0].path;
  std::size_t samples = 0;
  for (std::size_t f = 0; f < files.size(); ++f) {
    const InterleavedTextFile& file = files[f];
    const std::size_t c = file.channels.size();
    if (c == 0) throw std::invalid_argument(file.path + ": no channel names; expected >= 1");
    const Values values = ReadNumbers(file.path);
    if (values.v.empty() || values.v.size() % c != 0)
      throw std::invalid_argument(file.path + ": " + std::to_string(values.v.size()) +
                                  " values; expected a non-zero multiple of its " +
                                  std::to_string(c) + " channels");
    const std::size_t n = values.v.size() / c;
    if (f == 0) {
      samples = n;
      run.source_lines.resize(n);
      for (std::size_t k = 0; k < n; ++k) run.source_lines[k] = values.line[k * c];
    } else if (n != samples) {
      throw std::invalid_argument(file.path + ": " + std::to_string(n) + " samples; expected " +
                                  std::to_string(samples) + " as in " + files[0].path);
    }
    for (std::size_t j = 0; j < c; ++j) {
      std::vector<double> ch(n);
      for (std::size_t k = 0; k < n; ++k) ch[k] = values.v[k * c + j];
      if (run.Find(file.channels[j]) != nullptr)
        throw std::invalid_argument(file.path + ": channel `" + file.channels[j] +
                                    "` is named twice; expected unique channel names");
      run.Add(file.channels[j], file.unit, std::move(ch));
    }
  }
  return run;
}

}  // namespace adaptune
