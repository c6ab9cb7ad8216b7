// The closed loop without obstacles: TOPP-RA -> MPC -> PID -> Bullet.
#include "test_util.hpp"

#include <cmath>

using namespace apfsim;

TEST(Flight, ObstacleFree3dWaypointsAreFlownToTheGoal) {
  const auto s = test::load("tests/app/scenarios/free_3d.yaml");
  const auto r = test::fly(s, app::Method::kModified);
  const auto& m = r.summary;
  EXPECT_EQ(m.status, "reached_goal");
  ASSERT_TRUE(m.time_to_goal_s.has_value());
  EXPECT_LT(m.max_deviation_m, 0.5);
  EXPECT_NEAR(*m.time_to_goal_s, m.planned_duration_s, 0.15 * m.planned_duration_s);
  EXPECT_FALSE(m.min_clearance_m.has_value());  // no obstacles: null
  EXPECT_EQ(m.apf_activations, 0);
  EXPECT_FALSE(m.collided);
  // The log is 100 Hz and every row is finite.
  ASSERT_GT(r.log.size(), 100u);
  EXPECT_NEAR(r.log[1].t_s - r.log[0].t_s, 0.01, 1e-12);
  for (const auto& row : r.log) {
    ASSERT_TRUE(row.p_W_m.allFinite() && row.sp_p_W_m.allFinite() && row.v_W_mps.allFinite());
  }
}

TEST(Flight, SetpointRespectsTheScenarioLimits) {
  const auto s = test::load("tests/app/scenarios/free_3d.yaml");
  const auto r = test::fly(s, app::Method::kModified);
  for (const auto& row : r.log) {
    for (int i = 0; i < 3; ++i) {
      ASSERT_LE(std::abs(row.sp_v_W_mps[i]), s.uav.limits.v_max_mps[i] * (1 + 1e-6) + 1e-9) << row.t_s;
      ASSERT_LE(std::abs(row.sp_a_W_mps2[i]), s.uav.limits.a_max_mps2[i] * (1 + 1e-6) + 1e-9) << row.t_s;
    }
  }
}

TEST(Flight, HoverAtTheGoalWhenStartEqualsGoal) {
  // Degenerate but legal: a single waypoint at the start.
  const auto s = test::load("tests/app/scenarios/free_3d.yaml",
                            {{"mission.waypoints", "[[0, 0, 2]]"}});
  const auto r = test::fly(s, app::Method::kModified);
  EXPECT_EQ(r.summary.status, "reached_goal");
  EXPECT_DOUBLE_EQ(*r.summary.time_to_goal_s, 0.0);
}

TEST(Flight, SameSeedSameRunWithSensorNoise) {
  const auto s = test::load("scenarios/s2_small_obstacles.yaml", {{"sensor.noise_std", "0.03"}, {"seed", "5"}});
  const auto a = test::fly(s, app::Method::kModified);
  const auto b = test::fly(s, app::Method::kModified);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (size_t i = 0; i < a.log.size(); ++i) ASSERT_EQ(app::log_csv_row(a.log[i]), app::log_csv_row(b.log[i])) << i;
  auto strip = [](app::RunSummary m) {
    m.wall_time_s = 0;
    m.real_time_factor = 0;
    m.perception_ms_per_scan = 0;
    return app::summary_json(m);
  };
  EXPECT_EQ(strip(a.summary), strip(b.summary));
  // A different seed changes the noise, hence the log.
  const auto s2 = test::load("scenarios/s2_small_obstacles.yaml", {{"sensor.noise_std", "0.03"}, {"seed", "6"}});
  const auto c = test::fly(s2, app::Method::kModified);
  bool differs = c.log.size() != a.log.size();
  for (size_t i = 0; !differs && i < a.log.size(); ++i) differs = app::log_csv_row(a.log[i]) != app::log_csv_row(c.log[i]);
  EXPECT_TRUE(differs);
}

TEST(Flight, DegenerateButLegalWorldsRun) {
  // A 30 degree horizontal FOV, and an obstacle the sensor never sees
  // (beyond range_max): both complete without error or NaN.
  for (const auto& ov : std::vector<std::vector<scenario::Override>>{
           {{"sensor.fov_h_deg", "30"}},
           {{"sensor.range_max", "5"},
            {"world.obstacles", "[{box: {size: [2, 2, 2], xyz: [-30, 0, 3]}}]"}}}) {
    const auto s = test::load("tests/app/scenarios/free_3d.yaml", ov);
    const auto r = test::fly(s, app::Method::kModified);
    EXPECT_EQ(r.summary.status, "reached_goal") << ov[0].key;
    for (const auto& row : r.log) ASSERT_TRUE(row.f_t.allFinite() && row.p_W_m.allFinite());
  }
  // No obstacle is ever seen: zero clusters, no APF.
  const auto s = test::load("tests/app/scenarios/free_3d.yaml",
                            {{"sensor.range_max", "5"},
                             {"world.obstacles", "[{box: {size: [2, 2, 2], xyz: [-30, 0, 3]}}]"}});
  const auto r = test::fly(s, app::Method::kModified);
  EXPECT_EQ(r.summary.apf_activations, 0);
  ASSERT_TRUE(r.summary.min_clearance_m.has_value());
  EXPECT_GT(*r.summary.min_clearance_m, 25.0);
}

