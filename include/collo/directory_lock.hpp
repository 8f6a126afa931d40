// SPDX-License-Identifier: MIT
#pragma once
// An exclusive lock on an output path for the whole of a run, so that two runs never write the
// same directory at once (the second would delete the first's staging, or both would commit).
//
//   collo::PathLock lock("runs/1.5");  // holds runs/1.5.lock, or throws: another run holds it
//
// The lock is flock(2) on `<path>.lock`, a file beside the path, taken without waiting: a second
// run refuses at once, with the pid the holder wrote into the file. The kernel drops the lock
// when the holder's process ends however it ends (SIGKILL included), so a killed run never leaves
// a lock that blocks the next one; the file it leaves behind is taken over by the next run. The
// holder removes the file when it is done. The lock belongs to the open file, so forked children
// share it while they live (the isolated solves); it is not passed on through exec (O_CLOEXEC).
//
// Where flock is missing (not POSIX) the lock does nothing.

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <source_location>
#include <string>
#include <system_error>

#include "collo/error.hpp"

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#define COLLO_HAS_FLOCK 1
#endif

namespace collo {

/// An exclusive, non-blocking lock on `path` for this object's lifetime (see the opening
/// comment): `<path>.lock` beside it, holding the holder's pid.
class PathLock {
 public:
  /// Takes the lock or throws collo::Error naming `option`, the path and the holder's pid.
  /// Creates the parent directories if needed (the lock file lives there).
  explicit PathLock(std::string path, std::string option = "output directory",
                    std::source_location where = std::source_location::current()) {
    while (path.size() > 1 && path.back() == '/') path.pop_back();
    COLLO_CHECK_AT(where, !path.empty(), option << " is empty (expected a path)");
    lock_path_ = path + ".lock";
#if defined(COLLO_HAS_FLOCK)
    std::error_code ec;
    const std::filesystem::path parent = std::filesystem::absolute(lock_path_).parent_path();
    std::filesystem::create_directories(parent, ec);
    COLLO_CHECK_AT(where, !ec && std::filesystem::is_directory(parent),
                   option << " '" << path << "': cannot create output directory '"
                          << parent.string() << "' for its lock file ("
                          << (ec ? ec.message() : "not a directory") << ")");
    // A holder removes the file as it finishes: a lock taken on a file that was removed (or
    // replaced) meanwhile is on the wrong file, so it is taken again on the one at the path.
    for (int attempt = 0; attempt < 100; ++attempt) {
      fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      COLLO_CHECK_AT(where, fd_ >= 0,
                     option << " '" << path << "': cannot open its lock file '" << lock_path_
                            << "' (" << std::strerror(errno) << ")");
      int rc;
      do rc = ::flock(fd_, LOCK_EX | LOCK_NB);
      while (rc != 0 && errno == EINTR);
      if (rc != 0) {
        const int err = errno;
        const std::string holder = read_holder();
        ::close(fd_);
        fd_ = -1;
        COLLO_CHECK_AT(where, err != EWOULDBLOCK,
                       option << " '" << path << "' is in use: another run"
                              << (holder.empty() ? "" : " (pid " + holder + ")") << " holds '"
                              << lock_path_
                              << "' (expected one run at a time per directory; wait for it to "
                                 "end, or choose another path)");
        COLLO_CHECK_AT(where, false,
                       option << " '" << path << "': cannot lock '" << lock_path_ << "' ("
                              << std::strerror(err) << ")");
      }
      struct stat held {
      }, named{};
      if (::fstat(fd_, &held) == 0 && ::stat(lock_path_.c_str(), &named) == 0 &&
          held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
        owner_ = ::getpid();
        const std::string pid = std::to_string(owner_) + "\n";
        if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, pid.data(), pid.size(), 0);
        return;
      }
      ::close(fd_);
      fd_ = -1;
    }
    COLLO_CHECK_AT(where, false,
                   option << " '" << path << "': its lock file '" << lock_path_
                          << "' kept being replaced (expected one run at a time per directory)");
#else
    (void)where;
#endif
  }
  ~PathLock() {
#if defined(COLLO_HAS_FLOCK)
    if (fd_ < 0) return;
    // Only the process that took it removes the file (a forked child's copy just closes).
    if (::getpid() == owner_) ::unlink(lock_path_.c_str());
    ::close(fd_);
#endif
  }
  PathLock(const PathLock&) = delete;
  PathLock& operator=(const PathLock&) = delete;

  /// The lock file, `<path>.lock`.
  const std::string& lock_file() const { return lock_path_; }

 private:
  std::string read_holder() const {
    std::string text;
#if defined(COLLO_HAS_FLOCK)
    char buffer[32] = {};
    const ssize_t n = ::pread(fd_, buffer, sizeof buffer - 1, 0);
    for (ssize_t i = 0; i < n && buffer[i] >= '0' && buffer[i] <= '9'; ++i) text += buffer[i];
#endif
    return text;
  }

  std::string lock_path_;
  int fd_ = -1;
  long owner_ = -1;
};

}  // namespace collo
