// Outer loop of the PID cascade (runs at the setpoint rate, 100 Hz):
//   position error -> velocity command (P + setpoint velocity feed-forward,
//   correction saturated) -> velocity error -> acceleration command (PID,
//   anti-windup, + setpoint acceleration feed-forward, saturated) ->
//   desired force m (a_cmd + g z) (+ linear-drag compensation) with a tilt
//   limit -> collective thrust (projected on the current body z) and desired
//   attitude (thrust direction + setpoint yaw). The setpoint jerk gives the
//   body-rate feed-forward: d(b3)/dt = (I - b3 b3') m j / |F|, and
//   w_x = -b2 . d(b3)/dt, w_y = b1 . d(b3)/dt in the desired body frame.
#pragma once

#include "core/types.hpp"

namespace apfsim::control {

struct PositionControllerConfig {
  Vec3 kp_position = Vec3(1.2, 1.2, 1.5);         // [1/s]   position error -> velocity
  Vec3 kp_velocity = Vec3(2.5, 2.5, 3.5);         // [1/s]   velocity error -> acceleration
  Vec3 ki_velocity = Vec3(0.6, 0.6, 2.5);         // [1/s^2] integral of velocity error
  Vec3 kd_velocity = Vec3(0.0, 0.0, 0.0);         // [-]     on measured acceleration (filtered)
  double derivative_cutoff_hz = 10.0;             // low-pass on the D term [Hz]
  double max_velocity_correction_xy_mps = 3.0;    // |kp_position * e_p| horizontal [m/s]
  double max_velocity_correction_z_mps = 2.0;     // vertical [m/s]
  Vec3 max_integral_mps2 = Vec3(2.0, 2.0, 3.0);   // |integral term| [m/s^2]
  double max_accel_xy_mps2 = 6.0;                 // |a_cmd| horizontal [m/s^2]
  double max_accel_up_mps2 = 6.0;                 // a_cmd,z upper bound [m/s^2]
  double max_accel_down_mps2 = 6.0;               // -a_cmd,z upper bound [m/s^2]
  double max_tilt_rad = 35.0 * kPi / 180.0;       // angle of the thrust from vertical
  double min_thrust_fraction = 0.2;               // min vertical force / (m g)
  double max_thrust_fraction = 0.9;               // max collective / (sum of rotor maxima)
  bool drag_compensation = true;                  // add c .* v (VehicleParams::linear_drag)
  bool jerk_feedforward = true;                   // setpoint jerk -> body-rate feed-forward
};

// What the attitude loop tracks.
struct AttitudeTarget {
  Quat q_WB = Quat::Identity();     // desired attitude
  double thrust_N = 0.0;            // collective thrust
  Vec3 w_B_ff_radps = Vec3::Zero(); // body-rate feed-forward
  Vec3 a_cmd_W_mps2 = Vec3::Zero(); // commanded acceleration (for logs)
  Vec3 force_W_N = Vec3::Zero();    // desired force after limits
  bool tilt_limited = false;
  bool thrust_limited = false;
};

class PositionController {
 public:
  Status configure(const VehicleParams& vehicle, const PositionControllerConfig& config);
  void reset();
  // dt_s: time since the previous update (for I and D terms).
  Status update(const VehicleState& state, const TrajectoryPoint& setpoint, double dt_s,
                AttitudeTarget* out);
  const PositionControllerConfig& config() const { return config_; }
  const Vec3& integral() const { return integral_; }

  // Desired attitude whose body z is b3 (unit) with heading yaw.
  static Quat attitude_from_thrust(const Vec3& b3_W, double yaw_rad);

 private:
  // Steps of update(), in order.
  // Level attitude at hover thrust (m g) for a non-finite input.
  void fallback_output(const TrajectoryPoint& setpoint, AttitudeTarget* out) const;
  // Velocity error [m/s, W]: setpoint velocity + saturated P correction - measured.
  Vec3 velocity_error(const VehicleState& state, const TrajectoryPoint& setpoint) const;
  // D term: first-order low-pass of the measured acceleration [m/s^2, W].
  void update_derivative(const Vec3& v_W_mps, double dt_s);
  // I term with anti-windup: no integration outward while the output saturates.
  void update_integral(const Vec3& e_v_W_mps, double dt_s);
  // PID + feed-forward acceleration command, saturated [m/s^2, W]; flags saturation.
  Vec3 acceleration_command(const TrajectoryPoint& setpoint, const Vec3& e_v_W_mps, bool* sat_xy,
                            bool* sat_z) const;
  // Desired force [N, W] with drag compensation, vertical floor, thrust and tilt limits.
  Vec3 limited_force(const Vec3& a_cmd_W_mps2, const Vec3& v_W_mps, bool* sat_xy, bool* sat_z,
                     bool* tilt_limited) const;
  // Collective thrust on the current body z, desired attitude and jerk body-rate feed-forward.
  void thrust_and_attitude(const Quat& q_WB, const TrajectoryPoint& setpoint, const Vec3& F_W_N,
                           bool tilt_limited, AttitudeTarget* out) const;

  PositionControllerConfig config_;
  double mass_kg_ = 1.0;
  Vec3 drag_ = Vec3::Zero();
  double max_thrust_N_ = 0.0;
  Vec3 integral_ = Vec3::Zero();
  Vec3 accel_filt_ = Vec3::Zero();
  Vec3 prev_v_ = Vec3::Zero();
  bool have_prev_ = false;
  bool sat_xy_ = false, sat_z_ = false;
  bool configured_ = false;
};

}  // namespace apfsim::control
