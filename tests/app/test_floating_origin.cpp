// Precision over the whole accepted input range (coordinates up to 1e5 m):
// Bullet is the single-precision build, so the physics keeps a floating
// origin near the vehicle and the Embree LiDAR a frame at the start's grid
// point (sim/physics_world.hpp, sim/lidar/embree_ray_caster.hpp). Before,
// S1 moved 90 km away ended in a timeout 19.39 m from its goal: a float
// there moves in 8 mm steps, and a 1 kHz step slower than 3.9 m/s rounded to
// no motion.
#include "app/flight.hpp"
#include "test_util.hpp"

#include <sstream>

using namespace apfsim;

namespace {

// S1 with everything moved by (dx, dy, 0).
scenario::Scenario s1_moved(double dx, double dy) {
  std::ostringstream start, goal, wall;
  start.precision(17);
  goal.precision(17);
  wall.precision(17);
  start << "[" << dx << ", " << dy << ", 2]";
  goal << "[[" << dx + 40 << ", " << dy << ", 2]]";
  wall << "[{box: {size: [1, 20, 8], xyz: [" << dx + 20 << ", " << dy << ", 4], rpy: [0, 0, 0]}}]";
  return test::load("scenarios/s1_wall.yaml",
                    {{"uav.start", start.str()}, {"mission.waypoints", goal.str()}, {"world.obstacles", wall.str()}});
}

}  // namespace

TEST(FloatingOrigin, S1NinetyKilometresFromTheOriginModifiedShouldAvoidAsNearIt) {
  const auto near = test::fly(s1_moved(0, 0), app::Method::kModified);
  // 90112 m = 352 x 256 m: the far frames see the near numbers; only the
  // cloud's float world coordinates (8 mm apart out there) differ.
  const auto far = test::fly(s1_moved(90112, -90112), app::Method::kModified);
  ASSERT_EQ(near.summary.status, app::RunStatus::kReachedGoal);
  ASSERT_EQ(far.summary.status, app::RunStatus::kReachedGoal) << far.summary.message;
  EXPECT_NEAR(*far.summary.time_to_goal_s, *near.summary.time_to_goal_s, 0.5);
  EXPECT_NEAR(*far.summary.min_clearance_m, *near.summary.min_clearance_m, 0.1);
  EXPECT_NEAR(far.summary.path_length_m, near.summary.path_length_m, 0.01 * near.summary.path_length_m);
  // Off the grid (a start 90 km out at 37.5 m past a grid point) as well.
  const auto off = test::fly(s1_moved(90037.5, 89999.25), app::Method::kModified);
  ASSERT_EQ(off.summary.status, app::RunStatus::kReachedGoal) << off.summary.message;
  EXPECT_NEAR(*off.summary.time_to_goal_s, *near.summary.time_to_goal_s, 0.5);
}

TEST(FloatingOrigin, S1NinetyKilometresFromTheOriginConventionalShouldStallAsNearIt) {
  const auto near = test::fly(s1_moved(0, 0), app::Method::kConventional);
  const auto far = test::fly(s1_moved(-90112, 90112), app::Method::kConventional);
  EXPECT_EQ(near.summary.status, app::RunStatus::kTimeout);
  EXPECT_EQ(far.summary.status, app::RunStatus::kTimeout);
  EXPECT_TRUE(far.summary.oscillation);
  EXPECT_NEAR(far.summary.final_distance_m, near.summary.final_distance_m, 1.0);
}

// The flight of the issue: 19 km straight with the default limits (2 m/s,
// 1 m/s^2), sensor off, 9,519 s planned. Before: timeout after 28,587 s,
// 0.53 m from the goal (at x = 19 km a float moves in 2 mm steps). About
// 45 s in Release; not run under the sanitizers (some 8 minutes there).
TEST(FloatingOrigin, AStraight19KilometreFlightReachesItsGoal) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "a 9,500 s flight: Release builds only";
#endif
  const auto s = test::load("tests/app/scenarios/free_3d.yaml",
                            {{"mission.waypoints", "[[19000, 0, 2]]"}, {"sensor.enabled", "false"},
                             {"uav.v_max", "[2, 2, 2]"}, {"uav.a_max", "[1, 1, 1]"}, {"mission.goal_tolerance", "0.5"}});
  app::RunOptions o;
  o.keep_log = false;  // 950,000 rows otherwise
  app::RunResult r;
  ASSERT_TRUE(app::run_flight(s, o, &r).ok());
  EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal) << r.summary.final_distance_m << " m from the goal";
  ASSERT_TRUE(r.summary.time_to_goal_s.has_value());
  EXPECT_NEAR(*r.summary.time_to_goal_s, r.summary.planned_duration_s, 10.0);
  EXPECT_LE(r.series.size(), app::BoundedSeries::kCapacity + 1);
}
