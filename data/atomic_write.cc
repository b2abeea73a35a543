#include "data/atomic_write.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace adaptune {
namespace {

// Builds "<path>: <what>: <strerror(err)>".
std::runtime_error ErrnoError(const std::string& path, const std::string& what, int err) {
  return std::runtime_error(path + ": " + what + ": " + std::strerror(err));
}

// Removes `tmp_path` if it exists, keeping errno intact for the caller's message.
void RemoveQuietly(const std::string& tmp_path) {
  const int saved = errno;
  ::unlink(tmp_path.c_str());
  errno = saved;
}

// Opens `fd_path` (already written) and fsyncs it so the data is on disk before the rename.
// Returns 0 on success, else the errno value.
int SyncFile(const std::string& fd_path) {
  const int fd = ::open(fd_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  int err = 0;
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  return err;
}

}  // namespace

std::string AtomicTempPath(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
}

void AtomicWrite(const std::string& path,
                 const std::function<void(const std::string& tmp_path)>& writer) {
  if (path.empty()) throw std::runtime_error("AtomicWrite: empty output path");
  const std::string tmp = AtomicTempPath(path);
  try {
    writer(tmp);
  } catch (...) {
    RemoveQuietly(tmp);
    throw;
  }
  struct stat st;
  if (::stat(tmp.c_str(), &st) != 0) {
    const int err = errno;
    RemoveQuietly(tmp);
    throw ErrnoError(path, "the writer did not create temporary file `" + tmp + "`", err);
  }
  if (!S_ISREG(st.st_mode)) {
    RemoveQuietly(tmp);
    throw ErrnoError(path, "temporary file `" + tmp + "` is not a regular file", EINVAL);
  }
  if (const int err = SyncFile(tmp); err != 0) {
    RemoveQuietly(tmp);
    throw ErrnoError(path, "cannot flush temporary file `" + tmp + "`", err);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    RemoveQuietly(tmp);
    throw ErrnoError(path, "cannot rename temporary file `" + tmp + "` into place", err);
  }
}

void AtomicWriteText(const std::string& path, std::string_view contents) {
  AtomicWrite(path, [&](const std::string& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) throw ErrnoError(path, "cannot create temporary file `" + tmp + "`", errno);
    const char* data = contents.data();
    std::size_t left = contents.size();
    while (left > 0) {
      const ssize_t n = ::write(fd, data, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        const int err = errno;
        ::close(fd);
        throw ErrnoError(path, "cannot write temporary file `" + tmp + "`", err);
      }
      data += n;
      left -= static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) {
      throw ErrnoError(path, "cannot close temporary file `" + tmp + "`", errno);
    }
  });
}

}  // namespace adaptune
