// The vehicle as loaded from a URDF (urdfdom) plus the rotor constants YAML
// beside it: mass properties, collision geometry, rotors, the lidar mount and
// the visual mesh. Plain data; Bullet is built from it in physics_world.
#pragma once

#include "core/geometry.hpp"
#include "core/types.hpp"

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
  std::string rotors_yaml_path;
  std::string name;
  VehicleParams params;                    // mass, inertia, rotors, lidar mount, drag
  std::vector<VehicleCollision> collision; // body + rotor disks etc.
  TriangleMesh visual_mesh;                // in body frame (may be empty)
  std::string visual_mesh_path;
};

// Default model shipped in assets/kopterworx/ (path resolved at build time).
std::string default_urdf_path();

// Loads `urdf_path` and `<urdf dir>/rotors.yaml`. Rotor links are the child
// links listed in rotors.yaml; the lidar is the link named "lidar". On error,
// the message names the file and the element at fault.
Status load_vehicle_model(const std::string& urdf_path, VehicleModel* out);

}  // namespace apfsim::sim
