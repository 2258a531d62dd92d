#include "experiments/runner/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace cti {

OutputFolderLock::OutputFolderLock(const std::string& dir) : dir_(dir) {
  // O_CLOEXEC: a program the holder starts (figures.py) does not inherit the lock and cannot
  // keep it after the holder ends.
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(fmt::format("cannot open folder {}: {}", dir, std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw std::runtime_error(fmt::format(
          "another `cti run` is writing {} (it holds the folder's lock until it ends): wait for it to finish, or "
          "give another --out folder",
          dir));
    throw std::runtime_error(fmt::format("cannot lock folder {}: {}", dir, std::strerror(err)));
  }
}

OutputFolderLock::~OutputFolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace cti
