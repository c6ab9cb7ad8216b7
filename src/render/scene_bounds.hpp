// Internal to apfsim_render: the world-space extents of a SceneSpec that the
// auto camera, the clip planes and the ground grid are derived from.
#pragma once

#include "render/scene.hpp"

#include <array>
#include <limits>

namespace apfsim::render::detail {

// Axis-aligned box grown point by point; non-finite points are ignored.
struct Bounds {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -Vec3::Constant(std::numeric_limits<double>::infinity());
  void add(const Vec3& p) {
    if (!p.allFinite()) return;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool valid() const { return (lo.array() <= hi.array()).all(); }
};

// Largest distance of a finite mesh vertex from the body origin.
double mesh_radius(const TriangleMesh& m);
// Radius of the box kept around each vehicle pose (0.65 m for the default
// vehicle mesh).
double vehicle_radius(const SceneSpec& spec);
// The 8 corners of the box [lo, hi]; bit 0 picks x, bit 1 y, bit 2 z.
std::array<Vec3, 8> corners(const Vec3& lo, const Vec3& hi);

// Ground grid rectangle [x0, x1] x [y0, y1] snapped to the major spacing.
struct Grid {
  double x0 = -5, x1 = 5, y0 = -5, y1 = 5, minor = 1, major = 5;
};

// The scene's horizontal extent (without points) plus a margin.
Grid make_grid(const SceneSpec& spec);

}  // namespace apfsim::render::detail
