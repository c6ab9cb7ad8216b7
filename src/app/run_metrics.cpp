#include "app/run_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace apfsim::app {

RunMetrics::RunMetrics(RunMetricsConfig config) : config_(std::move(config)) {
  const Vec3 approach = config_.goal_W_m - config_.start_W_m;
  if (approach.norm() >= 1e-6) u_approach_ = approach.normalized();
  last_p_ = config_.start_W_m;
}

void RunMetrics::add(const MetricSample& s) {
  const long k = ticks_++;
  path_length_m_ += (s.p_W_m - last_p_).norm();
  last_p_ = s.p_W_m;
  if (std::isfinite(s.clearance_m)) min_clearance_m_ = std::min(min_clearance_m_, s.clearance_m);
  if (k % kDeviationEvery == 0 && config_.distance_to_path_m) {
    max_deviation_m_ = std::max(max_deviation_m_, config_.distance_to_path_m(s.p_W_m));
  }
  // Activations and active time.
  if (s.apf_active) {
    if (!was_active_) ++activations_;
    apf_active_s_ += config_.dt_s;
  }
  // A deactivation restarts the search for a stretch back on the path.
  if (was_active_ && !s.apf_active) {
    since_off_ = 0;
    near_run_s_ = near_best_s_ = 0.0;
  }
  if (since_off_ >= 0) {
    if (since_off_ % kDeviationEvery == 0 && config_.distance_to_path_m) {
      if (config_.distance_to_path_m(s.p_W_m) <= kReturnDistance_m) {
        near_run_s_ += kDeviationEvery * config_.dt_s;
        near_best_s_ = std::max(near_best_s_, near_run_s_);
      } else {
        near_run_s_ = 0.0;
      }
    }
    ++since_off_;
  }
  was_active_ = s.apf_active;
  // Reversals of the velocity along start -> goal, beyond the dead band.
  const double va = s.v_W_mps.dot(u_approach_);
  const int sg = va > kReversalSpeed_mps ? 1 : (va < -kReversalSpeed_mps ? -1 : 0);
  if (sg != 0) {
    if (approach_sign_ != 0 && sg != approach_sign_) ++reversals_;
    approach_sign_ = sg;
  }
  goal_distance_.emplace_back(s.t_s, (s.p_W_m - config_.goal_W_m).norm());
}

void RunMetrics::add_final_point(const Vec3& p_W_m) {
  path_length_m_ += (p_W_m - last_p_).norm();
  last_p_ = p_W_m;
}

std::optional<double> RunMetrics::min_clearance_m() const {
  if (!std::isfinite(min_clearance_m_)) return std::nullopt;
  return min_clearance_m_;
}

bool RunMetrics::oscillation() const {
  if (goal_distance_.size() < 3 || u_approach_.isZero()) return false;
  if (goal_distance_.back().second <= config_.goal_tolerance_m) return false;  // reached: never oscillates
  const double T = goal_distance_.back().first;
  const double window = std::max(kMinStallWindow_s, T / 3.0);
  double best_before = std::numeric_limits<double>::infinity();
  double best_after = std::numeric_limits<double>::infinity();
  for (const auto& [t, d] : goal_distance_) {
    if (t < T - window) best_before = std::min(best_before, d);
    else best_after = std::min(best_after, d);
  }
  const bool stalled = std::isfinite(best_before) && best_after >= best_before - kStallProgress_m;
  return activations_ >= kMinActivations && reversals_ >= kMinReversals && stalled;
}

double median(std::vector<float>* v) {
  if (v->empty()) return 0.0;
  const auto h = static_cast<std::ptrdiff_t>(v->size() / 2);
  std::nth_element(v->begin(), v->begin() + h, v->end());
  const double hi = v->begin()[h];
  if (v->size() % 2 == 1) return hi;
  return 0.5 * (hi + static_cast<double>(*std::max_element(v->begin(), v->begin() + h)));
}

bool RunMetrics::returned_to_trajectory() const {
  return activations_ > 0 && since_off_ >= 0 && near_best_s_ >= kReturnHold_s;
}

}  // namespace apfsim::app
