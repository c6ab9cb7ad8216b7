// scenario.resolved.yaml: every key with its value after loading (defaults
// resolved), in the schema's order, so that the file reloads to the same
// scenario.
#include "scenario/scenario.hpp"

#include "scenario/obstacle_reader.hpp"
#include "scenario/schema.hpp"

#include <yaml-cpp/yaml.h>

namespace apfsim::scenario {

namespace {

using detail::shape_name;

void emit_vec(YAML::Emitter& e, const Vec3& v) {
  e << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << v.z() << YAML::EndSeq;
}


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

// An obstacle's motion as the loader reads it; nothing for a static one.
void emit_motion(YAML::Emitter& e, const ObstacleMotion& m) {
  if (m.kind == ObstacleMotion::Kind::kStatic) return;
  e << YAML::Key << "motion" << YAML::Value << YAML::Flow << YAML::BeginMap;
  if (m.kind == ObstacleMotion::Kind::kVelocity) {
    e << YAML::Key << "velocity" << YAML::Value;
    emit_vec(e, m.velocity_W_mps);
  } else {
    e << YAML::Key << "path" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const Vec3& p : m.path_W_m) emit_vec(e, p);
    e << YAML::EndSeq;
    e << YAML::Key << "speed" << YAML::Value << m.speed_mps;
    e << YAML::Key << "mode" << YAML::Value << detail::motion_mode_name(m.mode);
  }
  e << YAML::Key << "start_time" << YAML::Value << m.start_time_s;
  e << YAML::EndMap;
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
    emit_motion(e, o.shape.motion);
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
