#include "app/sensing.hpp"

#include "sim/lidar/bullet_ray_caster.hpp"
#include "sim/lidar/embree_ray_caster.hpp"

#include <exception>

namespace apfsim::app {

perception::ClusteringConfig clustering_config(const scenario::Scenario& s) {
  perception::ClusteringConfig c = s.perception;
  c.ground_removal = s.ground;
  return c;
}

Status Sensing::create(const scenario::Scenario& s, const sim::PhysicsWorld* physics,
                       std::unique_ptr<Sensing>* out) {
  auto sensing = std::unique_ptr<Sensing>(new Sensing());
  try {
    std::shared_ptr<sim::RayCaster> caster;
    if (s.sim.raycaster == scenario::RayCasterKind::kBullet) {
      if (physics == nullptr) return Status::Error(Status::Code::kInvalidInput, "bullet ray caster needs the physics world");
      sim::BulletRayCaster::Options o;
      o.ignore = physics->vehicle_object();
      o.frame_origin_W_m = &physics->origin_W_m();
      caster = std::make_shared<sim::BulletRayCaster>(physics->collision_world(), o);
    } else {
      // Its frame at the start's grid point: the physics' first origin too.
      caster = std::make_shared<sim::EmbreeRayCaster>(s.world(), sim::EmbreeRayCaster::Mode::kPacket16,
                                                      grid_origin_W_m(s.uav.start_W_m));
    }
    sensing->lidar_ = std::make_unique<sim::Lidar>(static_cast<const sim::LidarConfig&>(s.sensor), caster);
  } catch (const std::exception& e) {
    return Status::Error(Status::Code::kInvalidInput, std::string("sensor: ") + e.what());
  }
  sensing->clustering_ = clustering_config(s);
  sensing->backend_ = s.perception.backend;
  if (std::string e; !perception::backend_available(sensing->backend_, &e)) {
    return Status::Error(Status::Code::kInvalidInput, "perception.backend: " + e);
  }
  sensing->tracker_ = perception::ClusterTracker(s.perception.tracking);
  // The sensor's noise stream is its own, derived from the scenario seed.
  sensing->rng_.seed(s.seed * 0x9E3779B97F4A7C15ULL + 0x5EED);
  *out = std::move(sensing);
  return Status::Ok();
}

const std::vector<PerceivedObstacle>& Sensing::scan(const Vec3& p_W_m, const Mat3& R_WS, double t_s) {
  lidar_->caster().set_time(t_s);
  lidar_->scan(p_W_m, R_WS, &rng_, &scan_);
  obstacles_ = perception::cluster(scan_.points_W_m, p_W_m, clustering_, backend_);
  tracker_.update(t_s, &obstacles_);
  return obstacles_;
}

Status level_scan(const scenario::Scenario& s, const Vec3& at_W_m, double yaw_rad, LevelScan* out) {
  scenario::Scenario blind = s;
  blind.sim.raycaster = scenario::RayCasterKind::kEmbree;  // no physics world here
  std::unique_ptr<Sensing> sensing;
  if (Status st = Sensing::create(blind, nullptr, &sensing); !st.ok()) {
    return Status::Error(st.code, s.path + ": " + st.message);
  }
  const Mat3 R = Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()).toRotationMatrix();
  out->obstacles = sensing->scan(at_W_m, R, 0.0);  // the world at t = 0
  out->scan = sensing->last_scan();
  return Status::Ok();
}

}  // namespace apfsim::app
