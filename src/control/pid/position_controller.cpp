#include "control/pid/position_controller.hpp"

#include <algorithm>
#include <cmath>

namespace apfsim::control {

namespace {
bool finite_nonneg(const Vec3& v) { return v.allFinite() && (v.array() >= 0.0).all(); }

Vec3 clamp_xy_norm(const Vec3& v, double max_norm) {
  Vec3 r = v;
  const double n = v.head<2>().norm();
  if (n > max_norm && n > 0.0) r.head<2>() *= max_norm / n;
  return r;
}
}  // namespace

Status PositionController::configure(const VehicleParams& vehicle,
                                      const PositionControllerConfig& c) {
  configured_ = false;
  if (!(vehicle.mass_kg > 0.0) || !std::isfinite(vehicle.mass_kg) ||
      !finite_nonneg(vehicle.linear_drag_Nspm)) {
    return Status::Error(Status::Code::kInvalidInput, "position: invalid vehicle parameters");
  }
  if (!finite_nonneg(c.kp_position) || !finite_nonneg(c.kp_velocity) ||
      !finite_nonneg(c.ki_velocity) || !finite_nonneg(c.kd_velocity) ||
      !finite_nonneg(c.max_integral_mps2) || !(c.derivative_cutoff_hz > 0.0) ||
      !(c.max_velocity_correction_xy_mps >= 0.0) || !(c.max_velocity_correction_z_mps >= 0.0) ||
      !(c.max_accel_xy_mps2 >= 0.0) || !(c.max_accel_up_mps2 >= 0.0) ||
      !(c.max_accel_down_mps2 >= 0.0) || !(c.max_tilt_rad > 0.0) ||
      !(c.max_tilt_rad < 0.5 * kPi) || !(c.min_thrust_fraction > 0.0) ||
      !(c.max_thrust_fraction > 0.0) || !(c.max_thrust_fraction <= 1.0)) {
    return Status::Error(Status::Code::kInvalidInput, "position: invalid config");
  }
  double tmax = 0.0;
  for (const RotorParams& r : vehicle.rotors) tmax += r.thrust_max_N;
  if (vehicle.rotors.empty()) tmax = 2.0 * vehicle.mass_kg * kGravity_mps2;  // no rotor data
  max_thrust_N_ = c.max_thrust_fraction * tmax;
  if (max_thrust_N_ <= c.min_thrust_fraction * vehicle.mass_kg * kGravity_mps2) {
    return Status::Error(Status::Code::kInvalidInput, "position: rotors too weak for the mass");
  }
  config_ = c;
  mass_kg_ = vehicle.mass_kg;
  drag_ = vehicle.linear_drag_Nspm;
  configured_ = true;
  reset();
  return Status::Ok();
}

void PositionController::reset() {
  integral_.setZero();
  accel_filt_.setZero();
  prev_v_.setZero();
  have_prev_ = false;
  sat_xy_ = sat_z_ = false;
}

Quat PositionController::attitude_from_thrust(const Vec3& b3_W, double yaw_rad) {
  Vec3 b3 = b3_W.normalized();
  const Vec3 b1c(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  Vec3 b2 = b3.cross(b1c);
  if (b2.norm() < 1e-6) {
    // Thrust horizontal along the heading (never within the tilt limit):
    // keep any orthogonal frame.
    b2 = b3.cross(Vec3::UnitZ().cross(b3).norm() > 1e-6 ? Vec3::UnitZ() : Vec3::UnitX());
  }
  b2.normalize();
  const Vec3 b1 = b2.cross(b3);
  Mat3 R;
  R.col(0) = b1;
  R.col(1) = b2;
  R.col(2) = b3;
  return Quat(R).normalized();
}

void PositionController::fallback_output(const TrajectoryPoint& sp, AttitudeTarget* out) const {
  const double g = kGravity_mps2;
  *out = AttitudeTarget{};
  out->q_WB = attitude_from_thrust(Vec3::UnitZ(), std::isfinite(sp.yaw_rad) ? sp.yaw_rad : 0.0);
  out->thrust_N = mass_kg_ * g;
  out->force_W_N = Vec3(0, 0, mass_kg_ * g);
}

Vec3 PositionController::velocity_error(const VehicleState& state, const TrajectoryPoint& sp) const {
  const PositionControllerConfig& c = config_;
  Vec3 v_corr = c.kp_position.cwiseProduct(sp.p_W_m - state.p_W_m);
  v_corr = clamp_xy_norm(v_corr, c.max_velocity_correction_xy_mps);
  v_corr.z() = std::clamp(v_corr.z(), -c.max_velocity_correction_z_mps, c.max_velocity_correction_z_mps);
  const Vec3 v_cmd = sp.v_W_mps + v_corr;
  return v_cmd - state.v_W_mps;
}

void PositionController::update_derivative(const Vec3& v_W_mps, double dt_s) {
  if (have_prev_ && dt_s > 0.0) {
    const Vec3 acc = (v_W_mps - prev_v_) / dt_s;
    const double alpha = 1.0 - std::exp(-2.0 * kPi * config_.derivative_cutoff_hz * dt_s);
    accel_filt_ += alpha * (acc - accel_filt_);
  }
  prev_v_ = v_W_mps;
  have_prev_ = true;
}

void PositionController::update_integral(const Vec3& e_v, double dt_s) {
  const PositionControllerConfig& c = config_;
  for (int i = 0; i < 3; ++i) {
    const bool sat = i < 2 ? sat_xy_ : sat_z_;
    const double inc = c.ki_velocity(i) * e_v(i) * dt_s;
    if (sat && inc * integral_(i) > 0.0) continue;
    integral_(i) = std::clamp(integral_(i) + inc, -c.max_integral_mps2(i), c.max_integral_mps2(i));
  }
}

Vec3 PositionController::acceleration_command(const TrajectoryPoint& sp, const Vec3& e_v, bool* sat_xy,
                                              bool* sat_z) const {
  const PositionControllerConfig& c = config_;
  Vec3 a_cmd = sp.a_W_mps2 + c.kp_velocity.cwiseProduct(e_v) + integral_ -
               c.kd_velocity.cwiseProduct(accel_filt_);
  if (a_cmd.head<2>().norm() > c.max_accel_xy_mps2) *sat_xy = true;
  a_cmd = clamp_xy_norm(a_cmd, c.max_accel_xy_mps2);
  if (a_cmd.z() > c.max_accel_up_mps2 || a_cmd.z() < -c.max_accel_down_mps2) *sat_z = true;
  a_cmd.z() = std::clamp(a_cmd.z(), -c.max_accel_down_mps2, c.max_accel_up_mps2);
  return a_cmd;
}

Vec3 PositionController::limited_force(const Vec3& a_cmd, const Vec3& v_W_mps, bool* sat_xy, bool* sat_z,
                                       bool* tilt_limited) const {
  const PositionControllerConfig& c = config_;
  const double g = kGravity_mps2;
  Vec3 F = mass_kg_ * (a_cmd + Vec3(0, 0, g));
  if (c.drag_compensation) F += drag_.cwiseProduct(v_W_mps);
  // Vertical force floor, tilt limit, total thrust limit (vertical first).
  const double fz_min = c.min_thrust_fraction * mass_kg_ * g;
  if (F.z() < fz_min) {
    F.z() = fz_min;
    *sat_z = true;
  }
  if (F.z() > max_thrust_N_) {
    F.z() = max_thrust_N_;
    *sat_z = true;
  }
  const double fxy_tilt = F.z() * std::tan(c.max_tilt_rad);
  const double fxy_total = std::sqrt(std::max(0.0, max_thrust_N_ * max_thrust_N_ - F.z() * F.z()));
  const double fxy_max = std::min(fxy_tilt, fxy_total);
  *tilt_limited = false;
  if (F.head<2>().norm() > fxy_max) {
    F = clamp_xy_norm(F, fxy_max);
    *tilt_limited = true;
    *sat_xy = true;
  }
  return F;
}

void PositionController::thrust_and_attitude(const Quat& q_WB, const TrajectoryPoint& sp, const Vec3& F,
                                             bool tilt_limited, AttitudeTarget* out) const {
  const Vec3 b3_now = q_WB * Vec3::UnitZ();
  out->q_WB = attitude_from_thrust(F, sp.yaw_rad);
  out->thrust_N = std::clamp(F.dot(b3_now), 0.0, max_thrust_N_);
  out->w_B_ff_radps.setZero();
  if (config_.jerk_feedforward && sp.j_W_mps3.allFinite() && !tilt_limited && F.norm() > 1e-6) {
    const Mat3 Rd = out->q_WB.toRotationMatrix();
    const Vec3 b3 = Rd.col(2);
    const Vec3 dF = mass_kg_ * sp.j_W_mps3;
    const Vec3 db3 = (dF - b3 * b3.dot(dF)) / F.norm();
    out->w_B_ff_radps = Vec3(-Rd.col(1).dot(db3), Rd.col(0).dot(db3), 0.0);
  }
}

Status PositionController::update(const VehicleState& state, const TrajectoryPoint& sp,
                                  double dt_s, AttitudeTarget* out) {
  if (out == nullptr) return Status::Error(Status::Code::kInvalidInput, "position: null output");
  if (!configured_) return Status::Error(Status::Code::kInvalidInput, "position: not configured");
  const Quat q = state.q_WB.normalized();
  const bool state_ok = state.p_W_m.allFinite() && state.v_W_mps.allFinite() &&
                        state.q_WB.coeffs().allFinite() && state.q_WB.norm() > 0.5;
  const bool sp_ok = sp.p_W_m.allFinite() && sp.v_W_mps.allFinite() &&
                     sp.a_W_mps2.allFinite() && std::isfinite(sp.yaw_rad);
  if (!state_ok || !sp_ok || !(dt_s >= 0.0) || !std::isfinite(dt_s)) {
    // Level attitude at hover thrust: the least harmful command we have.
    fallback_output(sp, out);
    return Status::Error(Status::Code::kNonFinite, "position: non-finite state or setpoint");
  }

  const Vec3 e_v = velocity_error(state, sp);  // position -> velocity
  update_derivative(state.v_W_mps, dt_s);
  update_integral(e_v, dt_s);
  bool sat_xy = false, sat_z = false, tilt_limited = false;
  const Vec3 a_cmd = acceleration_command(sp, e_v, &sat_xy, &sat_z);
  const Vec3 F = limited_force(a_cmd, state.v_W_mps, &sat_xy, &sat_z, &tilt_limited);
  sat_xy_ = sat_xy;
  sat_z_ = sat_z;

  thrust_and_attitude(q, sp, F, tilt_limited, out);
  out->a_cmd_W_mps2 = a_cmd;
  out->force_W_N = F;
  out->tilt_limited = tilt_limited;
  out->thrust_limited = sat_z;
  return Status::Ok();
}

}  // namespace apfsim::control
