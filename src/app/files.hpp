// File output helpers: atomic writes (temporary name, then rename) so a
// killed run never leaves a truncated file behind.
#pragma once

#include <string>

namespace apfsim::app {

// Writes `content` to `path` through `path.tmp` + rename. False on failure
// with `error` set.
bool write_file_atomic(const std::string& path, const std::string& content, std::string* error);

// Creates the directory and its parents. False with `error` on failure.
bool make_dirs(const std::string& path, std::string* error);

// An exclusive lock on an output directory, held while a run writes into it
// (flock on DIR/.apfsim.lock, which is removed when the lock is released):
// a second apfsim process that asks for the same directory fails at once.
// Released by the destructor; the kernel also releases it if the process dies.
class DirLock {
 public:
  DirLock() = default;
  ~DirLock() { release(); }
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  // False with `error` = "<dir>: ..." when another process holds it or the
  // lock file cannot be made.
  bool acquire(const std::string& dir, std::string* error);
  void release();

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace apfsim::app
