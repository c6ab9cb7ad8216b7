// world.random: determinism, the clear radius, the path check (and an
// independent finer flood fill over exact distances), and clear errors.
#include "scenario/random_world.hpp"
#include "scenario/scenario.hpp"
#include "sim/clearance.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <string>
#include <vector>

using namespace apfsim;
using scenario::Scenario;

namespace {

const char* kFile = "/virtual/random.yaml";

// Start (0, 0), a waypoint (20, 5) and the goal (40, 0), at 2 m.
std::string scenario_text(const std::string& random, const std::string& top_seed = "1",
                          const std::string& obstacles = "") {
  return "name: rw\nseed: " + top_seed +
         "\nuav:\n  start: [0, 0, 2]\n  v_max: [2, 2, 2]\n  a_max: [1, 1, 1]\n"
         "mission:\n  waypoints: [[20, 5, 2], [40, 0, 2]]\n"
         "world:\n  random: " + random + "\n" + obstacles;
}

Scenario load_ok(const std::string& text) {
  Scenario s;
  const Status st = scenario::load_scenario_from_string(text, kFile, {}, &s);
  EXPECT_TRUE(st.ok()) << st.message;
  return s;
}

std::string load_error(const std::string& text) {
  Scenario s;
  const Status st = scenario::load_scenario_from_string(text, kFile, {}, &s);
  EXPECT_FALSE(st.ok()) << "expected an error for:\n" << text;
  EXPECT_EQ(st.message.find('\n'), std::string::npos) << st.message;
  EXPECT_EQ(st.message.rfind(std::string(kFile) + ": ", 0), 0u) << st.message;
  return st.message;
}

const std::vector<std::string> kKinds = {
    "{kind: forest, count: 25, area: [4, -10, 36, 12]}",
    "{kind: walls, count: 10, area: [4, -10, 36, 12]}",
    "{kind: maze, count: 30, area: [5, -10, 35, 15], cell: 5}",
    "{kind: mixed, count: 20, area: [4, -10, 36, 12]}",
};

std::vector<Vec3> protected_points(const Scenario& s) {
  std::vector<Vec3> p{s.uav.start_W_m};
  p.insert(p.end(), s.mission.waypoints_W_m.begin(), s.mission.waypoints_W_m.end());
  return p;
}

// Independent check: 8-connected flood fill on a 0.1 m grid whose cells are
// free when the exact 3D distance (sim/clearance) from the cell centre at the
// flight altitude to every obstacle is at least `clearance`. The search
// domain is the same rectangle the generator uses.
bool fine_flood_fill(const Scenario& s, const Vec2& lo, const Vec2& hi, double clearance, double z) {
  const double res = 0.1;
  const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / res));
  const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / res));
  const WorldGeometry world = s.world();
  std::vector<std::uint8_t> free(static_cast<size_t>(nx) * ny, 0);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Vec3 p(lo.x() + (i + 0.5) * res, lo.y() + (j + 0.5) * res, z);
      free[static_cast<size_t>(j) * nx + i] = sim::distance_to_obstacles_m(world, p) >= clearance;
    }
  }
  auto cell = [&](const Vec3& p) {
    const int i = static_cast<int>(std::floor((p.x() - lo.x()) / res));
    const int j = static_cast<int>(std::floor((p.y() - lo.y()) / res));
    return static_cast<size_t>(j) * nx + i;
  };
  const auto pts = protected_points(s);
  std::vector<std::uint8_t> seen(free.size(), 0);
  std::deque<size_t> open{cell(pts[0])};
  if (!free[open.front()]) return false;
  seen[open.front()] = 1;
  while (!open.empty()) {
    const size_t c = open.front();
    open.pop_front();
    const int i = static_cast<int>(c % nx), j = static_cast<int>(c / nx);
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
        const size_t n = static_cast<size_t>(b) * nx + a;
        if (free[n] && !seen[n]) {
          seen[n] = 1;
          open.push_back(n);
        }
      }
    }
  }
  for (const auto& p : pts) {
    if (!seen[cell(p)]) return false;
  }
  return true;
}

