// The footprints of generated obstacles and the path check that accepts a
// random world only when the start, every waypoint and the goal are
// connected with the vehicle's clearance (random_world.hpp, README
// "Randomized worlds").
#include "scenario/random_world.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

namespace apfsim::scenario {

// ---------------------------------------------------------------- footprints

Footprint footprint_of(const Shape& s) {
  Footprint f;
  const Mat3 R = s.X_WS.linear();
  const Vec3 t = s.X_WS.translation();
  f.c = t.head<2>();
  const bool upright = std::abs(R(2, 2)) > 1.0 - 1e-9;
  auto rect_from_box = [&](const Vec3& lo, const Vec3& hi) {  // world bounding rectangle
    f.kind = Footprint::Kind::kRect;
    f.c = 0.5 * (lo + hi).head<2>();
    f.half_m = 0.5 * (hi - lo).head<2>();
    f.yaw_rad = 0.0;
  };
  switch (s.kind) {
    case Shape::Kind::kSphere:
      f.kind = Footprint::Kind::kCircle;
      f.radius_m = s.radius_m;
      return f;
    case Shape::Kind::kCylinder:
      if (upright) {
        f.kind = Footprint::Kind::kCircle;
        f.radius_m = s.radius_m;
        return f;
      } else {
        const Vec3 axis = R.col(2);
        Vec3 h;
        for (int i = 0; i < 3; ++i) {
          h[i] = std::abs(axis[i]) * 0.5 * s.height_m + s.radius_m * std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i]));
        }
        rect_from_box(t - h, t + h);
        return f;
      }
    case Shape::Kind::kBox:
      if (upright) {
        f.kind = Footprint::Kind::kRect;
        f.half_m = 0.5 * s.box_size_m.head<2>();
        f.yaw_rad = std::atan2(R(1, 0), R(0, 0));
        return f;
      } else {
        const Vec3 h = R.cwiseAbs() * (0.5 * s.box_size_m);
        rect_from_box(t - h, t + h);
        return f;
      }
    case Shape::Kind::kMesh: {
      if (s.mesh.vertices_m.empty()) {
        rect_from_box(t, t);
        return f;
      }
      Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (const auto& v : s.mesh.vertices_m) {
        const Vec3 w = s.X_WS * v.cast<double>();
        lo = lo.cwiseMin(w);
        hi = hi.cwiseMax(w);
      }
      rect_from_box(lo, hi);
      return f;
    }
  }
  return f;
}

double footprint_distance(const Footprint& f, const Vec2& p) {
  const Vec2 d = p - f.c;
  if (f.kind == Footprint::Kind::kCircle) return d.norm() - f.radius_m;
  const double c = std::cos(f.yaw_rad), s = std::sin(f.yaw_rad);
  const Vec2 local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  const Vec2 q = local.cwiseAbs() - f.half_m;
  return q.cwiseMax(0.0).norm() + std::min(std::max(q.x(), q.y()), 0.0);
}

// ---------------------------------------------------------------- path check

bool path_exists(const std::vector<Footprint>& footprints, const PathCheck& check, const std::vector<Vec2>& points,
                 std::string* why) {
  auto say = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  const double res = check.resolution_m;
  const int nx = std::max(1, static_cast<int>(std::ceil((check.hi.x() - check.lo.x()) / res)));
  const int ny = std::max(1, static_cast<int>(std::ceil((check.hi.y() - check.lo.y()) / res)));
  std::vector<std::uint8_t> blocked(static_cast<size_t>(nx) * static_cast<size_t>(ny), 0);
  auto center = [&](int i, int j) { return Vec2(check.lo.x() + (i + 0.5) * res, check.lo.y() + (j + 0.5) * res); };
  for (const auto& f : footprints) {
    const double reach = (f.kind == Footprint::Kind::kCircle ? f.radius_m : f.half_m.norm()) + check.inflation_m;
    const int i0 = std::max(0, static_cast<int>(std::floor((f.c.x() - reach - check.lo.x()) / res)));
    const int i1 = std::min(nx - 1, static_cast<int>(std::floor((f.c.x() + reach - check.lo.x()) / res)));
    const int j0 = std::max(0, static_cast<int>(std::floor((f.c.y() - reach - check.lo.y()) / res)));
    const int j1 = std::min(ny - 1, static_cast<int>(std::floor((f.c.y() + reach - check.lo.y()) / res)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        auto& b = blocked[static_cast<size_t>(j) * nx + i];
        if (!b && footprint_distance(f, center(i, j)) < check.inflation_m) b = 1;
      }
    }
  }
  auto cell_of = [&](const Vec2& p, int* i, int* j) {
    *i = static_cast<int>(std::floor((p.x() - check.lo.x()) / res));
    *j = static_cast<int>(std::floor((p.y() - check.lo.y()) / res));
    return *i >= 0 && *j >= 0 && *i < nx && *j < ny;
  };
  if (points.empty()) return true;
  auto name = [&](size_t k) {
    return k == 0 ? std::string("the start") : k + 1 == points.size() ? std::string("the goal")
                                                                      : "waypoint " + std::to_string(k - 1);
  };
  std::vector<size_t> idx;
  for (size_t k = 0; k < points.size(); ++k) {
    int i = 0, j = 0;
    if (!cell_of(points[k], &i, &j)) return say(name(k) + " is outside the path-check domain");
    const size_t c = static_cast<size_t>(j) * nx + i;
    if (blocked[c]) return say(name(k) + " is in a blocked cell");
    idx.push_back(c);
  }
  // Breadth-first flood from the start over 4-connected free cells.
  std::vector<std::uint8_t> seen(blocked.size(), 0);
  std::deque<size_t> open{idx[0]};
  seen[idx[0]] = 1;
  while (!open.empty()) {
    const size_t c = open.front();
    open.pop_front();
    const int i = static_cast<int>(c % nx), j = static_cast<int>(c / nx);
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int a = i + di[k], b = j + dj[k];
      if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
      const size_t n = static_cast<size_t>(b) * nx + a;
      if (blocked[n] || seen[n]) continue;
      seen[n] = 1;
      open.push_back(n);
    }
  }
  for (size_t k = 1; k < idx.size(); ++k) {
    if (!seen[idx[k]]) return say(name(k) + " is not reachable from the start");
  }
  return true;
}

PathCheck path_check_for(const RandomWorldSpec& spec, const RandomWorldContext& ctx) {
  PathCheck c;
  Vec2 lo(spec.x_min_m, spec.y_min_m), hi(spec.x_max_m, spec.y_max_m);
  lo = lo.cwiseMin(ctx.start_W_m.head<2>());
  hi = hi.cwiseMax(ctx.start_W_m.head<2>());
  for (const auto& w : ctx.waypoints_W_m) {
    lo = lo.cwiseMin(w.head<2>());
    hi = hi.cwiseMax(w.head<2>());
  }
  c.lo = lo - Vec2::Constant(spec.search_margin_m);
  c.hi = hi + Vec2::Constant(spec.search_margin_m);
  c.resolution_m = spec.resolution_m;
  c.inflation_m = ctx.vehicle_radius_m + spec.margin_m;
  return c;
}

}  // namespace apfsim::scenario
