// Closed-form and API tests of TOPP-RA and Trajectory.
#include "planning/toppra/toppra.hpp"
#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace apfsim::planning {
namespace {

AxisLimits limits(double v, double a) { return test::box_limits(v, a); }

TEST(Toppra, StraightLine30mIs17s) {
  // v = 2, a = 1: 2 s to accelerate over 2 m, 26 m cruise = 13 s, 2 s decel.
  Trajectory traj;
  ASSERT_TRUE(plan_time_optimal({Vec3(0, 0, 0), Vec3(30, 0, 0)}, limits(2, 1), ToppraOptions{}, &traj).ok());
  EXPECT_NEAR(traj.duration_s(), 17.0, 17.0 * 1e-3);
  EXPECT_NEAR(traj.duration_s(), 17.0, 17.0 * 1e-4);  // in practice much closer than the 0.1% spec
  // Profile: v = t in the ramp, 2 in the cruise, symmetric ramp down.
  EXPECT_NEAR(traj.sample(1.0).v_W_mps.x(), 1.0, 1e-2);
  EXPECT_NEAR(traj.sample(1.0).p_W_m.x(), 0.5, 1e-2);
  EXPECT_NEAR(traj.sample(1.0).a_W_mps2.x(), 1.0, 1e-9);
  EXPECT_NEAR(traj.sample(8.5).v_W_mps.x(), 2.0, 1e-9);
  EXPECT_NEAR(traj.sample(8.5).a_W_mps2.x(), 0.0, 1e-9);
  EXPECT_NEAR(traj.sample(8.5).p_W_m.x(), 15.0, 1e-2);
  EXPECT_NEAR(traj.sample(16.0).v_W_mps.x(), 1.0, 1e-2);
  EXPECT_NEAR(traj.sample(16.0).a_W_mps2.x(), -1.0, 1e-9);
  EXPECT_EQ(traj.sample(8.5).v_W_mps.y(), 0.0);
  EXPECT_EQ(traj.sample(8.5).p_W_m.z(), 0.0);
}

TEST(Toppra, StraightLineCoarseGridStillAccurate) {
  Trajectory traj;
  ToppraOptions opt;
  opt.grid_intervals = 100;
  ASSERT_TRUE(plan_time_optimal({Vec3(0, 0, 0), Vec3(30, 0, 0)}, limits(2, 1), opt, &traj).ok());
  EXPECT_NEAR(traj.duration_s(), 17.0, 17.0 * 1e-2);
  EXPECT_GE(traj.duration_s(), 17.0 - 1e-9);  // can never beat the continuous optimum
}

TEST(Toppra, DiagonalLineUsesEveryAxisLimit) {
  // Direction (1,1,1)/sqrt3: each axis carries 1/sqrt3 of the motion, so the
  // path speed may reach v sqrt3 and the path acceleration a sqrt3.
  // T = L / v_eff + v_eff / a_eff = 30 / (2 sqrt3) + 2 = 10.660254 s.
  const Vec3 dir = Vec3(1, 1, 1).normalized();
  Trajectory traj;
  ASSERT_TRUE(plan_time_optimal({Vec3(1, 2, 3), Vec3(1, 2, 3) + 30.0 * dir}, limits(2, 1), ToppraOptions{}, &traj).ok());
  EXPECT_NEAR(traj.duration_s(), 30.0 / (2.0 * std::sqrt(3.0)) + 2.0, 1e-3 * 10.66);
  const TrajectoryPoint mid = traj.sample(0.5 * traj.duration_s());
  EXPECT_NEAR(mid.v_W_mps.x(), 2.0, 1e-6);
  EXPECT_NEAR(mid.v_W_mps.z(), 2.0, 1e-6);
}

TEST(Toppra, TriangularProfileWhenTooShortToCruise) {
  // L = 2 m, v = 2, a = 1: v^2/a = 4 m > L, never reaches v_max.
  // T = 2 sqrt(L / a) = 2 sqrt2 = 2.8284271 s, peak speed sqrt(a L) = sqrt2.
  Trajectory traj;
  ASSERT_TRUE(plan_time_optimal({Vec3(0, 0, 0), Vec3(0, 2, 0)}, limits(2, 1), ToppraOptions{}, &traj).ok());
  EXPECT_NEAR(traj.duration_s(), 2.0 * std::sqrt(2.0), 1e-3 * 2.83);
  EXPECT_NEAR(traj.sample(0.5 * traj.duration_s()).v_W_mps.y(), std::sqrt(2.0), 1e-2);
}

TEST(Toppra, PerAxisLimitsAreIndependent) {
  // Motion along z only: only the z limits matter.
  AxisLimits l = limits(2, 1);
  l.v_max_mps.z() = 1.0;
  l.a_max_mps2.z() = 0.5;
  Trajectory traj;
  ASSERT_TRUE(plan_time_optimal({Vec3(0, 0, 0), Vec3(0, 0, 10)}, l, ToppraOptions{}, &traj).ok());
  // T = L / v + v / a = 10 + 2 = 12 s.
  EXPECT_NEAR(traj.duration_s(), 12.0, 12e-3);
}

TEST(Toppra, EndpointsAndRestAndClamping) {
  const std::vector<Vec3> pts = {Vec3(0, 0, 2), Vec3(6, 4, 3), Vec3(10, -3, 5), Vec3(15, 2, 2)};
  Trajectory traj;
  ASSERT_TRUE(plan_time_optimal(pts, limits(3, 1.5), ToppraOptions{}, &traj).ok());
  const double T = traj.duration_s();
  ASSERT_GT(T, 0.0);
  EXPECT_EQ(traj.sample(0.0).p_W_m, pts.front());
  EXPECT_EQ(traj.sample(T).p_W_m, pts.back());
  EXPECT_EQ(traj.sample(0.0).v_W_mps, Vec3::Zero());
  EXPECT_EQ(traj.sample(T).v_W_mps, Vec3::Zero());
  const TrajectoryPoint before = traj.sample(-4.0);
  EXPECT_EQ(before.p_W_m, pts.front());
  EXPECT_EQ(before.t_s, 0.0);
  const TrajectoryPoint after = traj.sample(T + 100.0);
  EXPECT_EQ(after.p_W_m, pts.back());
  EXPECT_EQ(after.v_W_mps, Vec3::Zero());
  EXPECT_EQ(after.a_W_mps2, Vec3::Zero());
  EXPECT_EQ(after.t_s, T);
  EXPECT_EQ(traj.s_at(T), traj.path_length_m());
  EXPECT_EQ(traj.s_at(0.0), 0.0);
  EXPECT_TRUE(traj.sample(std::nan("")).p_W_m.allFinite());
}

TEST(Toppra, SampleUniformAt100Hz) {
  Trajectory traj;
  ASSERT_TRUE(plan_time_optimal({Vec3(0, 0, 0), Vec3(30, 0, 0)}, limits(2, 1), ToppraOptions{}, &traj).ok());
  const auto pts = traj.sample_uniform(100.0);
  const double T = traj.duration_s();
  ASSERT_GE(pts.size(), 1700u);
  EXPECT_EQ(pts.size(), static_cast<size_t>(std::ceil(T * 100.0 - 1e-9)) + 1);
  for (size_t k = 0; k + 1 < pts.size(); ++k) EXPECT_NEAR(pts[k].t_s, 0.01 * static_cast<double>(k), 1e-12);
  EXPECT_EQ(pts.back().t_s, T);
  EXPECT_EQ(pts.back().p_W_m, Vec3(30, 0, 0));
  EXPECT_TRUE(traj.sample_uniform(0.0).empty());
  EXPECT_TRUE(traj.sample_uniform(-5.0).empty());
}

TEST(Toppra, SampleUniformKeepingEveryTenthIsEveryTenthOfTheFullGridAndTheEnd) {
  Trajectory traj;
  ASSERT_TRUE(plan_time_optimal({Vec3(0, 0, 2), Vec3(12, 5, 3), Vec3(20, 0, 2)}, limits(2, 1), ToppraOptions{}, &traj).ok());
  const auto all = traj.sample_uniform(100.0);
  const auto tenth = traj.sample_uniform(100.0, 10);
  ASSERT_EQ(tenth.size(), (all.size() - 2) / 10 + 2);  // k = 0, 10, ... below the end, then the end
  for (size_t i = 0; i + 1 < tenth.size(); ++i) EXPECT_EQ(tenth[i].p_W_m, all[10 * i].p_W_m) << i;
  EXPECT_EQ(tenth.back().t_s, all.back().t_s);
  EXPECT_EQ(traj.sample_uniform(100.0, 0).size(), all.size());  // 0 is taken as 1
}

TEST(Toppra, VelocityAndAccelerationAreDerivativesOfPosition) {
  // s(t) is sampled exactly (quadratic within an interval), so central
  // differences of the position must reproduce v and a.
  const std::vector<Vec3> pts = {Vec3(0, 0, 2), Vec3(6, 4, 3), Vec3(10, -3, 5), Vec3(15, 2, 2)};
  Trajectory traj;
  ASSERT_TRUE(plan_time_optimal(pts, limits(3, 1.5), ToppraOptions{}, &traj).ok());
  const double h = 1e-4;
  const auto& tg = traj.grid_t();
  for (double f : {0.1, 0.25, 0.4, 0.55, 0.7, 0.9}) {
    // Middle of a grid interval, so that t +- h stays inside it.
    const size_t i = static_cast<size_t>(f * static_cast<double>(tg.size() - 1));
    const double t = 0.5 * (tg[i] + tg[i + 1]);
    ASSERT_LT(2 * h, tg[i + 1] - tg[i]);
    const Vec3 pm = traj.sample(t - h).p_W_m, p0 = traj.sample(t).p_W_m, pp = traj.sample(t + h).p_W_m;
    const TrajectoryPoint s = traj.sample(t);
    EXPECT_NEAR(((pp - pm) / (2 * h) - s.v_W_mps).norm(), 0.0, 1e-5) << t;
    EXPECT_NEAR(((pp - 2 * p0 + pm) / (h * h) - s.a_W_mps2).norm(), 0.0, 1e-3) << t;
  }
}

TEST(Toppra, SIsMonotone) {
  Trajectory traj;
  ASSERT_TRUE(plan_time_optimal({Vec3(0, 0, 0), Vec3(4, 4, 0), Vec3(8, 0, 0)}, limits(2, 1), ToppraOptions{}, &traj).ok());
  double prev = -1.0;
  for (double t = 0.0; t <= traj.duration_s(); t += 0.003) {
    const double s = traj.s_at(t);
    EXPECT_GE(s, prev);
    prev = s;
  }
}

TEST(Toppra, ZeroLengthPathStaysAtThePoint) {
  const Vec3 a(1, 2, 3);
  Trajectory traj;
  ASSERT_TRUE(plan_time_optimal({a, a}, limits(2, 1), ToppraOptions{}, &traj).ok());
  EXPECT_EQ(traj.duration_s(), 0.0);
  EXPECT_EQ(traj.sample(0.0).p_W_m, a);
  EXPECT_EQ(traj.sample(3.0).p_W_m, a);
  EXPECT_EQ(traj.sample(3.0).v_W_mps, Vec3::Zero());
  const auto pts = traj.sample_uniform(100.0);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_EQ(pts[0].p_W_m, a);
  ASSERT_TRUE(plan_time_optimal({a}, limits(2, 1), ToppraOptions{}, &traj).ok());
  EXPECT_EQ(traj.duration_s(), 0.0);
}

TEST(Toppra, DuplicateWaypointsAreHandled) {
  Trajectory a, b;
  ASSERT_TRUE(plan_time_optimal({Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(5, 5, 0), Vec3(5, 5, 0), Vec3(10, 0, 0)},
                                limits(2, 1), ToppraOptions{}, &a)
                  .ok());
  ASSERT_TRUE(plan_time_optimal({Vec3(0, 0, 0), Vec3(5, 5, 0), Vec3(10, 0, 0)}, limits(2, 1), ToppraOptions{}, &b).ok());
  EXPECT_DOUBLE_EQ(a.duration_s(), b.duration_s());
}

TEST(Toppra, RejectsInvalidInputWithMessage) {
  Trajectory traj;
  const std::vector<Vec3> line = {Vec3(0, 0, 0), Vec3(10, 0, 0)};
  auto expect_fail = [&](const std::vector<Vec3>& pts, const AxisLimits& l, int n, const char* what) {
    ToppraOptions opt;
    opt.grid_intervals = n;
    const Status st = plan_time_optimal(pts, l, opt, &traj);
    EXPECT_FALSE(st.ok()) << what;
    EXPECT_FALSE(st.message.empty()) << what;
  };
  expect_fail({}, limits(2, 1), 1000, "no points");
  expect_fail({Vec3(0, 0, 0), Vec3(std::nan(""), 0, 0)}, limits(2, 1), 1000, "NaN point");
  expect_fail(line, limits(0, 1), 1000, "zero v");
  expect_fail(line, limits(2, -1), 1000, "negative a");
  AxisLimits nan_l = limits(2, 1);
  nan_l.v_max_mps.y() = std::nan("");
  expect_fail(line, nan_l, 1000, "NaN v");
  AxisLimits inf_l = limits(2, 1);
  inf_l.a_max_mps2.z() = std::numeric_limits<double>::infinity();
  expect_fail(line, inf_l, 1000, "inf a");
  expect_fail(line, limits(2, 1), 1, "one interval");
  expect_fail(line, limits(2, 1), 0, "zero intervals");
  EXPECT_FALSE(plan_time_optimal(line, limits(2, 1), ToppraOptions{}, nullptr).ok());
  const Status st = plan_time_optimal(line, limits(-2, 1), ToppraOptions{}, &traj);
  EXPECT_EQ(st.code, Status::Code::kInvalidInput);
  EXPECT_NE(st.message.find("v_max"), std::string::npos);
}

TEST(Toppra, HeadingFollowsTangent) {
  Trajectory traj;
  ASSERT_TRUE(plan_time_optimal({Vec3(0, 0, 0), Vec3(0, 10, 0)}, limits(2, 1), ToppraOptions{}, &traj).ok());
  EXPECT_NEAR(traj.heading_rad(1.0), kPi / 2, 1e-12);
}

}  // namespace
}  // namespace apfsim::planning
