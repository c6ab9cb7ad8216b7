#include "scenario/scenario.hpp"

#include "sim/clearance.hpp"
#include "sim/mesh_loader.hpp"
#include "sim/vehicle_model.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace apfsim::scenario {

namespace fs = std::filesystem;

namespace {

// Thrown inside the loader only; load_scenario turns it into a Status.
struct LoadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr double kMaxCoordinate_m = 1e5;  // 100 km: beyond this float physics breaks down

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string fmt(double v) {
  std::ostringstream os;
  os << std::setprecision(12) << v;
  return os.str();
}

// A YAML mapping being read under a key path, with the checks every value
// gets: type, finiteness, range, and no keys beyond those read.
class Section {
 public:
  Section(const std::string& file, const std::string& path, const YAML::Node& node)
      : file_(file), path_(path), node_(node) {
    if (!node_.IsMap()) fail(path_.empty() ? "" : path_, "expected a mapping" + got(node_));
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw LoadError(file_ + ": " + (key.empty() ? std::string("(top level)") : key) + ": " + what);
  }

  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

  bool has(const std::string& k) {
    known_.insert(k);
    return static_cast<bool>(node_[k]) && !node_[k].IsNull();
  }

  YAML::Node raw(const std::string& k) {
    known_.insert(k);
    return node_[k];
  }

  Section section(const std::string& k, bool required = false) {
    if (!has(k)) {
      if (required) fail(key(k), "required section missing");
      return Section(file_, key(k), YAML::Node(YAML::NodeType::Map));
    }
    return Section(file_, key(k), node_[k]);
  }

  std::string str(const std::string& k, const std::string& def, bool required = false) {
    if (!has(k)) {
      if (required) fail(key(k), "required key missing");
      return def;
    }
    const YAML::Node n = node_[k];
    if (!n.IsScalar()) fail(key(k), "expected a string" + got(n));
    return n.Scalar();
  }

  std::string choice(const std::string& k, const std::string& def, const std::vector<std::string>& options) {
    const std::string v = str(k, def);
    if (std::find(options.begin(), options.end(), v) == options.end()) {
      std::string all;
      for (const auto& o : options) all += (all.empty() ? "" : " | ") + o;
      fail(key(k), "expected one of " + all + ", got '" + v + "'");
    }
    return v;
  }

  bool boolean(const std::string& k, bool def) {
    if (!has(k)) return def;
    const YAML::Node n = node_[k];
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(key(k), "expected true or false" + got(n));
    return v;
  }

  double number(const std::string& k, double def, double lo, double hi, bool lo_open = false,
                bool required = false) {
    if (!has(k)) {
      if (required) fail(key(k), "required key missing");
      return def;
    }
    return check_number(key(k), node_[k], lo, hi, lo_open);
  }

  std::int64_t integer(const std::string& k, std::int64_t def, std::int64_t lo, std::int64_t hi) {
    if (!has(k)) return def;
    const YAML::Node n = node_[k];
    const double v = check_number(key(k), n, static_cast<double>(lo), static_cast<double>(hi), false);
    if (std::floor(v) != v) fail(key(k), "expected a whole number, got " + n.Scalar());
    return static_cast<std::int64_t>(v);
  }

  Vec3 vec3(const std::string& k, const Vec3& def, double lo, double hi, bool lo_open = false,
            bool required = false) {
    if (!has(k)) {
      if (required) fail(key(k), "required key missing");
      return def;
    }
    return check_vec3(key(k), node_[k], lo, hi, lo_open);
  }

  double check_number(const std::string& where, const YAML::Node& n, double lo, double hi, bool lo_open) const {
    if (!n.IsScalar()) fail(where, "expected a number" + got(n));
    double v = 0.0;
    const std::string& s = n.Scalar();
    if (!YAML::convert<double>::decode(n, v)) fail(where, "expected a number, got '" + s + "'");
    if (!std::isfinite(v)) fail(where, "must be a finite number, got " + s);
    if (lo_open ? !(v > lo) : !(v >= lo)) {
      fail(where, "must be " + std::string(lo_open ? "> " : ">= ") + fmt(lo) + ", got " + s);
    }
    if (!(v <= hi)) fail(where, "must be <= " + fmt(hi) + ", got " + s);
    return v;
  }

