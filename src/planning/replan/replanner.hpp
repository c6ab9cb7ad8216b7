// Re-planning after a long avoidance: the paper's second open problem.
//
// Batinovic et al., Sec. III-A: after an activation from t_k to t_k + t_o
// "the UAV continues ... following the trajectory point with state
// x(t_k + t_o)"; they note that after a long avoidance x(t_k + t_o) may
// already be the last point of the trajectory, so the rest of the mission
// is skipped. `mission.replan` chooses what happens then:
//   kNever (the paper): the trajectory clock runs through the activation and
//     the vehicle resumes at x(t_k + t_o), whatever it skipped.
//   kAfterApf (an extension): when the APF deactivates and the vehicle is
//     farther than distance_m from x(t_k + t_o), TOPP-RA plans a new
//     trajectory from the vehicle's position and velocity through the
//     waypoints not yet reached, under the same limits, and the trajectory
//     clock restarts on it.
//
// The new path is the C2 spline through {q, remaining waypoints} with its
// start tangent clamped to v / |v| and TOPP-RA started at path speed |v|,
// so position and velocity are continuous at the re-plan (the velocity is
// cut to the fastest the limits can still stop in time, or to the box, where
// |v| is more: Plan::start_speed_mps says what was used). Below
// min_start_speed_mps the plan starts at rest (natural start).
//
// Waypoints reached (the rule, documented in the README): the route's
// waypoints are taken in order. Waypoint i counts as reached
//   * when the vehicle has come within waypoint_tolerance_m of it (checked
//     every tick by observe(); the scenario's mission.goal_tolerance), or
//   * when, at a re-plan, the vehicle's nearest point on the plan in force
//     lies at or past waypoint i along that plan's path ("passed along the
//     path").
// Reaching waypoint i marks every earlier one reached too. The goal (the
// last waypoint) is never dropped by passing: it stays in every plan until
// the run ends at it.
//
// Eigen only, nothing throws. The plans live as long as the Replanner, at
// stable addresses (the supervisor holds a pointer to the one in force).
#pragma once

#include "core/types.hpp"
#include "planning/toppra/toppra.hpp"
#include "planning/toppra/trajectory.hpp"

#include <memory>
#include <string>
#include <vector>

namespace apfsim::planning {

enum class ReplanPolicy { kNever, kAfterApf };
bool parse_replan_policy(const std::string& text, ReplanPolicy* out);
const char* replan_policy_name(ReplanPolicy p);

struct ReplanConfig {
  ReplanPolicy policy = ReplanPolicy::kNever;
  double distance_m = 1.0;            // mission.replan_distance
  double waypoint_tolerance_m = 0.5;  // mission.goal_tolerance
  AxisLimits limits;                  // the scenario's (the same as the first plan's)
  ToppraOptions toppra;               // start_path_speed_mps is set per re-plan
  double min_start_speed_mps = 0.05;  // slower: the plan starts at rest
};

// One plan of a run: the first (index 0) or a re-plan.
struct Plan {
  int index = 0;
  double t_start_s = 0.0;         // mission time at which its clock reads 0
  std::vector<Vec3> points_W_m;   // its start followed by its waypoints
  std::vector<int> route_index;   // points_W_m[j] is route[route_index[j]] (start of a re-plan: -1)
  Trajectory trajectory;
  double start_speed_mps = 0.0;   // the path speed it starts at (0: at rest)
  double requested_speed_mps = 0.0;  // |v| at the re-plan
};

class Replanner {
 public:
  // route_W_m: the scenario's start followed by its waypoints; `first` the
  // trajectory planned through them (plan 0). kInvalidInput on a bad config.
  Status configure(const ReplanConfig& config, std::vector<Vec3> route_W_m, Trajectory first);

  // Every tick: marks waypoints the vehicle is within tolerance of.
  void observe(const Vec3& q_W_m);

  // At the supervisor's switch-off, with x_planned the plan's point at that
  // time (x(t_k + t_o)): re-plans when the policy and the distance say so.
  // Returns the new plan, or nullptr when it keeps the one in force (also
  // when planning fails: last_error() then says why and the run flies on).
  const Plan* on_apf_off(double t_s, const Vec3& q_W_m, const Vec3& v_W_mps, const Vec3& x_planned_W_m);

  const Plan& current() const { return *plans_.back(); }
  const std::vector<std::unique_ptr<Plan>>& plans() const { return plans_; }
  int replans() const { return static_cast<int>(plans_.size()) - 1; }
  // The route index of the first waypoint not yet reached (route.size(): all).
  int next_waypoint() const { return next_; }
  const ReplanConfig& config() const { return config_; }
  // Re-plans that failed (TOPP-RA or the fit returned an error), the last message.
  int failures() const { return failures_; }
  const std::string& last_error() const { return last_error_; }

 private:
  // Marks waypoints passed along the plan in force at q (the nearest point).
  void mark_passed(const Vec3& q_W_m);
  void mark_reached(int route_index);

  ReplanConfig config_;
  std::vector<Vec3> route_;
  std::vector<std::unique_ptr<Plan>> plans_;
  int next_ = 1;
  int failures_ = 0;
  std::string last_error_;
};

}  // namespace apfsim::planning
