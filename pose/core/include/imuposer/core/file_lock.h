// Advisory locks between processes (flock(2) on a lock file): how runs that share an output folder
// agree who renders an item and who writes the summary files. The lock is released when the FileLock
// is destroyed or the process dies (the kernel drops it), so a killed run never leaves a stale lock.
// Where the file system has no flock (ENOLCK: NFS without lockd) the lock is granted unlocked: runs
// then do not coordinate, and each still writes only whole files under unique temporaries.
#pragma once
#include <optional>
#include <string>

namespace imuposer {

class FileLock {
 public:
  // Waits for the lock on `path` (created if missing). InputError naming `path` when it cannot be created.
  static FileLock acquire(const std::string& path);
  // The lock when no other process holds it, else nullopt (never waits).
  static std::optional<FileLock> try_acquire(const std::string& path);

  FileLock(FileLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  FileLock& operator=(FileLock&&) = delete;
  FileLock(const FileLock&) = delete;
  ~FileLock();

 private:
  explicit FileLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace imuposer