// Does the straight segment a-b (at altitude) come within `clearance` of an obstacle?
bool segment_blocked(const Scenario& s, const Vec3& a, const Vec3& b, double clearance) {
  const WorldGeometry world = s.world();
  const int n = static_cast<int>(std::ceil((b - a).norm() / 0.05));
  for (int k = 0; k <= n; ++k) {
    if (sim::distance_to_obstacles_m(world, a + (b - a) * (static_cast<double>(k) / n)) < clearance) return true;
  }
  return false;
}

}  // namespace

TEST(RandomWorld, UniformDrawsArePinned) {
  // The raw engine is specified by the standard; the draws are ours, so the
  // worlds are the same with every standard library.
  std::mt19937_64 rng(42);
  const std::uint64_t raw = rng();
  EXPECT_EQ(raw, 13930160852258120406ull);
  std::mt19937_64 a(42);
  EXPECT_EQ(scenario::uniform01(a), static_cast<double>(raw >> 11) * 0x1.0p-53);
  std::mt19937_64 b = scenario::attempt_rng(7, 0), c = scenario::attempt_rng(7, 0), d = scenario::attempt_rng(7, 1);
  const double x = scenario::uniform(b, -3.0, 5.0);
  EXPECT_EQ(x, scenario::uniform(c, -3.0, 5.0));
  EXPECT_GE(x, -3.0);
  EXPECT_LT(x, 5.0);
  EXPECT_NE(x, scenario::uniform(d, -3.0, 5.0));
  for (int i = 0; i < 1000; ++i) EXPECT_LT(scenario::uniform_index(b, 7), 7u);
  EXPECT_EQ(scenario::uniform(b, 2.0, 2.0), 2.0);
}

TEST(RandomWorld, SameSeedSameWorldByteIdentical) {
  for (const auto& k : kKinds) {
    const Scenario a = load_ok(scenario_text(k, "5"));
    const Scenario b = load_ok(scenario_text(k, "5"));
    ASSERT_FALSE(a.obstacles.empty()) << k;
    const std::string ya = scenario::to_resolved_yaml(a, 60.0), yb = scenario::to_resolved_yaml(b, 60.0);
    EXPECT_EQ(ya, yb) << k;
    EXPECT_EQ(ya.find("random"), std::string::npos) << "the resolved file must not generate again";
  }
}

TEST(RandomWorld, ResolvedScenarioReloadsToTheIdenticalWorld) {
  for (const auto& k : kKinds) {
    const Scenario a = load_ok(scenario_text(k, "9", "  obstacles:\n    - sphere: {radius: 1, xyz: [30, -8, 3]}\n"));
    const std::string ya = scenario::to_resolved_yaml(a, std::nullopt);
    const Scenario b = load_ok(ya);
    ASSERT_EQ(a.obstacles.size(), b.obstacles.size()) << k;
    for (size_t i = 0; i < a.obstacles.size(); ++i) {
      const Shape &p = a.obstacles[i].shape, &q = b.obstacles[i].shape;
      EXPECT_EQ(p.kind, q.kind);
      EXPECT_EQ(p.box_size_m, q.box_size_m) << k << " #" << i;
      EXPECT_EQ(p.radius_m, q.radius_m);
      EXPECT_EQ(p.height_m, q.height_m);
      EXPECT_EQ(p.X_WS.matrix(), q.X_WS.matrix()) << k << " #" << i;  // exactly, not approximately
      EXPECT_EQ(a.obstacles[i].rpy_rad, b.obstacles[i].rpy_rad);
    }
    EXPECT_EQ(ya, scenario::to_resolved_yaml(b, std::nullopt)) << k;
  }
}

