// Run metrics (app/run_metrics.hpp) on synthetic ticks with hand-computed
// answers: no simulator, a straight planned path along x (distance = |y|).
#include "app/run_metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace apfsim;
using app::MetricSample;
using app::RunMetrics;

namespace {

constexpr double kDt = 0.01;
constexpr double kSumTol = 1e-9;  // sums of a few thousand doubles

RunMetrics make(const Vec3& goal = Vec3(40, 0, 2)) {
  app::RunMetricsConfig c;
  c.start_W_m = Vec3(0, 0, 2);
  c.goal_W_m = goal;
  c.goal_tolerance_m = 0.5;
  c.dt_s = kDt;
  c.distance_to_path_m = [](const Vec3& p) { return std::abs(p.y()); };
  return RunMetrics(c);
}

MetricSample at(long k, const Vec3& p, const Vec3& v = Vec3::Zero(), bool active = false, double clearance = NAN) {
  MetricSample s;
  s.t_s = k * kDt;
  s.p_W_m = p;
  s.v_W_mps = v;
  s.apf_active = active;
  s.clearance_m = clearance;
  return s;
}

}  // namespace

TEST(RunMetrics, GivenStraightFlightThenPathLengthFinalDistanceAndNoClearance) {
  RunMetrics m = make();
  for (long k = 0; k <= 1000; ++k) m.add(at(k, Vec3(0.03 * k, 0, 2), Vec3(3, 0, 0)));  // 30 m in 10 s
  EXPECT_NEAR(m.path_length_m(), 30.0, kSumTol);
  EXPECT_NEAR(m.final_distance_m(), 10.0, kSumTol);
  EXPECT_FALSE(m.min_clearance_m().has_value());  // no obstacles: null
  EXPECT_EQ(m.apf_activations(), 0);
  EXPECT_FALSE(m.oscillation());
  EXPECT_FALSE(m.returned_to_trajectory());  // never left it: no activation
}

TEST(RunMetrics, GivenCollisionStepThenTheFinalPointCountsInTheLength) {
  RunMetrics m = make();
  m.add(at(0, Vec3(0, 0, 2)));
  m.add(at(1, Vec3(1, 0, 2)));
  m.add_final_point(Vec3(1, 2, 2));
  EXPECT_NEAR(m.path_length_m(), 3.0, kSumTol);
  EXPECT_NEAR(m.final_distance_m(), std::hypot(39.0, 2.0), kSumTol);
}

TEST(RunMetrics, GivenClearancesAndOffsetsThenMinimumClearanceAndDeviationAtTwentyHertz) {
  RunMetrics m = make();
  // y = k / 10: the deviation is sampled at ticks 0, 5, 10 only -> max 1.0 (tick 10), not 1.2 (tick 12).
  for (long k = 0; k <= 12; ++k) m.add(at(k, Vec3(k * 0.1, k * 0.1, 2), Vec3::Zero(), false, 5.0 - 0.25 * k));
  EXPECT_NEAR(m.max_deviation_m(), 1.0, kSumTol);
  ASSERT_TRUE(m.min_clearance_m().has_value());
  EXPECT_NEAR(*m.min_clearance_m(), 2.0, kSumTol);
}

TEST(RunMetrics, GivenOnOnOffOnThenTwoActivationsAndThreeTicksActive) {
  RunMetrics m = make();
  const bool pattern[] = {false, true, true, false, true, false};
  for (long k = 0; k < 6; ++k) m.add(at(k, Vec3(0, 0, 2), Vec3::Zero(), pattern[k]));
  EXPECT_EQ(m.apf_activations(), 2);
  EXPECT_NEAR(m.apf_active_s(), 3 * kDt, kSumTol);
}

TEST(RunMetrics, GivenBackAndForthInFrontOfAWallThenOscillation) {
  // 60 s stuck around x = 10 +- 1, moving at +-0.5 m/s, switching on every 2 s.
  RunMetrics m = make();
  for (long k = 0; k <= 6000; ++k) {
    const double t = k * kDt;
    const double vx = std::sin(kPi * t) >= 0 ? 0.5 : -0.5;
    m.add(at(k, Vec3(10 + std::sin(kPi * t) / kPi, 0, 2), Vec3(vx, 0, 0), std::fmod(t, 2.0) < 1.0));
  }
  EXPECT_GE(m.approach_reversals(), 3);
  EXPECT_GE(m.apf_activations(), 3);
  EXPECT_TRUE(m.oscillation());
}

