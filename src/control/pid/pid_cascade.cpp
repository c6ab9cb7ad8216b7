#include "control/pid/pid_cascade.hpp"

#include <cmath>

namespace apfsim::control {

Status PidCascade::configure(const VehicleParams& vehicle, const PidCascadeConfig& config) {
  configured_ = false;
  if (!(config.position_period_s > 0.0) || !std::isfinite(config.position_period_s)) {
    return Status::Error(Status::Code::kInvalidInput, "cascade: position_period_s must be > 0");
  }
  Status s = mixer_.configure(vehicle.rotors, config.mixer);
  if (!s.ok()) return s;
  s = position_.configure(vehicle, config.position);
  if (!s.ok()) return s;
  s = attitude_.configure(vehicle, config.attitude);
  if (!s.ok()) return s;
  config_ = config;
  mass_kg_ = vehicle.mass_kg;
  configured_ = true;
  reset();
  return Status::Ok();
}

void PidCascade::reset() {
  position_.reset();
  attitude_.reset();
  target_ = AttitudeTarget{};
  target_.thrust_N = mass_kg_ * kGravity_mps2;
  target_.force_W_N = Vec3(0, 0, target_.thrust_N);
  torque_.setZero();
  rate_cmd_.setZero();
  have_position_ = false;
  last_position_t_s_ = 0.0;
}

Status PidCascade::update_position(const VehicleState& state, const TrajectoryPoint& setpoint,
                                   double dt_s) {
  if (!configured_) return Status::Error(Status::Code::kInvalidInput, "cascade: not configured");
  return position_.update(state, setpoint, dt_s, &target_);
}

Status PidCascade::update_attitude(const VehicleState& state, double dt_s, MixerOutput* out) {
  if (!configured_ || out == nullptr) {
    return Status::Error(Status::Code::kInvalidInput, "cascade: not configured or null output");
  }
  Status s = attitude_.update(state, target_, dt_s, &torque_, &rate_cmd_);
  Status m = mixer_.mix(target_.thrust_N, torque_, out);
  attitude_.set_saturation(out->roll_pitch_scale < 1.0, out->yaw_scale < 1.0);
  return s.ok() ? m : s;
}

Status PidCascade::update(double t_s, const VehicleState& state, const TrajectoryPoint& setpoint,
                          double dt_s, MixerOutput* out) {
  if (!configured_ || out == nullptr) {
    return Status::Error(Status::Code::kInvalidInput, "cascade: not configured or null output");
  }
  Status sp = Status::Ok();
  const double due = config_.position_period_s - 1e-9;
  if (!have_position_ || !(t_s - last_position_t_s_ < due)) {
    const double dt_pos = have_position_ ? t_s - last_position_t_s_ : config_.position_period_s;
    sp = update_position(state, setpoint, std::isfinite(dt_pos) && dt_pos > 0 ? dt_pos : 0.0);
    last_position_t_s_ = t_s;
    have_position_ = true;
  }
  Status sa = update_attitude(state, dt_s, out);
  return sp.ok() ? sa : sp;
}

}  // namespace apfsim::control
