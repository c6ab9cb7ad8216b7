#include "perception/tracking.hpp"

#include <algorithm>
#include <tuple>

namespace apfsim::perception {

ClusterTracker::ClusterTracker(const TrackerConfig& config) : config_(config) {}

void ClusterTracker::reset() {
  tracks_.clear();
  next_id_ = 0;
}

void ClusterTracker::predict(Track* t, double t_s) const {
  const double dt = std::max(0.0, t_s - t->t_s);
  const double q = config_.process_accel_mps2 * config_.process_accel_mps2;
  t->p_W_m += dt * t->v_W_mps;
  // P' = F P F^T + Q, F = [1 dt; 0 1].
  const double pp = t->P_pp + 2.0 * dt * t->P_pv + dt * dt * t->P_vv + q * dt * dt * dt * dt / 4.0;
  const double pv = t->P_pv + dt * t->P_vv + q * dt * dt * dt / 2.0;
  const double vv = t->P_vv + q * dt * dt;
  t->P_pp = pp;
  t->P_pv = pv;
  t->P_vv = vv;
  t->t_s = t_s;
}

void ClusterTracker::correct(Track* t, const Vec3& z_W_m) const {
  const double r = config_.measurement_std_m * config_.measurement_std_m;
  const double s = t->P_pp + r;
  const double k_p = t->P_pp / s, k_v = t->P_pv / s;
  const Vec3 innovation = z_W_m - t->p_W_m;
  t->p_W_m += k_p * innovation;
  t->v_W_mps += k_v * innovation;
  // P = (I - K H) P, H = [1 0].
  const double pp = (1.0 - k_p) * t->P_pp;
  const double pv = (1.0 - k_p) * t->P_pv;
  const double vv = t->P_vv - k_v * t->P_pv;
  t->P_pp = pp;
  t->P_pv = pv;
  t->P_vv = vv;
}

void ClusterTracker::update(double t_s, std::vector<PerceivedObstacle>* clusters) {
  for (Track& t : tracks_) predict(&t, t_s);
  // Candidate pairs within the gate, nearest first.
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    for (size_t j = 0; j < clusters->size(); ++j) {
      const double d = (tracks_[i].p_W_m - (*clusters)[j].centroid_W_m).norm();
      if (d < config_.gate_m) pairs.emplace_back(d, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> cluster_of(tracks_.size(), -1), track_of(clusters->size(), -1);
  for (const auto& [d, i, j] : pairs) {
    if (cluster_of[i] >= 0 || track_of[j] >= 0) continue;
    cluster_of[i] = static_cast<int>(j);
    track_of[j] = static_cast<int>(i);
  }
  for (size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    if (cluster_of[i] < 0) {
      ++t.misses;
      continue;
    }
    const PerceivedObstacle& c = (*clusters)[static_cast<size_t>(cluster_of[i])];
    correct(&t, c.centroid_W_m);
    t.points = c.points;
    ++t.updates;
    t.misses = 0;
  }
  // Clusters without a track start one; their index is appended to track_of.
  for (size_t j = 0; j < clusters->size(); ++j) {
    if (track_of[j] >= 0) continue;
    Track t;
    t.id = next_id_++;
    t.p_W_m = (*clusters)[j].centroid_W_m;
    t.points = (*clusters)[j].points;
    t.updates = 1;
    t.t_s = t_s;
    t.P_pp = config_.measurement_std_m * config_.measurement_std_m;
    t.P_vv = config_.initial_speed_std_mps * config_.initial_speed_std_mps;
    track_of[j] = static_cast<int>(tracks_.size());
    tracks_.push_back(t);
  }
  for (size_t j = 0; j < clusters->size(); ++j) {
    const Track& t = tracks_[static_cast<size_t>(track_of[j])];
    (*clusters)[j].track = t.id;
    (*clusters)[j].velocity_W_mps = t.v_W_mps;
  }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& t) { return t.misses > config_.max_misses; }),
                tracks_.end());
}

}  // namespace apfsim::perception
