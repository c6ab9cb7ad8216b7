// core/motion.hpp and pose_at: closed-form positions of moving obstacles,
// literal expected values for every mode, and a seeded property sweep.
#include "core/geometry.hpp"
#include "core/motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace apfsim {
namespace {

void expect_vec_eq(const Vec3& a, const Vec3& b) {
  EXPECT_EQ(a.x(), b.x());
  EXPECT_EQ(a.y(), b.y());
  EXPECT_EQ(a.z(), b.z());
}

void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}

// The 3-4-5 path: start (0, 0, 0) -> (3, 0, 0) -> (3, 4, 0); open length 7,
// closed length 12 (the way back to the start is 5 m).
ObstacleMotion path_345(ObstacleMotion::Mode mode, double speed_mps, double start_time_s = 0.0) {
  ObstacleMotion m;
  m.kind = ObstacleMotion::Kind::kPath;
  m.path_W_m = {Vec3(3, 0, 0), Vec3(3, 4, 0)};
  m.speed_mps = speed_mps;
  m.mode = mode;
  m.start_time_s = start_time_s;
  return m;
}

TEST(ObstacleMotion, GivenStaticWhenEvaluatedAtAnyTimeThenAtTheStart) {
  const ObstacleMotion m;
  EXPECT_FALSE(m.moving());
  const Vec3 start(1, 2, 3);
  for (double t : {-5.0, 0.0, 1.0, 1e6}) expect_vec_eq(position_at(m, start, t), start);
}

TEST(ObstacleMotion, GivenVelocityWhenBeforeAndAfterStartTimeThenWaitsThenMovesLinearly) {
  ObstacleMotion m;
  m.kind = ObstacleMotion::Kind::kVelocity;
  m.velocity_W_mps = Vec3(1, 2, 0);
  m.start_time_s = 2.0;
  EXPECT_TRUE(m.moving());
  const Vec3 start(1, 1, 1);
  expect_vec_eq(position_at(m, start, -1.0), start);
  expect_vec_eq(position_at(m, start, 0.0), start);
  expect_vec_eq(position_at(m, start, 2.0), start);
  expect_vec_eq(position_at(m, start, 5.0), Vec3(4, 7, 1));
  expect_vec_eq(position_at(m, start, 1002.0), Vec3(1001, 2001, 1));
}

TEST(ObstacleMotion, GivenPathOnceWhenEvaluatedThenAlongThePolylineAndStopsAtTheEnd) {
  const ObstacleMotion m = path_345(ObstacleMotion::Mode::kOnce, 1.0, 1.0);
  const Vec3 o = Vec3::Zero();
  expect_vec_eq(position_at(m, o, 0.0), o);              // before start_time
  expect_vec_eq(position_at(m, o, 1.0), o);              // at start_time
  expect_vec_eq(position_at(m, o, 2.5), Vec3(1.5, 0, 0));
  expect_vec_eq(position_at(m, o, 4.0), Vec3(3, 0, 0));  // exactly at the corner
  expect_vec_eq(position_at(m, o, 6.0), Vec3(3, 2, 0));
  expect_vec_eq(position_at(m, o, 8.0), Vec3(3, 4, 0));  // exactly at the end
  expect_vec_eq(position_at(m, o, 9.0), Vec3(3, 4, 0));
  expect_vec_eq(position_at(m, o, 1e6), Vec3(3, 4, 0));
}

TEST(ObstacleMotion, GivenPathLoopWhenEvaluatedThenBackToTheStartAndRepeats) {
  const ObstacleMotion m = path_345(ObstacleMotion::Mode::kLoop, 2.0);
  const Vec3 o = Vec3::Zero();
  expect_vec_eq(position_at(m, o, 1.5), Vec3(3, 0, 0));    // s = 3: first corner
  expect_vec_eq(position_at(m, o, 3.5), Vec3(3, 4, 0));    // s = 7: last point
  expect_vec_eq(position_at(m, o, 4.75), Vec3(1.5, 2, 0)); // s = 9.5: half way back
  expect_vec_eq(position_at(m, o, 6.0), o);                // s = 12: the start again
  expect_vec_eq(position_at(m, o, 6.5), Vec3(1, 0, 0));
  expect_vec_eq(position_at(m, o, 6000.0 + 1.5), Vec3(3, 0, 0));  // 1000 periods later
  expect_vec_eq(position_at(m, o, 6000.0 + 4.75), Vec3(1.5, 2, 0));
}

