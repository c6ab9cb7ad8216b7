// The metrics of one run, computed online from the control ticks (no log
// needs to be kept): path length, minimum clearance, maximum deviation from
// the planned path, APF activations and active time, the paper's
// local-minimum behaviour (`oscillation`) and `returned_to_trajectory`.
// Eigen only; the run loop feeds it one sample per control tick, and the
// tests feed it synthetic samples. README.md, "The APF supervisor", gives the
// rules in words.
#pragma once

#include "core/types.hpp"

#include <functional>
#include <limits>
#include <optional>
#include <vector>

namespace apfsim::app {

struct MetricSample {
  double t_s = 0.0;
  Vec3 p_W_m = Vec3::Zero();
  Vec3 v_W_mps = Vec3::Zero();
  bool apf_active = false;
  double clearance_m = std::numeric_limits<double>::quiet_NaN();  // NaN: no obstacles
};

struct RunMetricsConfig {
  Vec3 start_W_m = Vec3::Zero();
  Vec3 goal_W_m = Vec3::Zero();
  double goal_tolerance_m = 0.5;
  double dt_s = 0.01;  // the control period
  // Distance from a point to the planned path (the costliest metric: it is
  // evaluated every kDeviationEvery ticks).
  std::function<double(const Vec3&)> distance_to_path_m;
};

class RunMetrics {
 public:
  // Ticks between evaluations of the distance to the planned path (20 Hz at
  // 100 Hz: 5 cm of travel at 1 m/s).
  static constexpr int kDeviationEvery = 5;
  // `oscillation`: at least this many activations and approach reversals,
  // reversals counted beyond +-kReversalSpeed, a stall window of at least
  // kMinStallWindow or a third of the run, and progress of less than
  // kStallProgress over it.
  static constexpr int kMinActivations = 3, kMinReversals = 3;
  static constexpr double kReversalSpeed_mps = 0.1, kMinStallWindow_s = 10.0, kStallProgress_m = 0.5;
  // `returned_to_trajectory`: within kReturnDistance of the path for at least
  // kReturnHold after the last deactivation.
  static constexpr double kReturnDistance_m = 0.5, kReturnHold_s = 2.0;

  explicit RunMetrics(RunMetricsConfig config);

  // One control tick (index k from 0, in order).
  void add(const MetricSample& s);
  // Motion after the last tick that is not a tick of its own (the contact
  // step of a collision): counts toward the path length and the final point.
  void add_final_point(const Vec3& p_W_m);

  double path_length_m() const { return path_length_m_; }
  std::optional<double> min_clearance_m() const;
  double max_deviation_m() const { return max_deviation_m_; }
  int apf_activations() const { return activations_; }
  double apf_active_s() const { return apf_active_s_; }
  double final_distance_m() const { return (last_p_ - config_.goal_W_m).norm(); }
  // The two rules over the whole run (call after the last sample).
  bool oscillation() const;
  int approach_reversals() const { return ticks_ < 3 ? 0 : reversals_; }
  bool returned_to_trajectory() const;

 private:
  RunMetricsConfig config_;
  Vec3 u_approach_ = Vec3::Zero();  // unit start -> goal (zero if they coincide)
  long ticks_ = 0;
  Vec3 last_p_ = Vec3::Zero();
  double path_length_m_ = 0.0;
  double min_clearance_m_ = std::numeric_limits<double>::infinity();
  double max_deviation_m_ = 0.0;
  int activations_ = 0;
  double apf_active_s_ = 0.0;
  bool was_active_ = false;
  int approach_sign_ = 0, reversals_ = 0;
  std::vector<std::pair<double, double>> goal_distance_;  // (t, |p - goal|) per tick, for the stall window
  // Since the last deactivation: ticks, the current and the longest stretch near the path.
  long since_off_ = -1;
  double near_run_s_ = 0.0, near_best_s_ = 0.0;
};

// The median of *v (the mean of the middle two for an even count); 0 for
// none. Reorders *v. (The run's median wall time per scan.)
double median(std::vector<float>* v);

}  // namespace apfsim::app
