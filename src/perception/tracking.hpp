// Cluster tracking across scans (issue #13, beyond the paper): each scan's
// clusters are associated with the tracks of the previous scans by nearest
// centroid within a gate, and each track's centroid and velocity are
// estimated by a constant-velocity Kalman filter, one per axis (the axes
// share the model and are independent). Eigen only, deterministic.
//
// Association: global nearest neighbour, greedily: all (track, cluster)
// pairs whose distance from the track's predicted centroid to the cluster's
// centroid is below gate_m, taken in order of increasing distance (ties by
// track, then cluster index); each track and each cluster is used once.
// Unassociated clusters start tracks (ids 0, 1, 2, ... in cluster order);
// a track not associated for more than max_misses scans is dropped.
//
// Model per axis, state [p, v]: p' = p + v dt, v' = v, with white
// acceleration noise of std process_accel_mps2 (Q = s^2 [dt^4/4, dt^3/2;
// dt^3/2, dt^2]); the centroid is measured with std measurement_std_m. A new
// track starts at its centroid at rest with velocity std initial_speed_std_mps.
//
// Note: a centroid is the mean of the points the LiDAR sees, which shift as
// the viewpoint moves: a static obstacle seen from a passing vehicle gets an
// apparent velocity (S1's static wall: median 0.58 m/s in tracks.csv; README,
// "Perceiving motion"), which apf.lookahead_s then acts on.
#pragma once

#include "core/geometry.hpp"
#include "core/types.hpp"

#include <vector>

namespace apfsim::perception {

struct TrackerConfig {
  double gate_m = 2.0;                 // association gate on centroid distance [m]
  double process_accel_mps2 = 2.0;     // white-acceleration noise std [m/s^2]
  double measurement_std_m = 0.2;      // centroid measurement noise std [m]
  double initial_speed_std_mps = 3.0;  // a new track's velocity std [m/s]
  int max_misses = 3;                  // scans a track coasts without a cluster
};

struct Track {
  int id = 0;
  Vec3 p_W_m = Vec3::Zero();    // filtered centroid
  Vec3 v_W_mps = Vec3::Zero();  // filtered velocity
  int points = 0;               // points of the last associated cluster
  int updates = 0;              // clusters associated so far
  int misses = 0;               // consecutive scans without one
  double t_s = 0.0;             // time of the state
  // Per-axis covariance [p, v] (shared by the three axes).
  double P_pp = 0.0, P_pv = 0.0, P_vv = 0.0;
};

class ClusterTracker {
 public:
  explicit ClusterTracker(const TrackerConfig& config = TrackerConfig{});

  void reset();

  // One scan at t_s (after the previous one): predicts every track to t_s,
  // associates, updates, starts and drops tracks, and writes each cluster's
  // track id and velocity into it (clusters[i].track, .velocity_W_mps).
  void update(double t_s, std::vector<PerceivedObstacle>* clusters);

  // Live tracks, in id order; those updated by this scan have misses == 0.
  const std::vector<Track>& tracks() const { return tracks_; }

 private:
  void predict(Track* t, double t_s) const;
  void correct(Track* t, const Vec3& z_W_m) const;

  TrackerConfig config_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
};

}  // namespace apfsim::perception
