// Moving obstacles in the loop (issue #13): the physics, the LiDAR, the
// clearance metric and obstacles.csv all see the obstacle at its
// closed-form pose. Paired: flown blind the crossing pole is hit, with the
// sensor and the modified APF it is avoided.
#include "app/moving_view.hpp"
#include "sim/clearance.hpp"
#include "test_util.hpp"

#include <cmath>

using namespace apfsim;

namespace {

scenario::Scenario crossing(const std::vector<scenario::Override>& ov = {}) {
  return test::load("scenarios/d1_crossing.yaml", ov);
}

}  // namespace

TEST(MovingObstacles, CrossingPoleFlownBlindShouldCrash) {
  const auto r = test::fly(crossing({{"sensor.enabled", "false"}}), app::Method::kModified);
  EXPECT_EQ(r.summary.status, app::RunStatus::kCollision);
  EXPECT_EQ(r.summary.collision_obstacle, 0);
  // Where the planned vehicle meets the pole: x about 20 m, t about 10-12 s.
  EXPECT_NEAR(r.log.back().p_W_m.x(), 19.0, 1.5);
  EXPECT_GT(r.summary.sim_time_s, 9.0);
  EXPECT_LT(r.summary.sim_time_s, 12.0);
}

TEST(MovingObstacles, CrossingPoleWithModifiedApfShouldAvoid) {
  const auto r = test::fly(crossing(), app::Method::kModified);
  EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal);
  ASSERT_TRUE(r.summary.min_clearance_m.has_value());
  EXPECT_GT(*r.summary.min_clearance_m, 1.0);
  EXPECT_GT(r.summary.apf_activations, 0);
}

// The static pole where the moving one starts is never in the way: the
// clearance the run reports is measured to the pole where it is at each tick.
TEST(MovingObstacles, ClearanceIsMeasuredToThePoleWhereItIsAtEachTick) {
  const auto s = crossing({{"sensor.enabled", "false"}});
  const auto r = test::fly(s, app::Method::kModified);
  const WorldGeometry w = s.world();
  ASSERT_GT(r.log.size(), 500u);
  for (size_t i = 0; i < r.log.size(); i += 97) {
    const app::LogRow& row = r.log[i];
    // The pole's axis at t: (20, -6 + 0.5 t); the vehicle is within its height.
    const Vec2 axis(20.0, -6.0 + 0.5 * row.t_s);
    const double expected = (row.p_W_m.head<2>() - axis).norm() - 1.0;
    EXPECT_NEAR(row.clearance_m, expected, 1e-4) << "t = " << row.t_s;  // log rows hold the double
    EXPECT_NEAR(row.clearance_m, sim::distance_to_obstacles_m(w, row.p_W_m, row.t_s), 1e-12);
  }
}

TEST(MovingObstacles, ObstacleLogIsTenHertzAtTheClosedFormPosition) {
  const auto r = test::fly(crossing({{"sensor.enabled", "false"}}), app::Method::kModified);
  ASSERT_GT(r.obstacle_log.size(), 50u);
  for (size_t i = 0; i < r.obstacle_log.size(); ++i) {
    const app::ObstacleSample& o = r.obstacle_log[i];
    EXPECT_NEAR(o.t_s, 0.1 * static_cast<double>(i), 1e-9);
    EXPECT_EQ(o.obstacle, 0);
    EXPECT_EQ(o.p_W_m, Vec3(20.0, -6.0 + 0.5 * o.t_s, 4.0)) << o.t_s;
  }
  const std::string csv = app::obstacles_csv(r.obstacle_log);
  EXPECT_EQ(csv.substr(0, csv.find('\n', 30) + 1), "t_s,obstacle,x_m,y_m,z_m\n0.00,0,20,-6,4\n");
}

TEST(MovingObstacles, StaticWorldWritesNoObstacleLog) {
  const auto r = test::fly(test::load("tests/app/scenarios/free_3d.yaml"), app::Method::kModified);
  EXPECT_TRUE(r.obstacle_log.empty());
}

namespace {

Shape sphere_moving_along_x(double x0, double vx) {
  Shape s;
  s.kind = Shape::Kind::kSphere;
  s.radius_m = 1.0;
  s.X_WS.translation() = Vec3(x0, 0, 2);
  s.motion.kind = ObstacleMotion::Kind::kVelocity;
  s.motion.velocity_W_mps = Vec3(vx, 0, 0);
  return s;
}

}  // namespace

TEST(MovingView, WorldAtTimePlacesTheMovingObstaclesAndLeavesTheStaticOnes) {
  WorldGeometry w;
  w.obstacles.push_back(sphere_moving_along_x(-10.0, 2.0));
  w.obstacles.push_back(sphere_moving_along_x(5.0, 0.0));  // velocity 0: static
  const WorldGeometry at = app::world_at_time(w, 3.0);
  EXPECT_EQ(at.obstacles[0].X_WS.translation(), Vec3(-4, 0, 2));
  EXPECT_FALSE(at.obstacles[0].motion.moving());
  EXPECT_EQ(at.obstacles[1].X_WS.translation(), Vec3(5, 0, 2));
}

