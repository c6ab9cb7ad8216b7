// Randomized worlds: `world.random` in a scenario asks for generated
// obstacles (forest, walls, maze or mixed) that the loader appends to the
// scenario's obstacles as ordinary Shapes. Generation is deterministic for a
// seed (std::mt19937_64 with our own uniform draws, never the
// implementation-defined std::uniform_*_distribution), keeps a clear radius
// around the start and every waypoint, and only returns worlds in which a 2D
// grid search finds a path with the vehicle's clearance from the start
// through every waypoint to the goal. See README.md, "Randomized worlds".
// Eigen and yaml-cpp only.
#pragma once

#include "core/geometry.hpp"
#include "core/types.hpp"
#include "scenario/scenario.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace apfsim::scenario {

// The parsed `world.random` mapping; every default is here and in README.md.
struct RandomWorldSpec {
  std::string kind;                       // forest | walls | maze | mixed (required)
  int count = 0;                          // obstacles (maze: wall segments) (required)
  double x_min_m = 0, y_min_m = 0, x_max_m = 0, y_max_m = 0;  // area (required)
  std::optional<std::uint64_t> seed;      // default: the scenario's top-level seed
  double clear_radius_m = 3.0;            // horizontal, around start and every waypoint
  double margin_m = 0.5;                  // path check: footprints inflated by vehicle radius + margin
  double resolution_m = 0.25;             // path check grid cell
  double search_margin_m = 1.0;           // path check domain: area + start + waypoints, expanded by this
  int max_attempts = 50;                  // worlds drawn (sub-seeds) before giving up
  double radius_min_m = 0.3, radius_max_m = 0.8;       // cylinders (forest, mixed)
  double height_min_m = 4.0, height_max_m = 10.0;      // cylinders, walls, boxes, maze walls
  double length_min_m = 3.0, length_max_m = 8.0;       // walls (walls, mixed)
  double thickness_m = 0.3;                            // walls and maze walls
  double cell_m = 5.0;                                 // maze grid pitch
  double box_min_m = 1.0, box_max_m = 3.0;             // mixed boxes: footprint side lengths
  double sphere_radius_min_m = 0.5, sphere_radius_max_m = 1.5;  // mixed spheres
  double sphere_z_min_m = 1.0, sphere_z_max_m = 4.0;            // mixed spheres: centre height
  // moving: {count, speed}: that many of the generated obstacles (not maze
  // walls) move at a constant speed in a random horizontal direction,
  // ping-ponging between their start and where their footprint meets the
  // area's edge (random_motion.cpp).
  int moving_count = 0;
  double moving_speed_min_mps = 0.5, moving_speed_max_mps = 1.5;
};

// Parses `node` (the value of world.random). `file` and `key` ("world.random")
// prefix messages, which are one line: "<file>: world.random.count: must be ...".
Status parse_random_world(const YAML::Node& node, const std::string& file, const std::string& key,
                          RandomWorldSpec* out);

// What the generator needs from the rest of the scenario.
struct RandomWorldContext {
  Vec3 start_W_m = Vec3::Zero();
  std::vector<Vec3> waypoints_W_m;        // the last is the goal
  std::vector<Shape> fixed_obstacles;     // the scenario's own obstacles (they take part in the path check)
  double vehicle_radius_m = 0.85;         // horizontal body radius (URDF half extents)
  std::uint64_t scenario_seed = 1;
};

struct RandomWorldResult {
  std::vector<ObstacleSpec> obstacles;    // X_WS built from xyz and rpy_rad (z-y-x), values on a 1e-6 grid
  int attempts = 0;                       // worlds drawn, the last accepted
  std::uint64_t seed = 0;                 // the base seed used
};

// Draws the world. `file` and `key` prefix error messages.
Status generate_random_world(const RandomWorldSpec& spec, const RandomWorldContext& ctx, const std::string& file,
                             const std::string& key, RandomWorldResult* out);

// parse_random_world + generate_random_world against a partly loaded
// scenario (start, waypoints, seed and obstacles read): what the loader calls.
Status generate_random_obstacles(const YAML::Node& node, const std::string& file, const std::string& key,
                                 const Scenario& partial, double vehicle_radius_m, std::vector<ObstacleSpec>* out);

// ---------------------------------------------------------------- pieces (tests)

// Values on a 1e-6 grid: printed with 15 significant digits (the resolved
// YAML) they read back as the identical double, so a resolved scenario
// reloads to the identical world. (N / 1e6 is correctly rounded, hence the
// nearest double to the decimal N e-6.)
inline double q6(double v) { return std::round(v * 1e6) / 1e6; }

// Uniform draws from the raw 64-bit output, identical on every platform.
double uniform01(std::mt19937_64& rng);                       // [0, 1), 53 bits
double uniform(std::mt19937_64& rng, double lo, double hi);   // [lo, hi)
std::size_t uniform_index(std::mt19937_64& rng, std::size_t n);  // [0, n), n > 0
// The generator of attempt `attempt` (0-based) for a base seed.
std::mt19937_64 attempt_rng(std::uint64_t seed, int attempt);

// An obstacle's outline on the ground plane: a circle or an oriented
// rectangle (half extents along its yaw). Others (tilted shapes, meshes) use
// their world-aligned bounding rectangle.
struct Footprint {
  enum class Kind { kCircle, kRect } kind = Kind::kCircle;
  Vec2 c = Vec2::Zero();
  double radius_m = 0.0;                  // circle
  Vec2 half_m = Vec2::Zero();             // rectangle
  double yaw_rad = 0.0;                   // rectangle
};
Footprint footprint_of(const Shape& s);
// Signed horizontal distance from p to the outline (negative inside).
double footprint_distance(const Footprint& f, const Vec2& p);

// The path check: an occupancy grid over [lo, hi] at `resolution` whose cell
// is blocked when its centre is closer than `inflation` to a footprint; true
// when the cells of all `points` are free and 4-connected to the first one.
struct PathCheck {
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();
  double resolution_m = 0.25;
  double inflation_m = 1.35;
};
bool path_exists(const std::vector<Footprint>& footprints, const PathCheck& check, const std::vector<Vec2>& points,
                 std::string* why = nullptr);
// The domain the loader uses: the area, start and waypoints, expanded.
PathCheck path_check_for(const RandomWorldSpec& spec, const RandomWorldContext& ctx);

// world.random.moving: picks spec.moving_count distinct obstacles of
// `generated` (partial Fisher-Yates) and gives each, drawn in that order from
// rng, a direction in [0, 2 pi) and a speed in the speed range: a pingpong
// path from its start to where its footprint (circle radius, or rectangle
// half diagonal) meets the area's edge along that direction. Values on the
// 1e-6 grid. An obstacle already at the edge in that direction moves the
// opposite way; one with no room either way (an area no wider than it)
// stays static.
void assign_random_motion(const RandomWorldSpec& spec, std::mt19937_64& rng, std::vector<ObstacleSpec>* generated);

}  // namespace apfsim::scenario
