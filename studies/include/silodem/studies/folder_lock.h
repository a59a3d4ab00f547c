#pragma once
// One silodem session at a time in a run folder.
#include <cerrno>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "silodem/studies/state_file.h"

namespace silodem::studies {

// One session at a time in a run folder: an advisory lock on the folder itself, which the
// kernel drops however the process ends (SIGKILL included), so it never goes stale.
class FolderLock {
 public:
  // Throws StateFileError when another process holds the folder.
  explicit FolderLock(const std::string& dir) {
    fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ >= 0 && ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      ::close(fd_);
      fd_ = -1;
      if (e == EWOULDBLOCK)
        throw StateFileError(dir + ": another silodem process is running in this folder; wait for it or stop it first");
    }
  }
  // Whether another process holds dir's lock now (false when dir cannot be opened).
  static bool heldElsewhere(const std::string& dir) {
    try {
      FolderLock probe(dir);
      return false;
    } catch (const StateFileError&) {
      return true;
    }
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace silodem::studies