  Vec3 check_vec3(const std::string& where, const YAML::Node& n, double lo, double hi, bool lo_open) const {
    if (!n.IsSequence()) fail(where, "expected a list of 3 numbers" + got(n));
    if (n.size() != 3) fail(where, "expected 3 numbers, got " + std::to_string(n.size()));
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = check_number(where + "[" + std::to_string(i) + "]", n[i], lo, hi, lo_open);
    return v;
  }

  // Every key present must have been read.
  void finish() const {
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) fail(path_, "keys must be plain strings");
      const std::string k = kv.first.Scalar();
      if (known_.count(k)) continue;
      std::string best;
      size_t best_d = 1000;
      for (const auto& cand : known_) {
        const size_t d = edit_distance(k, cand);
        if (d < best_d) {
          best_d = d;
          best = cand;
        }
      }
      std::string msg = "unknown key";
      if (!best.empty() && best_d <= std::max<size_t>(2, k.size() / 3)) msg += " (did you mean '" + best + "'?)";
      fail(key(k), msg);
    }
  }

  static std::string got(const YAML::Node& n) {
    switch (n.Type()) {
      case YAML::NodeType::Sequence: return ", got a list";
      case YAML::NodeType::Map: return ", got a mapping";
      case YAML::NodeType::Null: return ", got nothing";
      case YAML::NodeType::Scalar: return ", got '" + n.Scalar() + "'";
      default: return "";
    }
  }

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  std::string file_;
  std::string path_;
  YAML::Node node_;
  std::set<std::string> known_;
};

Eigen::Isometry3d pose_from(const Vec3& xyz, const Vec3& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

std::string resolve(const std::string& dir, const std::string& p) {
  const fs::path fp(p);
  return (fp.is_absolute() ? fp : fs::path(dir) / fp).lexically_normal().string();
}

ObstacleSpec read_obstacle(Section& item, const std::string& dir) {
  static const std::vector<std::string> kinds = {"box", "cylinder", "sphere", "mesh"};
  std::vector<std::string> present;
  for (const auto& k : kinds) {
    if (item.has(k)) present.push_back(k);
  }
  if (present.empty()) item.fail(item.path(), "expected exactly one of box, cylinder, sphere, mesh");
  if (present.size() > 1) {
    item.fail(item.path(), "has two shape keys (" + present[0] + " and " + present[1] + "); use one per item");
  }
  item.finish();
  const std::string kind = present[0];
  Section s = item.section(kind);
  ObstacleSpec o;
  const Vec3 xyz = s.vec3("xyz", Vec3::Zero(), -kMaxCoordinate_m, kMaxCoordinate_m, false, true);
  o.rpy_rad = s.vec3("rpy", Vec3::Zero(), -4 * kPi, 4 * kPi);
  o.shape.X_WS = pose_from(xyz, o.rpy_rad);
  if (kind == "box") {
    o.shape.kind = Shape::Kind::kBox;
    o.shape.box_size_m = s.vec3("size", Vec3::Ones(), 0.0, 1e4, true, true);
  } else if (kind == "cylinder") {
    o.shape.kind = Shape::Kind::kCylinder;
    o.shape.radius_m = s.number("radius", 0.5, 0.0, 1e4, true, true);
    o.shape.height_m = s.number("height", 1.0, 0.0, 1e4, true, true);
  } else if (kind == "sphere") {
    o.shape.kind = Shape::Kind::kSphere;
    o.shape.radius_m = s.number("radius", 0.5, 0.0, 1e4, true, true);
  } else {
    o.shape.kind = Shape::Kind::kMesh;
    o.file_as_written = s.str("file", "", true);
    o.scale = s.number("scale", 1.0, 0.0, 1e4, true);
    o.shape.source = resolve(dir, o.file_as_written);
    if (Status st = sim::load_mesh(o.shape.source, o.scale, &o.shape.mesh); !st.ok()) {
      s.fail(s.key("file"), st.message);
    }
  }
  s.finish();
  return o;
}

std::string shape_name(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kBox: return "box";
    case Shape::Kind::kCylinder: return "cylinder";
    case Shape::Kind::kSphere: return "sphere";
    case Shape::Kind::kMesh: return "mesh";
  }
  return "?";
}

