// The Bullet world: static obstacles and ground, and the quadcopter as one
// rigid body built from the URDF's inertial and collision data. Rotors are
// first-order motors whose thrust acts along body +z at the rotor hub; rotor
// drag gives the yaw reaction torque; linear air drag acts at the CoM.
// Bullet types stay behind this interface.
//
// Floating origin: Bullet is the single-precision build, whose float moves
// in 2 mm steps at 19 km (a 1 kHz step slower than 1 m/s would round to no
// motion). Its coordinates are therefore the world's minus an origin kept
// near the vehicle: reset() puts it on the kOriginGrid_m grid point nearest
// the start, and a step that leaves the vehicle more than kRecentre_m from it
// (on any axis) moves it by whole grid cells to the grid point nearest the
// vehicle; the vehicle's float position then shifts exactly (a multiple of
// 256 m), every obstacle is placed again from its double-precision pose.
// Everything this interface gives and takes is in the world frame (double);
// collision_world() is in Bullet's frame: world minus origin_W_m().
// A scenario within 128 m of the world origin that stays within 512 m of
// its start never moves the origin off 0.
#pragma once

#include "core/geometry.hpp"
#include "core/types.hpp"
#include "sim/vehicle_model.hpp"

#include <memory>
#include <vector>

class btCollisionWorld;
class btCollisionObject;
class btVector3;

namespace apfsim::sim {

struct PhysicsConfig {
  double rate_hz = 1000.0;  // physics step rate; an integer multiple of the control rate
};

struct ContactInfo {
  bool in_contact = false;
  int obstacle_index = -2;  // -1: ground, >= 0: world obstacle, -2: none
  Vec3 p_W_m = Vec3::Zero();
};

class PhysicsWorld {
 public:
  PhysicsWorld(const VehicleModel& vehicle, const WorldGeometry& world, const PhysicsConfig& config);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // Vehicle at rest at p_W_m with yaw, level, rotors spinning at hover thrust;
  // time 0, moving obstacles back at their pose at t = 0.
  void reset(const Vec3& p_W_m, double yaw_rad);

  // Overwrites the body's velocities (world-frame linear, body-frame
  // angular). Values are passed through unchecked: the flight loop's fault
  // injection uses it to give the physics a non-finite state.
  void set_velocity(const Vec3& v_W_mps, const Vec3& w_B_radps);

  // Commanded thrust per rotor, N (clamped to [0, thrust_max]).
  void set_rotor_commands(const std::vector<double>& thrust_cmd_N);

  // Advances one physics step of 1/rate_hz. Moving obstacles (kinematic) are
  // first placed at pose_at(shape, time_s() + dt_s()), the time the step ends
  // at, so after the step every obstacle is exactly (in Bullet's float) at its
  // closed-form pose at time_s().
  void step();

  VehicleState state() const;
  const std::vector<double>& rotor_thrusts_N() const { return thrust_N_; }
  double time_s() const { return time_s_; }
  double dt_s() const { return dt_s_; }
  double hover_thrust_per_rotor_N() const;

  // Contact between the vehicle and anything (static or moving obstacle,
  // ground), as of the last step.
  ContactInfo contact() const;
  // Narrow-phase pairs Bullet keeps (diagnostics: static-static pairs must
  // never appear).
  int contact_manifolds() const;

  // The world for ray casting (the LiDAR's Bullet back end): the obstacles as
  // of the last step (moving ones at their pose at time_s()). The vehicle
  // body is in it too, on its own collision group: filter it out.
  const btCollisionWorld* collision_world() const;
  const btCollisionObject* vehicle_object() const;
  int vehicle_user_index() const { return kVehicleIndex; }
  static constexpr int kVehicleIndex = -100;
  // Bullet's frame: a world point p_W is p_W - origin_W_m() in collision_world().
  const Vec3& origin_W_m() const { return origin_W_m_; }
  static constexpr double kRecentre_m = 512.0;

 private:
  void reset_moving_obstacles();
  // Moves the origin to the grid point nearest p_W_m (nothing if it is there).
  void move_origin(const Vec3& p_W_m);
  Vec3 to_world(const btVector3& p_bullet) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
  VehicleParams params_;
  std::vector<double> cmd_N_;
  std::vector<double> thrust_N_;
  std::vector<double> lag_alpha_;  // per rotor: 1 - exp(-dt / time constant)
  double dt_s_;
  double time_s_ = 0.0;
  Vec3 origin_W_m_ = Vec3::Zero();
};

}  // namespace apfsim::sim
