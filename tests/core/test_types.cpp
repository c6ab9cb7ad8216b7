// core/types.hpp: closed-form checks of the small shared helpers.
#include "core/types.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace apfsim {
namespace {

TEST(WrapAngle, GivenAnglesAroundTheCircleWhenWrappedThenInHalfOpenMinusPiToPi) {
  EXPECT_DOUBLE_EQ(wrap_angle_rad(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle_rad(kPi), -kPi);  // +pi maps to -pi: the interval is [-pi, pi)
  EXPECT_DOUBLE_EQ(wrap_angle_rad(-kPi), -kPi);
  EXPECT_NEAR(wrap_angle_rad(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_angle_rad(-5 * kPi / 2), -kPi / 2, 1e-14);
}

TEST(WrapAngle, JustBelowMinusPiWrapsToMinusPiNotPlusPi) {
  // Regression (found with the yaw tracker): fmod gave a tiny negative, and
  // r + 2 pi rounded up to 2 pi, so the result was +pi, outside [-pi, pi).
  const double a = std::nextafter(-kPi, -1e9);
  const double w = wrap_angle_rad(a);
  EXPECT_LT(w, kPi);
  EXPECT_GE(w, -kPi);
}

TEST(WrapAngle, SeededSweepStaysInRangeAndKeepsTheAngle) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (int i = 0; i < 100000; ++i) {
    const double a = (i % 2 == 0) ? u(rng) : kPi * std::round(u(rng));  // odd: exact multiples of pi
    const double w = wrap_angle_rad(a);
    ASSERT_GE(w, -kPi) << a;
    ASSERT_LT(w, kPi) << a;
    ASSERT_NEAR(std::cos(w), std::cos(a), 1e-9) << a;
    ASSERT_NEAR(std::sin(w), std::sin(a), 1e-9) << a;
  }
}

}  // namespace
}  // namespace apfsim
