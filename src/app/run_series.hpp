// The logged series a run's images are drawn from (report.cpp), held within
// a bounded size whatever the run's length: the loop keeps every control
// tick while there are fewer than kCapacity, and beyond that drops every
// other kept row and doubles its step, so a run holds at most kCapacity rows
// (2621 s at 100 Hz before the first halving) and always its last one. The
// images of longer runs are drawn at the coarser step; log.csv keeps every
// row (or every --log-rate row), streamed to its file (flight.hpp LogSink).
#pragma once

#include "core/geometry.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace apfsim::app {

struct LogRow;

struct RunSeries {
  std::vector<double> t_s;
  std::vector<Vec3> p_W_m, rpy_rad;
  std::vector<Vec3> f_t;
  std::vector<double> f_t_norm;
  std::vector<std::uint8_t> active;

  void push(const LogRow& r);
  std::size_t size() const { return t_s.size(); }
  // Keeps the rows at even positions (0, 2, 4, ...).
  void halve();
};

class BoundedSeries {
 public:
  static constexpr std::size_t kCapacity = std::size_t{1} << 18;
  // capacity: rounded up to an even number of at least 2.
  explicit BoundedSeries(std::size_t capacity = kCapacity) : capacity_(capacity < 2 ? 2 : capacity + capacity % 2) {}
  void add(const LogRow& r);
  // The kept rows and, when it was not kept, the last row added.
  RunSeries finish() &&;
  std::size_t step() const { return step_; }

 private:
  std::size_t capacity_;
  std::size_t step_ = 1;  // rows kept: every step-th added
  std::size_t added_ = 0;
  RunSeries kept_;
  // The last row added, when it was not kept.
  bool has_last_ = false;
  double last_t_s_ = 0.0, last_f_t_norm_ = 0.0;
  Vec3 last_p_W_m_, last_rpy_rad_, last_f_t_;
  std::uint8_t last_active_ = 0;
};

}  // namespace apfsim::app
