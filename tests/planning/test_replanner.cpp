// Re-planning after a long avoidance (planning/replan/replanner.hpp): the
// clamped-start spline and TOPP-RA from a moving start against closed forms,
// a seeded sweep (a re-plan starts at the current state and respects every
// limit), the waypoints-reached rule, and the supervisor's clock restart.
#include "planning/apf/supervisor.hpp"
#include "planning/path/cubic_spline_path.hpp"
#include "planning/replan/replanner.hpp"
#include "planning/toppra/toppra.hpp"
#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace apfsim::planning {
namespace {

void expect_vec(const Vec3& got, const Vec3& want, double tol) {
  EXPECT_NEAR(got.x(), want.x(), tol);
  EXPECT_NEAR(got.y(), want.y(), tol);
  EXPECT_NEAR(got.z(), want.z(), tol);
}

AxisLimits limits(double v, double a) { return test::box_limits(v, a); }

// ---------------------------------------------------------------- spline

TEST(CubicSplinePathClamped, TwoPointsWithAPerpendicularTangentMatchTheHandComputedCubic) {
  // y0 = 0, y1 = (10, 0, 0), D = (0, 1, 0), h = 10, M_1 = 0:
  //   M_0 = 3 ((y1 - y0) / h - D) / h = (0.3, -0.3, 0)
  //   q(s) = D s + M_0 s^2 / 2 - M_0 s^3 / (6 h)  ->  q(5) = (3.125, 1.875, 0).
  CubicSplinePath p;
  ASSERT_TRUE(CubicSplinePath::fit({Vec3(0, 0, 0), Vec3(10, 0, 0)}, Vec3(0, 1, 0), &p).ok());
  expect_vec(p.d1(0.0), Vec3(0, 1, 0), 1e-12);
  expect_vec(p.position(5.0), Vec3(3.125, 1.875, 0), 1e-12);
  expect_vec(p.d2(0.0), Vec3(0.3, -0.3, 0), 1e-12);
  expect_vec(p.d2(10.0), Vec3::Zero(), 1e-12);  // natural end
  expect_vec(p.position(10.0), Vec3(10, 0, 0), 0.0);
}

TEST(CubicSplinePathClamped, ChordTangentOnTwoPointsIsTheStraightLine) {
  CubicSplinePath p;
  ASSERT_TRUE(CubicSplinePath::fit({Vec3(1, 2, 3), Vec3(4, 6, 3)}, Vec3(0.6, 0.8, 0), &p).ok());
  for (double s : {0.0, 1.0, 2.5, 5.0}) expect_vec(p.position(s), Vec3(1, 2, 3) + s * Vec3(0.6, 0.8, 0), 1e-12);
}

TEST(CubicSplinePathClamped, IsC2AtInteriorKnotsAndKeepsTheTangent) {
  const std::vector<Vec3> pts{Vec3(0, 0, 2), Vec3(5, 3, 2), Vec3(9, -2, 3), Vec3(14, 1, 2)};
  const Vec3 d = Vec3(-0.3, 0.9, 0.1).normalized();
  CubicSplinePath p;
  ASSERT_TRUE(CubicSplinePath::fit(pts, d, &p).ok());
  expect_vec(p.d1(0.0), d, 1e-12);
  const auto& kn = p.knots_m();
  for (size_t k = 1; k + 1 < kn.size(); ++k) {
    expect_vec(p.position(kn[k]), pts[k], 1e-12);
    expect_vec(p.d1(kn[k] - 1e-9), p.d1(kn[k] + 1e-9), 1e-7);
    expect_vec(p.d2(kn[k] - 1e-9), p.d2(kn[k] + 1e-9), 1e-7);
  }
  expect_vec(p.d2(kn.back()), Vec3::Zero(), 1e-12);
}

TEST(CubicSplinePathClamped, RejectsANonFiniteTangent) {
  CubicSplinePath p;
  EXPECT_FALSE(CubicSplinePath::fit({Vec3(0, 0, 0), Vec3(1, 0, 0)}, Vec3(NAN, 0, 0), &p).ok());
}

// ---------------------------------------------------------------- TOPP-RA from a moving start

Trajectory plan_line(double length_m, double v_max, double a_max, double sd0) {
  CubicSplinePath p;
  EXPECT_TRUE(CubicSplinePath::fit({Vec3(0, 0, 2), Vec3(length_m, 0, 2)}, Vec3(1, 0, 0), &p).ok());
  ToppraOptions o;
  o.start_path_speed_mps = sd0;
  Trajectory t;
  EXPECT_TRUE(plan_time_optimal(p, limits(v_max, a_max), o, &t).ok());
  return t;
}

TEST(ToppraStartSpeed, StraightLineFromCruiseBelowTheLimitMatchesTheTrapezoid) {
  // 10 m, v 2, a 1, from 1.5 m/s: 0.5 s up to 2 (0.875 m), 2 s down (2 m),
  // 7.125 m at 2 m/s (3.5625 s): 6.0625 s.
  const Trajectory t = plan_line(10.0, 2.0, 1.0, 1.5);
  EXPECT_NEAR(t.sample(0.0).v_W_mps.x(), 1.5, 1e-12);
  EXPECT_NEAR(t.duration_s(), 6.0625, 5e-3);
  EXPECT_NEAR(t.sample(t.duration_s()).v_W_mps.norm(), 0.0, 1e-12);
}

TEST(ToppraStartSpeed, TooFastToStopInTimeStartsAtTheFastestSpeedThatCanStop) {
  // 1 m at a = 1 m/s^2 stops from at most sqrt(2 a L) = sqrt(2) m/s.
  const Trajectory t = plan_line(1.0, 10.0, 1.0, 5.0);
  EXPECT_NEAR(t.grid_sd().front(), std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(t.duration_s(), std::sqrt(2.0), 1e-3);
}

TEST(ToppraStartSpeed, AboveTheVelocityBoxStartsAtTheBox) {
  const Trajectory t = plan_line(100.0, 2.0, 1.0, 3.0);
  EXPECT_NEAR(t.grid_sd().front(), 2.0, 1e-12);
}

TEST(ToppraStartSpeed, RejectsANegativeOrNonFiniteStartSpeed) {
  CubicSplinePath p;
  ASSERT_TRUE(CubicSplinePath::fit({Vec3(0, 0, 2), Vec3(5, 0, 2)}, &p).ok());
  Trajectory t;
  for (double sd0 : {-1.0, std::nan(""), HUGE_VAL}) {
    ToppraOptions o;
    o.start_path_speed_mps = sd0;
    EXPECT_FALSE(plan_time_optimal(p, limits(2, 1), o, &t).ok()) << sd0;
  }
}

// ---------------------------------------------------------------- the replanner

ReplanConfig after_apf(const AxisLimits& l, double distance_m = 1.0, double tol_m = 0.5) {
  ReplanConfig c;
  c.policy = ReplanPolicy::kAfterApf;
  c.distance_m = distance_m;
  c.waypoint_tolerance_m = tol_m;
  c.limits = l;
  return c;
}

Replanner make(const std::vector<Vec3>& route, const ReplanConfig& c) {
  Trajectory first;
  EXPECT_TRUE(plan_time_optimal(route, c.limits, ToppraOptions{}, &first).ok());
  Replanner r;
  EXPECT_TRUE(r.configure(c, route, first).ok());
  return r;
}

// Random route in a 40 x 40 x 10 m box, random limits, a vehicle state near it.
TEST(Replanner, SeededSweepAReplanStartsAtTheCurrentStateAndRespectsEveryLimit) {
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> uxy(-20, 20), uz(1, 10), uv(0.5, 4.0), ua(0.3, 3.0), frac(-0.9, 0.9);
  std::uniform_int_distribution<int> npts(2, 6);
  int clamped = 0;
  for (int c = 0; c < 60; ++c) {
    std::vector<Vec3> route;
    const int n = npts(rng);
    while (static_cast<int>(route.size()) < n) {
      const Vec3 p(uxy(rng), uxy(rng), uz(rng));
      if (route.empty() || (p - route.back()).norm() > 3.0) route.push_back(p);
    }
    AxisLimits l;
    l.v_max_mps = Vec3(uv(rng), uv(rng), uv(rng));
    l.a_max_mps2 = Vec3(ua(rng), ua(rng), ua(rng));
    Replanner r = make(route, after_apf(l, 0.0, 0.1));
    const Vec3 q(uxy(rng), uxy(rng), uz(rng));
    const Vec3 v(frac(rng) * l.v_max_mps.x(), frac(rng) * l.v_max_mps.y(), frac(rng) * l.v_max_mps.z());
    const Plan* p = r.on_apf_off(7.5, q, v, q + Vec3(0.5, 0, 0));
    ASSERT_NE(p, nullptr) << "case " << c << ": " << r.last_error();
    const std::string where = "case " + std::to_string(c);
    EXPECT_EQ(p->index, 1);
    EXPECT_DOUBLE_EQ(p->t_start_s, 7.5);
    EXPECT_EQ(p->points_W_m.back(), route.back()) << where;
    const TrajectoryPoint p0 = p->trajectory.sample(0.0);
    expect_vec(p0.p_W_m, q, 1e-12);
    EXPECT_LE(p->start_speed_mps, p->requested_speed_mps + 1e-12) << where;
    if (p->start_speed_mps > p->requested_speed_mps - 1e-9) {
      expect_vec(p0.v_W_mps, v, 1e-9);  // the vehicle's own velocity
    } else {
      ++clamped;  // cannot stop in time from v: starts slower, along v
      expect_vec(p0.v_W_mps, v.normalized() * p->start_speed_mps, 1e-9);
    }
    for (const TrajectoryPoint& s : p->trajectory.sample_uniform(200.0)) {
      ASSERT_TRUE(s.p_W_m.allFinite() && s.v_W_mps.allFinite() && s.a_W_mps2.allFinite()) << where;
      for (int j = 0; j < 3; ++j) {
        EXPECT_LE(std::abs(s.v_W_mps[j]), 1.003 * l.v_max_mps[j]) << where << " t " << s.t_s << " axis " << j;
        EXPECT_LE(std::abs(s.a_W_mps2[j]), 1.003 * l.a_max_mps2[j]) << where << " t " << s.t_s << " axis " << j;
      }
    }
    const TrajectoryPoint end = p->trajectory.sample(p->trajectory.duration_s());
    expect_vec(end.p_W_m, route.back(), 1e-9);
    EXPECT_EQ(end.v_W_mps.norm(), 0.0);
  }
  EXPECT_LT(clamped, 30);  // most start at the vehicle's own velocity
}

const std::vector<Vec3> kRoute{Vec3(0, 0, 2), Vec3(10, 0, 2), Vec3(10, 10, 2), Vec3(20, 10, 2)};

TEST(Replanner, NeverPolicyKeepsThePlan) {
  ReplanConfig c = after_apf(limits(2, 1));
  c.policy = ReplanPolicy::kNever;
  Replanner r = make(kRoute, c);
  EXPECT_EQ(r.on_apf_off(5.0, Vec3(3, 5, 2), Vec3(1, 0, 0), Vec3(8, 0, 2)), nullptr);
  EXPECT_EQ(r.replans(), 0);
}

TEST(Replanner, WithinTheDistanceOfXtkToKeepsThePlan) {
  Replanner r = make(kRoute, after_apf(limits(2, 1), 1.0));
  EXPECT_EQ(r.on_apf_off(5.0, Vec3(5, 0.9, 2), Vec3(1, 0, 0), Vec3(5, 0, 2)), nullptr);
  const Plan* p = r.on_apf_off(6.0, Vec3(5, 1.1, 2), Vec3(1, 0, 0), Vec3(5, 0, 2));
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(r.replans(), 1);
  EXPECT_EQ(p->points_W_m.size(), 4u);  // q and the three waypoints: none reached
  EXPECT_EQ(p->route_index[1], 1);
}

TEST(Replanner, AWaypointWithinToleranceCountsAsReached) {
  Replanner r = make(kRoute, after_apf(limits(2, 1), 1.0, 0.5));
  r.observe(Vec3(10.4, 0.0, 2.0));  // 0.4 m from waypoint 1
  EXPECT_EQ(r.next_waypoint(), 2);
  // Far off to the side of the second leg, before its waypoint: only 2 and 3 remain.
  const Plan* p = r.on_apf_off(9.0, Vec3(14, 3, 2), Vec3(0, 1, 0), Vec3(10, 6, 2));
  ASSERT_NE(p, nullptr);
  ASSERT_EQ(p->points_W_m.size(), 3u);
  EXPECT_EQ(p->route_index[1], 2);
  EXPECT_EQ(p->points_W_m[1], kRoute[2]);
}

TEST(Replanner, AWaypointPassedAlongThePathIsDropped) {
  // Never within tolerance of waypoint 1 (10, 0), but abeam of the second
  // leg at y = 4: the nearest point of the plan lies past waypoint 1.
  Replanner r = make(kRoute, after_apf(limits(2, 1), 1.0, 0.5));
  r.observe(Vec3(8.0, 2.0, 2.0));
  EXPECT_EQ(r.next_waypoint(), 1);
  const Plan* p = r.on_apf_off(9.0, Vec3(12.5, 4.0, 2.0), Vec3(0, 1, 0), Vec3(10, 8, 2));
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(r.next_waypoint(), 2);
  EXPECT_EQ(p->route_index[1], 2);
}

TEST(Replanner, TheGoalIsNeverDroppedByPassing) {
  const std::vector<Vec3> route{Vec3(0, 0, 2), Vec3(10, 0, 2)};
  Replanner r = make(route, after_apf(limits(2, 1)));
  const Plan* p = r.on_apf_off(9.0, Vec3(14, 3, 2), Vec3(1, 0, 0), Vec3(10, 0, 2));  // past the goal
  ASSERT_NE(p, nullptr);
  ASSERT_EQ(p->points_W_m.size(), 2u);
  EXPECT_EQ(p->points_W_m[1], route[1]);
}

TEST(Replanner, ASlowVehicleReplansFromRest) {
  Replanner r = make(kRoute, after_apf(limits(2, 1)));
  const Plan* p = r.on_apf_off(9.0, Vec3(5, 3, 2), Vec3(0.01, 0, 0), Vec3(8, 0, 2));
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->start_speed_mps, 0.0);
  EXPECT_EQ(p->trajectory.sample(0.0).v_W_mps.norm(), 0.0);
}

TEST(Replanner, RejectsABadConfig) {
  Replanner r;
  ReplanConfig c = after_apf(limits(2, 1));
  EXPECT_FALSE(r.configure(c, {Vec3(0, 0, 2)}, Trajectory{}).ok());
  c.distance_m = -1;
  EXPECT_FALSE(r.configure(c, kRoute, Trajectory{}).ok());
  c.distance_m = NAN;
  EXPECT_FALSE(r.configure(c, kRoute, Trajectory{}).ok());
}

TEST(ReplanPolicy, NamesRoundTrip) {
  for (ReplanPolicy p : {ReplanPolicy::kNever, ReplanPolicy::kAfterApf}) {
    ReplanPolicy back{};
    ASSERT_TRUE(parse_replan_policy(replan_policy_name(p), &back));
    EXPECT_EQ(back, p);
  }
  ReplanPolicy x{};
  EXPECT_FALSE(parse_replan_policy("always", &x));
}

// ---------------------------------------------------------------- in the supervisor

TEST(ApfSupervisorReplan, GivenAFarSwitchOffThenTheClockRestartsOnTheNewPlan) {
  const AxisLimits l = limits(2, 1);
  Trajectory first;
  ASSERT_TRUE(plan_time_optimal(kRoute, l, ToppraOptions{}, &first).ok());
  Replanner rp;
  ASSERT_TRUE(rp.configure(after_apf(l), kRoute, first).ok());
  SupervisorConfig c;
  c.v_max_mps = l.v_max_mps;
  ApfSupervisor sup;
  const std::vector<double> offsets{0.01, 0.5};
  ASSERT_TRUE(sup.configure(c, &first, offsets).ok());
  sup.set_replanner(&rp);
  std::vector<Vec3> ref;
  SupervisorInput in;
  in.q_W_m = Vec3(4, 3, 2);
  in.v_W_mps = Vec3(0.5, -0.5, 0);
  in.p_virtual_W_m = in.q_W_m;
  in.t_s = 6.0;
  in.forces.f_t = Vec3(0, 1, 0);  // active
  EXPECT_TRUE(sup.tick(in, &ref).active);
  in.t_s = 6.01;
  in.forces.f_t = Vec3::Zero();  // switches off 3 m from x(6.01)
  const SupervisorTick& k = sup.tick(in, &ref);
  EXPECT_TRUE(k.switched_off);
  ASSERT_TRUE(k.replanned);
  EXPECT_EQ(k.plan, 1);
  EXPECT_DOUBLE_EQ(k.trajectory_time_s, 0.0);
  expect_vec(ref[0], rp.current().trajectory.sample(0.01).p_W_m, 1e-12);
  EXPECT_NEAR((ref[0] - in.q_W_m).norm(), 0.01 * in.v_W_mps.norm(), 1e-3);  // moving on from q along v
  in.t_s = 7.01;
  const SupervisorTick& k2 = sup.tick(in, &ref);
  EXPECT_FALSE(k2.replanned);
  EXPECT_EQ(k2.plan, 1);
  EXPECT_NEAR(k2.trajectory_time_s, 1.0, 1e-12);
  sup.reset();  // a new run starts on the first plan
  in.t_s = 0.0;
  EXPECT_EQ(sup.tick(in, &ref).plan, 0);
  expect_vec(ref[0], first.sample(0.01).p_W_m, 1e-12);
}

}  // namespace
}  // namespace apfsim::planning
