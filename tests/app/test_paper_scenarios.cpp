// Paired scenario regressions (as the MRS trackers' ..._should_avoid /
// ..._should_crash): the paper's four worlds, modified vs conventional APF.
#include "test_util.hpp"

using namespace apfsim;

TEST(PaperScenarios, S1WallModifiedShouldAvoid) {
  const auto r = test::fly(test::load("scenarios/s1_wall.yaml"), app::Method::kModified);
  EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal) << r.summary.message;
  EXPECT_FALSE(r.summary.collided);
  ASSERT_TRUE(r.summary.min_clearance_m.has_value());
  EXPECT_GE(*r.summary.min_clearance_m, 2.0);
  EXPECT_FALSE(r.summary.oscillation);
  EXPECT_GT(r.summary.apf_activations, 0);
}

TEST(PaperScenarios, S1WallConventionalShouldStall) {
  const auto r = test::fly(test::load("scenarios/s1_wall.yaml"), app::Method::kConventional);
  EXPECT_FALSE(r.summary.reached_goal);
  EXPECT_EQ(r.summary.status, app::RunStatus::kTimeout) << r.summary.message;
  EXPECT_TRUE(r.summary.oscillation);
  EXPECT_FALSE(r.summary.collided);
}

// S2 and S4 under the default reading (apf.command: velocity_correction):
// the claims `s2_small_corrections` and `s4_avoids` are not reproduced
// (README, "Reproduction study"); these tests pin what the method does.
TEST(PaperScenarios, S2SmallObstaclesModifiedShouldAvoid) {
  const auto r = test::fly(test::load("scenarios/s2_small_obstacles.yaml"), app::Method::kModified);
  EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal) << r.summary.message;
  EXPECT_FALSE(r.summary.collided);
  EXPECT_GT(r.summary.apf_activations, 0);
}

TEST(PaperScenarios, S2SmallObstaclesConventionalShouldReturnToTrajectory) {
  const auto r = test::fly(test::load("scenarios/s2_small_obstacles.yaml"), app::Method::kConventional);
  EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal) << r.summary.message;
  EXPECT_TRUE(r.summary.returned_to_trajectory);
}

TEST(PaperScenarios, S3CylindersModifiedShouldAvoid) {
  const auto r = test::fly(test::load("scenarios/s3_cylinders.yaml"), app::Method::kModified);
  EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal) << r.summary.message;
  EXPECT_FALSE(r.summary.collided);
  ASSERT_TRUE(r.summary.min_clearance_m.has_value());
  EXPECT_GE(*r.summary.min_clearance_m, 1.0);
}

TEST(PaperScenarios, S4MazeModifiedShouldNotCollide) {
  const auto r = test::fly(test::load("scenarios/s4_maze.yaml"), app::Method::kModified);
  EXPECT_FALSE(r.summary.collided) << r.summary.message;
  ASSERT_TRUE(r.summary.min_clearance_m.has_value());
  EXPECT_GE(*r.summary.min_clearance_m, 1.0);
}

TEST(PaperScenarios, S5ExperimentModifiedShouldAvoid) {
  const auto r = test::fly(test::load("scenarios/s5_experiment.yaml"), app::Method::kModified);
  EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal) << r.summary.message;
  EXPECT_FALSE(r.summary.collided);
}

TEST(PaperScenarios, S5ExperimentConventionalShouldStall) {
  const auto r = test::fly(test::load("scenarios/s5_experiment.yaml"), app::Method::kConventional);
  EXPECT_FALSE(r.summary.reached_goal);
  EXPECT_TRUE(r.summary.oscillation);
  EXPECT_FALSE(r.summary.collided);
}

TEST(PaperScenarios, S3CylindersConventionalShouldNotDiveIntoTheGround) {
  // Regression: the first wave evaluated the forces at the centre of mass,
  // below the rings that see the cylinders, so the field pushed down, and
  // the ground is not a cluster; the conventional run ended in the ground.
  const auto s = test::load("scenarios/s3_cylinders.yaml");
  const auto r = test::fly(s, app::Method::kConventional);
  EXPECT_NE(r.summary.collision_obstacle, -1) << r.summary.message;
  double z_min = 1e9;
  for (const auto& row : r.log) z_min = std::min(z_min, row.p_W_m.z());
  EXPECT_GT(z_min, s.apf.supervisor.min_altitude_m - 0.3);
}
