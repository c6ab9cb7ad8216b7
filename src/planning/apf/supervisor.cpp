#include "planning/apf/supervisor.hpp"

#include <algorithm>
#include <cmath>

namespace apfsim::planning {

bool parse_apf_command(const std::string& text, ApfCommand* out) {
  if (text == "velocity") *out = ApfCommand::kVelocity;
  else if (text == "velocity_correction") *out = ApfCommand::kVelocityCorrection;
  else if (text == "goal_point") *out = ApfCommand::kGoalPoint;
  else if (text == "correction") *out = ApfCommand::kCorrection;
  else return false;
  return true;
}

const char* apf_command_name(ApfCommand c) {
  switch (c) {
    case ApfCommand::kVelocity: return "velocity";
    case ApfCommand::kVelocityCorrection: return "velocity_correction";
    case ApfCommand::kGoalPoint: return "goal_point";
    case ApfCommand::kCorrection: return "correction";
  }
  return "?";
}

Vec3 saturate_velocity(const Vec3& v_W_mps, const Vec3& v_max_mps, VelocitySaturation mode) {
  if (mode == VelocitySaturation::kPerAxis) return v_W_mps.cwiseMax(-v_max_mps).cwiseMin(v_max_mps);
  double scale = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(v_W_mps[i]) > v_max_mps[i]) scale = std::min(scale, v_max_mps[i] / std::abs(v_W_mps[i]));
  }
  return scale * v_W_mps;
}

Status validate_supervisor_config(const SupervisorConfig& c) {
  auto bad = [](const std::string& m) { return Status::Error(Status::Code::kInvalidInput, "apf supervisor: " + m); };
  if (!std::isfinite(c.velocity_gain) || c.velocity_gain < 0.0) return bad("velocity_gain must be finite and >= 0");
  if (!c.v_max_mps.allFinite() || (c.v_max_mps.array() <= 0.0).any()) return bad("v_max must be positive");
  if (!std::isfinite(c.f_threshold) || c.f_threshold <= 0.0) return bad("f_threshold must be > 0");
  if (!std::isfinite(c.f_threshold_off) || c.f_threshold_off <= 0.0 || c.f_threshold_off > c.f_threshold) {
    return bad("f_threshold_off must be in (0, f_threshold]");
  }
  if (!std::isfinite(c.min_altitude_m) || c.min_altitude_m < 0.0) return bad("min_altitude must be >= 0");
  if (!std::isfinite(c.k_att_per_s) || !std::isfinite(c.att_max_mps)) return bad("attraction gains must be finite");
  return Status::Ok();
}

Status ApfSupervisor::configure(const SupervisorConfig& c, const Trajectory* trajectory, std::vector<double> offsets_s) {
  auto bad = [](const std::string& m) { return Status::Error(Status::Code::kInvalidInput, "apf supervisor: " + m); };
  if (trajectory == nullptr) return bad("no trajectory");
  if (offsets_s.empty()) return bad("no reference offsets");
  for (double t : offsets_s) {
    if (!std::isfinite(t) || t < 0.0) return bad("reference offsets must be finite and >= 0");
  }
  if (Status st = validate_supervisor_config(c); !st.ok()) return st;
  switch_.configure(c);
  trajectory_ = trajectory;
  first_ = trajectory;
  offsets_s_ = std::move(offsets_s);
  reset();
  return Status::Ok();
}

void ApfSupervisor::reset() {
  last_ = SupervisorTick{};
  switch_.reset();
  trajectory_ = first_;
  t0_s_ = 0.0;
}

void ApfSwitch::configure(const SupervisorConfig& c) {
  config_ = c;
  reset();
}

