#include "planning/replan/replanner.hpp"

#include "planning/path/cubic_spline_path.hpp"

#include <cmath>

namespace apfsim::planning {

bool parse_replan_policy(const std::string& text, ReplanPolicy* out) {
  if (text == "never") *out = ReplanPolicy::kNever;
  else if (text == "after_apf") *out = ReplanPolicy::kAfterApf;
  else return false;
  return true;
}

const char* replan_policy_name(ReplanPolicy p) {
  switch (p) {
    case ReplanPolicy::kNever: return "never";
    case ReplanPolicy::kAfterApf: return "after_apf";
  }
  return "?";
}

Status Replanner::configure(const ReplanConfig& c, std::vector<Vec3> route_W_m, Trajectory first) {
  auto bad = [](const std::string& m) { return Status::Error(Status::Code::kInvalidInput, "replanner: " + m); };
  if (route_W_m.size() < 2) return bad("the route needs a start and at least one waypoint");
  if (!std::isfinite(c.distance_m) || c.distance_m < 0.0) return bad("distance_m must be finite and >= 0");
  if (!std::isfinite(c.waypoint_tolerance_m) || c.waypoint_tolerance_m < 0.0) {
    return bad("waypoint_tolerance_m must be finite and >= 0");
  }
  if (!std::isfinite(c.min_start_speed_mps) || c.min_start_speed_mps < 0.0) {
    return bad("min_start_speed_mps must be finite and >= 0");
  }
  config_ = c;
  route_ = std::move(route_W_m);
  plans_.clear();
  auto p = std::make_unique<Plan>();
  p->points_W_m = route_;
  for (size_t i = 0; i < route_.size(); ++i) p->route_index.push_back(static_cast<int>(i));
  p->trajectory = std::move(first);
  plans_.push_back(std::move(p));
  next_ = 1;
  failures_ = 0;
  last_error_.clear();
  return Status::Ok();
}

void Replanner::mark_reached(int route_index) {
  if (route_index >= next_) next_ = route_index + 1;  // and every earlier one (callers pass a route index)
}

void Replanner::observe(const Vec3& q_W_m) {
  const double tol2 = config_.waypoint_tolerance_m * config_.waypoint_tolerance_m;
  for (int i = static_cast<int>(route_.size()) - 1; i >= next_; --i) {
    if ((route_[static_cast<size_t>(i)] - q_W_m).squaredNorm() <= tol2) {
      mark_reached(i);
      return;
    }
  }
}

void Replanner::mark_passed(const Vec3& q_W_m) {
  const Plan& plan = current();
  double s_near = 0.0;
  plan.trajectory.path().distance_to_path_m(q_W_m, &s_near);
  // Chord position of each plan point along the path (duplicates skipped, as the spline does).
  const int goal = static_cast<int>(route_.size()) - 1;
  double chord = 0.0;
  for (size_t j = 1; j < plan.points_W_m.size(); ++j) {
    const double h = (plan.points_W_m[j] - plan.points_W_m[j - 1]).norm();
    if (h > CubicSplinePath::kDuplicateTolerance_m) chord += h;
    const int r = plan.route_index[j];
    if (r < 0 || r >= goal) continue;  // the goal is never dropped by passing
    if (chord <= s_near + 1e-9) mark_reached(r);
  }
}

const Plan* Replanner::on_apf_off(double t_s, const Vec3& q_W_m, const Vec3& v_W_mps, const Vec3& x_planned_W_m) {
  if (config_.policy == ReplanPolicy::kNever) return nullptr;
  if (!q_W_m.allFinite() || !v_W_mps.allFinite()) return nullptr;
  if ((q_W_m - x_planned_W_m).norm() <= config_.distance_m) return nullptr;
  mark_passed(q_W_m);
  if (next_ >= static_cast<int>(route_.size())) return nullptr;  // nothing left to fly to

  auto p = std::make_unique<Plan>();
  p->index = static_cast<int>(plans_.size());
  p->t_start_s = t_s;
  p->points_W_m.push_back(q_W_m);
  p->route_index.push_back(-1);
  for (size_t i = static_cast<size_t>(next_); i < route_.size(); ++i) {
    p->points_W_m.push_back(route_[i]);
    p->route_index.push_back(static_cast<int>(i));
  }
  const double speed = v_W_mps.norm();
  p->requested_speed_mps = speed;
  CubicSplinePath path;
  ToppraOptions options = config_.toppra;
  Status st;
  if (speed >= config_.min_start_speed_mps && speed > 0.0) {
    st = CubicSplinePath::fit(p->points_W_m, Vec3(v_W_mps / speed), &path);
    options.start_path_speed_mps = speed;
  } else {
    st = CubicSplinePath::fit(p->points_W_m, &path);
    options.start_path_speed_mps = 0.0;
  }
  if (st.ok()) st = plan_time_optimal(path, config_.limits, options, &p->trajectory);
  if (!st.ok()) {
    ++failures_;
    last_error_ = "re-plan at t = " + std::to_string(t_s) + " s failed: " + st.message;
    return nullptr;
  }
  const std::vector<double>& sd = p->trajectory.grid_sd();
  p->start_speed_mps = sd.empty() ? 0.0 : sd.front();
  plans_.push_back(std::move(p));
  return plans_.back().get();
}

}  // namespace apfsim::planning