TEST(MovingView, SweptHasOneFootprintPerTenthOfASecondOfEachMovingObstacle) {
  WorldGeometry w;
  w.obstacles.push_back(sphere_moving_along_x(-10.0, 2.0));
  w.obstacles.push_back(sphere_moving_along_x(5.0, 0.0));
  const WorldGeometry swept = app::swept_obstacles(w, 10.0);
  ASSERT_EQ(swept.obstacles.size(), 101u);  // 0, 0.1, ..., 10 s; the static one is left out
  EXPECT_EQ(swept.obstacles.front().X_WS.translation(), Vec3(-10, 0, 2));
  EXPECT_EQ(swept.obstacles.back().X_WS.translation(), Vec3(10, 0, 2));
  // A long run is capped, still from 0 to the end.
  const WorldGeometry long_run = app::swept_obstacles(w, 1e4);
  EXPECT_EQ(long_run.obstacles.size(), static_cast<size_t>(app::kSweptSamples + 1));
  EXPECT_EQ(long_run.obstacles.back().X_WS.translation(), Vec3(-10 + 2e4, 0, 2));
  const auto tracks = app::obstacle_tracks(w, 10.0);
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].size(), 101u);
}

// A vehicle hovering at the origin and a sphere passing along x at 1 m/s:
// the closest approach is when the sphere is over the origin, t = 10 s.
TEST(MovingView, MinClearanceMomentIsTheClosestApproachOfTheMovingSphere) {
  WorldGeometry w;
  w.obstacles.push_back(sphere_moving_along_x(-10.0, 1.0));
  std::vector<double> t;
  std::vector<Vec3> p;
  for (int i = 0; i <= 200; ++i) {
    t.push_back(0.1 * i);
    p.push_back(Vec3(0, 3, 2));
  }
  const auto m = app::min_clearance_moment(w, t, p);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->index, 100u);
  EXPECT_NEAR(m->t_s, 10.0, 1e-9);
  EXPECT_NEAR(m->clearance_m, 2.0, 1e-9);
  EXPECT_FALSE(app::min_clearance_moment(WorldGeometry{}, t, p).has_value());
}

// The tracker in the loop: the crossing pole is one track from its first
// scan, and while the vehicle approaches head-on (t in [1, 6] s) its
// estimated velocity is the pole's (0, 0.5, 0) m/s within 5 cm/s. Later,
// as the vehicle swings past, the visible side changes and the centroid,
// hence the estimate, drifts (0.1-0.2 m/s, tracking.hpp's note).
TEST(MovingObstacles, CrossingPoleIsOneTrackWithItsVelocity) {
  const auto r = test::fly(crossing(), app::Method::kModified);
  ASSERT_FALSE(r.track_log.empty());
  int rows = 0;
  for (const app::TrackSample& t : r.track_log) {
    EXPECT_EQ(t.track, 0) << t.t_s;
    if (t.t_s < 1.0 || t.t_s > 6.0) continue;
    ++rows;
    EXPECT_LT((t.v_W_mps.head<2>() - Vec2(0.0, 0.5)).norm(), 0.05) << t.t_s;
  }
  EXPECT_EQ(rows, 51);  // every scan at 10 Hz
  EXPECT_EQ(app::tracks_csv({}), "t_s,track,cx_m,cy_m,cz_m,vx_mps,vy_mps,vz_mps,points\n");
}

// apf.lookahead_s moves the tracked pole along its velocity before the
// forces are evaluated: the forces and the flight differ from the static
// method's, and with no look-ahead the run is the paper's method exactly.
TEST(MovingObstacles, LookaheadChangesTheForcesOnlyWhenSet) {
  const auto base = test::fly(crossing(), app::Method::kModified);
  const auto zero = test::fly(crossing({{"apf.lookahead_s", "0"}}), app::Method::kModified);
  const auto ahead = test::fly(crossing({{"apf.lookahead_s", "2"}}), app::Method::kModified);
  ASSERT_EQ(base.log.size(), zero.log.size());
  for (size_t i = 0; i < base.log.size(); ++i) ASSERT_EQ(base.log[i].f_t, zero.log[i].f_t) << i;
  size_t differ = 0;
  for (size_t i = 0; i < std::min(base.log.size(), ahead.log.size()); ++i) {
    if (base.log[i].f_t != ahead.log[i].f_t) ++differ;
  }
  EXPECT_GT(differ, 100u);
  EXPECT_EQ(ahead.summary.status, app::RunStatus::kReachedGoal);
}

// d2_head_on: a ball coming down the path. Blind, the vehicle meets it
// head-on; with the sensor and the modified APF it goes round it.
TEST(MovingObstacles, HeadOnBallFlownBlindShouldCrash) {
  const auto r = test::fly(test::load("scenarios/d2_head_on.yaml", {{"sensor.enabled", "false"}}),
                           app::Method::kModified);
  EXPECT_EQ(r.summary.status, app::RunStatus::kCollision);
  EXPECT_EQ(r.summary.collision_obstacle, 0);
}

TEST(MovingObstacles, HeadOnBallWithModifiedApfShouldAvoid) {
  const auto r = test::fly(test::load("scenarios/d2_head_on.yaml"), app::Method::kModified);
  EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal);
  ASSERT_TRUE(r.summary.min_clearance_m.has_value());
  EXPECT_GT(*r.summary.min_clearance_m, 2.0);
}
