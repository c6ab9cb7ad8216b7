// The APF supervisor (planning/apf/supervisor.hpp): each branch of the switch
// and each command reading on a one-obstacle case against hand-computed
// references, the running clock (resume at x(t_k + t_o)), the altitude floor,
// the hysteresis band and the khatib attraction.
#include "planning/apf/supervisor.hpp"
#include "planning/toppra/toppra.hpp"
#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace apfsim::planning {
namespace {

constexpr double kExact = 1e-12;   // arithmetic of a few doubles
constexpr double kPlanTol = 1e-9;  // samples of the same trajectory

// A straight 30 m line at 2 m altitude, v_max 2 m/s, a_max 1 m/s^2 (17 s).
Trajectory line() { return test::straight_line_30m(); }

const std::vector<double> kOffsets{0.01, 0.21, 0.41, 1.01};

SupervisorInput input(double t, const Vec3& f_t, const Vec3& q = Vec3(3, 1, 2), const Vec3& p_v = Vec3(3.1, 1, 2)) {
  SupervisorInput in;
  in.t_s = t;
  in.q_W_m = q;
  in.p_virtual_W_m = p_v;
  in.forces.f_t = f_t;
  in.forces.f_rt = f_t;
  in.goal_W_m = Vec3(30, 0, 2);
  return in;
}

ApfSupervisor make(const Trajectory& traj, ApfCommand cmd, double gain = 1.0) {
  SupervisorConfig c;
  c.command = cmd;
  c.velocity_gain = gain;
  c.v_max_mps = Vec3::Constant(2.0);
  c.f_threshold = 0.2;
  c.f_threshold_off = 0.2;
  ApfSupervisor s;
  EXPECT_TRUE(s.configure(c, &traj, kOffsets).ok());
  return s;
}

void expect_vec(const Vec3& got, const Vec3& want, double tol) {
  EXPECT_NEAR(got.x(), want.x(), tol);
  EXPECT_NEAR(got.y(), want.y(), tol);
  EXPECT_NEAR(got.z(), want.z(), tol);
}

TEST(ApfSupervisor, GivenForceBelowThresholdWhenTickedThenFollowsTheTrajectory) {
  const Trajectory traj = line();
  for (ApfCommand c : {ApfCommand::kVelocity, ApfCommand::kVelocityCorrection, ApfCommand::kGoalPoint,
                       ApfCommand::kCorrection}) {
    ApfSupervisor sup = make(traj, c);
    std::vector<Vec3> ref;
    const SupervisorTick& k = sup.tick(input(4.0, Vec3(0.19, 0.0, 0.0)), &ref);
    EXPECT_FALSE(k.active);
    ASSERT_EQ(ref.size(), kOffsets.size());
    for (size_t i = 0; i < ref.size(); ++i) expect_vec(ref[i], traj.sample(4.0 + kOffsets[i]).p_W_m, kPlanTol);
  }
}

TEST(ApfSupervisor, GivenVelocityReadingWhenActiveThenHorizonMovesAlongGainTimesForce) {
  const Trajectory traj = line();
  ApfSupervisor sup = make(traj, ApfCommand::kVelocity);
  std::vector<Vec3> ref;
  // F_t = (-0.5, 0.3, 0): |F_t| = 0.583 >= 0.2; v = F_t (gain 1, inside the box).
  const SupervisorTick& k = sup.tick(input(4.0, Vec3(-0.5, 0.3, 0.0)), &ref);
  ASSERT_TRUE(k.active);
  EXPECT_TRUE(k.switched_on);
  expect_vec(k.v_cmd_W_mps, Vec3(-0.5, 0.3, 0.0), kExact);
  // r_i = p_v + v tau_i, e.g. tau = 1.01: (3.1 - 0.505, 1 + 0.303, 2).
  expect_vec(ref[3], Vec3(2.595, 1.303, 2.0), kExact);
}

TEST(ApfSupervisor, GivenVelocityReadingWithLargeGainWhenActiveThenClippedPerAxis) {
  const Trajectory traj = line();
  ApfSupervisor sup = make(traj, ApfCommand::kVelocity, 10.0);
  std::vector<Vec3> ref;
  const SupervisorTick& k = sup.tick(input(4.0, Vec3(-0.5, 0.1, 0.0)), &ref);
  expect_vec(k.v_cmd_W_mps, Vec3(-2.0, 1.0, 0.0), kExact);  // (-5, 1, 0) clipped at 2 m/s per axis
}

TEST(ApfSupervisor, GivenVelocityCorrectionReadingWhenActiveThenFieldIsAddedToThePlannedVelocity) {
  const Trajectory traj = line();
  ApfSupervisor sup = make(traj, ApfCommand::kVelocityCorrection);
  std::vector<Vec3> ref;
  const double t = 8.0;  // cruising at 2 m/s along +x
  const Vec3 v_plan = traj.sample(t).v_W_mps;
  ASSERT_NEAR(v_plan.x(), 2.0, 1e-6);
  // v = sat((2, 0, 0) + (-0.5, 0.8, 0)) = (1.5, 0.8, 0).
  const SupervisorTick& k = sup.tick(input(t, Vec3(-0.5, 0.8, 0.0)), &ref);
  ASSERT_TRUE(k.active);
  expect_vec(k.v_cmd_W_mps, Vec3(v_plan.x() - 0.5, 0.8, 0.0), kExact);
  expect_vec(ref[1], Vec3(3.1 + 0.21 * (v_plan.x() - 0.5), 1.0 + 0.21 * 0.8, 2.0), kExact);
  // Pushing forward while cruising saturates at v_max: (2 + 0.5) -> 2.
  ApfSupervisor sup2 = make(traj, ApfCommand::kVelocityCorrection);
  const SupervisorTick& k2 = sup2.tick(input(t, Vec3(0.5, 0.0, 0.0)), &ref);
  EXPECT_DOUBLE_EQ(k2.v_cmd_W_mps.x(), 2.0);
}

TEST(ApfSupervisor, GivenGoalPointReadingWhenActiveThenEverySampleIsVehiclePlusForce) {
  const Trajectory traj = line();
  ApfSupervisor sup = make(traj, ApfCommand::kGoalPoint);
  std::vector<Vec3> ref;
  const SupervisorTick& k = sup.tick(input(4.0, Vec3(0.4, -0.6, 0.1)), &ref);
  ASSERT_TRUE(k.active);
  expect_vec(k.goal_point_W_m, Vec3(3.4, 0.4, 2.1), kExact);  // q = (3, 1, 2) + F_t
  for (const Vec3& r : ref) expect_vec(r, Vec3(3.4, 0.4, 2.1), kExact);
}

TEST(ApfSupervisor, GivenCorrectionReadingWhenActiveThenPlannedPointsAreDisplacedByTheForce) {
  const Trajectory traj = line();
  ApfSupervisor sup = make(traj, ApfCommand::kCorrection, 2.0);
  std::vector<Vec3> ref;
  const SupervisorTick& k = sup.tick(input(4.0, Vec3(-0.3, 0.5, 0.0)), &ref);
  ASSERT_TRUE(k.active);
  expect_vec(k.offset_W_m, Vec3(-0.6, 1.0, 0.0), kExact);  // gain 2 x F_t, in m
  for (size_t i = 0; i < ref.size(); ++i) {
    expect_vec(ref[i], traj.sample(4.0 + kOffsets[i]).p_W_m + Vec3(-0.6, 1.0, 0.0), kPlanTol);
  }
}

TEST(ApfSupervisor, GivenActivationFromTkToTkPlusToWhenForceDropsThenResumesAtXOfTkPlusTo) {
  const Trajectory traj = line();
  ApfSupervisor sup = make(traj, ApfCommand::kVelocity);
  std::vector<Vec3> ref;
  sup.tick(input(1.99, Vec3(0.1, 0, 0)), &ref);
  for (int i = 0; i <= 300; ++i) sup.tick(input(2.0 + 0.01 * i, Vec3(-0.5, 0.5, 0)), &ref);  // t_k = 2, active to 5
  EXPECT_NEAR(sup.last().t_k_s, 2.0, kExact);
  const SupervisorTick& k = sup.tick(input(5.01, Vec3(0.05, 0, 0)), &ref);
  EXPECT_FALSE(k.active);
  EXPECT_TRUE(k.switched_off);
  EXPECT_NEAR(k.t_k_s, 2.0, kExact);
  EXPECT_NEAR(k.t_o_s, 3.01, 1e-9);
  // The first sample is x(t_k + t_o + tau_0): the clock ran through the activation.
  expect_vec(ref[0], traj.sample(k.t_k_s + k.t_o_s + kOffsets[0]).p_W_m, kPlanTol);
  EXPECT_GT(ref[0].x(), traj.sample(2.0).p_W_m.x() + 4.0);  // not where the APF took over
}

TEST(ApfSupervisor, FloorLimitsTheDescentToTheRoomLeft) {
  // Regression: the first wave's floor, max(v_z, min(0, room)), allowed no
  // descent at all above the floor and a descent below it.
  const Trajectory traj = line();
  ApfSupervisor sup = make(traj, ApfCommand::kVelocity);
  std::vector<Vec3> ref;
  // 0.3 m above the 1 m floor: at most 0.3 m/s down.
  EXPECT_NEAR(sup.tick(input(4.0, Vec3(0, 0, -1.5), Vec3(3, 1, 1.3), Vec3(3, 1, 1.3)), &ref).v_cmd_W_mps.z(), -0.3,
              kExact);
  // 3 m above it: the field's -1.5 m/s is left alone.
  EXPECT_NEAR(sup.tick(input(4.01, Vec3(0, 0, -1.5), Vec3(3, 1, 4), Vec3(3, 1, 4)), &ref).v_cmd_W_mps.z(), -1.5,
              kExact);
  // Below the floor: no descent; a climb passes.
  EXPECT_EQ(sup.tick(input(4.02, Vec3(0, 0, -1.5), Vec3(3, 1, 0.8), Vec3(3, 1, 0.8)), &ref).v_cmd_W_mps.z(), 0.0);
  EXPECT_NEAR(sup.tick(input(4.03, Vec3(0, 0, 1.5), Vec3(3, 1, 0.8), Vec3(3, 1, 0.8)), &ref).v_cmd_W_mps.z(), 1.5,
              kExact);
}

TEST(ApfSupervisor, GivenPositionReadingWhenFieldPushesDownThenNoSampleGoesBelowTheFloor) {
  const Trajectory traj = line();  // at z = 2
  ApfSupervisor sup = make(traj, ApfCommand::kCorrection);
  std::vector<Vec3> ref;
  const SupervisorTick& k = sup.tick(input(4.0, Vec3(0.2, 0.0, -3.0)), &ref);
  EXPECT_NEAR(k.offset_W_m.z(), -1.0, kExact);  // 2 m plan, 1 m floor
  for (const Vec3& r : ref) EXPECT_NEAR(r.z(), 1.0, kPlanTol);
}

TEST(ApfSupervisor, GivenHysteresisBandWhenForceWandersThenSwitchesOnHighOffLow) {
  const Trajectory traj = line();
  SupervisorConfig c;
  c.command = ApfCommand::kVelocity;
  c.f_threshold = 1.0;
  c.f_threshold_off = 0.5;
  ApfSupervisor sup;
  ASSERT_TRUE(sup.configure(c, &traj, kOffsets).ok());
  std::vector<Vec3> ref;
  EXPECT_FALSE(sup.tick(input(1.00, Vec3(0.8, 0, 0)), &ref).active);
  EXPECT_TRUE(sup.tick(input(1.01, Vec3(1.2, 0, 0)), &ref).active);
  EXPECT_TRUE(sup.tick(input(1.02, Vec3(0.8, 0, 0)), &ref).active);   // inside the band: stays on
  EXPECT_FALSE(sup.tick(input(1.03, Vec3(0.4, 0, 0)), &ref).active);  // below the off threshold
  EXPECT_FALSE(sup.tick(input(1.04, Vec3(0.8, 0, 0)), &ref).active);  // inside the band: stays off
}

TEST(ApfSupervisor, KhatibAttractionIsNotScaledByVelocityGain) {
  // Regression: velocity_gain multiplied the attraction, whose k_att is in
  // (m/s)/m already. q = (0, 0, 2), goal (10, 0, 2), k_att 0.1: F_att =
  // (1, 0, 0) m/s; F_t = (0.05, 0.02, 0) with gain 10 -> v = (1.5, 0.2, 0).
  const Trajectory traj = line();
  SupervisorConfig c;
  c.attraction = true;
  c.k_att_per_s = 0.1;
  c.att_max_mps = 2.0;
  c.velocity_gain = 10.0;
  ApfSupervisor sup;
  ASSERT_TRUE(sup.configure(c, &traj, kOffsets).ok());
  std::vector<Vec3> ref;
  SupervisorInput in = input(0.0, Vec3(0.05, 0.02, 0.0), Vec3(0, 0, 2), Vec3(0, 0, 2));
  in.goal_W_m = Vec3(10, 0, 2);
  const SupervisorTick& k = sup.tick(in, &ref);
  EXPECT_TRUE(k.active);
  expect_vec(k.v_cmd_W_mps, Vec3(1.5, 0.2, 0.0), kExact);
}

TEST(ApfSupervisor, ConfigureRejectsBadSettings) {
  const Trajectory traj = line();
  SupervisorConfig c;
  ApfSupervisor sup;
  EXPECT_FALSE(sup.configure(c, nullptr, kOffsets).ok());
  EXPECT_FALSE(sup.configure(c, &traj, {}).ok());
  c.f_threshold_off = 0.3;  // above f_threshold 0.2
  EXPECT_FALSE(sup.configure(c, &traj, kOffsets).ok());
  c.f_threshold_off = 0.2;
  c.velocity_gain = std::nan("");
  EXPECT_FALSE(sup.configure(c, &traj, kOffsets).ok());
}

TEST(ApfSupervisor, CommandNamesRoundTrip) {
  for (ApfCommand c : {ApfCommand::kVelocity, ApfCommand::kVelocityCorrection, ApfCommand::kGoalPoint,
                       ApfCommand::kCorrection}) {
    ApfCommand back = ApfCommand::kVelocity;
    ASSERT_TRUE(parse_apf_command(apf_command_name(c), &back));
    EXPECT_EQ(back, c);
  }
  ApfCommand x;
  EXPECT_FALSE(parse_apf_command("speed", &x));
}

TEST(SaturateVelocity, PerAxisOrKeepingTheDirection) {
  const Vec3 vmax(2.0, 2.0, 1.0);
  const auto kAxis = VelocitySaturation::kPerAxis;
  const auto kDir = VelocitySaturation::kDirection;
  // Inside the box: unchanged either way.
  EXPECT_EQ(saturate_velocity(Vec3(1.0, -0.5, 0.2), vmax, kAxis), Vec3(1.0, -0.5, 0.2));
  EXPECT_EQ(saturate_velocity(Vec3(1.0, -0.5, 0.2), vmax, kDir), Vec3(1.0, -0.5, 0.2));
  // The seed-7 forest case: F_t ~ (607, -1321) x gain 10.
  const Vec3 v(6070.0, -13210.0, 0.0);
  EXPECT_EQ(saturate_velocity(v, vmax, kAxis), Vec3(2.0, -2.0, 0.0));  // turned to -45 deg
  const Vec3 d = saturate_velocity(v, vmax, kDir);
  EXPECT_DOUBLE_EQ(d.y(), -2.0);                     // the binding axis at its limit
  EXPECT_NEAR(d.x(), 2.0 * 6070.0 / 13210.0, kExact);  // the direction kept
  EXPECT_NEAR(std::atan2(d.y(), d.x()), std::atan2(v.y(), v.x()), kExact);
  // The tightest axis binds (z has the smaller limit here).
  const Vec3 z = saturate_velocity(Vec3(3.0, 0.0, -3.0), vmax, kDir);
  EXPECT_DOUBLE_EQ(z.z(), -1.0);
  EXPECT_DOUBLE_EQ(z.x(), 1.0);
}

}  // namespace
}  // namespace apfsim::planning