Vec3 ApfSwitch::floor_velocity(const Vec3& v_W_mps, const Vec3& p_virtual_W_m) const {
  Vec3 v = v_W_mps;
  if (config_.ground && config_.min_altitude_m > 0.0 && v.z() < 0.0) {
    // Descend at most room / 1 s: reach the floor no sooner than in 1 s,
    // never pass it; at or below it, no descent. (The first wave's
    // max(v_z, min(0, room)) was inverted: it allowed no descent above the
    // floor and a descent below it; test FloorLimitsTheDescentToTheRoomLeft.)
    const double room_m = std::max(0.0, p_virtual_W_m.z() - config_.min_altitude_m);
    v.z() = std::max(v.z(), -room_m / 1.0);
  }
  return v;
}

Vec3 ApfSwitch::floor_offset(const Vec3& offset_W_m, const std::vector<Vec3>& undisplaced) const {
  Vec3 o = offset_W_m;
  if (config_.ground && config_.min_altitude_m > 0.0 && o.z() < 0.0) {
    for (const Vec3& p : undisplaced) {
      // The lowest the displaced sample may go: the floor, or the plan itself where it is lower.
      const double lowest = std::min(config_.min_altitude_m, p.z());
      o.z() = std::max(o.z(), lowest - p.z());
    }
    o.z() = std::min(o.z(), 0.0);
  }
  return o;
}

void ApfSupervisor::replan(double t_s, const Vec3& q_W_m, const Vec3& v_W_mps, SupervisorTick* k) {
  k->replanned = false;
  if (replanner_ == nullptr) return;
  replanner_->observe(q_W_m);
  if (!k->switched_off) return;
  const Vec3 x_planned = trajectory_->sample(t_s - t0_s_).p_W_m;  // x(t_k + t_o)
  if (const Plan* p = replanner_->on_apf_off(t_s, q_W_m, v_W_mps, x_planned)) {
    trajectory_ = &p->trajectory;
    t0_s_ = p->t_start_s;
    k->replanned = true;
    k->plan = p->index;
  }
}

MotionCommand ApfSwitch::decide(const ApfForces& forces, const Vec3& q_W_m, const Vec3& p_virtual_W_m,
                                const Vec3& goal_W_m, const Trajectory& plan, double plan_time_s,
                                const std::vector<double>& offsets_s) {
  const Vec3& f_t = forces.f_t;
  bool active = false;
  if (config_.attraction) {
    active = true;  // the classic APF: the field alone flies the vehicle
  } else {
    active = apf_active(forces, was_active_ ? config_.f_threshold_off : config_.f_threshold);
  }
  was_active_ = active;
  MotionCommand cmd;
  if (!active) return cmd;
  const double gain = config_.velocity_gain;
  auto velocity = [&](const Vec3& v) {
    cmd.kind = MotionCommand::Kind::kVelocity;
    cmd.value = floor_velocity(saturate_velocity(v, config_.v_max_mps, config_.saturation), p_virtual_W_m);
    return cmd;
  };
  if (config_.attraction) {
    const Vec3 f_att = attractive_force(q_W_m, goal_W_m, config_.k_att_per_s, config_.att_max_mps);
    return velocity(f_att + gain * f_t);
  }
  switch (config_.command) {
    case ApfCommand::kVelocity: return velocity(gain * f_t);
    case ApfCommand::kVelocityCorrection: return velocity(plan.sample(plan_time_s).v_W_mps + gain * f_t);
    case ApfCommand::kGoalPoint:
      base_.assign(offsets_s.size(), q_W_m);
      cmd.kind = MotionCommand::Kind::kGoalPoint;
      cmd.value = q_W_m + floor_offset(gain * f_t, base_);
      return cmd;
    case ApfCommand::kCorrection:
      base_.resize(offsets_s.size());
      for (size_t i = 0; i < offsets_s.size(); ++i) base_[i] = plan.sample(plan_time_s + offsets_s[i]).p_W_m;
      cmd.kind = MotionCommand::Kind::kOffset;
      cmd.value = floor_offset(gain * f_t, base_);
      return cmd;
  }
  return cmd;
}