TEST(Flight, KhatibFliesTheFieldAloneToTheGoal) {
  const auto s = test::load("tests/app/scenarios/free_3d.yaml", {{"mission.waypoints", "[[20, 5, 3]]"}});
  const auto r = test::fly(s, app::Method::kKhatib);
  EXPECT_EQ(r.summary.status, "reached_goal");
  EXPECT_GT(r.summary.apf_active_s, 0.0);  // the field flies the whole way
}

// Fault injection: a NaN put into the state, the MPC reference or the
// attitude loop ends the run as `diverged`, at the tick it was put in,
// with a message, a finite log up to that tick and no other status.
TEST(Flight, InjectedNonFiniteValuesEndTheRunAsDiverged) {
  const auto s = test::load("tests/app/scenarios/free_3d.yaml");
  struct Case {
    app::FaultInjection::Kind kind;
    const char* message;
  };
  for (const Case& c : {Case{app::FaultInjection::Kind::kVehicleState, "non-finite vehicle state"},
                        Case{app::FaultInjection::Kind::kReference, "non-finite setpoint"},
                        Case{app::FaultInjection::Kind::kAttitude, "non-finite vehicle state"}}) {
    app::RunOptions o;
    o.fault.kind = c.kind;
    o.fault.at_s = 3.0;
    app::RunResult r;
    ASSERT_TRUE(app::run_flight(s, o, &r).ok());
    SCOPED_TRACE(static_cast<int>(c.kind));
    EXPECT_EQ(r.summary.status, "diverged");
    EXPECT_NE(r.summary.message.find(c.message), std::string::npos) << r.summary.message;
    EXPECT_FALSE(r.summary.reached_goal);
    EXPECT_FALSE(r.summary.collided);
    EXPECT_NEAR(r.summary.sim_time_s, 3.0, 0.011);
    ASSERT_FALSE(r.log.empty());
    EXPECT_NEAR(r.log.back().t_s, 3.0, 0.011);
    for (const auto& row : r.log) ASSERT_TRUE(row.p_W_m.allFinite() && row.v_W_mps.allFinite()) << row.t_s;
    EXPECT_TRUE(std::isfinite(r.summary.path_length_m));
    EXPECT_TRUE(std::isfinite(r.summary.final_distance_m));
    EXPECT_TRUE(std::isfinite(r.summary.max_deviation_m));
  }
  // Without a fault the same scenario reaches its goal (the control case).
  EXPECT_EQ(test::fly(s, app::Method::kModified).summary.status, "reached_goal");
}

TEST(Flight, ParseFaultAcceptsKindAtSecondsOnly) {
  app::FaultInjection f;
  std::string err;
  ASSERT_TRUE(app::parse_fault("state@2.5", &f, &err)) << err;
  EXPECT_EQ(f.kind, app::FaultInjection::Kind::kVehicleState);
  EXPECT_DOUBLE_EQ(f.at_s, 2.5);
  ASSERT_TRUE(app::parse_fault("reference@0", &f, &err));
  EXPECT_EQ(f.kind, app::FaultInjection::Kind::kReference);
  ASSERT_TRUE(app::parse_fault("attitude@10", &f, &err));
  EXPECT_EQ(f.kind, app::FaultInjection::Kind::kAttitude);
  for (const char* bad : {"", "state", "state@", "state@x", "state@-1", "state@nan", "state@inf", "motor@1",
                          "state@1s", "@1"}) {
    err.clear();
    EXPECT_FALSE(app::parse_fault(bad, &f, &err)) << bad;
    EXPECT_FALSE(err.empty()) << bad;
  }
}

// Paired regression on one generated forest (seed 7): the rotational field
// swings the vehicle round a trunk; clipped per axis the command turns 45
// deg back toward the trunk and the vehicle hits it, scaled as a whole it
// keeps F_t's direction and passes (README, "The APF supervisor").
TEST(Flight, ForestSeed7PerAxisSaturationShouldCrash) {
  const auto s = test::load("scenarios/random_forest.yaml", {{"seed", "7"}});
  const auto r = test::fly(s, app::Method::kModified);
  EXPECT_EQ(r.summary.status, "collision");
  EXPECT_LT(r.summary.sim_time_s, 10.0);
}

TEST(Flight, ForestSeed7DirectionSaturationShouldAvoid) {
  const auto s =
      test::load("scenarios/random_forest.yaml", {{"seed", "7"}, {"apf.velocity_saturation", "direction"}});
  const auto r = test::fly(s, app::Method::kModified);
  EXPECT_EQ(r.summary.status, "reached_goal");
  ASSERT_TRUE(r.summary.min_clearance_m.has_value());
  EXPECT_GT(*r.summary.min_clearance_m, 1.5);
}
