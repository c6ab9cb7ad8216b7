#include "app/moving_view.hpp"

#include "sim/clearance.hpp"

#include <algorithm>
#include <cmath>

namespace apfsim::app {

namespace {

Shape placed(const Shape& s, double t_s) {
  Shape out = s;
  out.X_WS = pose_at(s, t_s);
  out.motion = ObstacleMotion{};
  return out;
}

// Sample times over [0, t_end_s]: 10 Hz, or fewer when that exceeds max.
std::vector<double> sample_times(double t_end_s, int max_samples) {
  const double t_end = std::max(0.0, t_end_s);
  const int n = std::clamp(static_cast<int>(std::ceil(10.0 * t_end)), 1, max_samples);
  std::vector<double> t;
  for (int i = 0; i <= n; ++i) t.push_back(t_end * static_cast<double>(i) / n);
  return t;
}

}  // namespace

WorldGeometry world_at_time(const WorldGeometry& world, double t_s) {
  WorldGeometry w;
  w.ground = world.ground;
  for (const Shape& s : world.obstacles) w.obstacles.push_back(s.motion.moving() ? placed(s, t_s) : s);
  return w;
}

WorldGeometry swept_obstacles(const WorldGeometry& world, double t_end_s) {
  WorldGeometry w;
  w.ground = false;
  const std::vector<double> times = sample_times(t_end_s, kSweptSamples);
  for (const Shape& s : world.obstacles) {
    if (!s.motion.moving()) continue;
    for (double t : times) w.obstacles.push_back(placed(s, t));
  }
  return w;
}

std::vector<std::vector<Vec3>> obstacle_tracks(const WorldGeometry& world, double t_end_s) {
  std::vector<std::vector<Vec3>> tracks;
  const std::vector<double> times = sample_times(t_end_s, 100000);
  for (const Shape& s : world.obstacles) {
    if (!s.motion.moving()) continue;
    std::vector<Vec3> track;
    for (double t : times) track.push_back(pose_at(s, t).translation());
    tracks.push_back(std::move(track));
  }
  return tracks;
}

std::optional<ClearanceMoment> min_clearance_moment(const WorldGeometry& world, const std::vector<double>& t_s,
                                                    const std::vector<Vec3>& p_W_m) {
  if (world.obstacles.empty() || t_s.empty() || t_s.size() != p_W_m.size()) return std::nullopt;
  std::optional<ClearanceMoment> best;
  for (size_t i = 0; i < t_s.size(); ++i) {
    const double d = sim::distance_to_obstacles_m(world, p_W_m[i], t_s[i]);
    if (!best || d < best->clearance_m) best = ClearanceMoment{i, t_s[i], d};
  }
  return best;
}

}  // namespace apfsim::app