TEST(RandomWorld, DifferentSeedDifferentWorld) {
  for (const auto& k : kKinds) {
    const Scenario a = load_ok(scenario_text(k, "5"));
    const Scenario b = load_ok(scenario_text(k, "6"));
    EXPECT_NE(scenario::to_resolved_yaml(a, 60.0).substr(30), scenario::to_resolved_yaml(b, 60.0).substr(30)) << k;
    EXPECT_NE(a.obstacles.front().shape.X_WS.translation(), b.obstacles.front().shape.X_WS.translation()) << k;
  }
  // random.seed pins the world whatever the top-level seed (which still drives the noise).
  const Scenario c = load_ok(scenario_text("{kind: forest, count: 10, area: [4, -10, 36, 12], seed: 3}", "1"));
  const Scenario d = load_ok(scenario_text("{kind: forest, count: 10, area: [4, -10, 36, 12], seed: 3}", "2"));
  ASSERT_EQ(c.obstacles.size(), d.obstacles.size());
  for (size_t i = 0; i < c.obstacles.size(); ++i) {
    EXPECT_EQ(c.obstacles[i].shape.X_WS.matrix(), d.obstacles[i].shape.X_WS.matrix());
  }
  EXPECT_NE(c.seed, d.seed);
}

TEST(RandomWorld, StartWaypointsAndGoalKeepTheClearRadius) {
  for (const auto& k : kKinds) {
    for (const double clear : {3.0, 5.0}) {
      const std::string spec = k.substr(0, k.size() - 1) + ", clear_radius: " + std::to_string(clear) + "}";
      for (int seed = 1; seed <= 8; ++seed) {
        const Scenario s = load_ok(scenario_text(spec, std::to_string(seed)));
        for (const auto& p : protected_points(s)) {
          for (const auto& o : s.obstacles) {
            // The exact 3D distance is at least the horizontal one.
            EXPECT_GE(sim::distance_to_shape_m(o.shape, p), clear - 1e-9) << spec << " seed " << seed;
          }
        }
      }
    }
  }
}

TEST(RandomWorld, EveryWorldHasAPathAndTheCheckIsNotTrivial) {
  const double vehicle_radius = Vec2(0.6, 0.6).norm();  // the Kopterworx URDF
  int blocked_straight = 0;
  for (const auto& k : kKinds) {
    for (int seed = 1; seed <= 6; ++seed) {
      const Scenario s = load_ok(scenario_text(k, std::to_string(seed)));
      // Our own grid search on the result.
      scenario::RandomWorldSpec spec;
      scenario::RandomWorldContext ctx;
      ctx.start_W_m = s.uav.start_W_m;
      ctx.waypoints_W_m = s.mission.waypoints_W_m;
      ctx.vehicle_radius_m = vehicle_radius;
      // The area of each kind, as in kKinds.
      const bool maze = k.find("maze") != std::string::npos;
      spec.x_min_m = maze ? 5 : 4;
      spec.y_min_m = -10;
      spec.x_max_m = maze ? 35 : 36;
      spec.y_max_m = maze ? 15 : 12;
      const scenario::PathCheck check = scenario::path_check_for(spec, ctx);
      std::vector<scenario::Footprint> fps;
      for (const auto& o : s.obstacles) fps.push_back(scenario::footprint_of(o.shape));
      std::vector<Vec2> pts;
      for (const auto& p : protected_points(s)) pts.push_back(p.head<2>());
      std::string why;
      EXPECT_TRUE(scenario::path_exists(fps, check, pts, &why)) << k << " seed " << seed << ": " << why;
      // Independent: finer flood fill over exact distances at the flight
      // altitude (0.05 m slack for sampling the coarse path between cells).
      EXPECT_TRUE(fine_flood_fill(s, check.lo, check.hi, check.inflation_m - 0.05, 2.0)) << k << " seed " << seed;
      const auto p = protected_points(s);
      for (size_t i = 0; i + 1 < p.size(); ++i) {
        if (segment_blocked(s, p[i], p[i + 1], check.inflation_m)) {
          ++blocked_straight;
          break;
        }
      }
    }
  }
  // Most of these worlds block the straight line, so the search matters.
  EXPECT_GT(blocked_straight, 12);
}

