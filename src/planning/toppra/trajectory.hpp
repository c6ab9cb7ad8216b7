// Time-parameterised trajectory q(s(t)) produced by TOPP-RA.
//
// Storage: the uniform s grid s_0..s_N, the path speed sd_i = ds/dt at each
// grid point, the constant path acceleration u_i = sdd on each interval
// [s_i, s_{i+1}] and the grid times t_i. Inside an interval u is constant, so
// s(t) = s_i + sd_i tau + u_i tau^2 / 2 with tau = t - t_i (exact, no
// re-integration). Then
//   p = q(s),  v = q'(s) sd,  a = q'(s) sdd + q''(s) sd^2,
//   j = q'''(s) sd^3 + 3 q''(s) sd sdd           (inside an interval).
// TrajectoryPoint::yaw_rad is left at 0; use heading_rad() for the path
// tangent heading if a yaw reference is wanted.
#pragma once

#include "core/types.hpp"
#include "planning/path/cubic_spline_path.hpp"

#include <vector>

namespace apfsim::planning {

class Trajectory {
 public:
  Trajectory() = default;

  // Builds from grid data (used by plan_time_optimal). sd.size() == s.size()
  // == t.size() == N + 1 and u.size() == N; a single grid point (N = 0)
  // makes a zero-duration trajectory. No validation beyond sizes.
  static Trajectory from_grid(CubicSplinePath path, std::vector<double> s, std::vector<double> sd,
                              std::vector<double> u, std::vector<double> t);

  double duration_s() const { return t_.empty() ? 0.0 : t_.back(); }

  // Clamps t to [0, T]. Before the start: at rest at the start (or, for a
  // trajectory that starts in motion, grid_sd()[0] > 0, its state at t = 0);
  // past the end: at rest at the goal (v = a = j = 0). The returned t_s is
  // the clamped time.
  TrajectoryPoint sample(double t_s) const;
  // Samples at t = k / rate_hz for k = 0, 1, ... while t < T, plus a final
  // sample exactly at T. rate_hz <= 0 (or NaN) gives an empty vector.
  // keep_every > 1 keeps only the samples k = 0, keep_every, 2 keep_every, ...
  // of that grid (and still the end point).
  std::vector<TrajectoryPoint> sample_uniform(double rate_hz, std::size_t keep_every = 1) const;

  const CubicSplinePath& path() const { return path_; }
  // Length of the path parameter range, path().length_m() (chord-length
  // parameter, so s_at(duration_s()) == path_length_m()). For the true
  // geometric length use path().arc_length_m().
  double path_length_m() const { return path_.length_m(); }
  double s_at(double t_s) const;
  double sd_at(double t_s) const;  // ds/dt
  // atan2 of the xy part of the path tangent at s(t) (0 if it is vertical).
  double heading_rad(double t_s) const;

  // Grid data (for tests and diagnostics).
  const std::vector<double>& grid_s() const { return s_; }
  const std::vector<double>& grid_sd() const { return sd_; }
  const std::vector<double>& grid_u() const { return u_; }
  const std::vector<double>& grid_t() const { return t_; }

 private:
  // Interval index i with t_i <= t < t_{i+1}, t already clamped into [0, T).
  int interval_at(double t) const;
  // s, sd, sdd at clamped time t; `i` receives the interval (-1: at rest).
  void state_at(double t, double* s, double* sd, double* sdd, int* i) const;

  CubicSplinePath path_;
  std::vector<double> s_, sd_, u_, t_;
};

}  // namespace apfsim::planning
