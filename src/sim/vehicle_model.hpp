// The vehicle as loaded from a URDF (urdfdom) plus the rotor constants YAML
// beside it: mass properties, collision geometry, rotors, the lidar mount and
// the visual mesh. Plain data; Bullet is built from it in physics_world.
#pragma once

#include "core/geometry.hpp"
#include "core/types.hpp"

#include <map>
#include <string>
#include <vector>

namespace apfsim::sim {

// One collision primitive of the vehicle, pose in the body frame B (origin at
// the centre of mass).
struct VehicleCollision {
  Shape shape;  // X_WS here means X_BS
  std::string link;
};

struct VehicleModel {
  std::string urdf_path;
  std::string name;
  VehicleParams params;                    // mass, inertia, rotors, lidar mount, drag
  std::vector<VehicleCollision> collision; // body + rotor disks etc.
  TriangleMesh visual_mesh;                // in body frame (may be empty)
  std::string visual_mesh_path;
  std::map<std::string, Eigen::Isometry3d> link_poses_B;  // every link's pose in B (fixed joints)
};

// Default model shipped in assets/kopterworx/ (path resolved at build time).
std::string default_urdf_path();

// Loads `urdf_path` with the rotor constants that go with it (rotors.yaml
// beside it, read by scenario::load_rotor_constants). The rotor links are
// those rotors.spin_dir names; the lidar is the link named "lidar". On error,
// the message names the file (the URDF, or rotors.source) and the element at
// fault.
Status load_vehicle_model(const std::string& urdf_path, const RotorConstants& rotors, VehicleModel* out);

// The two halves of load_vehicle_model: the URDF alone (params.rotors left
// empty), then the rotor constants applied to it (rotor links must exist, and
// the rotors must hover the vehicle with a control margin).
Status load_urdf_model(const std::string& urdf_path, VehicleModel* out);
Status apply_rotor_constants(const RotorConstants& rotors, VehicleModel* out);

}  // namespace apfsim::sim
