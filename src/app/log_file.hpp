// log.csv written as the flight goes (a LogSink, flight.hpp): the rows are
// formatted into a buffer and appended to DIR/log.csv.tmp, which finish()
// renames to DIR/log.csv. A run killed mid-flight leaves log.csv.tmp, never
// a partial log.csv; an unfinished file is removed by the destructor.
#pragma once

#include "app/flight.hpp"

#include <cstdio>
#include <string>

namespace apfsim::app {

class LogCsvFile : public LogSink {
 public:
  // Keeps every stride-th row and always the last (report.hpp log_stride_for).
  LogCsvFile(std::string path, int stride);
  ~LogCsvFile() override;
  LogCsvFile(const LogCsvFile&) = delete;
  LogCsvFile& operator=(const LogCsvFile&) = delete;

  void begin(const std::vector<std::string>& diagnostic_names) override;
  void add(const LogRow& row) override;
  // Writes the last row (if the stride skipped it), closes and renames.
  // False with *error ("<path>: <reason>") if any write failed.
  bool finish(std::string* error);

 private:
  void flush();
  void fail(const std::string& what);

  std::string path_, tmp_;
  long stride_ = 1;
  std::FILE* f_ = nullptr;
  std::string buf_;
  long rows_ = 0;
  bool has_last_ = false;
  LogRow last_;
  std::string error_;
};

}  // namespace apfsim::app
