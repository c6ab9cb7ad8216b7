// Scenario files: the YAML schema, its validation (once, at load) and the
// resolved write-back. Every number has its unit in the name; every default
// is written here and in README.md.
#pragma once

#include "core/geometry.hpp"
#include "control/mpc/mpc_tracker.hpp"
#include "core/types.hpp"
#include "perception/clustering.hpp"
#include "perception/tracking.hpp"
#include "planning/apf/apf_forces.hpp"
#include "planning/apf/supervisor.hpp"
#include "sim/lidar/scan_pattern.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace apfsim::scenario {

// The choice keys as the program sees them: enums, parsed once at load from
// the names in scenario/schema.cpp (the only place they are spelled).
enum class YawMode { kFixed, kFollow };                 // uav.yaw
enum class ForcePoint { kSensor, kCentreOfMass };       // apf.evaluate_at
enum class RayCasterKind { kEmbree, kBullet };          // sim.raycaster
using ObstaclePoint = planning::ApfParams::ObstaclePoint;  // apf.obstacle_point
using ClusteringBackend = perception::ClusteringBackend;   // perception.backend

struct UavSpec {
  std::string urdf;          // resolved absolute path; default: built-in Kopterworx
  std::string urdf_as_written;  // "" when defaulted
  RotorConstants rotors;     // rotors.yaml beside the URDF, as loaded (scenario/rotors.hpp)
  Vec3 start_W_m = Vec3(0, 0, 2);
  double start_yaw_rad = 0.0;
  AxisLimits limits;         // v_max, a_max per axis
  // Heading (the paper's state is [q, psi] with psi_dot_max, psi_ddot_max):
  // `follow` turns the vehicle toward its commanded horizontal velocity
  // through the MPC's yaw axis, within the two limits below; `fixed` keeps
  // start_yaw (the first wave's behaviour).
  YawMode yaw_mode = YawMode::kFollow;
  double yaw_rate_max_radps = 1.0;   // psi_dot_max (not given by the paper)
  double yaw_acc_max_radps2 = 1.0;   // psi_ddot_max (not given by the paper)
};

struct MissionSpec {
  std::vector<Vec3> waypoints_W_m;  // flown in order from start; last is the goal
  double goal_tolerance_m = 0.5;
  // Re-planning after a long avoidance (an extension; planning/replan/replanner.hpp).
  planning::ReplanPolicy replan = planning::ReplanPolicy::kNever;
  double replan_distance_m = 1.0;
};

struct ObstacleSpec {
  Shape shape;               // pose and size; meshes loaded, scaled
  std::string file_as_written;  // mesh only
  double scale = 1.0;        // mesh only
  Vec3 rpy_rad = Vec3::Zero();
};

// The sensor section: the LiDAR's own config (sim::LidarConfig: range, FOV,
// channels, azimuth step, rate and noise, with their defaults, the VLP-16's)
// and the scenario's switch.
struct SensorSpec : sim::LidarConfig {
  bool enabled = true;       // sensor.enabled: false flies blind (no scans)
};

struct ApfSpec {
  // The force laws' own parameters (planning/apf/apf_forces.hpp holds their
  // defaults, Table I's scenario 1): k_rt, k_rr, d0, f_threshold, d_min and
  // obstacle_point.
  planning::ApfParams forces;
  // Hysteresis (an extension): the APF switches off below this; unset, it is
  // f_threshold, the paper's single threshold.
  std::optional<double> f_threshold_off;
  double f_threshold_off_value() const { return f_threshold_off ? *f_threshold_off : forces.f_threshold; }
  // The supervisor's own config (planning/apf/supervisor.hpp, with its
  // defaults): its keys are apf.command, velocity_gain, velocity_saturation,
  // min_altitude, k_att and att_max. Its other members come from the other
  // sections and are set by the run: v_max (uav.v_max), the thresholds
  // (f_threshold, f_threshold_off), ground (world.ground) and attraction
  // (the khatib method).
  planning::SupervisorConfig supervisor;
  // Where Eqs. 3 and 6 are evaluated: at the LiDAR origin the cloud was seen
  // from (q_o is the cluster point nearest that same origin), or at the
  // centre of mass (the first wave's choice: biased downward, README).
  ForcePoint evaluate_at = ForcePoint::kSensor;
  // An extension (issue #13), not the paper: each tracked cluster's points
  // are moved along its estimated velocity by this look-ahead before Eqs. 3
  // and 6 are evaluated (0: the paper's static method).
  double lookahead_s = 0.0;
};

