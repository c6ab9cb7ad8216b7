// Inner loop of the PID cascade (runs at the physics rate, 1 kHz):
//   quaternion attitude error -> body-rate command (P, + feed-forward,
//   saturated) -> rate error -> angular acceleration (PID: P and I on the
//   rate error, D on the measured angular acceleration, low-pass filtered)
//   -> body torque J alpha + w x J w.
//
// Error: q_e = q_WB^-1 q_WB_des (shortest way, w >= 0), e = 2 q_e.vec(), the
// rotation vector for small errors, in body axes. Gains are per body axis;
// the yaw gains are lower than roll/pitch (the mixer also gives yaw the
// lowest priority).
#pragma once

#include "control/pid/position_controller.hpp"
#include "core/types.hpp"

namespace apfsim::control {

struct AttitudeControllerConfig {
  Vec3 kp_attitude = Vec3(6.0, 6.0, 3.0);       // [1/s]   attitude error -> rate
  Vec3 max_rate_radps = Vec3(3.0, 3.0, 1.5);    // |rate command| [rad/s]
  Vec3 kp_rate = Vec3(16.0, 16.0, 8.0);         // [1/s]   rate error -> angular accel
  Vec3 ki_rate = Vec3(4.0, 4.0, 2.0);           // [1/s^2]
  Vec3 kd_rate = Vec3(0.3, 0.3, 0.1);           // [-]     on measured angular accel
  Vec3 max_rate_integral_radps2 = Vec3(3.0, 3.0, 1.0);  // |I term| [rad/s^2]
  double derivative_cutoff_hz = 50.0;           // low-pass on the D term [Hz]
  bool gyroscopic_compensation = true;          // add w x J w
};

class AttitudeController {
 public:
  Status configure(const VehicleParams& vehicle, const AttitudeControllerConfig& config);
  void reset();
  // dt_s: time since the previous update. Writes the body torque [N m] and,
  // optionally, the body-rate command [rad/s].
  Status update(const VehicleState& state, const AttitudeTarget& target, double dt_s,
                Vec3* torque_B_Nm, Vec3* rate_cmd_B_radps = nullptr);
  const AttitudeControllerConfig& config() const { return config_; }
  // Anti-windup from the mixer: while roll/pitch or yaw torque is being cut,
  // the rate integrators of those axes do not grow outward.
  void set_saturation(bool roll_pitch, bool yaw) {
    sat_rp_ = roll_pitch;
    sat_yaw_ = yaw;
  }
  const Vec3& integral() const { return integral_; }

  // Attitude error 2 vec(q^-1 q_des) in body axes (w >= 0) [rad].
  static Vec3 attitude_error(const Quat& q_WB, const Quat& q_WB_des);

 private:
  AttitudeControllerConfig config_;
  Mat3 J_ = Mat3::Identity();
  Vec3 integral_ = Vec3::Zero();
  Vec3 prev_w_ = Vec3::Zero();
  Vec3 wdot_filt_ = Vec3::Zero();
  bool have_prev_ = false;
  bool sat_rp_ = false, sat_yaw_ = false;
  bool configured_ = false;
};

}  // namespace apfsim::control
