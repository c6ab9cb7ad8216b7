// Shared fixtures of the planning tests: per-axis box limits and the
// straight 30 m line most closed-form cases fly.
#pragma once

#include "planning/toppra/toppra.hpp"

#include <gtest/gtest.h>

namespace apfsim::planning::test {

// The same velocity and acceleration limit on every axis.
inline AxisLimits box_limits(double v_mps, double a_mps2) {
  AxisLimits l;
  l.v_max_mps = Vec3::Constant(v_mps);
  l.a_max_mps2 = Vec3::Constant(a_mps2);
  return l;
}

// (0, 0, 2) -> (30, 0, 2) at v_max 2 m/s, a_max 1 m/s^2: 17 s.
inline Trajectory straight_line_30m() {
  Trajectory t;
  EXPECT_TRUE(plan_time_optimal({Vec3(0, 0, 2), Vec3(30, 0, 2)}, box_limits(2, 1), ToppraOptions{}, &t).ok());
  return t;
}

}  // namespace apfsim::planning::test
