// The closed loop without obstacles: TOPP-RA -> MPC -> PID -> Bullet.
#include "app/summary_json.hpp"
#include "test_util.hpp"

#include <cmath>

using namespace apfsim;

TEST(Flight, ObstacleFree3dWaypointsAreFlownToTheGoal) {
  const auto s = test::load("tests/app/scenarios/free_3d.yaml");
  const auto r = test::fly(s, app::Method::kModified);
  const auto& m = r.summary;
  EXPECT_EQ(m.status, app::RunStatus::kReachedGoal);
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
  EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal);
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
    m.perception_ms_per_scan_median = 0;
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
    EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal) << ov[0].key;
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
  EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal);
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
    EXPECT_EQ(r.summary.status, app::RunStatus::kDiverged);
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
  EXPECT_EQ(test::fly(s, app::Method::kModified).summary.status, app::RunStatus::kReachedGoal);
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
  EXPECT_EQ(r.summary.status, app::RunStatus::kCollision);
  EXPECT_LT(r.summary.sim_time_s, 10.0);
}

TEST(Flight, ForestSeed7DirectionSaturationShouldAvoid) {
  const auto s =
      test::load("scenarios/random_forest.yaml", {{"seed", "7"}, {"apf.velocity_saturation", "direction"}});
  const auto r = test::fly(s, app::Method::kModified);
  EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal);
  ASSERT_TRUE(r.summary.min_clearance_m.has_value());
  EXPECT_GT(*r.summary.min_clearance_m, 1.5);
}

// uav.yaw: follow (the paper's [q, psi] state): the heading turns toward the
// commanded horizontal velocity within yaw_rate_max, so a sensor with a 90
// deg field of view looks where the vehicle flies. Paired: with a fixed yaw
// the same sensor looks along +x while the vehicle flies north past a pole
// standing 2 m beside the path, and sees it only when it is abreast.
namespace {

scenario::Scenario narrow_fov_pole_north(const std::string& yaw_mode) {
  const std::string yaml =
      "name: narrow_fov\n"
      "uav: {start: [0, 0, 2], v_max: [2, 2, 2], a_max: [1, 1, 1], yaw: " + yaw_mode +
      ", yaw_rate_max: 0.5, yaw_acc_max: 0.5}\n"
      "mission: {waypoints: [[0, 40, 2]]}\n"
      "world: {obstacles: [{cylinder: {radius: 0.3, height: 6, xyz: [2, 20, 3]}}]}\n"
      "sensor: {fov_h_deg: 90}\n"
      "time_limit: 15\n";
  scenario::Scenario s;
  const Status st = scenario::load_scenario_from_string(yaml, test::source_path("tests/app/narrow_fov.yaml"), {}, &s);
  EXPECT_TRUE(st.ok()) << st.message;
  return s;
}

constexpr double kYawRateTol_radps = 1e-3;  // setpoint differences over one tick

}  // namespace

TEST(Flight, GivenNarrowFovAndYawFollowWhenFlyingNorthThenTheSensorLooksAhead) {
  const auto s = narrow_fov_pole_north("follow");
  const auto r = test::fly(s, app::Method::kModified);
  double first_seen_y = 1e9;
  for (size_t i = 1; i < r.log.size(); ++i) {
    const auto& row = r.log[i];
    const auto& prev = r.log[i - 1];
    const double rate = std::abs(wrap_angle_rad(row.sp_yaw_rad - prev.sp_yaw_rad)) / (row.t_s - prev.t_s);
    ASSERT_LE(rate, s.uav.yaw_rate_max_radps + kYawRateTol_radps) << row.t_s;
    // The quarter turn takes at least (pi/2) / yaw_rate_max.
    if (row.t_s < (kPi / 2) / s.uav.yaw_rate_max_radps) {
      ASSERT_LT(row.sp_yaw_rad, kPi / 2 - 1e-3) << row.t_s;
    }
    if (std::abs(row.t_s - 5.0) < 1e-9) {
      EXPECT_FALSE(row.apf_active);
      EXPECT_NEAR(row.rpy_rad.z(), kPi / 2, 0.1) << "heading north at t = 5 s";
    }
    if (row.clusters > 0) first_seen_y = std::min(first_seen_y, row.p_W_m.y());
  }
  EXPECT_LT(first_seen_y, 12.0) << "the pole ahead was not seen 8 m before it";
}

TEST(Flight, GivenNarrowFovAndFixedYawWhenFlyingNorthThenThePoleIsSeenOnlyWhenAbreast) {
  const auto s = narrow_fov_pole_north("fixed");
  const auto r = test::fly(s, app::Method::kModified);
  for (const auto& row : r.log) {
    EXPECT_NEAR(row.sp_yaw_rad, 0.0, 1e-12);
    // Bearing of the pole from +x is atan2(20 - y, 2) > 45 deg while y < 18 m.
    if (row.p_W_m.y() < 17.0) {
      ASSERT_EQ(row.clusters, 0) << "y = " << row.p_W_m.y();
    }
  }
}
