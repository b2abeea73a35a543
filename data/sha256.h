// SHA-256 (FIPS 180-4) of bytes and files, to record in fitted-parameter files which inputs a fit
// was made from.
#ifndef ADAPTUNE_DATA_SHA256_H_
#define ADAPTUNE_DATA_SHA256_H_

#include <string>
#include <string_view>

namespace adaptune {

// Lower-case hexadecimal SHA-256 digest (64 characters) of `bytes`: OpenSSL's (hardware SHA
// extensions where the CPU has them) when the build found OpenSSL, else Sha256HexPortable.
std::string Sha256Hex(std::string_view bytes);

// The same digest by this file's own FIPS 180-4 implementation (no dependency).
std::string Sha256HexPortable(std::string_view bytes);

// Digest of the contents of the file at `path`. Throws std::runtime_error naming the file when it
// cannot be read.
std::string Sha256FileHex(const std::string& path);

}  // namespace adaptune

#endif  // ADAPTUNE_DATA_SHA256_H_
