// world.random.moving (issue #13): constant-speed, ping-ponging obstacles
// drawn from the world's seeded stream. See random_world.hpp.
#include "scenario/random_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace apfsim::scenario {

namespace {

// Distance from c along the unit direction d to the edge of [lo, hi]
// (c inside); +inf when d is zero.
double distance_to_edge(const Vec2& c, const Vec2& d, const Vec2& lo, const Vec2& hi) {
  double t = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 2; ++i) {
    if (d[i] > 0.0) t = std::min(t, (hi[i] - c[i]) / d[i]);
    if (d[i] < 0.0) t = std::min(t, (lo[i] - c[i]) / d[i]);
  }
  return t;
}

}  // namespace

void assign_random_motion(const RandomWorldSpec& spec, std::mt19937_64& rng, std::vector<ObstacleSpec>* generated) {
  const size_t n = generated->size();
  const size_t count = std::min(static_cast<size_t>(std::max(0, spec.moving_count)), n);
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  for (size_t k = 0; k < count; ++k) {
    std::swap(order[k], order[k + uniform_index(rng, n - k)]);
    ObstacleSpec& o = (*generated)[order[k]];
    const double heading = uniform(rng, 0.0, 2.0 * kPi);
    const double speed = uniform(rng, spec.moving_speed_min_mps, spec.moving_speed_max_mps);
    const Footprint f = footprint_of(o.shape);
    const double reach = f.kind == Footprint::Kind::kCircle ? f.radius_m : f.half_m.norm();
    const Vec2 c = o.shape.X_WS.translation().head<2>();
    // The centre's box: the area shrunk by the reach (or the area itself
    // when the obstacle is wider than that leaves).
    Vec2 lo(spec.x_min_m, spec.y_min_m), hi(spec.x_max_m, spec.y_max_m);
    if (hi.x() - lo.x() > 2.0 * reach && hi.y() - lo.y() > 2.0 * reach) {
      lo += Vec2::Constant(reach);
      hi -= Vec2::Constant(reach);
    }
    lo = lo.cwiseMin(c);  // a centre nearer the edge than its reach: from where it is
    hi = hi.cwiseMax(c);
    Vec2 d(std::cos(heading), std::sin(heading));
    double t = distance_to_edge(c, d, lo, hi);
    if (!(t > 1e-3)) {  // at the edge in that direction: the other way
      d = -d;
      t = distance_to_edge(c, d, lo, hi);
    }
    if (!(t > 1e-3) || !std::isfinite(t)) continue;
    const Vec2 end = c + t * d;
    ObstacleMotion& m = o.shape.motion;
    m.kind = ObstacleMotion::Kind::kPath;
    m.path_W_m = {Vec3(q6(end.x()), q6(end.y()), o.shape.X_WS.translation().z())};
    m.speed_mps = std::max(1e-6, q6(speed));
    m.mode = ObstacleMotion::Mode::kPingpong;
  }
}

}  // namespace apfsim::scenario
