#include "planning/apf/apf_forces.hpp"

#include <cmath>

namespace apfsim::planning {

ApfForces repulsive_force_single(const Vec3& q_W_m, double phi_rad, const Vec3& q_o_W_m, const Vec3& centroid_W_m,
                                 const ApfParams& params) {
  ApfForces f;
  if (!q_W_m.allFinite() || !q_o_W_m.allFinite() || !centroid_W_m.allFinite() || !std::isfinite(phi_rad)) return f;
  const double d0 = params.d0_m;
  const double d_min = params.d_min_m > 0.0 ? params.d_min_m : 1e-9;
  if (!(d0 > 0.0)) return f;

  Vec3 e = q_W_m - q_o_W_m;  // obstacle -> vehicle
  const double d_raw = e.norm();
  if (d_raw > d0) return f;  // beyond the influence distance
  double d = d_raw;
  if (d < d_min) {
    d = d_min;
    if (d_raw > 0.0) {
      e *= d_min / d_raw;
    } else {
      e = -d_min * Vec3(std::cos(phi_rad), std::sin(phi_rad), 0.0);  // contact: push backwards
    }
  }
  if (d > d0) return f;  // d_min > d0: nothing sensible to do
  const double scale = (1.0 / d - 1.0 / d0) / (d * d * d);

  f.f_rt = params.k_rt * scale * e;

  // Eq. 7: theta = wrap(phi - rho), rho the bearing of the centroid.
  const Vec3 to_c = centroid_W_m - q_W_m;
  const double rho = std::atan2(to_c.y(), to_c.x());  // atan2(0, 0) = 0
  const double theta = wrap_angle_rad(phi_rad - rho);
  const double rx = e.x(), ry = e.y();
  const Vec3 rot = (theta >= 0.0) ? Vec3(ry, -rx, 0.0)    // [[0, 1], [-1, 0]] (r - r_o)
                                  : Vec3(-ry, rx, 0.0);   // [[0, -1], [1, 0]] (r - r_o)
  f.f_rr = params.k_rr * scale * rot;
  f.f_t = f.f_rt + f.f_rr;
  return f;
}

ApfForces compute_repulsive_forces(const Vec3& q_W_m, double phi_rad, const std::vector<PerceivedObstacle>& obstacles,
                                   const ApfParams& params) {
  ApfForces total;
  const bool centroid = params.obstacle_point == ApfParams::ObstaclePoint::kCentroid;
  for (const PerceivedObstacle& o : obstacles) {
    const ApfForces f =
        repulsive_force_single(q_W_m, phi_rad, centroid ? o.centroid_W_m : o.nearest_W_m, o.centroid_W_m, params);
    total.f_rt += f.f_rt;
    total.f_rr += f.f_rr;
  }
  total.f_t = total.f_rt + total.f_rr;
  return total;
}

Vec3 attractive_force(const Vec3& q_W_m, const Vec3& goal_W_m, double k_att, double max_N) {
  if (!q_W_m.allFinite() || !goal_W_m.allFinite() || !std::isfinite(k_att)) return Vec3::Zero();
  Vec3 f = k_att * (goal_W_m - q_W_m);
  if (max_N > 0.0 && std::isfinite(max_N)) {
    const double n = f.norm();
    if (n > max_N) f *= max_N / n;
  }
  return f;
}

}  // namespace apfsim::planning
