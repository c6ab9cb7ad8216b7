// The cluster tracker (perception/tracking.hpp): closed-form cases (a
// cluster moving at constant velocity, one at rest, two far apart, one that
// disappears) and a seeded sweep with centroid noise.
#include "perception/tracking.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace apfsim;
using perception::ClusterTracker;

namespace {

PerceivedObstacle at(const Vec3& c, int points = 50) {
  PerceivedObstacle o;
  o.centroid_W_m = c;
  o.nearest_W_m = c;
  o.points = points;
  return o;
}

}  // namespace

TEST(Tracking, GivenClusterAtConstantVelocityThenTheEstimateConverges) {
  ClusterTracker tr;
  const Vec3 v(1.0, -0.5, 0.0);
  for (int k = 0; k <= 30; ++k) {  // 3 s at 10 Hz
    const double t = 0.1 * k;
    std::vector<PerceivedObstacle> c{at(Vec3(5, 2, 1) + t * v)};
    tr.update(t, &c);
    EXPECT_EQ(c[0].track, 0);  // one stable id
    if (k >= 20) {
      EXPECT_LT((c[0].velocity_W_mps - v).norm(), 0.05) << t;
    }
  }
  ASSERT_EQ(tr.tracks().size(), 1u);
  EXPECT_EQ(tr.tracks()[0].updates, 31);
  // Noise-free constant velocity: the filtered centroid is on the line.
  EXPECT_LT((tr.tracks()[0].p_W_m - (Vec3(5, 2, 1) + 3.0 * v)).norm(), 1e-3);
}

TEST(Tracking, GivenClusterAtRestThenZeroVelocityExactly) {
  ClusterTracker tr;
  for (int k = 0; k < 10; ++k) {
    std::vector<PerceivedObstacle> c{at(Vec3(3, 3, 1))};
    tr.update(0.1 * k, &c);
    EXPECT_EQ(c[0].velocity_W_mps, Vec3::Zero());
  }
}

TEST(Tracking, GivenTwoClustersBeyondTheGateThenEachKeepsItsIdWhateverTheOrder) {
  ClusterTracker tr;
  for (int k = 0; k < 20; ++k) {
    const double t = 0.1 * k;
    std::vector<PerceivedObstacle> c{at(Vec3(0, 0, 1) + Vec3(t, 0, 0)), at(Vec3(0, 5, 1) - Vec3(t, 0, 0))};
    if (k % 2) std::swap(c[0], c[1]);  // the clustering's order is not stable
    tr.update(t, &c);
    const int id_lower = c[0].centroid_W_m.y() < 2.5 ? c[0].track : c[1].track;
    const int id_upper = c[0].centroid_W_m.y() < 2.5 ? c[1].track : c[0].track;
    EXPECT_EQ(id_lower, 0);
    EXPECT_EQ(id_upper, 1);
  }
}

TEST(Tracking, GivenClusterThatDisappearsThenTheTrackCoastsThenIsDropped) {
  perception::TrackerConfig cfg;
  cfg.max_misses = 3;
  ClusterTracker tr(cfg);
  std::vector<PerceivedObstacle> c{at(Vec3(1, 1, 1))};
  tr.update(0.0, &c);
  for (int k = 1; k <= 3; ++k) {
    std::vector<PerceivedObstacle> none;
    tr.update(0.1 * k, &none);
    ASSERT_EQ(tr.tracks().size(), 1u) << k;
    EXPECT_EQ(tr.tracks()[0].misses, k);
  }
  std::vector<PerceivedObstacle> none;
  tr.update(0.4, &none);
  EXPECT_TRUE(tr.tracks().empty());
  // A cluster at the old place later is a new track.
  std::vector<PerceivedObstacle> again{at(Vec3(1, 1, 1))};
  tr.update(0.5, &again);
  EXPECT_EQ(again[0].track, 1);
}

TEST(Tracking, GivenClusterBeyondTheGateThenANewTrack) {
  ClusterTracker tr;
  std::vector<PerceivedObstacle> a{at(Vec3(0, 0, 1))};
  tr.update(0.0, &a);
  std::vector<PerceivedObstacle> b{at(Vec3(2.5, 0, 1))};  // gate 2 m
  tr.update(0.1, &b);
  EXPECT_EQ(b[0].track, 1);
}

// Seeded sweep: random constant velocities up to 2 m/s with 0.1 m centroid
// noise; after 3 s the estimate is within 0.5 m/s, never NaN, one id each.
TEST(Tracking, GivenNoisyCentroidsThenVelocityWithinHalfAMetrePerSecond) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::uniform_real_distribution<double> speed(-2.0, 2.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 v(speed(rng), speed(rng), 0.0);
    ClusterTracker tr;
    Vec3 est = Vec3::Zero();
    for (int k = 0; k <= 30; ++k) {
      const double t = 0.1 * k;
      std::vector<PerceivedObstacle> c{at(Vec3(10, 0, 1) + t * v + Vec3(noise(rng), noise(rng), noise(rng)))};
      tr.update(t, &c);
      ASSERT_TRUE(c[0].velocity_W_mps.allFinite());
      ASSERT_EQ(c[0].track, 0) << trial;
      est = c[0].velocity_W_mps;
    }
    EXPECT_LT((est - v).norm(), 0.5) << trial << " v = " << v.transpose();
  }
}
