#include "control/mpc/yaw_tracker.hpp"

#include <cmath>
#include <string>

namespace apfsim::control {

namespace {
constexpr double kTwoPi = 2.0 * kPi;  // exactly twice the double kPi

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

// wrap_angle_rad() of an angle first reduced exactly (fmod) to (-2 pi, 2 pi):
// psi and its re-centred value fmod(psi, kTwoPi) then give the same bits (the
// fmod of the latter is itself), and the wrap works on a small, exact number.
// wrap_angle_rad() rounds up to +pi for inputs a hair below -pi; that is -pi
// in [-pi, pi).
double wrapped(double psi_rad) {
  const double w = wrap_angle_rad(std::fmod(psi_rad, kTwoPi));
  return w >= kPi ? w - kTwoPi : w;
}
}  // namespace

Status YawTracker::configure(const YawTrackerConfig& c) {
  configured_ = false;
  if (c.horizon < 2 || c.horizon > 200) {
    return Status::Error(Status::Code::kInvalidInput, "yaw: horizon must be in [2, 200]");
  }
  if (!positive_finite(c.dt_first_s) || !positive_finite(c.dt_rest_s)) {
    return Status::Error(Status::Code::kInvalidInput,
                         "yaw: dt_first_s and dt_rest_s must be positive and finite");
  }
  if (!positive_finite(c.q_yaw) || !positive_finite(c.p_snap)) {
    return Status::Error(Status::Code::kInvalidInput,
                         "yaw: q_yaw and p_snap must be positive and finite");
  }
  if (!std::isfinite(c.q_yaw_rate) || c.q_yaw_rate < 0.0) {
    return Status::Error(Status::Code::kInvalidInput,
                         "yaw: q_yaw_rate must be non-negative and finite");
  }
  const struct {
    double value;
    const char* name;
  } limits[] = {{c.yaw_rate_max_radps, "yaw_rate_max_radps"},
                {c.yaw_acc_max_radps2, "yaw_acc_max_radps2"},
                {c.yaw_jerk_max_radps3, "yaw_jerk_max_radps3"},
                {c.yaw_snap_max_radps4, "yaw_snap_max_radps4"}};
  for (const auto& l : limits) {
    if (!positive_finite(l.value)) {
      return Status::Error(Status::Code::kInvalidInput,
                           std::string("yaw: ") + l.name + " must be positive and finite");
    }
  }
  ChainMpcConfig cc;  // grid, governor, solver and soft settings: the defaults
  cc.horizon = c.horizon;
  cc.dt_first_s = c.dt_first_s;
  cc.dt_rest_s = c.dt_rest_s;
  cc.q_p = c.q_yaw;
  cc.q_v = c.q_yaw_rate;
  cc.q_a = 0.0;
  cc.q_j = 0.0;
  cc.p_snap = c.p_snap;
  cc.v_max = c.yaw_rate_max_radps;
  cc.a_max = c.yaw_acc_max_radps2;
  cc.j_max = c.yaw_jerk_max_radps3;
  cc.s_max = c.yaw_snap_max_radps4;
  Status s = chain_.configure(cc);
  if (!s.ok()) return Status::Error(s.code, "yaw: " + s.message);
  config_ = c;
  ref_.setZero(c.horizon);
  configured_ = true;
  publish();
  return Status::Ok();
}

Status YawTracker::reset(double yaw_rad) {
  const bool finite = std::isfinite(yaw_rad);
  chain_.reset(Eigen::Vector4d(finite ? yaw_rad : 0.0, 0.0, 0.0, 0.0));
  publish();
  if (!finite) return Status::Error(Status::Code::kNonFinite, "yaw: reset() to a non-finite yaw");
  return Status::Ok();
}

void YawTracker::publish() {
  Eigen::Vector4d x = chain_.state();
  if (std::abs(x(0)) > kRecentreAbove_rad) {
    // psi - k 2 pi, computed exactly (fmod is exact): the same heading.
    x(0) = std::fmod(x(0), kTwoPi);
    chain_.set_state(x);
  }
  setpoint_.yaw_rad = wrapped(x(0));
  setpoint_.yaw_rate_radps = x(1);
  setpoint_.yaw_acc_radps2 = x(2);
}

Status YawTracker::step(double yaw_ref_rad, YawSetpoint* out) {
  if (!configured_) {
    if (out != nullptr) *out = setpoint_;
    return Status::Error(Status::Code::kInvalidInput, "yaw: step() before configure()");
  }
  Status s;
  if (!std::isfinite(yaw_ref_rad)) {
    chain_.hold();
    s = Status::Error(Status::Code::kNonFinite, "yaw: non-finite reference");
  } else {
    // The representation of the reference nearest the current yaw: the
    // short way round. Differences of wrapped angles keep it accurate for
    // any magnitude of psi and of the reference.
    const double psi = chain_.state()(0);
    const double turn = wrap_angle_rad(yaw_ref_rad - wrapped(psi));
    ref_.setConstant(psi + turn);
    s = chain_.step(ref_);
  }
  publish();
  if (out != nullptr) *out = setpoint_;
  return s;
}

}  // namespace apfsim::control
