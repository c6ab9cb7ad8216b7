#include "scenario/point_checks.hpp"

#include "scenario/obstacle_reader.hpp"
#include "scenario/yaml_section.hpp"
#include "sim/clearance.hpp"

#include <limits>
#include <vector>

namespace apfsim::scenario::detail {

namespace {

class ClearanceCheck {
 public:
  ClearanceCheck(const std::string& path, const WorldGeometry& world, double body_radius_m)
      : path_(path), world_(world), body_radius_m_(body_radius_m) {
    for (const auto& o : world.obstacles) {
      Bound b;
      if (o.kind == Shape::Kind::kMesh && !o.mesh.vertices_m.empty()) {
        Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
        for (const auto& v : o.mesh.vertices_m) {
          lo = lo.cwiseMin(v.cast<double>());
          hi = hi.cwiseMax(v.cast<double>());
        }
        // World box of the rotated local box.
        const Vec3 c = o.X_WS * (0.5 * (lo + hi));
        const Vec3 h = o.X_WS.linear().cwiseAbs() * (0.5 * (hi - lo));
        b.lo = c - h;
        b.hi = c + h;
        b.mesh = true;
        b.cost = static_cast<double>(o.mesh.triangles.size());
      }
      bounds_.push_back(b);
    }
  }

  // Like sim::distance_to_obstacles_m, except that meshes whose bounding box
  // is at least the vehicle radius away are skipped: they can be neither the
  // nearest obstacle of a violation nor contain the point.
  double nearest(const Vec3& p, int* index) {
    double best = std::numeric_limits<double>::infinity();
    int best_i = -1;
    for (size_t i = 0; i < world_.obstacles.size(); ++i) {
      const Bound& b = bounds_[i];
      if (b.mesh && (p - p.cwiseMax(b.lo).cwiseMin(b.hi)).norm() >= body_radius_m_) {
        spend(1.0);
        continue;
      }
      spend(b.cost);
      const double d = sim::distance_to_shape_m(world_.obstacles[i], p);
      if (d < best) {
        best = d;
        best_i = static_cast<int>(i);
      }
    }
    *index = best_i;
    return best;
  }

 private:
  struct Bound {
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    bool mesh = false;
    double cost = 1.0;
  };

  void spend(double cost) {
    work_ += cost;
    if (work_ > limits::kMaxClearanceTests) {
      throw ReadError(path_ + ": world.obstacles: too much geometry to check the start and waypoints against (more than " +
                      fmt(limits::kMaxClearanceTests) + " point-primitive tests); use fewer waypoints, obstacles or triangles");
    }
  }

  const std::string& path_;
  const WorldGeometry& world_;
  double body_radius_m_;
  std::vector<Bound> bounds_;
  double work_ = 0.0;
};

}  // namespace

void check_points_clear(const std::string& path, const Scenario& s, const sim::VehicleModel& vehicle) {
  const double body_radius = vehicle.params.half_extents_m.head<2>().norm();
  const WorldGeometry world = s.world();
  ClearanceCheck clearance(path, world, body_radius);
  auto check_point = [&](const std::string& key, const Vec3& p) {
    int idx = -1;
    const double d = clearance.nearest(p, &idx);
    if (d < 0.0) {
      throw ReadError(path + ": " + key + ": point [" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) +
                      "] is inside obstacle world.obstacles[" + std::to_string(idx) + "] (" +
                      shape_name(world.obstacles[idx]) + ")");
    }
    if (d < body_radius) {
      throw ReadError(path + ": " + key + ": point is " + fmt(d) + " m from world.obstacles[" +
                      std::to_string(idx) + "], closer than the vehicle's radius " + fmt(body_radius) + " m");
    }
    if (world.ground && p.z() < vehicle.params.half_extents_m.z()) {
      throw ReadError(path + ": " + key + ": z = " + fmt(p.z()) + " m puts the vehicle into the ground (needs >= " +
                      fmt(vehicle.params.half_extents_m.z()) + " m)");
    }
  };
  check_point("uav.start", s.uav.start_W_m);
  for (size_t i = 0; i < s.mission.waypoints_W_m.size(); ++i) {
    check_point("mission.waypoints[" + std::to_string(i) + "]", s.mission.waypoints_W_m[i]);
  }
}

}  // namespace apfsim::scenario::detail
