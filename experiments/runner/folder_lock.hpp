#pragma once
// One writer per output folder: an advisory lock (flock(2)) on the folder itself, so no lock
// file is left behind. The kernel drops the lock when its holder ends, however it ends (kill -9
// included), so a killed run never blocks the next one.
#include <string>

namespace cti {

class OutputFolderLock {
 public:
  // Takes the lock on `dir`, an existing folder, without waiting. Throws std::runtime_error
  // naming the folder when it cannot be opened or when another process holds the lock.
  explicit OutputFolderLock(const std::string& dir);
  ~OutputFolderLock();
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;

  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  int fd_ = -1;
};

}  // namespace cti