const SupervisorTick& ApfSupervisor::tick(const SupervisorInput& in, std::vector<Vec3>* reference) {
  const MotionCommand cmd = switch_.decide(in.forces, in.q_W_m, in.p_virtual_W_m, in.goal_W_m, *trajectory_,
                                           in.t_s - t0_s_, offsets_s_);
  return execute(in.t_s, cmd, in.q_W_m, in.v_W_mps, in.p_virtual_W_m, reference);
}

const SupervisorTick& ApfSupervisor::execute(double t, const MotionCommand& cmd, const Vec3& q_W_m,
                                             const Vec3& v_W_mps, const Vec3& p_virtual_W_m,
                                             std::vector<Vec3>* reference) {
  SupervisorTick& k = last_;
  const bool was_active = k.active;
  const bool active = cmd.kind != MotionCommand::Kind::kFollow;  // a non-finite command flies on: the MPC reports it
  k.switched_on = active && !was_active;
  k.switched_off = !active && was_active;
  if (k.switched_on) {
    k.t_k_s = t;
    k.t_o_s = 0.0;
  } else if (active) {
    k.t_o_s = t - k.t_k_s;
  } else if (k.switched_off) {
    k.t_o_s = t - k.t_k_s;  // the APF flew from t_k to t_k + t_o = t
  }
  k.active = active;
  replan(t, q_W_m, v_W_mps, &k);
  const double tt = t - t0_s_;  // the trajectory clock
  k.trajectory_time_s = tt;  // the clock runs: on deactivation, x(t_k + t_o) = x(t)
  k.v_cmd_W_mps.setZero();
  k.offset_W_m.setZero();
  k.goal_point_W_m.setZero();

  const size_t n = offsets_s_.size();
  reference->resize(n);
  switch (cmd.kind) {
    case MotionCommand::Kind::kFollow:
      for (size_t i = 0; i < n; ++i) (*reference)[i] = trajectory_->sample(tt + offsets_s_[i]).p_W_m;
      break;
    case MotionCommand::Kind::kVelocity:
      k.v_cmd_W_mps = cmd.value;
      for (size_t i = 0; i < n; ++i) (*reference)[i] = p_virtual_W_m + cmd.value * offsets_s_[i];
      break;
    case MotionCommand::Kind::kGoalPoint:
      k.goal_point_W_m = cmd.value;
      k.offset_W_m = cmd.value - q_W_m;
      std::fill(reference->begin(), reference->end(), cmd.value);
      break;
    case MotionCommand::Kind::kOffset:
      k.offset_W_m = cmd.value;
      for (size_t i = 0; i < n; ++i) (*reference)[i] = trajectory_->sample(tt + offsets_s_[i]).p_W_m + cmd.value;
      break;
  }
  return k;
}

TrajectoryHeading::TrajectoryHeading(const Trajectory& trajectory, std::vector<Vec3> points)
    : trajectory_(trajectory), points_(std::move(points)) {
  double acc = 0;
  chord_m_.push_back(0);
  for (size_t i = 1; i < points_.size(); ++i) {
    acc += (points_[i] - points_[i - 1]).norm();
    chord_m_.push_back(acc);
  }
}

double TrajectoryHeading::operator()(const TrajectoryPoint& planned, const Vec3& q_W_m) {
  const Vec2 vxy = planned.v_W_mps.head<2>();
  if (vxy.norm() > 1e-3) return std::atan2(vxy.y(), vxy.x());
  if (points_.empty()) return last_rad_;
  const double t_s = planned.t_s;
  const double s = (t_s >= trajectory_.duration_s()) ? chord_m_.back() + 1 : trajectory_.s_at(t_s);
  size_t k = points_.size() - 1;
  for (size_t i = 1; i < points_.size(); ++i) {
    if (chord_m_[i] > s + 1e-9) {
      k = i;
      break;
    }
  }
  const Vec2 d = (points_[k] - q_W_m).head<2>();
  if (d.norm() < 1e-6) return last_rad_;
  last_rad_ = std::atan2(d.y(), d.x());
  return last_rad_;
}

}  // namespace apfsim::planning
