#include "app/batch_queue.hpp"

#include <algorithm>

namespace apfsim::app {

BatchQueue::BatchQueue(const std::vector<size_t>& group_of) : group_of_(group_of) {
  size_t n = 0;
  for (const size_t g : group_of) n = std::max(n, g + 1);
  groups_.resize(n);
  for (size_t t = 0; t < group_of.size(); ++t) groups_[group_of[t]].runs.push_back(t);
}

bool BatchQueue::before(const Group& a, size_t ia, const Group& b, size_t ib) {
  // Untimed groups first (their cost is unknown), fewest started first among
  // them, so that each group's first run starts before any group's second.
  if ((a.timed == 0) != (b.timed == 0)) return a.timed == 0;
  if (a.timed == 0) return a.started != b.started ? a.started < b.started : ia < ib;
  const double ma = a.wall_s / static_cast<double>(a.timed);
  const double mb = b.wall_s / static_cast<double>(b.timed);
  return ma != mb ? ma > mb : ia < ib;
}

std::optional<size_t> BatchQueue::next() {
  std::lock_guard<std::mutex> l(mu_);
  size_t best = groups_.size();
  for (size_t g = 0; g < groups_.size(); ++g) {
    if (groups_[g].started == groups_[g].runs.size()) continue;
    if (best == groups_.size() || before(groups_[g], g, groups_[best], best)) best = g;
  }
  if (best == groups_.size()) return std::nullopt;
  Group& g = groups_[best];
  return g.runs[g.started++];
}

void BatchQueue::finished(size_t t, double wall_s) {
  std::lock_guard<std::mutex> l(mu_);
  if (t >= group_of_.size() || !(wall_s >= 0)) return;
  Group& g = groups_[group_of_[t]];
  ++g.timed;
  g.wall_s += wall_s;
}

}  // namespace apfsim::app
