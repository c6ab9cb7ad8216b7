#include "control/pid/attitude_controller.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace apfsim::control {

namespace {
bool finite_nonneg(const Vec3& v) { return v.allFinite() && (v.array() >= 0.0).all(); }
}  // namespace

Status AttitudeController::configure(const VehicleParams& vehicle,
                                     const AttitudeControllerConfig& c) {
  configured_ = false;
  const Mat3& J = vehicle.inertia_B_kgm2;
  if (!J.allFinite() || (J - J.transpose()).cwiseAbs().maxCoeff() > 1e-9 ||
      Eigen::SelfAdjointEigenSolver<Mat3>(J).eigenvalues().minCoeff() <= 0.0) {
    return Status::Error(Status::Code::kInvalidInput, "attitude: inertia must be symmetric PD");
  }
  if (!finite_nonneg(c.kp_attitude) || !finite_nonneg(c.max_rate_radps) ||
      !finite_nonneg(c.kp_rate) || !finite_nonneg(c.ki_rate) || !finite_nonneg(c.kd_rate) ||
      !finite_nonneg(c.max_rate_integral_radps2) || !(c.derivative_cutoff_hz > 0.0)) {
    return Status::Error(Status::Code::kInvalidInput, "attitude: invalid config");
  }
  config_ = c;
  J_ = J;
  configured_ = true;
  reset();
  return Status::Ok();
}

void AttitudeController::reset() {
  integral_.setZero();
  prev_w_.setZero();
  wdot_filt_.setZero();
  have_prev_ = false;
  sat_rp_ = sat_yaw_ = false;
}

Vec3 AttitudeController::attitude_error(const Quat& q_WB, const Quat& q_WB_des) {
  Quat qe = q_WB.normalized().conjugate() * q_WB_des.normalized();
  if (qe.w() < 0.0) qe.coeffs() = -qe.coeffs();
  return 2.0 * qe.vec();
}

Status AttitudeController::update(const VehicleState& state, const AttitudeTarget& target,
                                  double dt_s, Vec3* torque_B_Nm, Vec3* rate_cmd_B_radps) {
  if (torque_B_Nm == nullptr) {
    return Status::Error(Status::Code::kInvalidInput, "attitude: null output");
  }
  if (!configured_) {
    *torque_B_Nm = Vec3::Zero();
    return Status::Error(Status::Code::kInvalidInput, "attitude: not configured");
  }
  const bool ok = state.q_WB.coeffs().allFinite() && state.q_WB.norm() > 0.5 &&
                  state.w_B_radps.allFinite() && target.q_WB.coeffs().allFinite() &&
                  target.q_WB.norm() > 0.5 && target.w_B_ff_radps.allFinite() &&
                  std::isfinite(dt_s) && dt_s >= 0.0;
  if (!ok) {
    // Damp the rates only (no attitude reference we can trust).
    const Vec3 w = state.w_B_radps.allFinite() ? state.w_B_radps : Vec3::Zero();
    *torque_B_Nm = -J_ * config_.kp_rate.cwiseProduct(w);
    if (rate_cmd_B_radps) rate_cmd_B_radps->setZero();
    return Status::Error(Status::Code::kNonFinite, "attitude: non-finite state or target");
  }
  const AttitudeControllerConfig& c = config_;
  const Vec3& w = state.w_B_radps;

  const Vec3 e = attitude_error(state.q_WB, target.q_WB);
  Vec3 w_cmd = c.kp_attitude.cwiseProduct(e) + target.w_B_ff_radps;
  w_cmd = w_cmd.cwiseMax(-c.max_rate_radps).cwiseMin(c.max_rate_radps);
  const Vec3 e_w = w_cmd - w;

  if (have_prev_ && dt_s > 0.0) {
    const Vec3 wdot = (w - prev_w_) / dt_s;
    const double alpha = 1.0 - std::exp(-2.0 * kPi * c.derivative_cutoff_hz * dt_s);
    wdot_filt_ += alpha * (wdot - wdot_filt_);
  }
  prev_w_ = w;
  have_prev_ = true;

  for (int i = 0; i < 3; ++i) {
    const bool sat = i < 2 ? sat_rp_ : sat_yaw_;
    const double inc = c.ki_rate(i) * e_w(i) * dt_s;
    if (sat && inc * integral_(i) > 0.0) continue;
    integral_(i) = std::clamp(integral_(i) + inc, -c.max_rate_integral_radps2(i),
                              c.max_rate_integral_radps2(i));
  }

  const Vec3 alpha_cmd = c.kp_rate.cwiseProduct(e_w) + integral_ - c.kd_rate.cwiseProduct(wdot_filt_);
  Vec3 tau = J_ * alpha_cmd;
  if (c.gyroscopic_compensation) tau += w.cross(J_ * w);
  *torque_B_Nm = tau;
  if (rate_cmd_B_radps) *rate_cmd_B_radps = w_cmd;
  return Status::Ok();
}

}  // namespace apfsim::control