TEST(ObstacleMotion, GivenPathPingpongWhenEvaluatedThenReversesAtEitherEnd) {
  const ObstacleMotion m = path_345(ObstacleMotion::Mode::kPingpong, 1.0);
  const Vec3 o = Vec3::Zero();
  expect_vec_eq(position_at(m, o, 3.0), Vec3(3, 0, 0));    // corner going out
  expect_vec_eq(position_at(m, o, 7.0), Vec3(3, 4, 0));    // far end
  expect_vec_eq(position_at(m, o, 9.0), Vec3(3, 2, 0));    // on the way back
  expect_vec_eq(position_at(m, o, 11.0), Vec3(3, 0, 0));   // corner going back
  expect_vec_eq(position_at(m, o, 12.5), Vec3(1.5, 0, 0));
  expect_vec_eq(position_at(m, o, 14.0), o);               // back at the start
  expect_vec_eq(position_at(m, o, 15.0), Vec3(1, 0, 0));   // and out again
  expect_vec_eq(position_at(m, o, 1400.0 + 9.0), Vec3(3, 2, 0));  // 100 periods later
}

TEST(ObstacleMotion, GivenZeroLengthSegmentsWhenEvaluatedThenFiniteAndSkipped) {
  ObstacleMotion m;
  m.kind = ObstacleMotion::Kind::kPath;
  m.path_W_m = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 0, 0), Vec3(2, 2, 0), Vec3(2, 2, 0)};
  m.speed_mps = 1.0;
  const Vec3 o = Vec3::Zero();
  for (auto mode : {ObstacleMotion::Mode::kOnce, ObstacleMotion::Mode::kLoop, ObstacleMotion::Mode::kPingpong}) {
    m.mode = mode;
    expect_vec_eq(position_at(m, o, 0.5), Vec3(0.5, 0, 0));
    expect_vec_eq(position_at(m, o, 2.0), Vec3(2, 0, 0));
    expect_vec_eq(position_at(m, o, 3.0), Vec3(2, 1, 0));
    expect_vec_eq(position_at(m, o, 4.0), Vec3(2, 2, 0));
    for (double t = 0.0; t < 20.0; t += 0.125) EXPECT_TRUE(position_at(m, o, t).allFinite()) << t;
  }
  // Every point at the start: a path of length zero never leaves it.
  m.path_W_m = {o, o};
  for (auto mode : {ObstacleMotion::Mode::kOnce, ObstacleMotion::Mode::kLoop, ObstacleMotion::Mode::kPingpong}) {
    m.mode = mode;
    for (double t : {0.0, 1.0, 1e3}) expect_vec_eq(position_at(m, o, t), o);
  }
}

TEST(ObstacleMotion, GivenNoSpeedOrNoPathOrZeroVelocityThenNotMovingAndAtTheStart) {
  const Vec3 start(4, 5, 6);
  ObstacleMotion m = path_345(ObstacleMotion::Mode::kLoop, 0.0);
  EXPECT_FALSE(m.moving());
  m.speed_mps = -1.0;
  EXPECT_FALSE(m.moving());
  expect_vec_eq(position_at(m, start, 10.0), start);
  m.speed_mps = std::nan("");
  EXPECT_FALSE(m.moving());
  m.speed_mps = 1.0;
  m.path_W_m.clear();
  EXPECT_FALSE(m.moving());
  expect_vec_eq(position_at(m, start, 10.0), start);
  ObstacleMotion v;
  v.kind = ObstacleMotion::Kind::kVelocity;
  EXPECT_FALSE(v.moving());
}

