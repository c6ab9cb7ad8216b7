// Pinhole camera for the 3D scene render, and the matrices the renderer
// loads into GL (OpenGL conventions: camera looks down -z, clip z in [-1, 1]).
#pragma once

#include "core/types.hpp"

namespace apfsim::render {

struct Camera {
  Vec3 eye = Vec3(-10.0, -10.0, 10.0);  // world frame, metres
  Vec3 target = Vec3::Zero();            // point on the optical axis
  Vec3 up = Vec3::UnitZ();               // approximate up direction
  double fov_y_deg = 45.0;               // vertical field of view
};

// Fails on non-finite values, eye == target, up parallel to the view
// direction, or a field of view outside (0, 180).
Status validate_camera(const Camera& cam);

// World -> camera (eye) transform as a 4x4 matrix (gluLookAt convention).
Eigen::Matrix4d view_matrix(const Camera& cam);
// Camera -> clip (gluPerspective convention).
Eigen::Matrix4d perspective_matrix(double fov_y_deg, double aspect, double z_near, double z_far);

// Projects a world point into an image of width x height pixels.
// Pixel coordinates: x to the right, y down, (0, 0) is the top-left corner
// of the top-left pixel, so pixel (i, j) covers [i, i+1) x [j, j+1).
// Returns false when the point is behind the camera (depth <= 0).
bool project_to_pixel(const Camera& cam, int width, int height, const Vec3& p_W, Vec2* px, double* depth = nullptr);

}  // namespace apfsim::render