TEST(RandomWorld, PathCheckFindsABlockedDomain) {
  scenario::PathCheck check;
  check.lo = Vec2(-2, -6);
  check.hi = Vec2(22, 6);
  check.resolution_m = 0.25;
  check.inflation_m = 1.35;
  const std::vector<Vec2> pts{Vec2(0, 0), Vec2(20, 0)};
  scenario::Footprint wall;
  wall.kind = scenario::Footprint::Kind::kRect;
  wall.c = Vec2(10, 0);
  wall.half_m = Vec2(0.15, 4.0);  // ends 2 m from the domain's edges: more than the inflation
  EXPECT_TRUE(scenario::path_exists({wall}, check, pts));
  wall.half_m = Vec2(0.15, 5.0);  // ends 1 m from the edges: less than the inflation
  EXPECT_FALSE(scenario::path_exists({wall}, check, pts));
  wall.half_m = Vec2(0.15, 5.5);
  std::string why;
  EXPECT_FALSE(scenario::path_exists({wall}, check, pts, &why));
  EXPECT_NE(why.find("goal"), std::string::npos) << why;
  // A rotated wall by its yaw: 45 degrees shortens its y reach to 5.5 / sqrt(2).
  wall.yaw_rad = kPi / 4;
  EXPECT_TRUE(scenario::path_exists({wall}, check, pts));
}

TEST(RandomWorld, ImpossibleSettingsGiveAClearError) {
  const auto t0 = std::chrono::steady_clock::now();
  // Thousands of trees in a strip the mission must cross.
  std::string e = load_error(scenario_text("{kind: forest, count: 5000, area: [5, -12, 12, 12]}"));
  EXPECT_NE(e.find(": world.random: no world with a free path from the start through the waypoints to the goal"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("50 attempts"), std::string::npos) << e;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);
  // A fixed wall across the whole domain.
  e = load_error(scenario_text("{kind: forest, count: 2, area: [4, -10, 36, 12], max_attempts: 3}", "1",
                               "  obstacles:\n    - box: {size: [0.5, 60, 5], xyz: [10, 0, 2.5]}\n"));
  EXPECT_NE(e.find("world.random: no world with a free path"), std::string::npos) << e;
  EXPECT_NE(e.find("3 attempts"), std::string::npos) << e;
  // An area that lies entirely inside the clear radius.
  e = load_error(scenario_text("{kind: forest, count: 3, area: [-1, -1, 1, 1]}"));
  EXPECT_NE(e.find("world.random.count: could not place 3 obstacles"), std::string::npos) << e;
  // Work is bounded, whatever the file asks for.
  const auto t1 = std::chrono::steady_clock::now();
  e = load_error(scenario_text("{kind: forest, count: 10000, area: [5, -100, 100, 100], resolution: 0.05}"));
  EXPECT_NE(e.find("world.random: generating and checking this world needs more than"), std::string::npos) << e;
  e = load_error(scenario_text("{kind: maze, count: 5, area: [5, -100, 100, 100], cell: 0.001}"));
  EXPECT_NE(e.find("world.random.cell: the maze grid would have more than"), std::string::npos) << e;
  e = load_error(scenario_text("{kind: forest, count: 5, area: [5, -9000, 9000, 9000], resolution: 0.01}"));
  EXPECT_NE(e.find("world.random.resolution: the path-check grid would have"), std::string::npos) << e;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 20.0);
  // More maze walls than grid edges.
  e = load_error(scenario_text("{kind: maze, count: 500, area: [5, -10, 35, 15]}"));
  EXPECT_NE(e.find("world.random.count: the maze grid"), std::string::npos) << e;
}

