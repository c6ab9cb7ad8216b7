#include "scenario/scenario.hpp"
#include "scenario/random_world.hpp"
#include "scenario/rotors.hpp"
#include "scenario/schema.hpp"
#include "scenario/yaml_document.hpp"
#include "scenario/yaml_section.hpp"

#include "sim/clearance.hpp"
#include "sim/mesh_loader.hpp"
#include "sim/vehicle_model.hpp"

#include <yaml-cpp/yaml.h>

#if __has_include(<console_bridge/console.h>)
#include <console_bridge/console.h>  // urdfdom logs parse errors through it
#define APFSIM_HAVE_CONSOLE_BRIDGE 1
#endif

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace apfsim::scenario {

namespace fs = std::filesystem;

namespace {

// Thrown inside the loader only; load_scenario turns it into a Status.
using LoadError = detail::ReadError;
using detail::fmt;
using detail::parse_checked;
using detail::got;
using detail::Section;
using detail::shown;

using limits::kMaxCoordinate_m;



std::string resolve(const std::string& dir, const std::string& p) {
  // Absolute, so scenario.resolved.yaml (written into the run directory)
  // still finds the files.
  const fs::path fp(p);
  std::error_code ec;
  const fs::path joined = fp.is_absolute() ? fp : fs::path(dir) / fp;
  const fs::path abs = fs::absolute(joined, ec);
  return (ec ? joined : abs).lexically_normal().string();
}

// A path named by the scenario must be a regular file (not a directory, a
// device such as /dev/zero or a FIFO, which would hang or exhaust memory).
// Returns "" or the problem; a missing file is left to the loader that
// reports it in its own words.
std::string file_kind_problem(const std::string& p, const std::string& expected) {
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (ec || !fs::exists(st)) return "";
  if (fs::is_directory(st)) return "is a directory, expected " + expected + ": " + p;
  if (!fs::is_regular_file(st)) return "not a regular file, expected " + expected + ": " + p;
  return "";
}

// Meshes already loaded by this load_scenario call (path, scale): a world
// that lists one mesh many times (or aliases it) reads it once.
using MeshCache = std::map<std::pair<std::string, double>, TriangleMesh>;

ObstacleSpec read_obstacle(Section& item, const std::string& dir, MeshCache* meshes) {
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
  o.shape.X_WS = pose_from_xyz_rpy(xyz, o.rpy_rad);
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
    const auto cache_key = std::make_pair(o.shape.source, o.scale);
    if (const auto it = meshes->find(cache_key); it != meshes->end()) {
      o.shape.mesh = it->second;
    } else {
      if (const std::string e = file_kind_problem(o.shape.source, "a mesh file"); !e.empty()) s.fail(s.key("file"), e);
      // Loaded unscaled and scaled here, in double, after a range check: a
      // float vertex times the scale may not fit a float (UB in the cast).
      if (Status st = sim::load_mesh(o.shape.source, 1.0, &o.shape.mesh); !st.ok()) {
        s.fail(s.key("file"), st.message);
      }
      double extent_m = 0.0;
      for (const auto& v : o.shape.mesh.vertices_m) {
        extent_m = std::max(extent_m, v.cast<double>().cwiseAbs().maxCoeff() * o.scale);
      }
      if (!(extent_m <= kMaxCoordinate_m)) {
        s.fail(s.key("file"), "mesh coordinates reach " + fmt(extent_m) + " m once scaled, beyond the " +
                                  fmt(kMaxCoordinate_m) + " m limit: " + o.shape.source);
      }
      for (auto& v : o.shape.mesh.vertices_m) v = (v.cast<double>() * o.scale).cast<float>();
      meshes->emplace(cache_key, o.shape.mesh);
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
  const YAML::Node value = parse_checked(ov.value, file, ov.key, file + ": --set " + ov.key, "value is not valid YAML");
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
  // Replace the entry rather than assign through it: assignment would
  // rebind a node that an alias may share with another key.
  YAML::Node parent = chain.back();
  if (parent[parts.back()]) parent.remove(parts.back());
  parent[parts.back()] = value;
}

const std::string kTooLarge = detail::too_large_problem("a scenario");

// Start and waypoints against the obstacles: exact distances (sim/clearance)
// with a bounding-box shortcut for meshes and a cap on the work.
class ClearanceCheck {
 public:
  ClearanceCheck(const std::string& path, const WorldGeometry& world, double body_radius_m)
      : path_(path), world_(world), body_radius_m_(body_radius_m) {
    for (const auto& o : world.obstacles) {
      Bound b;
      if (o.kind == Shape::Kind::kMesh && !o.mesh.vertices_m.empty()) {
        Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
        for (const auto& v : o.mesh.vertices_m) {
          lo = lo.cwiseMin(v.cast<double>());
          hi = hi.cwiseMax(v.cast<double>());
        }
        // World box of the rotated local box.
        const Vec3 c = o.X_WS * (0.5 * (lo + hi));
        const Vec3 h = o.X_WS.linear().cwiseAbs() * (0.5 * (hi - lo));
        b.lo = c - h;
        b.hi = c + h;
        b.mesh = true;
        b.cost = static_cast<double>(o.mesh.triangles.size());
      }
      bounds_.push_back(b);
    }
  }

  // Like sim::distance_to_obstacles_m, except that meshes whose bounding box
  // is at least the vehicle radius away are skipped: they can be neither the
  // nearest obstacle of a violation nor contain the point.
  double nearest(const Vec3& p, int* index) {
    double best = std::numeric_limits<double>::infinity();
    int best_i = -1;
    for (size_t i = 0; i < world_.obstacles.size(); ++i) {
      const Bound& b = bounds_[i];
      if (b.mesh && (p - p.cwiseMax(b.lo).cwiseMin(b.hi)).norm() >= body_radius_m_) {
        spend(1.0);
        continue;
      }
      spend(b.cost);
      const double d = sim::distance_to_shape_m(world_.obstacles[i], p);
      if (d < best) {
        best = d;
        best_i = static_cast<int>(i);
      }
    }
    *index = best_i;
    return best;
  }

 private:
  struct Bound {
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    bool mesh = false;
    double cost = 1.0;
  };

  void spend(double cost) {
    work_ += cost;
    if (work_ > limits::kMaxClearanceTests) {
      throw LoadError(path_ + ": world.obstacles: too much geometry to check the start and waypoints against (more than " +
                      fmt(limits::kMaxClearanceTests) + " point-primitive tests); use fewer waypoints, obstacles or triangles");
    }
  }

  const std::string& path_;
  const WorldGeometry& world_;
  double body_radius_m_;
  std::vector<Bound> bounds_;
  double work_ = 0.0;
};

// The vehicle: the URDF, then rotors.yaml beside it (read into uav->rotors
// once), in that order, so that a broken URDF is reported as such. urdfdom
// reports parse errors on stderr through console_bridge; the loader reports
// them itself, in one line, so the library is muted meanwhile.
Status load_vehicle_quietly(UavSpec* uav, sim::VehicleModel* vehicle) {
#ifdef APFSIM_HAVE_CONSOLE_BRIDGE
  const console_bridge::LogLevel level = console_bridge::getLogLevel();
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  const Status s = sim::load_urdf_model(uav->urdf, vehicle);
  console_bridge::setLogLevel(level);
#else
  const Status s = sim::load_urdf_model(uav->urdf, vehicle);
#endif
  if (!s.ok()) return s;
  if (uav->rotors.source.empty()) {
    if (Status r = load_rotor_constants(rotors_path_for(uav->urdf), &uav->rotors); !r.ok()) return r;
  }
  return sim::apply_rotor_constants(uav->rotors, vehicle);
}

// Reads the plain keys of one section (scenario/schema.hpp) in table order.
void read_keys(Section& sec, const std::string& section, Scenario* out) {
  using Kind = KeySpec::Kind;
  for (const KeySpec* key : section_keys(section)) {
    KeySpec renamed;  // a key given by its older name is read under that name
    const KeySpec* k = key;
    if (!key->alias.empty() && sec.has(key->alias)) {
      if (sec.has(key->key)) sec.fail(sec.key(key->alias), "give " + key->key + " or its older name, not both");
      renamed = *key;
      renamed.key = key->alias;
      k = &renamed;
    }
    switch (k->kind) {
      case Kind::kNumber:
        k->set(*out, sec.number(k->key, std::get<double>(k->get(*out)), k->lo, k->hi, k->lo_open, k->required));
        break;
      case Kind::kOptionalNumber:
        if (sec.has(k->key)) {
          k->set(*out, std::optional<double>(sec.number(k->key, 0.0, k->lo, k->hi, k->lo_open)));
        }
        break;
      case Kind::kInteger:
        k->set(*out, sec.integer(k->key, std::get<std::int64_t>(k->get(*out)), static_cast<std::int64_t>(k->lo),
                                 static_cast<std::int64_t>(k->hi), k->required));
        break;
      case Kind::kBool:
        k->set(*out, sec.boolean(k->key, std::get<bool>(k->get(*out))));
        break;
      case Kind::kString:
        k->set(*out, sec.str(k->key, std::get<std::string>(k->get(*out)), k->required));
        break;
      case Kind::kChoice:
        k->set(*out, sec.choice(k->key, std::get<std::string>(k->get(*out)), k->choices));
        break;
      case Kind::kVec3:
        k->set(*out, sec.vec3(k->key, std::get<Vec3>(k->get(*out)), k->lo, k->hi, k->lo_open, k->required));
        break;
      case Kind::kAxes:
        k->set(*out, sec.axes(k->key, std::get<Vec3>(k->get(*out)), k->lo, k->hi, k->lo_open));
        break;
      case Kind::kCustom:
        break;  // read by the section's own code
    }
  }
}

void load_impl(const std::string& text, const std::string& path, const std::vector<Override>& overrides,
               Scenario* out) {
  *out = Scenario{};
  out->path = path;
  out->dir = fs::path(path).parent_path().string();
  if (out->dir.empty()) out->dir = ".";
  if (text.size() > limits::kMaxFileBytes) throw LoadError(path + ": (file): " + kTooLarge);

  YAML::Node root = parse_checked(text, path, "", path + ": (file)", "not valid YAML");
  if (!root || root.IsNull()) throw LoadError(path + ": (file): empty, expected a scenario mapping");
  if (!root.IsMap()) {
    throw LoadError(path + ": (top level): expected a mapping of scenario sections" + got(root));
  }
  for (const auto& ov : overrides) apply_override(path, root, ov);

  Section top(path, "", root);
  out->name = top.str("name", "", true);
  if (out->name.empty() || out->name.find_first_of("/\\") != std::string::npos || out->name == "." ||
      out->name == "..") {
    top.fail("name", "must be a non-empty name without path separators");
  }
  // The name becomes a run directory name (runs/<name>-<method>).
  if (out->name.size() > limits::kMaxNameBytes) {
    top.fail("name", "must be at most " + std::to_string(limits::kMaxNameBytes) + " bytes long, got " +
                         std::to_string(out->name.size()));
  }
  if (std::any_of(out->name.begin(), out->name.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; })) {
    top.fail("name", "must not contain control characters, got '" + shown(out->name) + "'");
  }
  read_keys(top, "", out);

  {
    Section u = top.section("uav", true);
    if (u.has("urdf")) {
      out->uav.urdf_as_written = u.str("urdf", "");
      out->uav.urdf = resolve(out->dir, out->uav.urdf_as_written);
      if (const std::string e = file_kind_problem(out->uav.urdf, "a URDF file"); !e.empty()) u.fail(u.key("urdf"), e);
    } else {
      out->uav.urdf = sim::default_urdf_path();
    }
    read_keys(u, "uav", out);
    u.finish();
  }
  {
    Section m = top.section("mission", true);
    const YAML::Node w = m.raw("waypoints");
    const std::string key = m.key("waypoints");
    if (!w) m.fail(key, "required key missing");
    if (!w.IsSequence()) m.fail(key, "expected a list of [x, y, z] points" + got(w));
    if (w.size() == 0) m.fail(key, "needs at least one waypoint (the goal)");
    if (w.size() > 10000) m.fail(key, "more than 10000 waypoints");
    for (size_t i = 0; i < w.size(); ++i) {
      out->mission.waypoints_W_m.push_back(
          m.check_vec3(key + "[" + std::to_string(i) + "]", w[i], -kMaxCoordinate_m, kMaxCoordinate_m, false));
    }
    read_keys(m, "mission", out);
    m.finish();
  }
  {
    Section w = top.section("world");
    read_keys(w, "world", out);
    const YAML::Node obs = w.raw("obstacles");
    if (obs && !obs.IsNull()) {
      const std::string key = w.key("obstacles");
      if (!obs.IsSequence()) w.fail(key, "expected a list of obstacles" + got(obs));
      if (obs.size() > 100000) w.fail(key, "more than 100000 obstacles");
      MeshCache meshes;
      size_t triangles = 0;
      for (size_t i = 0; i < obs.size(); ++i) {
        Section item(path, key + "[" + std::to_string(i) + "]", obs[i]);
        out->obstacles.push_back(read_obstacle(item, out->dir, &meshes));
        triangles += out->obstacles.back().shape.mesh.triangles.size();
        if (triangles > limits::kMaxWorldTriangles) {
          w.fail(key + "[" + std::to_string(i) + "]", "the world's meshes have more than " +
                                                         std::to_string(limits::kMaxWorldTriangles) + " triangles in all");
        }
      }
    }
    if (w.has("random")) {  // generated obstacles (scenario/random_world.hpp), appended as ordinary ones
      sim::VehicleModel vehicle;
      if (Status s = load_vehicle_quietly(&out->uav, &vehicle); !s.ok()) {
        throw LoadError(path + ": uav.urdf: " + s.message);
      }
      std::vector<ObstacleSpec> generated;
      if (Status s = generate_random_obstacles(w.raw("random"), path, w.key("random"), *out,
                                               vehicle.params.half_extents_m.head<2>().norm(), &generated);
          !s.ok()) {
        throw LoadError(s.message);
      }
      for (auto& o : generated) {
        o.shape.X_WS = pose_from_xyz_rpy(o.shape.X_WS.translation(), o.rpy_rad);  // as a reload builds it
        out->obstacles.push_back(std::move(o));
      }
    }
    w.finish();
  }
  {
    Section s = top.section("sensor");
    auto& o = out->sensor;
    read_keys(s, "sensor", out);
    if (o.channels > 1 && o.fov_v_deg <= 0.0) s.fail(s.key("fov_v_deg"), "must be > 0 with more than one channel");
    const double rays = o.channels * std::ceil(o.fov_h_deg / o.azimuth_step_deg);
    if (rays > 4e6) s.fail(s.key("azimuth_step_deg"), "scan would have more than 4 million rays");
    s.finish();
  }
  {
    Section a = top.section("apf");
    auto& o = out->apf;
    read_keys(a, "apf", out);
    if (o.f_threshold_off && *o.f_threshold_off > o.forces.f_threshold) {
      a.fail(a.key("f_threshold_off"), "must be <= apf.f_threshold (" + fmt(o.forces.f_threshold) + "), got " +
                                           fmt(*o.f_threshold_off));
    }
    a.finish();
  }
  {
    Section p = top.section("perception");
    auto& o = out->perception;
    read_keys(p, "perception", out);
    if (o.max_points < o.min_points) p.fail(p.key("max_points"), "must be >= perception.min_points");
    p.finish();
  }
  {
    Section s = top.section("sim");
    auto& o = out->sim;
    read_keys(s, "sim", out);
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
    read_keys(m, "mpc", out);
    m.finish();
    if (std::abs(o.dt_first_s - 1.0 / out->sim.control_rate_hz) > 1e-9) {
      m.fail(m.key("dt_first"), "must equal the control period 1/sim.control_rate_hz = " +
                                    fmt(1.0 / out->sim.control_rate_hz) + " s");
    }
  }
  top.finish();

  // Cross checks against the geometry.
  sim::VehicleModel vehicle;
  if (Status s = load_vehicle_quietly(&out->uav, &vehicle); !s.ok()) {
    throw LoadError(path + ": uav.urdf: " + s.message);
  }
  const double body_radius = vehicle.params.half_extents_m.head<2>().norm();
  const WorldGeometry world = out->world();
  ClearanceCheck clearance(path, world, body_radius);
  auto check_point = [&](const std::string& key, const Vec3& p) {
    int idx = -1;
    const double d = clearance.nearest(p, &idx);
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

namespace {

// The message as printed: one line, bounded.
Status one_line_error(const std::string& message) {
  std::string m;
  for (const char c : message) {
    if (c == '\n') {
      m += "\\n";
    } else if (c == '\r') {
      m += "\\r";
    } else if (static_cast<unsigned char>(c) < 0x20 && c != '\t') {
      m += ' ';
    } else {
      m += c;
    }
  }
  if (m.size() > 4000) m = m.substr(0, 4000) + "...";
  return Status::Error(Status::Code::kInvalidInput, m);
}

template <class F>
Status guarded(const std::string& path, F&& load) {
  try {
    load();
  } catch (const LoadError& e) {
    return one_line_error(e.what());
  } catch (const YAML::Exception& e) {
    return one_line_error(path + ": (file): " + e.msg);
  } catch (const std::bad_alloc&) {
    return one_line_error(path + ": (file): out of memory while loading");
  } catch (const std::exception& e) {
    return one_line_error(path + ": (file): " + e.what());
  } catch (...) {
    return one_line_error(path + ": (file): unexpected error while loading");
  }
  return Status::Ok();
}

}  // namespace

Status load_scenario(const std::string& path, const std::vector<Override>& overrides, Scenario* out) {
  return guarded(path, [&] {
    *out = Scenario{};
    load_impl(detail::read_yaml_file(path, "not found"), path, overrides, out);
  });
}

Status load_scenario_from_string(const std::string& text, const std::string& virtual_path,
                                 const std::vector<Override>& overrides, Scenario* out) {
  return guarded(virtual_path, [&] { load_impl(text, virtual_path, overrides, out); });
}

namespace {

void emit_value(YAML::Emitter& e, const KeySpec::Value& v) {
  if (const double* d = std::get_if<double>(&v)) e << *d;
  else if (const std::int64_t* i = std::get_if<std::int64_t>(&v)) e << *i;
  else if (const bool* f = std::get_if<bool>(&v)) e << *f;
  else if (const std::string* t = std::get_if<std::string>(&v)) e << *t;
  else if (const Vec3* p = std::get_if<Vec3>(&v)) emit_vec(e, *p);
  else if (const auto* o = std::get_if<std::optional<double>>(&v)) {
    if (*o) e << **o; else e << YAML::Null;
  }
}

// Writes the plain keys of one section (scenario/schema.hpp) in table order;
// an optional key without a value and without a resolved form is left out.
void emit_keys(YAML::Emitter& e, const Scenario& s, const std::string& section) {
  for (const KeySpec* k : section_keys(section)) {
    if (k->kind == KeySpec::Kind::kCustom) continue;
    const KeySpec::Value v = k->resolved ? k->resolved(s) : k->get(s);
    if (const auto* o = std::get_if<std::optional<double>>(&v); o != nullptr && !*o) continue;
    e << YAML::Key << k->key << YAML::Value;
    if (const Vec3* p = std::get_if<Vec3>(&v); p != nullptr && k->kind == KeySpec::Kind::kAxes && axes_equal(*p)) {
      e << p->x();  // one number for all three axes, as it is usually written
    } else {
      emit_value(e, v);
    }
  }
}

void emit_obstacles(YAML::Emitter& e, const Scenario& s) {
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
  e << YAML::EndSeq;
}

}  // namespace

std::string to_resolved_yaml(const Scenario& s, std::optional<double> resolved_time_limit_s) {
  YAML::Emitter e;
  e.SetDoublePrecision(15);
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << s.name;
  emit_keys(e, s, "");  // description, seed, and time_limit when the file sets it
  if (!s.time_limit_s && resolved_time_limit_s) {
    e << YAML::Key << "time_limit" << YAML::Value << *resolved_time_limit_s;  // the default, resolved
  }
  e << YAML::Key << "uav" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "urdf" << YAML::Value << s.uav.urdf;
  emit_keys(e, s, "uav");
  e << YAML::EndMap;
  e << YAML::Key << "mission" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "waypoints" << YAML::Value << YAML::BeginSeq;
  for (const auto& w : s.mission.waypoints_W_m) emit_vec(e, w);
  e << YAML::EndSeq;
  emit_keys(e, s, "mission");
  e << YAML::EndMap;
  e << YAML::Key << "world" << YAML::Value << YAML::BeginMap;
  emit_keys(e, s, "world");
  emit_obstacles(e, s);
  e << YAML::EndMap;
  for (const char* section : {"sensor", "apf", "perception", "sim", "mpc"}) {
    e << YAML::Key << section << YAML::Value << YAML::BeginMap;
    emit_keys(e, s, section);
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace apfsim::scenario
