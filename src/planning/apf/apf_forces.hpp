// Artificial potential field forces of Batinovic et al. (Section III-D,
// Eqs. 3-7), Eigen only.
//
// Per perceived obstacle i, with q_o its nearest point (or centroid, see
// ApfParams::obstacle_point) and d = max(|q - q_o|, d_min):
//   F_rt = k_rt (1/d - 1/d0) (1/d^3) (q - q_o)            (Eq. 3, as printed,
//                                                          including 1/d^3)
//   F_rr = k_rr (1/d - 1/d0) (1/d^3) [R (r - r_o); 0]      (Eq. 6, X-Y plane)
// for d <= d0, and zero beyond d0. r, r_o are the xy parts of q, q_o and
//   R = [[0, 1], [-1, 0]]  if theta >= 0,   R = [[0, -1], [1, 0]]  if theta < 0
// (Eq. 7) with theta = wrap(phi - rho_i) in [-pi, pi), phi the heading of the
// vehicle along the trajectory and rho_i = atan2 of the xy vector from the
// vehicle to the obstacle's centroid C_i. Totals are sums over obstacles and
// f_t = f_rt + f_rr. k_rr = 0 is the conventional (translational) APF.
//
// Physical sense of the rotation (world z up, angles counter-clockwise):
// theta >= 0 means the centroid bears to the RIGHT of the heading (or dead
// ahead, theta = 0). R = [[0,1],[-1,0]] turns the obstacle-to-vehicle vector
// (r - r_o) by -90 deg (clockwise), so F_rr is tangential to the circle
// around the obstacle and makes the vehicle circulate clockwise around it
// seen from above: the vehicle is pushed to its LEFT (and forward while it is
// still approaching), i.e. away from the side the obstacle is on, passing it
// with the obstacle on its right. Dead ahead (theta = 0) it also turns left.
// For theta < 0 (obstacle to the left) the mirror image: counter-clockwise
// circulation, pushed to the right. Example: heading +x, obstacle at
// (3, -4) relative (right): r - r_o = (-3, 4), R (r - r_o) = (4, 3):
// forward and left.
//
// Guards (never NaN): d is floored at d_min_m, and when |q - q_o| < d_min_m
// the direction (q - q_o) is rescaled to length d_min_m, so the force
// saturates at its d_min value instead of shrinking to 0 at contact. If q
// coincides with q_o exactly, the translational direction is taken as
// "backwards", -(cos phi, sin phi, 0); F_rr uses the same rescaled xy vector
// (zero when the obstacle is straight above or below). Non-finite inputs
// give zero force for that obstacle.
#pragma once

#include "core/geometry.hpp"
#include "core/types.hpp"

#include <vector>

namespace apfsim::planning {

struct ApfParams {
  double k_rt = 153.0;   // translational repulsive gain
  double k_rr = 1720.0;  // rotational repulsive gain (0: conventional APF)
  double d0_m = 15.0;    // influence distance
  double f_threshold = 0.2;  // |F_t| >= this activates the APF (Sec. III-C)
  double d_min_m = 0.05;     // floor on d to avoid blow-up
  enum class ObstaclePoint { kNearest, kCentroid } obstacle_point = ObstaclePoint::kNearest;
};

struct ApfForces {
  Vec3 f_rt = Vec3::Zero();  // sum of translational components
  Vec3 f_rr = Vec3::Zero();  // sum of rotational components (z = 0)
  Vec3 f_t = Vec3::Zero();   // f_rt + f_rr
};

// Repulsive forces on a vehicle at q_W_m flying with heading phi_rad.
ApfForces compute_repulsive_forces(const Vec3& q_W_m, double phi_rad, const std::vector<PerceivedObstacle>& obstacles,
                                   const ApfParams& params);

// Forces of one obstacle point q_o (with centroid c for the angle rho).
ApfForces repulsive_force_single(const Vec3& q_W_m, double phi_rad, const Vec3& q_o_W_m, const Vec3& centroid_W_m,
                                 const ApfParams& params);

// Sec. III-C switch: true when |f_t| >= f_threshold (false for a non-finite
// f_t). The supervisor (supervisor.hpp) switches with it.
inline bool apf_active(const ApfForces& forces, double f_threshold) {
  return forces.f_t.allFinite() && forces.f_t.norm() >= f_threshold;
}
inline bool apf_active(const ApfForces& forces, const ApfParams& params) {
  return apf_active(forces, params.f_threshold);
}

// Attractive force of the classic Khatib APF baseline (not used by the
// paper's method, where U_a = 0): quadratic potential U_a = k_att |q_g - q|^2 / 2,
// F_att = k_att (q_g - q), saturated in magnitude at max_N (beyond
// |q_g - q| = max_N / k_att it becomes the conic field of constant magnitude
// max_N pointing at the goal). max_N <= 0 or +inf: no saturation.
// Non-finite input gives zero.
Vec3 attractive_force(const Vec3& q_W_m, const Vec3& goal_W_m, double k_att, double max_N);

}  // namespace apfsim::planning
