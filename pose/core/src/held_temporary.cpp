#include "imuposer/core/held_temporary.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"

namespace imuposer {
namespace fs = std::filesystem;

HeldTemporary::HeldTemporary(const std::string& path, Kind kind) : path_(temporary_path_for(path)) {
  if (kind == Kind::folder) {
    if (::mkdir(path_.c_str(), 0777) != 0)
      throw InputError(path + ": cannot create a temporary (" + std::strerror(errno) + ")");
    if ((fd_ = ::open(path_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) < 0) {
      const int e = errno;
      ::rmdir(path_.c_str());  // the folder just made, still empty
      throw InputError(path + ": cannot create a temporary (" + std::strerror(e) + ")");
    }
  } else {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0) throw InputError(path + ": cannot create a temporary (" + std::strerror(errno) + ")");
  }
  // Fresh and uniquely named, so no one else holds it. Where the file system has no flock (ENOLCK)
  // it stays unheld, and remove_abandoned_temporaries_of, unable to test a hold there, removes nothing.
  while (::flock(fd_, LOCK_EX | LOCK_NB) != 0 && errno == EINTR) {
  }
}

HeldTemporary::~HeldTemporary() {
  if (fd_ >= 0) ::close(fd_);
}

void remove_abandoned_temporaries_of(const std::string& path, std::chrono::seconds min_age) {
  const auto now = fs::file_time_type::clock::now();
  for (const std::string& t : temporaries_of(path)) {
    std::error_code ec;
    const fs::file_time_type modified = fs::last_write_time(t, ec);
    if (ec || now - modified < min_age) continue;
    const int fd = ::open(t.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) continue;
    int r = 0;
    while ((r = ::flock(fd, LOCK_EX | LOCK_NB)) != 0 && errno == EINTR) {
    }
    if (r == 0) fs::remove_all(t, ec);  // while holding it: a writer cannot take it over meanwhile
    ::close(fd);
  }
}

}  // namespace imuposer
