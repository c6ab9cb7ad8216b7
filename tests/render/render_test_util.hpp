// Helpers shared by the render tests (test-only).
#pragma once

#include "render/image.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace apfsim::render::testing {

// Pinhole projection written independently of render/camera.cpp: focal
// length in pixels from the vertical field of view, principal point at the
// image centre, y down.
inline Vec2 pinhole(const Vec3& eye, const Vec3& target, const Vec3& up, double fov_y_deg, int w, int h,
                    const Vec3& p) {
  const Vec3 fwd = (target - eye).normalized();
  const Vec3 right = fwd.cross(up).normalized();
  const Vec3 cam_up = right.cross(fwd);
  const Vec3 d = p - eye;
  const double depth = d.dot(fwd);
  const double focal = 0.5 * h / std::tan(0.5 * fov_y_deg * kPi / 180.0);
  return Vec2(0.5 * w + focal * d.dot(right) / depth, 0.5 * h - focal * d.dot(cam_up) / depth);
}

inline bool near_color(const Pixel& p, const Pixel& q, int tol) {
  return std::abs(p.r - q.r) <= tol && std::abs(p.g - q.g) <= tol && std::abs(p.b - q.b) <= tol;
}

inline ::testing::AssertionResult PixelNear(const Image& img, int x, int y, const Pixel& want, int tol) {
  const Pixel p = img.at(x, y);
  if (img.contains(x, y) && near_color(p, want, tol)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "pixel (" << x << ", " << y << ") = (" << int(p.r) << ", " << int(p.g)
                                       << ", " << int(p.b) << "), want (" << int(want.r) << ", " << int(want.g)
                                       << ", " << int(want.b) << ") +- " << tol;
}

inline std::string temp_path(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/apfsim_render_test_" + std::to_string(::getpid()) + "_" + name;
}

}  // namespace apfsim::render::testing
