// What the fuzz entry functions (fuzz_targets.h) share.
#ifndef ADAPTUNE_TESTS_FUZZ_FUZZ_COMMON_H_
#define ADAPTUNE_TESTS_FUZZ_FUZZ_COMMON_H_

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace adaptune::fuzz {

// A YAML input is named as a file in data/examples/, so that the relative paths of the seeds
// (base configs, trajectories, logged runs) resolve to the project's own example files.
inline const std::string& YamlSource() {
  static const std::string source = std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples/fuzz.yaml";
  return source;
}

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs `read`; the documented rejections return normally (fuzz_targets.h).
template <typename Read>
void Rejections(Read read) {
  try {
    read();
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
}

}  // namespace adaptune::fuzz

#endif  // ADAPTUNE_TESTS_FUZZ_FUZZ_COMMON_H_