TEST(RandomWorld, BadSpecsNameTheKey) {
  auto err = [&](const std::string& spec) { return load_error(scenario_text(spec)); };
  EXPECT_NE(err("{kind: forest, count: 0, area: [0, 0, 1, 1]}").find("world.random.count: must be >= 1, got 0"),
            std::string::npos);
  EXPECT_NE(err("{kind: jungle, count: 3, area: [0, 0, 1, 1]}")
                .find("world.random.kind: expected one of forest | walls | maze | mixed, got 'jungle'"),
            std::string::npos);
  EXPECT_NE(err("{count: 3, area: [0, 0, 1, 1]}").find("world.random.kind: required key missing"), std::string::npos);
  EXPECT_NE(err("{kind: forest, area: [0, 0, 1, 1]}").find("world.random.count: required key missing"),
            std::string::npos);
  EXPECT_NE(err("{kind: forest, count: 2}").find("world.random.area: required key missing"), std::string::npos);
  EXPECT_NE(err("{kind: forest, count: 2, area: [5, 0, 1, 1]}").find("world.random.area: xmax 1 must be > xmin 5"),
            std::string::npos);
  EXPECT_NE(err("{kind: forest, count: 2, area: [0, 0, 1]}").find("world.random.area: expected [xmin, ymin, xmax, ymax]"),
            std::string::npos);
  EXPECT_NE(err("{kind: forest, count: 2.5, area: [0, 0, 9, 9]}").find("world.random.count: expected a whole number"),
            std::string::npos);
  EXPECT_NE(err("{kind: forest, count: 2, area: [0, 0, 9, 9], radius: [2, 1]}")
                .find("world.random.radius: max 1 is below min 2"),
            std::string::npos);
  EXPECT_NE(err("{kind: forest, count: 2, area: [0, 0, 9, 9], cout: 3}")
                .find("world.random.cout: unknown key (did you mean 'count'?)"),
            std::string::npos);
  EXPECT_NE(err("{kind: forest, count: 2, area: [0, 0, 9, 9], clear_radius: 1}")
                .find("world.random.clear_radius: must be >= the vehicle radius + margin + resolution"),
            std::string::npos);
  EXPECT_NE(err("[1, 2]").find("world.random: expected a mapping"), std::string::npos);
  EXPECT_NE(err("{kind: forest, count: 2, area: [0, 0, 9, .nan]}").find("world.random.area[3]: must be a finite number"),
            std::string::npos);
}

TEST(RandomWorld, KindsMakeTheirShapes) {
  const Scenario f = load_ok(scenario_text(kKinds[0]));
  for (const auto& o : f.obstacles) {
    ASSERT_EQ(o.shape.kind, Shape::Kind::kCylinder);
    EXPECT_GE(o.shape.radius_m, 0.3);
    EXPECT_LE(o.shape.radius_m, 0.8);
    EXPECT_NEAR(o.shape.X_WS.translation().z(), 0.5 * o.shape.height_m, 1e-6);  // standing on the ground
  }
  const Scenario w = load_ok(scenario_text(kKinds[1]));
  for (const auto& o : w.obstacles) {
    ASSERT_EQ(o.shape.kind, Shape::Kind::kBox);
    EXPECT_EQ(o.shape.box_size_m.y(), 0.3);
    EXPECT_GE(o.shape.box_size_m.x(), 3.0);
    EXPECT_LE(o.shape.box_size_m.x(), 8.0);
  }
  const Scenario m = load_ok(scenario_text(kKinds[2]));
  EXPECT_EQ(m.obstacles.size(), 30u);
  for (const auto& o : m.obstacles) {
    ASSERT_EQ(o.shape.kind, Shape::Kind::kBox);
    EXPECT_TRUE(o.shape.X_WS.linear().isIdentity(0.0));  // axis-aligned
    const Vec3 c = o.shape.X_WS.translation();
    // Centred on a grid edge: one coordinate on a grid line, the other mid-cell.
    const double gx = std::fmod(c.x() - 5.0, 5.0), gy = std::fmod(c.y() + 10.0, 5.0);
    EXPECT_TRUE((std::abs(gx) < 1e-6 && std::abs(gy - 2.5) < 1e-6) || (std::abs(gy) < 1e-6 && std::abs(gx - 2.5) < 1e-6))
        << c.transpose();
  }
  const Scenario x = load_ok(scenario_text(kKinds[3], "2"));
  int kinds[4] = {0, 0, 0, 0};
  for (const auto& o : x.obstacles) ++kinds[static_cast<int>(o.shape.kind)];
  EXPECT_GT(kinds[static_cast<int>(Shape::Kind::kBox)], 0);
  EXPECT_GT(kinds[static_cast<int>(Shape::Kind::kCylinder)], 0);
  EXPECT_GT(kinds[static_cast<int>(Shape::Kind::kSphere)], 0);
  // Obstacles listed explicitly come first, the generated ones after them.
  const Scenario both = load_ok(scenario_text(kKinds[0], "1", "  obstacles:\n    - sphere: {radius: 1, xyz: [30, -8, 3]}\n"));
  EXPECT_EQ(both.obstacles.front().shape.kind, Shape::Kind::kSphere);
  EXPECT_EQ(both.obstacles.size(), 26u);
}

