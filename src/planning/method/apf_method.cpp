#include "planning/method/apf_method.hpp"

#include <cmath>

namespace apfsim::planning {

Status ApfMethod::reset(const MethodContext& c) {
  SupervisorConfig sup = c.supervisor;
  sup.attraction = variant_ == Variant::kKhatib;
  if (Status st = validate_supervisor_config(sup); !st.ok()) return st;
  if (!std::isfinite(c.lookahead_s) || c.lookahead_s < 0.0) {
    return Status::Error(Status::Code::kInvalidInput, "apf method: lookahead_s must be finite and >= 0");
  }
  if (c.offsets_s.empty()) return Status::Error(Status::Code::kInvalidInput, "apf method: no reference offsets");
  params_ = c.forces;
  if (variant_ != Variant::kModified) params_.k_rr = 0.0;  // conventional and khatib: translational only
  lookahead_s_ = c.lookahead_s;
  at_sensor_ = c.evaluate_at_sensor;
  offsets_s_ = c.offsets_s;
  switch_.configure(sup);
  forces_ = ApfForces{};
  return Status::Ok();
}

const std::vector<PerceivedObstacle>& ApfMethod::looked_ahead(const std::vector<PerceivedObstacle>& obstacles) {
  shifted_ = obstacles;
  for (PerceivedObstacle& o : shifted_) {
    if (o.track < 0) continue;
    const Vec3 shift = lookahead_s_ * o.velocity_W_mps;
    o.centroid_W_m += shift;
    o.nearest_W_m += shift;
    o.min_W_m += shift;
    o.max_W_m += shift;
  }
  return shifted_;
}

MotionCommand ApfMethod::command(const MethodObservation& obs) {
  static const std::vector<PerceivedObstacle> kNone;
  const std::vector<PerceivedObstacle>& seen = obs.obstacles ? *obs.obstacles : kNone;
  const Vec3 q = at_sensor_ ? obs.p_sensor_W_m : obs.state.p_W_m;
  forces_ = compute_repulsive_forces(q, obs.phi_rad, lookahead_s_ > 0.0 ? looked_ahead(seen) : seen, params_);
  if (obs.plan == nullptr) return MotionCommand{};
  return switch_.decide(forces_, obs.state.p_W_m, obs.p_virtual_W_m, obs.goal_W_m, *obs.plan, obs.plan_time_s,
                        offsets_s_);
}

}  // namespace apfsim::planning