TEST(RunMetrics, GivenTheSameSwingsThatEndAtTheGoalThenNoOscillation) {
  RunMetrics m = make(Vec3(10, 0, 2));
  for (long k = 0; k <= 6000; ++k) {
    const double t = k * kDt;
    const double vx = std::sin(kPi * t) >= 0 ? 0.5 : -0.5;
    m.add(at(k, Vec3(10 - 0.2 * std::abs(std::sin(kPi * t)), 0, 2), Vec3(vx, 0, 0), std::fmod(t, 2.0) < 1.0));
  }
  m.add(at(6001, Vec3(10, 0, 2)));  // at the goal
  EXPECT_FALSE(m.oscillation());
}

TEST(RunMetrics, GivenSwingsWhileProgressingThenNoOscillation) {
  // Reversals and activations, but 1 m closer to the goal every 10 s.
  RunMetrics m = make();
  for (long k = 0; k <= 6000; ++k) {
    const double t = k * kDt;
    const double vx = std::sin(kPi * t) >= 0 ? 0.5 : -0.5;
    m.add(at(k, Vec3(0.1 * t + std::sin(kPi * t) / kPi, 0, 2), Vec3(vx, 0, 0), std::fmod(t, 2.0) < 1.0));
  }
  EXPECT_FALSE(m.oscillation());
}

TEST(RunMetrics, GivenReturnAfterTheLastDeactivationThenReturnedOnlyIfHeldTwoSeconds) {
  auto fly = [](double hold_s) {
    RunMetrics m = make();
    long k = 0;
    for (; k < 100; ++k) m.add(at(k, Vec3(k * 0.02, 3.0, 2), Vec3::Zero(), true));  // 1 s active, 3 m off
    const long back = k + static_cast<long>(std::lround(hold_s / kDt));
    for (; k < back; ++k) m.add(at(k, Vec3(k * 0.02, 0.2, 2)));  // on the path
    for (long e = k + 100; k < e; ++k) m.add(at(k, Vec3(k * 0.02, 2.0, 2)));  // then off it again
    return m.returned_to_trajectory();
  };
  EXPECT_TRUE(fly(2.5));
  EXPECT_FALSE(fly(1.5));
}

TEST(RunMetrics, GivenASecondActivationThenOnlyTheStretchAfterTheLastCounts) {
  RunMetrics m = make();
  long k = 0;
  for (; k < 100; ++k) m.add(at(k, Vec3(0, 3, 2), Vec3::Zero(), true));
  for (; k < 500; ++k) m.add(at(k, Vec3(0, 0, 2)));        // 4 s back on the path
  for (; k < 600; ++k) m.add(at(k, Vec3(0, 3, 2), Vec3::Zero(), true));  // active again
  for (; k < 700; ++k) m.add(at(k, Vec3(0, 3, 2)));        // and never back
  EXPECT_FALSE(m.returned_to_trajectory());
}

TEST(RunMetrics, MedianIsTheMiddleValueOrTheMeanOfTheMiddleTwo) {
  std::vector<float> none;
  EXPECT_EQ(app::median(&none), 0.0);
  std::vector<float> odd = {5.0f, 1.0f, 4.0f, 2.0f, 3.0f};
  EXPECT_EQ(app::median(&odd), 3.0);
  std::vector<float> even = {0.004f, 0.001f, 0.003f, 0.002f};
  EXPECT_DOUBLE_EQ(app::median(&even), 0.5 * (double{0.002f} + double{0.003f}));
  std::vector<float> one = {7.0f};
  EXPECT_EQ(app::median(&one), 7.0);
  // Against sorting, over random lengths and values with repeats.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<float> v(1 + rng() % 50);
    for (float& x : v) x = static_cast<float>(rng() % 20) * 0.25f;
    std::vector<float> s = v;
    std::sort(s.begin(), s.end());
    const size_t n = s.size();
    const double expect = n % 2 ? s[n / 2] : 0.5 * (double{s[n / 2 - 1]} + double{s[n / 2]});
    EXPECT_EQ(app::median(&v), expect) << "n = " << n;
  }
}
