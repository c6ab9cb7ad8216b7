#include "scenario/random_world.hpp"
#include "scenario/yaml_section.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfsim::scenario {

namespace {

using limits::kMaxCoordinate_m;
constexpr int kMaxCount = 10000;
constexpr double kMaxGridCells = 16e6;
constexpr int kDrawsPerObstacle = 200;
constexpr double kMaxMazeEdges = 1e6;
// Elementary tests (an obstacle draw against one protected point, a grid
// cell visited) over all attempts: bounds the time a hostile file can take.
constexpr double kMaxWork = 3e8;

using detail::fmt;
// world.random is read with the loader's checks (yaml_section.hpp).
using Reader = detail::Section;
using RandomWorldError = detail::ReadError;


ObstacleSpec make_box(const Vec3& size, const Vec3& xyz, double yaw) {
  ObstacleSpec o;
  o.shape.kind = Shape::Kind::kBox;
  o.shape.box_size_m = Vec3(q6(size.x()), q6(size.y()), q6(size.z()));
  o.rpy_rad = Vec3(0, 0, q6(yaw));
  o.shape.X_WS = pose_from_xyz_rpy(Vec3(q6(xyz.x()), q6(xyz.y()), q6(xyz.z())), o.rpy_rad);
  return o;
}

ObstacleSpec make_cylinder(double r, double h, const Vec3& xyz) {
  ObstacleSpec o;
  o.shape.kind = Shape::Kind::kCylinder;
  o.shape.radius_m = q6(r);
  o.shape.height_m = q6(h);
  o.shape.X_WS = pose_from_xyz_rpy(Vec3(q6(xyz.x()), q6(xyz.y()), q6(xyz.z())), o.rpy_rad);
  return o;
}

ObstacleSpec make_sphere(double r, const Vec3& xyz) {
  ObstacleSpec o;
  o.shape.kind = Shape::Kind::kSphere;
  o.shape.radius_m = q6(r);
  o.shape.X_WS = pose_from_xyz_rpy(Vec3(q6(xyz.x()), q6(xyz.y()), q6(xyz.z())), o.rpy_rad);
  return o;
}

// One obstacle of a kind, drawn in a fixed order of draws.
ObstacleSpec draw_obstacle(const RandomWorldSpec& s, const std::string& kind, std::mt19937_64& rng) {
  const double x = uniform(rng, s.x_min_m, s.x_max_m);
  const double y = uniform(rng, s.y_min_m, s.y_max_m);
  if (kind == "forest" || kind == "cylinder") {
    const double r = uniform(rng, s.radius_min_m, s.radius_max_m);
    const double h = uniform(rng, s.height_min_m, s.height_max_m);
    return make_cylinder(r, h, Vec3(x, y, 0.5 * q6(h)));
  }
  if (kind == "walls" || kind == "wall") {
    const double yaw = uniform(rng, 0.0, kPi);
    const double len = uniform(rng, s.length_min_m, s.length_max_m);
    const double h = uniform(rng, s.height_min_m, s.height_max_m);
    return make_box(Vec3(len, s.thickness_m, h), Vec3(x, y, 0.5 * q6(h)), yaw);
  }
  if (kind == "box") {
    const double yaw = uniform(rng, 0.0, kPi);
    const double sx = uniform(rng, s.box_min_m, s.box_max_m);
    const double sy = uniform(rng, s.box_min_m, s.box_max_m);
    const double h = uniform(rng, s.height_min_m, s.height_max_m);
    return make_box(Vec3(sx, sy, h), Vec3(x, y, 0.5 * q6(h)), yaw);
  }
  // sphere
  const double r = uniform(rng, s.sphere_radius_min_m, s.sphere_radius_max_m);
  const double z = uniform(rng, s.sphere_z_min_m, s.sphere_z_max_m);
  return make_sphere(r, Vec3(x, y, z));
}

// The edges of the maze grid laid from (x_min, y_min) at the cell pitch.
struct MazeEdge {
  Vec2 a, b;  // end points
  bool along_x = true;
};

std::vector<MazeEdge> maze_edges(const RandomWorldSpec& s) {
  const int nx = static_cast<int>(std::floor((s.x_max_m - s.x_min_m) / s.cell_m + 1e-9));
  const int ny = static_cast<int>(std::floor((s.y_max_m - s.y_min_m) / s.cell_m + 1e-9));
  std::vector<MazeEdge> e;
  for (int j = 0; j <= ny; ++j) {  // lines y = const, segments along x
    for (int i = 0; i < nx; ++i) {
      e.push_back({Vec2(s.x_min_m + i * s.cell_m, s.y_min_m + j * s.cell_m),
                   Vec2(s.x_min_m + (i + 1) * s.cell_m, s.y_min_m + j * s.cell_m), true});
    }
  }
  for (int i = 0; i <= nx; ++i) {  // lines x = const, segments along y
    for (int j = 0; j < ny; ++j) {
      e.push_back({Vec2(s.x_min_m + i * s.cell_m, s.y_min_m + j * s.cell_m),
                   Vec2(s.x_min_m + i * s.cell_m, s.y_min_m + (j + 1) * s.cell_m), false});
    }
  }
  return e;
}

ObstacleSpec maze_wall(const RandomWorldSpec& s, const MazeEdge& e, double h) {
  const Vec2 mid = 0.5 * (e.a + e.b);
  // Each segment overlaps its neighbours by half a thickness, closing corners.
  const Vec3 size = e.along_x ? Vec3(s.cell_m + s.thickness_m, s.thickness_m, h)
                              : Vec3(s.thickness_m, s.cell_m + s.thickness_m, h);
  return make_box(size, Vec3(mid.x(), mid.y(), 0.5 * q6(h)), 0.0);
}

bool clear_of(const Footprint& f, const std::vector<Vec2>& points, double clear_radius_m) {
  for (const auto& p : points) {
    if (footprint_distance(f, p) < clear_radius_m) return false;
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------- draws

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = uniform01(rng);
  const double v = lo + (hi - lo) * u;
  return v < hi ? v : lo;  // rounding can reach hi; keep [lo, hi) (lo when lo == hi)
}

std::size_t uniform_index(std::mt19937_64& rng, std::size_t n) {
  const std::size_t i = static_cast<std::size_t>(uniform01(rng) * static_cast<double>(n));
  return std::min(i, n - 1);
}

std::mt19937_64 attempt_rng(std::uint64_t seed, int attempt) {
  // splitmix64 of the seed stepped by the golden ratio per attempt.
  std::uint64_t z = seed + static_cast<std::uint64_t>(attempt + 1) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z = z ^ (z >> 31);
  return std::mt19937_64(z);
}

// ---------------------------------------------------------------- parse

Status parse_random_world(const YAML::Node& node, const std::string& file, const std::string& key,
                          RandomWorldSpec* out) {
  try {
    *out = RandomWorldSpec{};
    Reader r(file, key, node, "a mapping (kind, count, area, ...)");
    RandomWorldSpec& s = *out;
    s.kind = r.choice("kind", {"forest", "walls", "maze", "mixed"});
    s.count = static_cast<int>(r.integer("count", 0, 1, kMaxCount, true));
    if (!r.has("area")) r.fail(r.key("area"), "required key missing");
    const auto a = r.list("area", 4, "[xmin, ymin, xmax, ymax]", -kMaxCoordinate_m, kMaxCoordinate_m, false);
    if (!(a[2] > a[0])) r.fail(r.key("area"), "xmax " + fmt(a[2]) + " must be > xmin " + fmt(a[0]));
    if (!(a[3] > a[1])) r.fail(r.key("area"), "ymax " + fmt(a[3]) + " must be > ymin " + fmt(a[1]));
    s.x_min_m = a[0];
    s.y_min_m = a[1];
    s.x_max_m = a[2];
    s.y_max_m = a[3];
    if (r.has("seed")) s.seed = static_cast<std::uint64_t>(r.integer("seed", 0, 0, std::int64_t{1} << 53, false));
    s.clear_radius_m = r.number("clear_radius", s.clear_radius_m, 0.0, 1e4, false);
    s.margin_m = r.number("margin", s.margin_m, 0.0, 100.0, false);
    s.resolution_m = r.number("resolution", s.resolution_m, 0.01, 10.0, false);
    s.search_margin_m = r.number("search_margin", s.search_margin_m, 0.0, 1e4, false);
    s.max_attempts = static_cast<int>(r.integer("max_attempts", s.max_attempts, 1, 10000, false));
    r.range("radius", &s.radius_min_m, &s.radius_max_m, 0.0, 1e3);
    r.range("height", &s.height_min_m, &s.height_max_m, 0.0, 1e3);
    r.range("length", &s.length_min_m, &s.length_max_m, 0.0, 1e4);
    s.thickness_m = r.number("thickness", s.thickness_m, 0.0, 1e3, true);
    s.cell_m = r.number("cell", s.cell_m, 0.0, 1e4, true);
    r.range("box_size", &s.box_min_m, &s.box_max_m, 0.0, 1e3);
    r.range("sphere_radius", &s.sphere_radius_min_m, &s.sphere_radius_max_m, 0.0, 1e3);
    if (r.has("sphere_z")) {
      const auto z = r.list("sphere_z", 2, "[min, max]", -kMaxCoordinate_m, kMaxCoordinate_m, false);
      if (z[1] < z[0]) r.fail(r.key("sphere_z"), "max " + fmt(z[1]) + " is below min " + fmt(z[0]));
      s.sphere_z_min_m = z[0];
      s.sphere_z_max_m = z[1];
    }
    if (r.has("moving")) {
      Reader m = r.section("moving");
      s.moving_count = static_cast<int>(m.integer("count", 0, 0, kMaxCount, true));
      m.range("speed", &s.moving_speed_min_mps, &s.moving_speed_max_mps, 0.0, 100.0);
      m.finish();
      if (s.kind == "maze") m.fail(m.path(), "maze walls do not move; use forest, walls or mixed");
      if (s.moving_count > s.count) {
        m.fail(m.key("count"), "must be <= " + key + ".count (" + std::to_string(s.count) + "), got " +
                                   std::to_string(s.moving_count));
      }
    }
    r.finish();
  } catch (const RandomWorldError& e) {
    return Status::Error(Status::Code::kInvalidInput, e.what());
  } catch (const YAML::Exception& e) {
    return Status::Error(Status::Code::kInvalidInput, file + ": " + key + ": " + e.msg);
  }
  return Status::Ok();
}

// ---------------------------------------------------------------- generate

namespace {

// The maze's wall positions clear of the start and waypoints (their count
// bounded first); the work of testing them is added to *work.
Status maze_candidates(const RandomWorldSpec& spec, const std::vector<Vec2>& points, const std::string& where,
                       std::vector<MazeEdge>* edges, double* work) {
  const double nx = std::floor((spec.x_max_m - spec.x_min_m) / spec.cell_m + 1e-9);
  const double ny = std::floor((spec.y_max_m - spec.y_min_m) / spec.cell_m + 1e-9);
  if (nx * (ny + 1) + ny * (nx + 1) > kMaxMazeEdges) {
    return Status::Error(Status::Code::kInvalidInput, where + ".cell: the maze grid would have more than " +
                                                          fmt(kMaxMazeEdges) + " edges; use a larger cell or a smaller area");
  }
  *work += (nx * (ny + 1) + ny * (nx + 1)) * static_cast<double>(points.size());
  for (const auto& e : maze_edges(spec)) {
    if (clear_of(footprint_of(maze_wall(spec, e, 1.0).shape), points, spec.clear_radius_m)) edges->push_back(e);
  }
  if (edges->size() < static_cast<size_t>(spec.count)) {
    return Status::Error(Status::Code::kInvalidInput,
                         where + ".count: the maze grid (cell " + fmt(spec.cell_m) + " m over the area) has " +
                             std::to_string(edges->size()) +
                             " wall positions clear of the start and waypoints, fewer than " +
                             std::to_string(spec.count));
  }
  return Status::Ok();
}

enum class Draw { kPlaced, kNotPlaced, kTooMuchWork };

// One attempt's obstacles: count distinct maze walls (partial Fisher-Yates),
// or count obstacles each drawn until clear of the start and waypoints.
Draw draw_attempt(const RandomWorldSpec& spec, const std::vector<MazeEdge>& edges, const std::vector<Vec2>& points,
                  std::mt19937_64& rng, std::vector<ObstacleSpec>* obs, std::vector<Footprint>* fps, double* work) {
  static const char* kMixed[] = {"cylinder", "box", "sphere", "wall"};
  if (spec.kind == "maze") {
    std::vector<MazeEdge> e = edges;
    for (int k = 0; k < spec.count; ++k) {
      const size_t pick = static_cast<size_t>(k) + uniform_index(rng, e.size() - static_cast<size_t>(k));
      std::swap(e[static_cast<size_t>(k)], e[pick]);
      const double h = uniform(rng, spec.height_min_m, spec.height_max_m);
      obs->push_back(maze_wall(spec, e[static_cast<size_t>(k)], h));
      fps->push_back(footprint_of(obs->back().shape));
    }
    return Draw::kPlaced;
  }
  for (int k = 0; k < spec.count; ++k) {
    bool placed = false;
    for (int d = 0; d < kDrawsPerObstacle && !placed; ++d) {
      *work += static_cast<double>(points.size());
      if (*work > kMaxWork) return Draw::kTooMuchWork;
      const std::string kind = spec.kind == "mixed" ? kMixed[uniform_index(rng, 4)] : spec.kind;
      ObstacleSpec o = draw_obstacle(spec, kind, rng);
      const Footprint f = footprint_of(o.shape);
      if (!clear_of(f, points, spec.clear_radius_m)) continue;
      obs->push_back(std::move(o));
      fps->push_back(f);
      placed = true;
    }
    if (!placed) return Draw::kNotPlaced;
  }
  return Draw::kPlaced;
}

// Adds the elementary tests of one path check to *work: the grid, the flood,
// and each footprint's inflated cells.
void add_path_check_work(const std::vector<Footprint>& fps, const PathCheck& check, double cells, double resolution_m,
                         double* work) {
  *work += 2.0 * cells;
  for (const auto& f : fps) {
    const double reach = (f.kind == Footprint::Kind::kCircle ? f.radius_m : f.half_m.norm()) + check.inflation_m;
    *work += std::min(cells, std::pow(2.0 * reach / resolution_m + 1.0, 2));
  }
}

}  // namespace

Status generate_random_world(const RandomWorldSpec& spec, const RandomWorldContext& ctx, const std::string& file,
                             const std::string& key, RandomWorldResult* out) {
  *out = RandomWorldResult{};
  auto error = [&](const std::string& k, const std::string& what) {
    return Status::Error(Status::Code::kInvalidInput, file + ": " + k + ": " + what);
  };
  const std::uint64_t seed = spec.seed.value_or(ctx.scenario_seed);
  out->seed = seed;
  const PathCheck check = path_check_for(spec, ctx);
  const double need = check.inflation_m + spec.resolution_m;
  if (spec.clear_radius_m < need) {
    return error(key + ".clear_radius", "must be >= the vehicle radius + margin + resolution (" + fmt(need) +
                                            " m) so that the start and waypoints stay free, got " +
                                            fmt(spec.clear_radius_m));
  }
  const double cells = std::ceil((check.hi.x() - check.lo.x()) / spec.resolution_m) *
                       std::ceil((check.hi.y() - check.lo.y()) / spec.resolution_m);
  if (cells > kMaxGridCells) {
    return error(key + ".resolution", "the path-check grid would have " + fmt(cells) + " cells (more than " +
                                          fmt(kMaxGridCells) + "); use a coarser resolution or a smaller area");
  }
  std::vector<Vec2> points{ctx.start_W_m.head<2>()};
  for (const auto& w : ctx.waypoints_W_m) points.push_back(w.head<2>());
  std::vector<Footprint> fixed;
  for (const auto& o : ctx.fixed_obstacles) fixed.push_back(footprint_of(o));

  double work = 0.0;
  const std::string too_much = "generating and checking this world needs more than " + fmt(kMaxWork) +
                               " elementary tests (obstacle draws x start and waypoints, plus path-check cells, over "
                               "all attempts); use fewer obstacles, waypoints or attempts, or a coarser resolution";
  std::vector<MazeEdge> edges;
  if (spec.kind == "maze") {
    if (Status st = maze_candidates(spec, points, file + ": " + key, &edges, &work); !st.ok()) return st;
  }
  int placement_failures = 0;
  std::string last_why;
  for (int attempt = 0; attempt < spec.max_attempts; ++attempt) {
    std::mt19937_64 rng = attempt_rng(seed, attempt);
    std::vector<ObstacleSpec> obs;
    std::vector<Footprint> fps = fixed;
    const Draw drawn = draw_attempt(spec, edges, points, rng, &obs, &fps, &work);
    if (drawn == Draw::kTooMuchWork) return error(key, too_much);
    if (drawn == Draw::kNotPlaced) {
      ++placement_failures;
      continue;
    }
    add_path_check_work(fps, check, cells, spec.resolution_m, &work);
    if (work > kMaxWork) return error(key, too_much);
    if (path_exists(fps, check, points, &last_why)) {
      assign_random_motion(spec, rng, &obs);  // after the check: it is of the world at t = 0
      out->obstacles = std::move(obs);
      out->attempts = attempt + 1;
      return Status::Ok();
    }
  }
  if (placement_failures == spec.max_attempts) {
    return error(key + ".count", "could not place " + std::to_string(spec.count) +
                                     " obstacles in the area outside the clear radius (" + fmt(spec.clear_radius_m) +
                                     " m around the start and waypoints); use a larger area or a smaller clear_radius");
  }
  return error(key, "no world with a free path from the start through the waypoints to the goal (clearance " +
                        fmt(check.inflation_m) + " m = vehicle radius + margin) in " +
                        std::to_string(spec.max_attempts) + " attempts from seed " + std::to_string(seed) + " (" +
                        last_why + "); use fewer obstacles, a larger area or a smaller margin");
}

Status generate_random_obstacles(const YAML::Node& node, const std::string& file, const std::string& key,
                                 const Scenario& partial, double vehicle_radius_m, std::vector<ObstacleSpec>* out) {
  RandomWorldSpec spec;
  if (Status st = parse_random_world(node, file, key, &spec); !st.ok()) return st;
  RandomWorldContext ctx;
  ctx.start_W_m = partial.uav.start_W_m;
  ctx.waypoints_W_m = partial.mission.waypoints_W_m;
  for (const auto& o : partial.obstacles) ctx.fixed_obstacles.push_back(o.shape);
  ctx.vehicle_radius_m = vehicle_radius_m;
  ctx.scenario_seed = partial.seed;
  RandomWorldResult result;
  if (Status st = generate_random_world(spec, ctx, file, key, &result); !st.ok()) return st;
  *out = std::move(result.obstacles);
  return Status::Ok();
}

}  // namespace apfsim::scenario
