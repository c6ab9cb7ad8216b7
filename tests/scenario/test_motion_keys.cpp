// world.obstacles[i].<shape>.motion (issue #13): read into Shape::motion,
// written back by scenario.resolved.yaml so that a reload is the same motion.
#include "scenario/scenario.hpp"

#include <gtest/gtest.h>

using namespace apfsim;

namespace {

scenario::Scenario load_world(const std::string& obstacles, Status* st_out = nullptr) {
  const std::string yaml =
      "name: motion\n"
      "uav: {start: [0, 0, 2], v_max: [2, 2, 2], a_max: [1, 1, 1]}\n"
      "mission: {waypoints: [[30, 0, 2]]}\n"
      "world:\n  obstacles:\n" +
      obstacles;
  scenario::Scenario s;
  const Status st = scenario::load_scenario_from_string(yaml, "motion.yaml", {}, &s);
  if (st_out) *st_out = st;
  else EXPECT_TRUE(st.ok()) << st.message;
  return s;
}

}  // namespace

TEST(MotionKeys, GivenVelocityThenConstantVelocityFromStartTime) {
  const auto s = load_world("    - sphere: {radius: 1, xyz: [15, 5, 2], motion: {velocity: [0, -1, 0], start_time: 2}}\n");
  const ObstacleMotion& m = s.obstacles.at(0).shape.motion;
  EXPECT_EQ(m.kind, ObstacleMotion::Kind::kVelocity);
  EXPECT_EQ(m.velocity_W_mps, Vec3(0, -1, 0));
  EXPECT_EQ(m.start_time_s, 2.0);
  EXPECT_EQ(pose_at(s.obstacles[0].shape, 1.0).translation(), Vec3(15, 5, 2));
  EXPECT_EQ(pose_at(s.obstacles[0].shape, 5.0).translation(), Vec3(15, 2, 2));
}

TEST(MotionKeys, GivenPathThenSpeedAndModeAndDefaultOnce) {
  const auto s = load_world(
      "    - box: {size: [1, 1, 1], xyz: [10, 5, 1], motion: {path: [[10, 9, 1], [14, 9, 1]], speed: 2, mode: pingpong}}\n"
      "    - cylinder: {radius: 0.5, height: 2, xyz: [20, 5, 1], motion: {path: [[20, 8, 1]], speed: 1}}\n");
  const ObstacleMotion& a = s.obstacles.at(0).shape.motion;
  EXPECT_EQ(a.kind, ObstacleMotion::Kind::kPath);
  EXPECT_EQ(a.mode, ObstacleMotion::Mode::kPingpong);
  EXPECT_EQ(a.speed_mps, 2.0);
  ASSERT_EQ(a.path_W_m.size(), 2u);
  // 8 m out, 8 m back at 2 m/s: at t = 5 s 2 m back from the far end.
  EXPECT_TRUE(pose_at(s.obstacles[0].shape, 5.0).translation().isApprox(Vec3(12, 9, 1), 1e-12));
  EXPECT_EQ(s.obstacles.at(1).shape.motion.mode, ObstacleMotion::Mode::kOnce);
  EXPECT_EQ(pose_at(s.obstacles[1].shape, 100.0).translation(), Vec3(20, 8, 1));
}

TEST(MotionKeys, GivenResolvedYamlWhenReloadedThenTheSameMotion) {
  const auto s = load_world(
      "    - sphere: {radius: 1, xyz: [15, 5, 2], motion: {velocity: [0.25, -1, 0.125], start_time: 2}}\n"
      "    - box: {size: [1, 1, 1], xyz: [10, 5, 1], motion: {path: [[10, 9, 1], [14, 9, 1]], speed: 2, mode: loop}}\n"
      "    - box: {size: [2, 2, 2], xyz: [25, 8, 1]}\n");
  scenario::Scenario back;
  const Status st = scenario::load_scenario_from_string(scenario::to_resolved_yaml(s, 100.0), "back.yaml", {}, &back);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(back.obstacles.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const ObstacleMotion& a = s.obstacles[i].shape.motion;
    const ObstacleMotion& b = back.obstacles[i].shape.motion;
    EXPECT_EQ(a.kind, b.kind) << i;
    EXPECT_EQ(a.velocity_W_mps, b.velocity_W_mps) << i;
    EXPECT_EQ(a.path_W_m, b.path_W_m) << i;
    EXPECT_EQ(a.speed_mps, b.speed_mps) << i;
    EXPECT_EQ(a.mode, b.mode) << i;
    EXPECT_EQ(a.start_time_s, b.start_time_s) << i;
  }
  EXPECT_EQ(scenario::to_resolved_yaml(back, 100.0), scenario::to_resolved_yaml(s, 100.0));
  EXPECT_EQ(scenario::to_resolved_yaml(s, 100.0).find("motion", scenario::to_resolved_yaml(s, 100.0).find("[25, 8, 1]")),
            std::string::npos);  // a static obstacle writes no motion
}

TEST(MotionKeys, GivenMalformedMotionThenOneLineNamingTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"{velocity: [0, 1]}", "world.obstacles[0].sphere.motion.velocity: expected 3 numbers, got 2"},
      {"{path: [[1, 2, 3]], speed: 1, start_time: -1}", "world.obstacles[0].sphere.motion.start_time: must be >= 0, got -1"},
      {"{path: [[1, 2, 3]]}", "world.obstacles[0].sphere.motion.speed: required key missing"},
      {"{path: [[1, 2, 3]], speed: 1, spin: 2}", "world.obstacles[0].sphere.motion.spin: unknown key"},
      {"{}", "world.obstacles[0].sphere.motion: expected velocity: [vx, vy, vz], or path: [[x, y, z], ...] with speed"},
      {"{velocity: [0, 101, 0]}", "world.obstacles[0].sphere.motion.velocity[1]: must be <= 100, got 101"},
  };
  for (const auto& [motion, message] : cases) {
    Status st;
    load_world(std::string("    - sphere: {radius: 1, xyz: [15, 5, 2], motion: ") + motion + "}\n", &st);
    ASSERT_FALSE(st.ok()) << motion;
    EXPECT_NE(st.message.find(message), std::string::npos) << st.message;
    EXPECT_EQ(st.message.find('\n'), std::string::npos);
  }
}