// The perception section: the clustering's own config
// (perception::ClusteringConfig: ground height, voxel, tolerance, point
// bounds, with their defaults) and the back end. Its tolerance_m is the key
// apf.cluster_tolerance (Table I lists it with the APF gains); ground_removal
// is not a key: the flight sets it from world.ground.
struct PerceptionSpec : perception::ClusteringConfig {
  ClusteringBackend backend = ClusteringBackend::kFast;
  perception::TrackerConfig tracking;  // the cluster tracker's own config (perception/tracking.hpp)
};

struct SimSpec {
  double physics_rate_hz = 1000.0;
  double control_rate_hz = 100.0;
  RayCasterKind raycaster = RayCasterKind::kEmbree;
};


struct Scenario {
  std::string path;          // the file as given
  std::string dir;           // its directory (relative paths resolve here)
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  std::optional<double> time_limit_s;  // default 3 x planned duration + 30
  UavSpec uav;
  MissionSpec mission;
  bool ground = true;
  std::vector<ObstacleSpec> obstacles;
  SensorSpec sensor;
  ApfSpec apf;
  PerceptionSpec perception;
  SimSpec sim;
  // The MPC tracker's own config (control/mpc/mpc_tracker.hpp, its defaults);
  // v_max_mps and a_max_mps2 are not keys: the flight sets them from
  // uav.limits (MpcConfig::set_limits).
  control::MpcConfig mpc;

  WorldGeometry world() const;
  const Vec3& goal_W_m() const { return mission.waypoints_W_m.back(); }
  // The points the trajectory is planned through: the start, then the waypoints.
  std::vector<Vec3> route_W_m() const {
    std::vector<Vec3> r{uav.start_W_m};
    r.insert(r.end(), mission.waypoints_W_m.begin(), mission.waypoints_W_m.end());
    return r;
  }
};

// An override "a.b.c=value" (value parsed as YAML) applied before validation.
struct Override {
  std::string key;
  std::string value;
};

// Parses "key=value"; false with a message if malformed.
bool parse_override(const std::string& text, Override* out, std::string* error);

// Loads and validates. On failure the Status message is one line:
// "<file>: <key.path>: <problem>" (file-level problems use "(file)" as the
// key path). Never throws.
//
// Input limits, checked before any value is read (see limits below):
//  - the file must be a regular file of at most kMaxFileBytes, UTF-8 text
//    (a UTF-8 byte order mark is fine; UTF-16/32, NUL bytes and control
//    characters other than tab/CR/LF are rejected);
//  - exactly one YAML document;
//  - collections nested at most kMaxDepth deep;
//  - no duplicate keys in a mapping (yaml-cpp would silently keep the first);
//  - anchors and aliases are allowed (e.g. `a_max: *limits`), but an alias
//    may not point into the node that contains it (a cycle), and the
//    document with every alias expanded may not exceed kMaxNodes nodes
//    (this stops "billion laughs" alias bombs in microseconds);
//  - start and waypoint clearance checks are capped at kMaxClearanceTests
//    point-primitive tests (mesh triangles count one each), and the meshes
//    of the world at kMaxWorldTriangles triangles.
Status load_scenario(const std::string& path, const std::vector<Override>& overrides, Scenario* out);

// The same for text already in memory (tests, fuzzing, stdin). `virtual_path`
// stands for the file: messages start with it and relative mesh and URDF
// paths resolve against its directory; it is never opened.
Status load_scenario_from_string(const std::string& text, const std::string& virtual_path,
                                 const std::vector<Override>& overrides, Scenario* out);

namespace limits {
constexpr std::size_t kMaxFileBytes = 2u << 20;     // 2 MiB
constexpr int kMaxDepth = 64;                       // nested lists / mappings
constexpr std::size_t kMaxNodes = 250000;           // after alias expansion
constexpr double kMaxClearanceTests = 5e6;
constexpr std::size_t kMaxWorldTriangles = 5000000;
constexpr std::size_t kMaxNameBytes = 128;          // scenario name (a run directory name)
constexpr double kMaxCoordinate_m = 1e5;            // 100 km: beyond this float physics breaks down
}  // namespace limits

// The scenario with every default filled in, as YAML that load_scenario
// accepts and that reproduces the run exactly.
std::string to_resolved_yaml(const Scenario& s, std::optional<double> resolved_time_limit_s);

}  // namespace apfsim::scenario
