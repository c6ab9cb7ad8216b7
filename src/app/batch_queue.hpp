// The order in which a batch's free workers take its pending runs.
//
// A batch's runs differ in cost by an order of magnitude (a stalled run flies
// until its time limit, a collision ends in a second), and a run cannot be
// split, so the last long run to start sets the batch's wall time. The queue
// therefore starts long runs first (longest processing time first), with the
// cost of a run estimated online from its group (one scenario with one
// method): a group none of whose runs has finished yet counts as the longest,
// so that every group is timed early; after that, the group with the largest
// mean wall time per finished run goes next. Within a group, runs start in
// the batch's canonical order (seed order).
//
// The order changes nothing a run writes: every run is its own seeded world,
// and the batch's rows are kept in the canonical order whatever the order in
// which they finish.
#pragma once

#include <cstddef>
#include <mutex>
#include <optional>
#include <vector>

namespace apfsim::app {

class BatchQueue {
 public:
  // group_of[t] is the group of pending run t; groups are numbered from 0.
  explicit BatchQueue(const std::vector<size_t>& group_of);

  // The pending run to start now (an index t into group_of), or nothing when
  // every run has been started. Thread-safe.
  std::optional<size_t> next();
  // Run t, returned by next(), finished after wall_s seconds. Thread-safe.
  void finished(size_t t, double wall_s);

 private:
  struct Group {
    std::vector<size_t> runs;  // pending runs, in canonical order
    size_t started = 0;        // runs[0 .. started) have been handed out
    size_t timed = 0;          // finished runs
    double wall_s = 0;         // their total wall time
  };
  // True if group a should start before group b (both have runs left).
  static bool before(const Group& a, size_t ia, const Group& b, size_t ib);

  std::mutex mu_;
  std::vector<Group> groups_;
  std::vector<size_t> group_of_;
};

}  // namespace apfsim::app