TEST(ObstacleMotion, GivenShapeWhenPoseAtThenTranslationMovesAndRotationStays) {
  Shape s;
  s.X_WS = pose_from_xyz_rpy(Vec3(1, 2, 3), Vec3(0.1, 0.2, 0.3));
  // Static: X_WS itself, bit for bit.
  EXPECT_TRUE(pose_at(s, 7.0).matrix() == s.X_WS.matrix());
  WorldGeometry w;
  w.obstacles.push_back(s);
  EXPECT_FALSE(has_moving_obstacles(w));
  s.motion.kind = ObstacleMotion::Kind::kVelocity;
  s.motion.velocity_W_mps = Vec3(0, -1, 0.5);
  const Eigen::Isometry3d X = pose_at(s, 2.0);
  EXPECT_TRUE(X.linear() == s.X_WS.linear());
  expect_vec_eq(X.translation(), Vec3(1, 0, 4));
  EXPECT_TRUE(pose_at(s, 0.0).matrix() == s.X_WS.matrix());
  w.obstacles.push_back(s);
  EXPECT_TRUE(has_moving_obstacles(w));
}

// Random paths (with repeated points), modes, speeds and start times.
ObstacleMotion random_path(std::mt19937_64& rng, Vec3* start) {
  std::uniform_real_distribution<double> U(-10.0, 10.0);
  std::uniform_int_distribution<int> points(1, 6), mode(0, 2);
  ObstacleMotion m;
  m.kind = ObstacleMotion::Kind::kPath;
  *start = Vec3(U(rng), U(rng), U(rng));
  const int n = points(rng);
  for (int i = 0; i < n; ++i) {
    if (i > 0 && mode(rng) == 0) {
      m.path_W_m.push_back(m.path_W_m.back());  // a zero-length segment
    } else {
      m.path_W_m.emplace_back(U(rng), U(rng), U(rng));
    }
  }
  m.speed_mps = 0.1 + 0.25 * (U(rng) + 10.0);
  m.mode = static_cast<ObstacleMotion::Mode>(mode(rng));
  m.start_time_s = 0.1 * (U(rng) + 10.0);
  return m;
}

double length(const Vec3& start, const std::vector<Vec3>& path, bool closed) {
  double L = 0.0;
  Vec3 a = start;
  for (const Vec3& b : path) {
    L += (b - a).norm();
    a = b;
  }
  return closed ? L + (start - a).norm() : L;
}

TEST(ObstacleMotion, SeededSweepSpeedBoundedFiniteAndPeriodic) {
  std::mt19937_64 rng(2024);
  const double dt_s = 0.01;
  for (int trial = 0; trial < 200; ++trial) {
    Vec3 start;
    const ObstacleMotion m = random_path(rng, &start);
    const double L_open = length(start, m.path_W_m, false);
    const double L_closed = length(start, m.path_W_m, true);
    Vec3 prev = position_at(m, start, -1.0);
    for (double t = -1.0 + dt_s; t < 40.0; t += dt_s) {
      const Vec3 p = position_at(m, start, t);
      ASSERT_TRUE(p.allFinite()) << "trial " << trial << " t " << t;
      // A chord is never longer than its arc.
      ASSERT_LE((p - prev).norm(), m.speed_mps * dt_s * (1.0 + 1e-9) + 1e-9) << "trial " << trial << " t " << t;
      prev = p;
      if (t < m.start_time_s) {
        ASSERT_EQ(p, start);  // waiting
      } else if (m.mode == ObstacleMotion::Mode::kLoop && L_closed > 0.0) {
        expect_vec_near(position_at(m, start, t + L_closed / m.speed_mps), p, 1e-8);
      } else if (m.mode == ObstacleMotion::Mode::kPingpong && L_open > 0.0) {
        expect_vec_near(position_at(m, start, t + 2.0 * L_open / m.speed_mps), p, 1e-8);
      }
    }
    if (m.mode == ObstacleMotion::Mode::kOnce) {
      expect_vec_eq(position_at(m, start, m.start_time_s + L_open / m.speed_mps + 1.0), m.path_W_m.back());
    }
  }
}

}  // namespace
}  // namespace apfsim
