// Temporaries that tell a live writer from a killed one. A run killed mid-write (kill -9, Ctrl-C, a
// crash, a power cut) leaves its hidden temporary beside the output; without a way to tell it from
// one another process is still writing, nothing may remove it, and repeated kills pile them up (a
// half-written MP4 each). A HeldTemporary keeps an flock(2) on its file or folder for as long as it
// lives; the kernel drops it when the process dies, so a later writer of the same output can remove
// what no one holds.
#pragma once
#include <chrono>
#include <string>

namespace imuposer {

class HeldTemporary {
 public:
  enum class Kind { file, folder };
  // Creates a fresh temporary for `path` (temporary_path_for's name; an empty file or an empty
  // folder) and holds it. InputError "PATH: cannot create a temporary (reason)" otherwise.
  HeldTemporary(const std::string& path, Kind kind);
  HeldTemporary(const HeldTemporary&) = delete;
  HeldTemporary& operator=(const HeldTemporary&) = delete;
  // Releases the hold; the temporary itself stays (renamed into place, or removed, by its owner).
  ~HeldTemporary();

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// Removes those of temporaries_of(path) that no process holds and that have not been modified for
// `min_age`: what killed runs left. The age guards the moment between a temporary's creation and
// its hold, and file systems whose flocks are local to one host (a run on another host keeps
// modifying what it writes). Where a hold cannot be tested (ENOLCK, EBADF on NFS) nothing is removed.
void remove_abandoned_temporaries_of(const std::string& path,
                                     std::chrono::seconds min_age = std::chrono::minutes(10));

}  // namespace imuposer
