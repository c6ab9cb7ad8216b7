#include "control/mpc/mpc_tracker.hpp"

#include <cmath>

namespace apfsim::control {

namespace {
bool positive_finite(const Vec3& v) { return v.allFinite() && (v.array() > 0.0).all(); }
bool nonnegative_finite(const Vec3& v) { return v.allFinite() && (v.array() >= 0.0).all(); }

// The scalar config of one axis.
ChainMpcConfig chain_config(const MpcConfig& c, int ax) {
  ChainMpcConfig a;
  static_cast<MpcSharedSettings&>(a) = c;  // horizon, grid, governor, solver, softening
  a.q_p = c.q_position(ax);
  a.q_v = c.q_velocity(ax);
  a.q_a = c.q_acceleration(ax);
  a.q_j = c.q_jerk(ax);
  a.p_snap = c.p_snap(ax);
  a.v_max = c.v_max_mps(ax);
  a.a_max = c.a_max_mps2(ax);
  a.j_max = c.j_max_mps3(ax);
  a.s_max = c.s_max_mps4(ax);
  return a;
}

Eigen::Vector4d axis_state(const TrajectoryPoint& s, int ax) {
  return Eigen::Vector4d(s.p_W_m(ax), s.v_W_mps(ax), s.a_W_mps2(ax), s.j_W_mps3(ax));
}

// One coordinate of an array of Vec3 as a strided vector (no copy).
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays must be densely packed");
Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<3>> axis_of(const std::vector<Vec3>& v,
                                                                    int ax) {
  return Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<3>>(
      v.front().data() + ax, static_cast<Eigen::Index>(v.size()));
}
}  // namespace

Eigen::Matrix4d MpcTracker::transition(double h) { return ChainMpc::transition(h); }

Eigen::Vector4d MpcTracker::input_vector(double h) { return ChainMpc::input_vector(h); }

Status MpcTracker::configure(const MpcConfig& c) {
  configured_ = false;
  // The chains check the same, per axis; checking here first keeps one
  // message for a config with several problems, whichever axis they are on.
  if (c.horizon < 2 || c.horizon > 200) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: horizon must be in [2, 200]");
  }
  if (!(c.dt_first_s > 0.0) || !(c.dt_rest_s > 0.0) || !std::isfinite(c.dt_first_s) ||
      !std::isfinite(c.dt_rest_s)) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: step lengths must be positive");
  }
  if (!positive_finite(c.q_position) || !nonnegative_finite(c.q_velocity) ||
      !nonnegative_finite(c.q_acceleration) || !nonnegative_finite(c.q_jerk) ||
      !positive_finite(c.p_snap)) {
    return Status::Error(Status::Code::kInvalidInput,
                         "mpc: weights must be finite, q_position and p_snap > 0");
  }
  if (!positive_finite(c.v_max_mps) || !positive_finite(c.a_max_mps2) ||
      !positive_finite(c.j_max_mps3) || !positive_finite(c.s_max_mps4)) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: limits must be positive and finite");
  }
  if (c.max_qp_iterations < 1 || !(c.qp_primal_tolerance > 0.0) ||
      !(c.soft_penalty_near > 0.0) || !(c.soft_penalty_far > 0.0) ||
      !std::isfinite(c.soft_penalty_near) || !std::isfinite(c.soft_penalty_far) ||
      !(c.soft_near_until_s >= 0.0)) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: invalid solver/soft settings");
  }
  config_ = c;
  N_ = c.horizon;
  for (int ax = 0; ax < 3; ++ax) {
    Status s = chains_[ax].configure(chain_config(c, ax));
    if (!s.ok()) return s;
  }
  configured_ = true;
  reset(state_);
  return Status::Ok();
}

void MpcTracker::reset(const TrajectoryPoint& initial) {
  state_ = initial;
  for (int ax = 0; ax < 3; ++ax) chains_[ax].reset(axis_state(initial, ax));
  last_iterations_ = 0;
  last_softened_ = false;
}

std::vector<double> MpcTracker::reference_offsets_s() const {
  return chains_[0].reference_offsets_s();
}

void MpcTracker::predicted_positions(std::vector<Vec3>* out) const {
  out->assign(N_, Vec3::Zero());
  if (!configured_) return;
  for (int ax = 0; ax < 3; ++ax) {
    for (int i = 0; i < N_; ++i) (*out)[i](ax) = chains_[ax].predicted_position(i);
  }
}

Status MpcTracker::step(const std::vector<Vec3>& ref_p_W_m, TrajectoryPoint* setpoint) {
  static const std::vector<Vec3> kNoVelocity;
  return step(ref_p_W_m, kNoVelocity, setpoint);
}

Status MpcTracker::step(const std::vector<Vec3>& ref_p_W_m, const std::vector<Vec3>& ref_v_W_mps,
                        TrajectoryPoint* setpoint) {
  if (!configured_) {
    if (setpoint != nullptr) *setpoint = state_;
    return Status::Error(Status::Code::kInvalidInput, "mpc: step() before configure()");
  }
  Status input_status = Status::Ok();
  const bool with_velocity = !ref_v_W_mps.empty();
  const bool sized = static_cast<int>(ref_p_W_m.size()) == N_ &&
                    (!with_velocity || static_cast<int>(ref_v_W_mps.size()) == N_);
  bool finite = true;
  if (sized) {
    for (int i = 0; i < N_ && finite; ++i) {
      finite = ref_p_W_m[i].allFinite() && (!with_velocity || ref_v_W_mps[i].allFinite());
    }
  }
  if (!sized || !finite) {
    // All axes stop around the current position (not only the bad one).
    input_status = sized ? Status::Error(Status::Code::kNonFinite, "mpc: non-finite reference sample")
                         : Status::Error(Status::Code::kInvalidInput,
                                         "mpc: reference must have `horizon` samples");
  }

  Status status = Status::Ok();
  last_iterations_ = 0;
  last_softened_ = false;
  for (int ax = 0; ax < 3; ++ax) {
    ChainMpc& chain = chains_[ax];
    Status s;
    if (!input_status.ok()) {
      s = chain.hold();
    } else if (with_velocity) {
      s = chain.step(axis_of(ref_p_W_m, ax), axis_of(ref_v_W_mps, ax));
    } else {
      s = chain.step(axis_of(ref_p_W_m, ax));
    }
    last_iterations_ += chain.last_iterations();
    axis_iterations_[ax] = chain.last_iterations();
    last_softened_ = last_softened_ || chain.last_softened();
    // The first failing axis sets the status; a state that had to be held
    // (not finite) overrides an earlier axis's solver failure.
    if (!s.ok()) {
      if (status.ok()) {
        status = s;
      } else if (chain.last_state_held() && status.code != Status::Code::kNonFinite) {
        status = Status::Error(Status::Code::kNonFinite, "mpc: virtual state not finite");
      }
    }
    const Eigen::Vector4d& x1 = chain.state();
    state_.p_W_m(ax) = x1(0);
    state_.v_W_mps(ax) = x1(1);
    state_.a_W_mps2(ax) = x1(2);
    state_.j_W_mps3(ax) = x1(3);
  }
  state_.t_s += config_.dt_first_s;
  if (setpoint != nullptr) *setpoint = state_;
  if (!input_status.ok()) return input_status;
  return status;
}

}  // namespace apfsim::control
