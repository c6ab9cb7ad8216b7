#include "scenario/scenario.hpp"
#include "scenario/random_world.hpp"
#include "scenario/rotors.hpp"
#include "scenario/obstacle_reader.hpp"
#include "scenario/point_checks.hpp"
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

void read_name(Section& top, Scenario* out) {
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
}

void read_uav(Section& top, Scenario* out) {
  Section u = top.section("uav", true);
  if (u.has("urdf")) {
    out->uav.urdf_as_written = u.str("urdf", "");
    out->uav.urdf = detail::resolve(out->dir, out->uav.urdf_as_written);
    if (const std::string e = detail::file_kind_problem(out->uav.urdf, "a URDF file"); !e.empty()) {
      u.fail(u.key("urdf"), e);
    }
  } else {
    out->uav.urdf = sim::default_urdf_path();
  }
  read_keys(u, "uav", out);
  u.finish();
}

void read_mission(Section& top, Scenario* out) {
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

sim::VehicleModel load_vehicle_or_fail(const std::string& path, Scenario* out) {
  sim::VehicleModel vehicle;
  if (Status s = load_vehicle_quietly(&out->uav, &vehicle); !s.ok()) {
    throw LoadError(path + ": uav.urdf: " + s.message);
  }
  return vehicle;
}

void read_world(Section& top, const std::string& path, Scenario* out) {
  Section w = top.section("world");
  read_keys(w, "world", out);
  detail::read_obstacles(w, out->dir, &out->obstacles);
  if (w.has("random")) {  // generated obstacles (scenario/random_world.hpp), appended as ordinary ones
    const sim::VehicleModel vehicle = load_vehicle_or_fail(path, out);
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

void read_sensor(Section& top, Scenario* out) {
  Section s = top.section("sensor");
  const auto& o = out->sensor;
  read_keys(s, "sensor", out);
  if (o.channels > 1 && o.fov_v_deg <= 0.0) s.fail(s.key("fov_v_deg"), "must be > 0 with more than one channel");
  const double rays = o.channels * std::ceil(o.fov_h_deg / o.azimuth_step_deg);
  if (rays > 4e6) s.fail(s.key("azimuth_step_deg"), "scan would have more than 4 million rays");
  s.finish();
}

void read_apf(Section& top, Scenario* out) {
  Section a = top.section("apf");
  const auto& o = out->apf;
  read_keys(a, "apf", out);
  if (o.f_threshold_off && *o.f_threshold_off > o.forces.f_threshold) {
    a.fail(a.key("f_threshold_off"), "must be <= apf.f_threshold (" + fmt(o.forces.f_threshold) + "), got " +
                                         fmt(*o.f_threshold_off));
  }
  a.finish();
}

void read_perception(Section& top, Scenario* out) {
  Section p = top.section("perception");
  read_keys(p, "perception", out);
  if (out->perception.max_points < out->perception.min_points) {
    p.fail(p.key("max_points"), "must be >= perception.min_points");
  }
  p.finish();
}

// After the sensor section: its rate must divide the control rate.
void read_sim(Section& top, Scenario* out) {
  Section s = top.section("sim");
  const auto& o = out->sim;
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

// After the sim section: the first step is the control period.
void read_mpc(Section& top, Scenario* out) {
  Section m = top.section("mpc");
  read_keys(m, "mpc", out);
  m.finish();
  if (std::abs(out->mpc.dt_first_s - 1.0 / out->sim.control_rate_hz) > 1e-9) {
    m.fail(m.key("dt_first"), "must equal the control period 1/sim.control_rate_hz = " +
                                  fmt(1.0 / out->sim.control_rate_hz) + " s");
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
  read_name(top, out);
  read_keys(top, "", out);
  read_uav(top, out);
  read_mission(top, out);
  read_world(top, path, out);
  read_sensor(top, out);
  read_apf(top, out);
  read_perception(top, out);
  read_sim(top, out);
  read_mpc(top, out);
  top.finish();
  detail::check_points_clear(path, *out, load_vehicle_or_fail(path, out));
}

}  // namespace

WorldGeometry Scenario::world() const {
  WorldGeometry w;
  w.ground = ground;
  w.ground_centre_W_m = grid_origin_W_m(Vec3(uav.start_W_m.x(), uav.start_W_m.y(), 0.0));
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

using detail::guarded;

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

}  // namespace apfsim::scenario
