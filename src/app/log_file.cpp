#include "app/log_file.hpp"

#include <cerrno>
#include <cstring>

namespace apfsim::app {

namespace {
constexpr std::size_t kFlushBytes = 1u << 20;
}

LogCsvFile::LogCsvFile(std::string path, int stride)
    : path_(std::move(path)), tmp_(path_ + ".tmp"), stride_(stride < 1 ? 1 : stride) {}

LogCsvFile::~LogCsvFile() {
  if (f_ != nullptr) {
    std::fclose(f_);
    std::remove(tmp_.c_str());
  }
}

void LogCsvFile::fail(const std::string& what) {
  if (error_.empty()) error_ = tmp_ + ": " + what + ": " + std::strerror(errno);
}

void LogCsvFile::begin(const std::vector<std::string>& diagnostic_names) {
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (f_ == nullptr) {
    fail("cannot create");
    return;
  }
  buf_ = log_csv_header(diagnostic_names);
  buf_.reserve(kFlushBytes + 1024);
}

void LogCsvFile::flush() {
  if (f_ != nullptr && !buf_.empty() && std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size()) {
    fail("write failed");
  }
  buf_.clear();
}

void LogCsvFile::add(const LogRow& row) {
  if (rows_++ % stride_ == 0) {
    buf_ += log_csv_row(row);
    has_last_ = false;
    if (buf_.size() >= kFlushBytes) flush();
  } else {
    last_ = row;
    has_last_ = true;
  }
}

bool LogCsvFile::finish(std::string* error) {
  if (has_last_) buf_ += log_csv_row(last_);
  has_last_ = false;
  flush();
  if (f_ != nullptr) {
    if (std::fclose(f_) != 0) fail("close failed");
    f_ = nullptr;
    if (error_.empty() && std::rename(tmp_.c_str(), path_.c_str()) != 0) fail("cannot rename to " + path_);
    if (!error_.empty()) std::remove(tmp_.c_str());
  } else if (error_.empty()) {
    error_ = tmp_ + ": never opened (the flight did not start)";
  }
  if (!error_.empty()) *error = error_;
  return error_.empty();
}

}  // namespace apfsim::app
