// Prescribed obstacle motion as plain data, and its closed-form position.
// Eigen only. Every component (physics, LiDAR, clearance, renderer) places a
// moving obstacle at position_at(motion, start, t): nothing is integrated, so
// nothing drifts and all of them agree at any time.
#pragma once

#include "core/types.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace apfsim {

// Translation-only motion of one obstacle (its orientation never changes).
// The obstacle's start position (its xyz at t = 0) is not stored here: it is
// the translation of the shape's X_WS.
struct ObstacleMotion {
  enum class Kind { kStatic, kVelocity, kPath };
  enum class Mode { kOnce, kLoop, kPingpong };
  Kind kind = Kind::kStatic;
  Vec3 velocity_W_mps = Vec3::Zero();  // kVelocity: constant, forever
  std::vector<Vec3> path_W_m;          // kPath: points after the start, world frame
  double speed_mps = 0.0;              // kPath: constant speed along the polyline
  Mode mode = Mode::kOnce;             // once: stop at the last point; loop: back to the start and
                                       // repeat; pingpong: reverse at either end
  double start_time_s = 0.0;           // waits at its start until then

  // True if the obstacle can leave its start: kVelocity with a non-zero
  // velocity, or kPath with speed_mps > 0 and at least one point. When false,
  // position_at is the start at every time (a non-positive or NaN speed never
  // moves).
  bool moving() const {
    switch (kind) {
      case Kind::kStatic:
        return false;
      case Kind::kVelocity:
        return velocity_W_mps != Vec3::Zero();
      case Kind::kPath:
        return speed_mps > 0.0 && !path_W_m.empty();
    }
    return false;
  }
};

namespace motion_detail {

// Point at arc length s_m (0 <= s_m) along the polyline start -> path[0] ->
// ... -> path[n-1], and back to start when `closed`. Exactly a vertex at a
// vertex's arc length; zero-length segments are skipped (no division). Past
// the end: the last vertex.
inline Vec3 point_at_arc_length(const Vec3& start_W_m, const std::vector<Vec3>& path_W_m, bool closed,
                                double s_m) {
  const size_t n = path_W_m.size();
  const size_t segments = closed ? n + 1 : n;
  Vec3 a = start_W_m;
  for (size_t i = 0; i < segments; ++i) {
    const Vec3& b = i < n ? path_W_m[i] : start_W_m;
    const double len_m = (b - a).norm();
    if (s_m <= len_m) return s_m >= len_m ? b : Vec3(a + (s_m / len_m) * (b - a));  // s < len: len > 0
    s_m -= len_m;
    a = b;
  }
  return a;  // rounding past the end
}

// Length of the polyline start -> path[0] -> ... -> path[n-1] (m), plus the
// closing segment path[n-1] -> start when `closed`.
inline double polyline_length_m(const Vec3& start_W_m, const std::vector<Vec3>& path_W_m, bool closed) {
  double len_m = 0.0;
  Vec3 a = start_W_m;
  for (const Vec3& b : path_W_m) {
    len_m += (b - a).norm();
    a = b;
  }
  if (closed && !path_W_m.empty()) len_m += (start_W_m - a).norm();
  return len_m;
}

}  // namespace motion_detail

// Position (world, m) at time t_s of an obstacle that starts at start_W_m.
// Closed form: before start_time_s the start; kVelocity: start + v (t -
// start_time); kPath: arc length s = speed (t - start_time) along the
// polyline, clamped at its end (once), modulo the closed polyline's length
// (loop) or reflected modulo twice the open length (pingpong).
inline Vec3 position_at(const ObstacleMotion& m, const Vec3& start_W_m, double t_s) {
  if (!m.moving() || !(t_s > m.start_time_s)) return start_W_m;
  const double dt_s = t_s - m.start_time_s;
  if (m.kind == ObstacleMotion::Kind::kVelocity) return start_W_m + dt_s * m.velocity_W_mps;
  using motion_detail::point_at_arc_length;
  using motion_detail::polyline_length_m;
  double s_m = m.speed_mps * dt_s;
  switch (m.mode) {
    case ObstacleMotion::Mode::kOnce:
      return point_at_arc_length(start_W_m, m.path_W_m, false, s_m);
    case ObstacleMotion::Mode::kLoop: {
      const double len_m = polyline_length_m(start_W_m, m.path_W_m, true);
      if (!(len_m > 0.0)) return start_W_m;
      return point_at_arc_length(start_W_m, m.path_W_m, true, std::fmod(s_m, len_m));
    }
    case ObstacleMotion::Mode::kPingpong: {
      const double len_m = polyline_length_m(start_W_m, m.path_W_m, false);
      if (!(len_m > 0.0)) return start_W_m;
      s_m = std::fmod(s_m, 2.0 * len_m);
      if (s_m > len_m) s_m = 2.0 * len_m - s_m;
      return point_at_arc_length(start_W_m, m.path_W_m, false, s_m);
    }
  }
  return start_W_m;
}

}  // namespace apfsim