void apply_override(const std::string& file, YAML::Node root, const Override& ov) {
  std::vector<std::string> parts;
  std::stringstream ss(ov.key);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  if (parts.empty() || std::any_of(parts.begin(), parts.end(), [](const auto& p) { return p.empty(); })) {
    throw LoadError(file + ": --set " + ov.key + ": malformed key path");
  }
  YAML::Node value;
  try {
    value = YAML::Load(ov.value);
  } catch (const YAML::Exception& e) {
    throw LoadError(file + ": --set " + ov.key + ": value is not valid YAML: " + e.msg);
  }
  // Walk with fresh handles (yaml-cpp node assignment rebinds, so a copy per
  // level keeps the tree intact).
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next && !next.IsMap() && !next.IsNull()) {
      throw LoadError(file + ": --set " + ov.key + ": '" + parts[i] + "' is not a section");
    }
    if (!next || next.IsNull()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

void load_impl(const std::string& path, const std::vector<Override>& overrides, Scenario* out) {
  *out = Scenario{};
  out->path = path;
  out->dir = fs::path(path).parent_path().string();
  if (out->dir.empty()) out->dir = ".";

  std::error_code ec;
  if (!fs::exists(path, ec)) throw LoadError(path + ": (file): not found");
  if (fs::is_directory(path, ec)) throw LoadError(path + ": (file): is a directory, expected a YAML file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LoadError(path + ": (file): cannot be read");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  if (text.size() > (8u << 20)) throw LoadError(path + ": (file): larger than 8 MiB, not a scenario");

  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw LoadError(path + ": (file): not valid YAML: " + e.msg + " at line " + std::to_string(e.mark.line + 1));
  }
  if (!root || root.IsNull()) throw LoadError(path + ": (file): empty, expected a scenario mapping");
  if (!root.IsMap()) {
    throw LoadError(path + ": (top level): expected a mapping of scenario sections" + Section::got(root));
  }
  for (const auto& ov : overrides) apply_override(path, root, ov);

  Section top(path, "", root);
  out->name = top.str("name", "", true);
  if (out->name.empty() || out->name.find_first_of("/\\") != std::string::npos || out->name == "." ||
      out->name == "..") {
    top.fail("name", "must be a non-empty name without path separators");
  }
  out->description = top.str("description", "");
  out->seed = static_cast<std::uint64_t>(top.integer("seed", 1, 0, (std::int64_t{1} << 53)));
  if (top.has("time_limit")) out->time_limit_s = top.number("time_limit", 0.0, 0.0, 1e6, true);

  {
    Section u = top.section("uav", true);
    if (u.has("urdf")) {
      out->uav.urdf_as_written = u.str("urdf", "");
      out->uav.urdf = resolve(out->dir, out->uav.urdf_as_written);
    } else {
      out->uav.urdf = sim::default_urdf_path();
    }
    out->uav.start_W_m = u.vec3("start", Vec3::Zero(), -kMaxCoordinate_m, kMaxCoordinate_m, false, true);
    out->uav.start_yaw_rad = u.number("start_yaw", 0.0, -4 * kPi, 4 * kPi);
    out->uav.limits.v_max_mps = u.vec3("v_max", Vec3::Zero(), 0.0, 50.0, true, true);
    out->uav.limits.a_max_mps2 = u.vec3("a_max", Vec3::Zero(), 0.0, 50.0, true, true);
    u.finish();
  }
  {
    Section m = top.section("mission", true);
    const YAML::Node w = m.raw("waypoints");
    const std::string key = m.key("waypoints");
    if (!w) m.fail(key, "required key missing");
    if (!w.IsSequence()) m.fail(key, "expected a list of [x, y, z] points" + Section::got(w));
    if (w.size() == 0) m.fail(key, "needs at least one waypoint (the goal)");
    if (w.size() > 10000) m.fail(key, "more than 10000 waypoints");
    for (size_t i = 0; i < w.size(); ++i) {
      out->mission.waypoints_W_m.push_back(
          m.check_vec3(key + "[" + std::to_string(i) + "]", w[i], -kMaxCoordinate_m, kMaxCoordinate_m, false));
    }
    out->mission.goal_tolerance_m = m.number("goal_tolerance", 0.5, 0.0, 100.0, true);
    m.finish();
  }
  {
    Section w = top.section("world");
    out->ground = w.boolean("ground", true);
    const YAML::Node obs = w.raw("obstacles");
    if (obs && !obs.IsNull()) {
      const std::string key = w.key("obstacles");
      if (!obs.IsSequence()) w.fail(key, "expected a list of obstacles" + Section::got(obs));
      if (obs.size() > 100000) w.fail(key, "more than 100000 obstacles");
      for (size_t i = 0; i < obs.size(); ++i) {
        Section item(path, key + "[" + std::to_string(i) + "]", obs[i]);
        out->obstacles.push_back(read_obstacle(item, out->dir));
      }
    }
    w.finish();
  }
  {
    Section s = top.section("sensor");
    auto& o = out->sensor;
    o.enabled = s.boolean("enabled", true);
    o.range_max_m = s.number("range_max", o.range_max_m, 0.0, 1000.0, true);
    o.fov_h_deg = s.number("fov_h_deg", o.fov_h_deg, 0.0, 360.0, true);
    o.fov_v_deg = s.number("fov_v_deg", o.fov_v_deg, 0.0, 180.0, false);
    o.channels = static_cast<int>(s.integer("channels", o.channels, 1, 1024));
    o.azimuth_step_deg = s.number("azimuth_step_deg", o.azimuth_step_deg, 0.0, 360.0, true);
    o.rate_hz = s.number("rate_hz", o.rate_hz, 0.0, 100.0, true);
    o.noise_std_m = s.number("noise_std", o.noise_std_m, 0.0, 10.0);
    if (o.channels > 1 && o.fov_v_deg <= 0.0) s.fail(s.key("fov_v_deg"), "must be > 0 with more than one channel");
    const double rays = o.channels * std::ceil(o.fov_h_deg / o.azimuth_step_deg);
    if (rays > 4e6) s.fail(s.key("azimuth_step_deg"), "scan would have more than 4 million rays");
    s.finish();
  }
  {
    Section a = top.section("apf");
    auto& o = out->apf;
    o.k_rt = a.number("k_rt", o.k_rt, 0.0, 1e9);
    o.k_rr = a.number("k_rr", o.k_rr, 0.0, 1e9);
    o.d0_m = a.number("d0", o.d0_m, 0.0, 1000.0, true);
    o.cluster_tolerance_m = a.number("cluster_tolerance", o.cluster_tolerance_m, 0.0, 100.0, true);
    o.f_threshold = a.number("f_threshold", o.f_threshold, 0.0, 1e9, true);
    o.obstacle_point = a.choice("obstacle_point", o.obstacle_point, {"nearest", "centroid"});
    o.d_min_m = a.number("d_min", o.d_min_m, 0.0, 10.0, true);
    o.k_att = a.number("k_att", o.k_att, 0.0, 1e6);
    o.att_max_mps = a.number("att_max", o.att_max_mps, 0.0, 100.0, true);
    a.finish();
  }
  {
    Section p = top.section("perception");
    auto& o = out->perception;
    o.backend = p.choice("backend", o.backend, {"fast", "pcl"});
    o.ground_height_m = p.number("ground_height", o.ground_height_m, 0.0, 100.0);
    o.voxel_m = p.number("voxel", o.voxel_m, 0.0, 10.0);
    o.min_points = static_cast<int>(p.integer("min_points", o.min_points, 1, 100000000));
    o.max_points = static_cast<int>(p.integer("max_points", o.max_points, 1, 100000000));
    if (o.max_points < o.min_points) p.fail(p.key("max_points"), "must be >= perception.min_points");
    p.finish();
  }
  {
    Section s = top.section("sim");
    auto& o = out->sim;
    o.physics_rate_hz = s.number("physics_rate_hz", o.physics_rate_hz, 0.0, 100000.0, true);
    o.control_rate_hz = s.number("control_rate_hz", o.control_rate_hz, 0.0, 10000.0, true);
    o.raycaster = s.choice("raycaster", o.raycaster, {"embree", "bullet"});
    const double ratio = o.physics_rate_hz / o.control_rate_hz;
    if (std::abs(ratio - std::round(ratio)) > 1e-9 || std::round(ratio) < 1) {
      s.fail(s.key("physics_rate_hz"), "must be an integer multiple of sim.control_rate_hz (" +
                                           fmt(o.physics_rate_hz) + " / " + fmt(o.control_rate_hz) + ")");
    }
    s.finish();
    const double sensor_ratio = o.control_rate_hz / out->sensor.rate_hz;
    if (std::abs(sensor_ratio - std::round(sensor_ratio)) > 1e-9 || std::round(sensor_ratio) < 1) {
      s.fail("sensor.rate_hz", "must divide sim.control_rate_hz (" + fmt(o.control_rate_hz) + " Hz) evenly, got " +
                                   fmt(out->sensor.rate_hz));
    }
  }
  {
    Section m = top.section("mpc");
    auto& o = out->mpc;
    o.horizon = static_cast<int>(m.integer("horizon", o.horizon, 2, 200));
    o.dt_first_s = m.number("dt_first", o.dt_first_s, 0.0, 1.0, true);
    o.dt_rest_s = m.number("dt_rest", o.dt_rest_s, 0.0, 5.0, true);
    o.q_position = m.number("q_position", o.q_position, 0.0, 1e9, true);
    o.q_velocity = m.number("q_velocity", o.q_velocity, 0.0, 1e9);
    o.r_snap = m.number("r_snap", o.r_snap, 0.0, 1e9, true);
    o.j_max_mps3 = m.vec3("j_max", o.j_max_mps3, 0.0, 1e4, true);
    o.s_max_mps4 = m.vec3("s_max", o.s_max_mps4, 0.0, 1e5, true);
    m.finish();
    if (std::abs(o.dt_first_s - 1.0 / out->sim.control_rate_hz) > 1e-9) {
      m.fail(m.key("dt_first"), "must equal the control period 1/sim.control_rate_hz = " +
                                    fmt(1.0 / out->sim.control_rate_hz) + " s");
    }
  }
  top.finish();

  // Cross checks against the geometry.
  sim::VehicleModel vehicle;
  if (Status s = sim::load_vehicle_model(out->uav.urdf, &vehicle); !s.ok()) {
    throw LoadError(path + ": uav.urdf: " + s.message);
  }
  const double body_radius = vehicle.params.half_extents_m.head<2>().norm();
  const WorldGeometry world = out->world();
  auto check_point = [&](const std::string& key, const Vec3& p) {
    int idx = -1;
    const double d = sim::distance_to_obstacles_m(world, p, &idx);
    if (d < 0.0) {
      throw LoadError(path + ": " + key + ": point [" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) +
                      "] is inside obstacle world.obstacles[" + std::to_string(idx) + "] (" +
                      shape_name(world.obstacles[idx]) + ")");
    }
    if (d < body_radius) {
      throw LoadError(path + ": " + key + ": point is " + fmt(d) + " m from world.obstacles[" +
                      std::to_string(idx) + "], closer than the vehicle's radius " + fmt(body_radius) + " m");
    }
    if (world.ground && p.z() < vehicle.params.half_extents_m.z()) {
      throw LoadError(path + ": " + key + ": z = " + fmt(p.z()) + " m puts the vehicle into the ground (needs >= " +
                      fmt(vehicle.params.half_extents_m.z()) + " m)");
    }
  };
  check_point("uav.start", out->uav.start_W_m);
  for (size_t i = 0; i < out->mission.waypoints_W_m.size(); ++i) {
    check_point("mission.waypoints[" + std::to_string(i) + "]", out->mission.waypoints_W_m[i]);
  }
}

