// BatchQueue: which pending run a free worker starts next (app/batch_queue.hpp).
#include "app/batch_queue.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>

using apfsim::app::BatchQueue;

namespace {

// Flies the runs (cost[t] seconds each, group group_of[t]) on `workers`
// simulated workers, each taking its next run from the queue as soon as it is
// free; returns the time the last run ends and fills the start order.
double makespan(const std::vector<size_t>& group_of, const std::vector<double>& cost, int workers,
                std::vector<size_t>* order) {
  BatchQueue q(group_of);
  struct Busy {
    double end;
    size_t t;
  };
  std::vector<Busy> busy;
  double now = 0, last = 0;
  auto start = [&]() {
    const auto t = q.next();
    if (!t) return false;
    order->push_back(*t);
    busy.push_back({now + cost[*t], *t});
    return true;
  };
  for (int w = 0; w < workers && start(); ++w) {
  }
  while (!busy.empty()) {
    auto it = std::min_element(busy.begin(), busy.end(), [](const Busy& a, const Busy& b) { return a.end < b.end; });
    const Busy b = *it;
    busy.erase(it);
    now = last = b.end;
    q.finished(b.t, cost[b.t]);
    start();
  }
  return last;
}

// The batch's canonical order for 8 seeds of one scenario with two methods:
// seed-major, so the groups alternate.
std::vector<size_t> two_groups(size_t seeds) {
  std::vector<size_t> g;
  for (size_t s = 0; s < seeds; ++s) {
    g.push_back(0);
    g.push_back(1);
  }
  return g;
}

}  // namespace

TEST(BatchQueue, EveryRunStartsExactlyOnceInSeedOrderWithinItsGroup) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const size_t n = 1 + rng() % 40, groups = 1 + rng() % 5;
    std::vector<size_t> group_of(n);
    std::vector<double> cost(n);
    for (size_t t = 0; t < n; ++t) {
      group_of[t] = rng() % groups;
      cost[t] = 0.01 + (rng() % 1000) / 100.0;
    }
    std::vector<size_t> order;
    makespan(group_of, cost, 1 + static_cast<int>(rng() % 4), &order);
    ASSERT_EQ(order.size(), n);
    EXPECT_EQ(std::set<size_t>(order.begin(), order.end()).size(), n);
    for (size_t g = 0; g < groups; ++g) {
      std::vector<size_t> in_g;
      for (size_t t : order) {
        if (group_of[t] == g) in_g.push_back(t);
      }
      EXPECT_TRUE(std::is_sorted(in_g.begin(), in_g.end())) << "group " << g;
    }
  }
}

TEST(BatchQueue, EachGroupsFirstRunStartsBeforeAnyGroupsSecond) {
  const std::vector<size_t> group_of = {0, 0, 0, 1, 1, 2};
  BatchQueue q(group_of);
  EXPECT_EQ(q.next(), 0u);
  EXPECT_EQ(q.next(), 3u);
  EXPECT_EQ(q.next(), 5u);
  EXPECT_EQ(q.next(), 1u);  // nothing timed yet: the fewest started, then the first group
  EXPECT_EQ(q.next(), 4u);
  EXPECT_EQ(q.next(), 2u);
  EXPECT_EQ(q.next(), std::nullopt);
}

TEST(BatchQueue, TheSlowestGroupGoesFirstOnceTimed) {
  const std::vector<size_t> group_of = {0, 1, 2, 0, 1, 2, 0, 1, 2};
  BatchQueue q(group_of);
  EXPECT_EQ(q.next(), 0u);
  EXPECT_EQ(q.next(), 1u);
  EXPECT_EQ(q.next(), 2u);
  q.finished(0, 1.0);
  q.finished(1, 5.0);
  // Group 2 is untimed and has started a run: it still counts as the longest.
  EXPECT_EQ(q.next(), 5u);
  q.finished(2, 0.5);
  EXPECT_EQ(q.next(), 4u);  // group 1, 5 s a run
  EXPECT_EQ(q.next(), 7u);
  EXPECT_EQ(q.next(), 3u);  // group 0, 1 s
  EXPECT_EQ(q.next(), 6u);
  EXPECT_EQ(q.next(), 8u);  // group 2, 0.5 s
  EXPECT_EQ(q.next(), std::nullopt);
  q.finished(99, 1.0);  // not a run: ignored
  q.finished(3, -1.0);  // not a duration: ignored
}

// The case of tools/bench.sh's batch: 8 seeds, a method that stalls until its
// time limit (1.6 s a run) beside one that ends early (0.1-0.43 s). In the
// canonical order the two workers end 1.43 s apart (the figures of a run of
// random_forest, 2026-12-17), the later at 8.445 s; longest first, 0.41 s
// apart, the later at 7.939 s, within one short run of an even split.
TEST(BatchQueue, LongRunsFirstBalancesTwoWorkers) {
  const std::vector<size_t> group_of = two_groups(8);
  const double s[8] = {0.119, 0.211, 0.124, 0.295, 0.422, 0.406, 0.097, 0.425};
  const double l[8] = {1.652, 1.654, 1.629, 1.792, 1.487, 1.854, 1.606, 1.689};
  std::vector<double> cost;
  for (int i = 0; i < 8; ++i) {
    cost.push_back(s[i]);
    cost.push_back(l[i]);
  }
  const double total = std::accumulate(cost.begin(), cost.end(), 0.0);
  std::vector<size_t> order;
  const double t = makespan(group_of, cost, 2, &order);
  EXPECT_LE(t, total / 2 + *std::max_element(s, s + 8));
  // The canonical order, for comparison: worker by worker, as the fixed queue did.
  double w[2] = {0, 0};
  for (double c : cost) *std::min_element(w, w + 2) += c;
  EXPECT_NEAR(*std::max_element(w, w + 2), 8.445, 1e-9);
  EXPECT_NEAR(t, 7.939, 1e-9);
}
