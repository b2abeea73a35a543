// Atomic file output: write to a temporary file beside the target, then rename it into place,
// so that readers never see a half-written file and a failed write leaves nothing behind.
#ifndef ADAPTUNE_DATA_ATOMIC_WRITE_H_
#define ADAPTUNE_DATA_ATOMIC_WRITE_H_

#include <functional>
#include <string>
#include <string_view>

namespace adaptune {

// Returns the temporary path AtomicWrite uses for `path`: `path + ".tmp.<pid>"` (same folder, so
// the final std::rename never crosses a file system).
std::string AtomicTempPath(const std::string& path);

// Calls `writer(tmp_path)`, which must create and completely write the file `tmp_path`, then
// flushes it to disk and renames it to `path` (replacing an existing file atomically on POSIX).
// If `writer` throws, the temporary file is removed and the exception is rethrown unchanged; if
// the writer produced no file, the flush or the rename fails, the temporary file is removed and
// std::runtime_error is thrown naming `path` and the errno text. No partial output remains at
// `path` or at the temporary path after an error. The new file gets the writer's permissions
// (normally 0666 & ~umask), not those of a file it replaces; a symlink at `path` is replaced, not
// followed. Not safe for two threads of the same process writing the same `path` concurrently
// (they would share the temporary name).
void AtomicWrite(const std::string& path,
                 const std::function<void(const std::string& tmp_path)>& writer);

// Atomically replaces `path` with exactly the bytes of `contents` (see AtomicWrite). Throws
// std::runtime_error naming `path` and the errno text on failure.
void AtomicWriteText(const std::string& path, std::string_view contents);

}  // namespace adaptune

#endif  // ADAPTUNE_DATA_ATOMIC_WRITE_H_
