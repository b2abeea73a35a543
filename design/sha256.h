// SHA-256 (FIPS 180-4) of a byte string, for the provenance of designed configs.
#pragma once

#include <string>
#include <string_view>

namespace adaptune {

// The digest as 64 lower-case hex digits.
std::string Sha256Hex(std::string_view data);
// The digest of a file's bytes; throws std::runtime_error naming the file when it cannot be read.
std::string Sha256HexOfFile(const std::string& path);

}  // namespace adaptune
