#include "app/files.hpp"

#include <cstdio>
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

}  // namespace apfsim::app