void emit_vec(YAML::Emitter& e, const Vec3& v) {
  e << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << v.z() << YAML::EndSeq;
}

}  // namespace

WorldGeometry Scenario::world() const {
  WorldGeometry w;
  w.ground = ground;
  for (const auto& o : obstacles) w.obstacles.push_back(o.shape);
  return w;
}

bool parse_override(const std::string& text, Override* out, std::string* error) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    *error = "--set " + text + ": expected key=value (e.g. apf.k_rr=0)";
    return false;
  }
  out->key = text.substr(0, eq);
  out->value = text.substr(eq + 1);
  return true;
}

Status load_scenario(const std::string& path, const std::vector<Override>& overrides, Scenario* out) {
  try {
    load_impl(path, overrides, out);
  } catch (const LoadError& e) {
    return Status::Error(Status::Code::kInvalidInput, e.what());
  } catch (const YAML::Exception& e) {
    return Status::Error(Status::Code::kInvalidInput, path + ": (file): " + e.msg);
  } catch (const std::exception& e) {
    return Status::Error(Status::Code::kInvalidInput, path + ": (file): " + e.what());
  }
  return Status::Ok();
}

std::string to_resolved_yaml(const Scenario& s, std::optional<double> resolved_time_limit_s) {
  YAML::Emitter e;
  e.SetDoublePrecision(15);
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << s.name;
  e << YAML::Key << "description" << YAML::Value << s.description;
  e << YAML::Key << "seed" << YAML::Value << s.seed;
  if (resolved_time_limit_s || s.time_limit_s) {
    e << YAML::Key << "time_limit" << YAML::Value << (s.time_limit_s ? *s.time_limit_s : *resolved_time_limit_s);
  }
  e << YAML::Key << "uav" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "urdf" << YAML::Value << s.uav.urdf;
  e << YAML::Key << "start" << YAML::Value;
  emit_vec(e, s.uav.start_W_m);
  e << YAML::Key << "start_yaw" << YAML::Value << s.uav.start_yaw_rad;
  e << YAML::Key << "v_max" << YAML::Value;
  emit_vec(e, s.uav.limits.v_max_mps);
  e << YAML::Key << "a_max" << YAML::Value;
  emit_vec(e, s.uav.limits.a_max_mps2);
  e << YAML::EndMap;
  e << YAML::Key << "mission" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "waypoints" << YAML::Value << YAML::BeginSeq;
  for (const auto& w : s.mission.waypoints_W_m) emit_vec(e, w);
  e << YAML::EndSeq;
  e << YAML::Key << "goal_tolerance" << YAML::Value << s.mission.goal_tolerance_m;
  e << YAML::EndMap;
  e << YAML::Key << "world" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "ground" << YAML::Value << s.ground;
  e << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
  for (const auto& o : s.obstacles) {
    const Vec3 xyz = o.shape.X_WS.translation();
    e << YAML::BeginMap << YAML::Key << shape_name(o.shape) << YAML::Value << YAML::Flow << YAML::BeginMap;
    switch (o.shape.kind) {
      case Shape::Kind::kBox:
        e << YAML::Key << "size" << YAML::Value;
        emit_vec(e, o.shape.box_size_m);
        break;
      case Shape::Kind::kCylinder:
        e << YAML::Key << "radius" << YAML::Value << o.shape.radius_m;
        e << YAML::Key << "height" << YAML::Value << o.shape.height_m;
        break;
      case Shape::Kind::kSphere:
        e << YAML::Key << "radius" << YAML::Value << o.shape.radius_m;
        break;
      case Shape::Kind::kMesh:
        e << YAML::Key << "file" << YAML::Value << o.shape.source;
        e << YAML::Key << "scale" << YAML::Value << o.scale;
        break;
    }
    e << YAML::Key << "xyz" << YAML::Value;
    emit_vec(e, xyz);
    e << YAML::Key << "rpy" << YAML::Value;
    emit_vec(e, o.rpy_rad);
    e << YAML::EndMap << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  const auto& se = s.sensor;
  e << YAML::Key << "sensor" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "enabled" << YAML::Value << se.enabled;
  e << YAML::Key << "range_max" << YAML::Value << se.range_max_m;
  e << YAML::Key << "fov_h_deg" << YAML::Value << se.fov_h_deg;
  e << YAML::Key << "fov_v_deg" << YAML::Value << se.fov_v_deg;
  e << YAML::Key << "channels" << YAML::Value << se.channels;
  e << YAML::Key << "azimuth_step_deg" << YAML::Value << se.azimuth_step_deg;
  e << YAML::Key << "rate_hz" << YAML::Value << se.rate_hz;
  e << YAML::Key << "noise_std" << YAML::Value << se.noise_std_m;
  e << YAML::EndMap;
  const auto& a = s.apf;
  e << YAML::Key << "apf" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "k_rt" << YAML::Value << a.k_rt;
  e << YAML::Key << "k_rr" << YAML::Value << a.k_rr;
  e << YAML::Key << "d0" << YAML::Value << a.d0_m;
  e << YAML::Key << "cluster_tolerance" << YAML::Value << a.cluster_tolerance_m;
  e << YAML::Key << "f_threshold" << YAML::Value << a.f_threshold;
  e << YAML::Key << "obstacle_point" << YAML::Value << a.obstacle_point;
  e << YAML::Key << "d_min" << YAML::Value << a.d_min_m;
  e << YAML::Key << "k_att" << YAML::Value << a.k_att;
  e << YAML::Key << "att_max" << YAML::Value << a.att_max_mps;
  e << YAML::EndMap;
  const auto& p = s.perception;
  e << YAML::Key << "perception" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "backend" << YAML::Value << p.backend;
  e << YAML::Key << "ground_height" << YAML::Value << p.ground_height_m;
  e << YAML::Key << "voxel" << YAML::Value << p.voxel_m;
  e << YAML::Key << "min_points" << YAML::Value << p.min_points;
  e << YAML::Key << "max_points" << YAML::Value << p.max_points;
  e << YAML::EndMap;
  e << YAML::Key << "sim" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "physics_rate_hz" << YAML::Value << s.sim.physics_rate_hz;
  e << YAML::Key << "control_rate_hz" << YAML::Value << s.sim.control_rate_hz;
  e << YAML::Key << "raycaster" << YAML::Value << s.sim.raycaster;
  e << YAML::EndMap;
  const auto& m = s.mpc;
  e << YAML::Key << "mpc" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "horizon" << YAML::Value << m.horizon;
  e << YAML::Key << "dt_first" << YAML::Value << m.dt_first_s;
  e << YAML::Key << "dt_rest" << YAML::Value << m.dt_rest_s;
  e << YAML::Key << "q_position" << YAML::Value << m.q_position;
  e << YAML::Key << "q_velocity" << YAML::Value << m.q_velocity;
  e << YAML::Key << "r_snap" << YAML::Value << m.r_snap;
  e << YAML::Key << "j_max" << YAML::Value;
  emit_vec(e, m.j_max_mps3);
  e << YAML::Key << "s_max" << YAML::Value;
  emit_vec(e, m.s_max_mps4);
  e << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace apfsim::scenario
