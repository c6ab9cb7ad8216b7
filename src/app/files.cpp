#include "app/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace apfsim::app {

bool write_file_atomic(const std::string& path, const std::string& content, std::string* error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      *error = path + ": cannot be written";
      return false;
    }
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      *error = path + ": write failed";
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    *error = path + ": rename failed: " + ec.message();
    return false;
  }
  return true;
}

bool make_dirs(const std::string& path, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec || !std::filesystem::is_directory(path)) {
    *error = path + ": cannot create directory" + (ec ? ": " + ec.message() : "");
    return false;
  }
  return true;
}

bool DirLock::acquire(const std::string& dir, std::string* error) {
  release();
  const std::string path = dir + "/.apfsim.lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = dir + ": cannot create the lock file .apfsim.lock: " + std::strerror(errno);
    return false;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd);
    *error = e == EWOULDBLOCK ? dir + ": another apfsim process is writing into this directory"
                              : dir + ": cannot lock the directory: " + std::strerror(e);
    return false;
  }
  fd_ = fd;
  path_ = path;
  return true;
}

void DirLock::release() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still holding the lock: no other process can be holding it
  ::close(fd_);
  fd_ = -1;
}

}  // namespace apfsim::app
