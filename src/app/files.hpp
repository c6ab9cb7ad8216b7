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

}  // namespace apfsim::app
