// Re-planning in the loop (issue #13, mission.replan): on S3, whose first
// detour is long, `after_apf` makes a new plan at the switch-off, the log
// marks it, the new plan starts where the vehicle is and respects the
// limits, plans.csv holds it, and the run stays deterministic; `never`
// (the paper) makes none.
#include "test_util.hpp"

#include <cmath>
#include <sstream>

using namespace apfsim;

namespace {

scenario::Scenario s3(const std::string& replan) {
  return test::load("scenarios/s3_cylinders.yaml", {{"mission.replan", replan}});
}

}  // namespace

TEST(Replan, NeverIsThePaperAndMakesNoPlan) {
  const auto r = test::fly(s3("never"), app::Method::kModified);
  EXPECT_EQ(r.summary.replans, 0);
  EXPECT_TRUE(r.replans.empty());
  for (const app::LogRow& row : r.log) ASSERT_EQ(row.plan, 0);
}

TEST(Replan, AfterApfOnS3ReplansAtASwitchOffFarFromThePlan) {
  const scenario::Scenario s = s3("after_apf");
  const auto r = test::fly(s, app::Method::kModified);
  ASSERT_GE(r.summary.replans, 1);
  ASSERT_EQ(r.replans.size(), static_cast<size_t>(r.summary.replans));
  // The log marks each re-plan: `plan` steps by one at its tick, right after the APF switched off.
  int plan = 0;
  size_t first_tick = 0;
  for (size_t i = 1; i < r.log.size(); ++i) {
    const app::LogRow& row = r.log[i];
    if (row.plan == plan) continue;
    ASSERT_EQ(row.plan, plan + 1) << "t = " << row.t_s;
    const app::ReplanRecord& rec = r.replans[static_cast<size_t>(plan)];
    EXPECT_NEAR(row.t_s, rec.t_start_s, 1e-9);
    EXPECT_FALSE(row.apf_active);
    EXPECT_TRUE(r.log[i - 1].apf_active);
    // It starts where the vehicle is (the planned point equals the vehicle's position at its first tick).
    EXPECT_NEAR((row.plan_p_W_m - row.p_W_m).norm(), 0.0, 1e-9);
    EXPECT_NEAR(rec.requested_speed_mps, row.v_W_mps.norm(), 1e-9);
    EXPECT_LE(rec.start_speed_mps, rec.requested_speed_mps + 1e-12);
    if (plan == 0) first_tick = i;
    plan = row.plan;
  }
  EXPECT_EQ(plan, r.summary.replans);
  // The first detour leaves the plan by more than replan_distance at the switch-off.
  ASSERT_GT(first_tick, 0u);
  const TrajectoryPoint x_tk_to = r.trajectory.sample(r.log[first_tick].t_s);
  EXPECT_GT((r.log[first_tick].p_W_m - x_tk_to.p_W_m).norm(), s.mission.replan_distance_m);
  // Each re-plan's path ends at the goal and keeps the limits (10 Hz samples: velocity from differences).
  for (const app::ReplanRecord& rec : r.replans) {
    ASSERT_GE(rec.points_W_m.size(), 2u);
    EXPECT_NEAR((rec.points_W_m.back() - s.goal_W_m()).norm(), 0.0, 1e-9);
    for (size_t i = 1; i + 1 < rec.points_W_m.size(); ++i) {
      const Vec3 v = (rec.points_W_m[i] - rec.points_W_m[i - 1]) * 10.0;
      for (int j = 0; j < 3; ++j) EXPECT_LE(std::abs(v[j]), 1.01 * s.uav.limits.v_max_mps[j]) << "axis " << j;
    }
  }
  EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal);  // (its time and length: README)
}

TEST(Replan, AfterApfRunsAreDeterministic) {
  const scenario::Scenario s = s3("after_apf");
  const auto a = test::fly(s, app::Method::kModified);
  const auto b = test::fly(s, app::Method::kModified);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (size_t i = 0; i < a.log.size(); i += 37) EXPECT_EQ(app::log_csv_row(a.log[i]), app::log_csv_row(b.log[i]));
  EXPECT_EQ(app::plans_csv(a.replans), app::plans_csv(b.replans));
}

TEST(Replan, PlansCsvHasOneBlockPerReplan) {
  const auto r = test::fly(s3("after_apf"), app::Method::kModified);
  ASSERT_FALSE(r.replans.empty());
  std::istringstream in(app::plans_csv(r.replans));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "plan,t_start_s,t_s,x_m,y_m,z_m");
  size_t rows = 0;
  while (std::getline(in, line)) ++rows;
  size_t expected = 0;
  for (const auto& rec : r.replans) expected += rec.points_W_m.size();
  EXPECT_EQ(rows, expected);
}
