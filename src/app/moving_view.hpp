// Moving obstacles in the run images (issue #13): the world at one time,
// the footprints swept along each track, the tracks themselves, and the
// moment of the run's minimum clearance. All from the closed-form motion
// (core/motion.hpp), so a redraw from log.csv and scenario.resolved.yaml
// gives the same images as the run.
#pragma once

#include "core/geometry.hpp"

#include <optional>
#include <vector>

namespace apfsim::app {

// The world with every moving obstacle placed at t_s (and made static).
WorldGeometry world_at_time(const WorldGeometry& world, double t_s);

// Each moving obstacle's footprint sampled along its motion over [0, t_end_s]
// (at most kSweptSamples per obstacle, at least 10 Hz for short runs):
// together, the area it swept. Static obstacles are left out.
constexpr int kSweptSamples = 600;
WorldGeometry swept_obstacles(const WorldGeometry& world, double t_end_s);

// Each moving obstacle's position (its xyz) over [0, t_end_s] at 10 Hz.
std::vector<std::vector<Vec3>> obstacle_tracks(const WorldGeometry& world, double t_end_s);

// The sample of least clearance to the obstacles at that sample's time, and
// the clearance (m); nullopt without obstacles or samples.
struct ClearanceMoment {
  size_t index = 0;
  double t_s = 0.0;
  double clearance_m = 0.0;
};
std::optional<ClearanceMoment> min_clearance_moment(const WorldGeometry& world, const std::vector<double>& t_s,
                                                    const std::vector<Vec3>& p_W_m);

}  // namespace apfsim::app
