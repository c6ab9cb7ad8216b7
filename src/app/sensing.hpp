// The vehicle's LiDAR and the clustering behind it, as the run loop sees
// them: a pose in, obstacles out.
#pragma once

#include "core/geometry.hpp"
#include "perception/clustering.hpp"
#include "perception/tracking.hpp"
#include "scenario/scenario.hpp"
#include "sim/lidar/lidar.hpp"
#include "sim/physics_world.hpp"

#include <memory>
#include <random>
#include <vector>

namespace apfsim::app {

perception::ClusteringConfig clustering_config(const scenario::Scenario& s);

class Sensing {
 public:
  // Builds the ray caster chosen by sim.raycaster from the same geometry the
  // physics collides with. `physics` may be null for the embree back end.
  static Status create(const scenario::Scenario& s, const sim::PhysicsWorld* physics,
                       std::unique_ptr<Sensing>* out);

  // One scan from the sensor at p_W_m with attitude R_WS, against the
  // obstacles' poses at t_s (moving obstacles), then clustering.
  const std::vector<PerceivedObstacle>& scan(const Vec3& p_W_m, const Mat3& R_WS, double t_s);

  const sim::LidarScan& last_scan() const { return scan_; }
  const std::vector<PerceivedObstacle>& obstacles() const { return obstacles_; }
  // The tracks after the last scan (perception/tracking.hpp).
  const std::vector<perception::Track>& tracks() const { return tracker_.tracks(); }
  double rate_hz() const { return lidar_->config().rate_hz; }

 private:
  std::unique_ptr<sim::Lidar> lidar_;
  perception::ClusteringConfig clustering_;
  perception::ClusteringBackend backend_ = perception::ClusteringBackend::kFast;
  std::mt19937_64 rng_;
  sim::LidarScan scan_;
  std::vector<PerceivedObstacle> obstacles_;
  perception::ClusterTracker tracker_;
};

// `apfsim scan` (and apfsim.scan in Python): one scan from a level sensor
// at at_W_m with heading yaw_rad, against the world at t = 0, with the
// Embree caster (no physics world is built). Fails with "<file>: <problem>"
// when the scenario's sensing cannot be built.
struct LevelScan {
  sim::LidarScan scan;
  std::vector<PerceivedObstacle> obstacles;
};
Status level_scan(const scenario::Scenario& s, const Vec3& at_W_m, double yaw_rad, LevelScan* out);

}  // namespace apfsim::app
