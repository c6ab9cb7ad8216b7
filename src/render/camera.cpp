#include "render/camera.hpp"

#include <cmath>

namespace apfsim::render {

Status validate_camera(const Camera& cam) {
  if (!cam.eye.allFinite() || !cam.target.allFinite() || !cam.up.allFinite() || !std::isfinite(cam.fov_y_deg)) {
    return Status::Error(Status::Code::kNonFinite, "camera: non-finite eye/target/up/fov");
  }
  const Vec3 f = cam.target - cam.eye;
  if (f.norm() < 1e-9) return Status::Error(Status::Code::kInvalidInput, "camera: eye equals target");
  if (cam.up.norm() < 1e-12 || f.normalized().cross(cam.up.normalized()).norm() < 1e-6) {
    return Status::Error(Status::Code::kInvalidInput, "camera: up vector is zero or parallel to the view direction");
  }
  if (!(cam.fov_y_deg > 0.0 && cam.fov_y_deg < 180.0)) {
    return Status::Error(Status::Code::kInvalidInput, "camera: fov_y_deg must be in (0, 180)");
  }
  return Status::Ok();
}

Eigen::Matrix4d view_matrix(const Camera& cam) {
  const Vec3 f = (cam.target - cam.eye).normalized();
  const Vec3 s = f.cross(cam.up).normalized();
  const Vec3 u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(cam.eye);
  m(1, 3) = -u.dot(cam.eye);
  m(2, 3) = f.dot(cam.eye);
  return m;
}

Eigen::Matrix4d perspective_matrix(double fov_y_deg, double aspect, double z_near, double z_far) {
  const double t = 1.0 / std::tan(0.5 * fov_y_deg * kPi / 180.0);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (z_far + z_near) / (z_near - z_far);
  m(2, 3) = 2.0 * z_far * z_near / (z_near - z_far);
  m(3, 2) = -1.0;
  return m;
}

bool project_to_pixel(const Camera& cam, int width, int height, const Vec3& p_W, Vec2* px, double* depth) {
  if (width <= 0 || height <= 0) return false;
  const Eigen::Vector4d pc = view_matrix(cam) * Eigen::Vector4d(p_W.x(), p_W.y(), p_W.z(), 1.0);
  const double d = -pc.z();
  if (depth) *depth = d;
  if (!(d > 0.0)) return false;
  const double t = 1.0 / std::tan(0.5 * cam.fov_y_deg * kPi / 180.0);
  const double aspect = static_cast<double>(width) / static_cast<double>(height);
  const double ndc_x = (t / aspect) * pc.x() / d;
  const double ndc_y = t * pc.y() / d;
  if (px) {
    *px = Vec2(0.5 * (ndc_x + 1.0) * width, 0.5 * (1.0 - ndc_y) * height);
  }
  return true;
}

}  // namespace apfsim::render
