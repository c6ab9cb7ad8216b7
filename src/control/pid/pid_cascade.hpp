// PID cascade for a multirotor: PositionController (100 Hz) ->
// AttitudeController (physics rate, 1 kHz) -> Mixer (per-rotor thrusts).
//
// Typical use, once per physics step (1 kHz):
//   cascade.update(t_s, state, setpoint, 0.001, &out);   // out.thrust_N
// The position loop runs whenever position_period_s has elapsed since its
// last run (the first call always runs it); the attitude loop and the mixer
// run on every call. Mixer saturation feeds the rate-loop anti-windup.
#pragma once

#include "control/mixer/mixer.hpp"
#include "control/pid/attitude_controller.hpp"
#include "control/pid/position_controller.hpp"
#include "core/types.hpp"

namespace apfsim::control {

struct PidCascadeConfig {
  PositionControllerConfig position;
  AttitudeControllerConfig attitude;
  MixerConfig mixer;
  double position_period_s = 0.01;  // outer-loop period [s] (100 Hz)
};

class PidCascade {
 public:
  // Rotor layout from vehicle.rotors; nothing is hard-coded.
  Status configure(const VehicleParams& vehicle, const PidCascadeConfig& config = {});
  void reset();

  // Runs position (when due), attitude and mixer. dt_s is the time since the
  // previous call (the physics step).
  Status update(double t_s, const VehicleState& state, const TrajectoryPoint& setpoint,
                double dt_s, MixerOutput* out);

  // The two halves, for callers that schedule the loops themselves.
  Status update_position(const VehicleState& state, const TrajectoryPoint& setpoint, double dt_s);
  Status update_attitude(const VehicleState& state, double dt_s, MixerOutput* out);

  const AttitudeTarget& attitude_target() const { return target_; }
  const Vec3& torque_command_B_Nm() const { return torque_; }
  const Vec3& rate_command_B_radps() const { return rate_cmd_; }
  const Mixer& mixer() const { return mixer_; }
  const PositionController& position_controller() const { return position_; }
  const AttitudeController& attitude_controller() const { return attitude_; }
  const PidCascadeConfig& config() const { return config_; }

 private:
  PidCascadeConfig config_;
  PositionController position_;
  AttitudeController attitude_;
  Mixer mixer_;
  AttitudeTarget target_;
  Vec3 torque_ = Vec3::Zero();
  Vec3 rate_cmd_ = Vec3::Zero();
  double mass_kg_ = 0.0;
  double last_position_t_s_ = 0.0;
  bool have_position_ = false;
  bool configured_ = false;
};

}  // namespace apfsim::control