// world.random.moving (issue #13): N of the generated obstacles ping-pong at
// a speed in the range between their start and the area's edge (their
// footprint inside it); the static world is the one without the key, and
// the resolved file reloads to the identical motion.
TEST(RandomWorld, GivenMovingCountThenThatManyPingPongInsideTheArea) {
  const std::string base = "{kind: forest, count: 12, area: [4, -10, 36, 12], radius: [0.5, 0.5]";
  const Scenario still = load_ok(scenario_text(base + "}", "4"));
  const Scenario moving = load_ok(scenario_text(base + ", moving: {count: 5, speed: [0.4, 0.9]}}", "4"));
  ASSERT_EQ(still.obstacles.size(), moving.obstacles.size());
  int n = 0;
  for (size_t i = 0; i < moving.obstacles.size(); ++i) {
    const Shape& a = still.obstacles[i].shape;
    const Shape& b = moving.obstacles[i].shape;
    EXPECT_EQ(a.X_WS.matrix(), b.X_WS.matrix()) << i;  // the same world at t = 0
    EXPECT_FALSE(a.motion.moving());
    if (!b.motion.moving()) continue;
    ++n;
    EXPECT_EQ(b.motion.mode, ObstacleMotion::Mode::kPingpong);
    EXPECT_GE(b.motion.speed_mps, 0.4);
    EXPECT_LE(b.motion.speed_mps, 0.9);
    ASSERT_EQ(b.motion.path_W_m.size(), 1u);
    const Vec3 end = b.motion.path_W_m[0];
    EXPECT_EQ(end.z(), b.X_WS.translation().z());  // horizontal
    // The far end: the footprint (radius 0.5) touches the area's edge.
    const double to_edge = std::min({end.x() - 4.0, 36.0 - end.x(), end.y() + 10.0, 12.0 - end.y()});
    EXPECT_NEAR(to_edge, 0.5, 1e-5) << i;
  }
  EXPECT_EQ(n, 5);
  const Scenario back = load_ok(scenario::to_resolved_yaml(moving, std::nullopt));
  EXPECT_EQ(scenario::to_resolved_yaml(back, std::nullopt), scenario::to_resolved_yaml(moving, std::nullopt));
  // Same seed, same motion.
  const Scenario again = load_ok(scenario_text(base + ", moving: {count: 5, speed: [0.4, 0.9]}}", "4"));
  EXPECT_EQ(scenario::to_resolved_yaml(again, 60.0), scenario::to_resolved_yaml(moving, 60.0));
}

TEST(RandomWorld, GivenBadMovingSpecThenOneLineNamingTheKey) {
  EXPECT_NE(load_error(scenario_text("{kind: maze, count: 30, area: [5, -10, 35, 15], moving: {count: 2}}"))
                .find("world.random.moving: maze walls do not move"),
            std::string::npos);
  EXPECT_NE(load_error(scenario_text("{kind: forest, count: 3, area: [4, -10, 36, 12], moving: {count: 4}}"))
                .find("world.random.moving.count: must be <= world.random.count (3), got 4"),
            std::string::npos);
  EXPECT_NE(load_error(scenario_text("{kind: forest, count: 3, area: [4, -10, 36, 12], moving: {speed: [1, 2]}}"))
                .find("world.random.moving.count: required key missing"),
            std::string::npos);
}
