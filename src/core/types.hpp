// apfsim core types: small, Eigen-only, shared by every layer.
//
// Naming follows the frame-and-units convention: p_W_m is a position in the
// world frame W in metres, v_W_mps a velocity in m/s, R_WB the rotation that
// takes body-frame vectors into the world frame. World frame: x forward/east,
// y left/north, z up. Body frame (FLU): x forward, y left, z up.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace apfsim {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

constexpr double kGravity_mps2 = 9.80665;
constexpr double kPi = 3.14159265358979323846;

// Result of an operation that can fail without throwing (per-tick code and
// algorithms). `ok()` is true on success; otherwise `message` says why.
struct Status {
  enum class Code { kOk = 0, kInvalidInput, kInfeasible, kNotConverged, kNonFinite, kInternal };
  Code code = Code::kOk;
  std::string message;

  static Status Ok() { return {}; }
  static Status Error(Code c, std::string msg) { return Status{c, std::move(msg)}; }
  bool ok() const { return code == Code::kOk; }
};

// Per-axis kinematic box limits (symmetric: |v_i| <= v_max_mps(i)).
struct AxisLimits {
  Vec3 v_max_mps = Vec3::Constant(2.0);
  Vec3 a_max_mps2 = Vec3::Constant(1.0);
};

// One sample of a translational reference (trajectory point / setpoint).
struct TrajectoryPoint {
  double t_s = 0.0;
  Vec3 p_W_m = Vec3::Zero();
  Vec3 v_W_mps = Vec3::Zero();
  Vec3 a_W_mps2 = Vec3::Zero();
  Vec3 j_W_mps3 = Vec3::Zero();
  double yaw_rad = 0.0;
};

// Full rigid-body state of the vehicle as the controller sees it.
struct VehicleState {
  Vec3 p_W_m = Vec3::Zero();        // body origin (centre of mass) in world
  Vec3 v_W_mps = Vec3::Zero();      // linear velocity in world
  Quat q_WB = Quat::Identity();     // attitude, body -> world
  Vec3 w_B_radps = Vec3::Zero();    // angular velocity in body frame
};

// One rotor as the mixer and the physics see it.
struct RotorParams {
  Vec3 p_B_m = Vec3::Zero();   // rotor hub position in body frame
  int spin_dir = 1;            // +1: counter-clockwise seen from above (reaction torque -z), -1: clockwise
  double thrust_max_N = 60.0;  // max thrust of one rotor
  double time_constant_s = 0.05;  // first-order motor lag
  double drag_torque_coeff_m = 0.016;  // yaw reaction torque = coeff * thrust  [N m / N]
};

// The rotor constants URDF cannot express (rotors.yaml beside the URDF; read
// and validated by the scenario loader, applied by sim::load_vehicle_model).
struct RotorConstants {
  std::string source;               // the file they came from, for messages
  double thrust_max_N = 50.0;       // max thrust of one rotor
  double time_constant_s = 0.05;    // first-order motor lag
  double drag_torque_coeff_m = 0.016;  // yaw reaction torque per N of thrust [N m / N]
  Vec3 linear_drag_Nspm = Vec3(0.3, 0.3, 0.5);  // F_drag = -c .* v (world axes) [N s/m]
  // Rotor link names with their spin (+1 ccw seen from above, -1 cw), in file order.
  std::vector<std::pair<std::string, int>> spin_dir;
};

// Vehicle parameters shared by physics and control (from URDF + rotor YAML).
struct VehicleParams {
  double mass_kg = 9.5;
  Mat3 inertia_B_kgm2 = Mat3::Identity();   // about the centre of mass, body axes
  std::vector<RotorParams> rotors;
  Vec3 p_B_lidar_m = Vec3(0, 0, 0.3);        // lidar origin in body frame
  Vec3 linear_drag_Nspm = Vec3(0.3, 0.3, 0.5);  // F_drag = -c .* v  (world axes)
  Vec3 half_extents_m = Vec3(0.6, 0.6, 0.225);  // bounding half extents for clearance
};

// Wrap an angle to [-pi, pi).
inline double wrap_angle_rad(double a) {
  const double two_pi = 2.0 * kPi;
  double r = std::fmod(a + kPi, two_pi);
  if (r < 0) r += two_pi;
  if (r >= two_pi) r -= two_pi;  // a tiny negative r + 2 pi rounds up to 2 pi: that is -pi, not +pi
  return r - kPi;
}

}  // namespace apfsim
