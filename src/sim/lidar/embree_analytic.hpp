// The Embree user geometry of EmbreeRayCaster's spheres and cylinders: one
// primitive per shape, intersected in closed form (double precision) in the
// shape frame. Internal to the LiDAR library.
#pragma once

#include "core/types.hpp"

#include <embree3/rtcore.h>

namespace apfsim::sim::embree_analytic {

// A sphere or a cylinder (axis: local z) at its current pose in the world.
struct Analytic {
  bool cylinder = false;
  Mat3 R_SW = Mat3::Identity();  // world -> shape rotation
  Mat3 R_WS = Mat3::Identity();
  Vec3 t_W = Vec3::Zero();       // shape origin in the world, m
  double radius = 0.5;           // m
  double half_height = 0.5;      // cylinder only, m
  int object = 0;                // obstacle index
  RTCBounds bounds{};            // world AABB (set_bounds)
};

// Sets a.bounds: the world AABB of the shape at its current pose (t_W,
// R_WS), padded for float.
void set_bounds(Analytic* a);

// Embree callbacks; the geometry's user data is a std::vector<Analytic>
// indexed by primID.
void bounds_callback(const RTCBoundsFunctionArguments* args);
void intersect_callback(const RTCIntersectFunctionNArguments* args);

}  // namespace apfsim::sim::embree_analytic
