#include "imuposer/core/file_lock.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sys/file.h>

#include "imuposer/core/error.h"

namespace imuposer {
namespace {

int open_lock_file(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0 && errno == EACCES)
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);  // another user's lock file: flock works read-only
  if (fd < 0) throw InputError(path + ": cannot create the lock file (" + std::strerror(errno) + ")");
  return fd;
}

// File systems without flock (NFS without lockd): run unlocked, as before locks existed.
bool locking_unsupported(int e) {
  return e == ENOLCK || e == ENOTSUP || e == EOPNOTSUPP || e == EINVAL;
}

}  // namespace

FileLock FileLock::acquire(const std::string& path) {
  const int fd = open_lock_file(path);
  int r;
  while ((r = ::flock(fd, LOCK_EX)) != 0 && errno == EINTR) {
  }
  if (r != 0 && !locking_unsupported(errno)) {
    const int e = errno;
    ::close(fd);
    throw InputError(path + ": cannot lock (" + std::strerror(e) + ")");
  }
  return FileLock(fd);
}

std::optional<FileLock> FileLock::try_acquire(const std::string& path) {
  const int fd = open_lock_file(path);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0 && !locking_unsupported(errno)) {
    const int e = errno;
    ::close(fd);
    if (e == EWOULDBLOCK) return std::nullopt;
    throw InputError(path + ": cannot lock (" + std::strerror(e) + ")");
  }
  return FileLock(fd);
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing drops the flock
}

}  // namespace imuposer
