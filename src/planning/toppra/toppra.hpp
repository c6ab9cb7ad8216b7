// TOPP-RA: time-optimal path parameterisation by reachability analysis
// (Pham & Pham, IEEE T-RO 2018), written from scratch for apfsim.
//
// Problem. Path q(s), s in [0, L] (CubicSplinePath). Variables x = sd^2 and
// u = sdd, uniform grid s_i = i ds, i = 0..N, ds = L / N. On each interval
// [s_i, s_{i+1}] u_i is constant, so x_{i+1} = x_i + 2 ds u_i exactly.
// Constraints, per axis j, with the per-axis box limits of AxisLimits:
//   velocity      |q'_j(s) sd| <= v_j      <=>  x <= (v_j / |q'_j(s)|)^2
//   acceleration  |q'_j(s) u + q''_j(s) x| <= a_j
// and at rest at both ends: x_0 = x_N = 0 (or, with
// ToppraOptions::start_path_speed_mps, x_0 = sd0^2 where the limits allow it).
//
// Discretisation: "interpolation" (in Pham & Pham's terms, as opposed to
// "collocation"), extended with exact interior points. Stage i constrains the pair (u_i, x_i) at BOTH ends of
// its interval: acceleration at s_i with (u_i, x_i) and at s_{i+1} with
// (u_i, x_i + 2 ds u_i); the velocity bound at s_{i+1} is carried by
// K_{i+1}. Because x(s) = x_i + 2 (s - s_i) u_i holds exactly inside the
// interval, any interior point gives constraints that are still linear in
// (u_i, x_i); stage i also gets
//   * velocity + acceleration at the interval midpoint,
//   * velocity at the two quarter points,
//   * velocity + acceleration at every spline knot strictly inside the
//     interval (the path's third derivative jumps there, so the
//     acceleration has a kink between grid points),
//   * velocity + acceleration at 7 evenly spaced points of every spline
//     segment shorter than 8 ds (a short segment can hide inside one grid
//     interval).
// The grid stays uniform. Limits hold to rounding at grid points (both
// one-sided accelerations) and within ~0.3 % in between at N = 1000 even
// with 0.1 m waypoint spacing (plain interpolation: up to ~6 %).
//
// Algorithm. Backward pass: K_N = {0}; K_i = { x : exists u with (u, x)
// feasible at stage i and x + 2 ds u in K_{i+1} }, an interval [0, xmax_i].
// Each step is a 2-variable LP (max x; min x is always 0 since (u, x) =
// (0, 0) is feasible) over ~25 half-planes, solved exactly without an LP
// library: an active-set walk over the vertices of the feasible polygon
// (crossings of one lower and one upper bound on u), O(m) per step and
// 1-3 steps typically, with the full pairwise Fourier-Motzkin enumeration
// as a fallback (the two agree to ~1e-16 relative).
// Forward pass: x_0 = 0 (or sd0^2), u_i = the largest u feasible at (., x_i) with
// x_i + 2 ds u in K_{i+1} (greedy, time-optimal on the grid).
// Time: t_{i+1} = t_i + 2 ds / (sd_i + sd_{i+1}) (exact for constant u).
//
// Never throws; failures come back as a Status with a message.
#pragma once

#include "core/types.hpp"
#include "planning/path/cubic_spline_path.hpp"
#include "planning/toppra/trajectory.hpp"

#include <vector>

namespace apfsim::planning {

struct ToppraOptions {
  int grid_intervals = 1000;  // N, must be in [2, 10'000'000]
  // false: plain interpolation discretisation (grid ends only), for
  // comparison; keep true for flying.
  bool interior_points = true;
  // Path speed sd at s = 0 [m/s] (a re-plan from a moving vehicle; with a
  // unit start tangent it is the speed). The forward pass starts at
  // x_0 = min(sd0^2, xmax_0): where the limits cannot stop the vehicle in
  // time from sd0 (or sd0 breaks the velocity bound at s = 0), it starts at
  // the fastest speed they can, and grid_sd()[0] tells which. 0: at rest.
  double start_path_speed_mps = 0.0;
};

// Fits a CubicSplinePath through points_W_m (start first, then waypoints)
// and parameterises it time-optimally, at rest at both ends. A single
// distinct point gives a duration-0 trajectory that stays at the point.
Status plan_time_optimal(const std::vector<Vec3>& points_W_m, const AxisLimits& limits,
                         const ToppraOptions& options, Trajectory* out);

// Same, on an already fitted path.
Status plan_time_optimal(const CubicSplinePath& path, const AxisLimits& limits, const ToppraOptions& options,
                         Trajectory* out);

}  // namespace apfsim::planning
