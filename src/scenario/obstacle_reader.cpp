#include "scenario/obstacle_reader.hpp"

#include "sim/mesh_loader.hpp"

#include <algorithm>
#include <filesystem>

namespace apfsim::scenario::detail {

namespace fs = std::filesystem;
using limits::kMaxCoordinate_m;

std::string resolve(const std::string& dir, const std::string& p) {
  const fs::path fp(p);
  std::error_code ec;
  const fs::path joined = fp.is_absolute() ? fp : fs::path(dir) / fp;
  const fs::path abs = fs::absolute(joined, ec);
  return (ec ? joined : abs).lexically_normal().string();
}

std::string file_kind_problem(const std::string& p, const std::string& expected) {
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (ec || !fs::exists(st)) return "";
  if (fs::is_directory(st)) return "is a directory, expected " + expected + ": " + p;
  if (!fs::is_regular_file(st)) return "not a regular file, expected " + expected + ": " + p;
  return "";
}

const char* motion_mode_name(ObstacleMotion::Mode m) {
  switch (m) {
    case ObstacleMotion::Mode::kOnce: return "once";
    case ObstacleMotion::Mode::kLoop: return "loop";
    case ObstacleMotion::Mode::kPingpong: return "pingpong";
  }
  return "?";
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

namespace {

// Meshes already loaded by this load_scenario call (path, scale): a world
// that lists one mesh many times (or aliases it) reads it once.
using MeshCache = std::map<std::pair<std::string, double>, TriangleMesh>;

constexpr double kMaxObstacleSpeed_mps = 100.0;
constexpr size_t kMaxMotionPoints = 10000;

// An obstacle's `motion` (core/motion.hpp), absent: static. Either
// {velocity: [vx, vy, vz]} or {path: [[x, y, z], ...], speed: S, mode:
// once | loop | pingpong}, with an optional start_time.
ObstacleMotion read_motion(Section& shape) {
  ObstacleMotion m;
  if (!shape.has("motion")) return m;
  Section ms = shape.section("motion");
  const bool velocity = ms.has("velocity"), path = ms.has("path");
  if (velocity && path) ms.fail(ms.path(), "has both velocity and path; give one");
  if (!velocity && !path) {
    ms.fail(ms.path(), "expected velocity: [vx, vy, vz], or path: [[x, y, z], ...] with speed");
  }
  m.start_time_s = ms.number("start_time", 0.0, 0.0, 1e6);
  if (velocity) {
    m.kind = ObstacleMotion::Kind::kVelocity;
    m.velocity_W_mps = ms.vec3("velocity", Vec3::Zero(), -kMaxObstacleSpeed_mps, kMaxObstacleSpeed_mps);
    for (const char* k : {"speed", "mode"}) {
      if (ms.has(k)) ms.fail(ms.key(k), "belongs to a path motion, not a velocity");
    }
  } else {
    m.kind = ObstacleMotion::Kind::kPath;
    const YAML::Node pts = ms.raw("path");
    const std::string key = ms.key("path");
    if (!pts.IsSequence()) ms.fail(key, "expected a list of [x, y, z] points" + got(pts));
    if (pts.size() == 0) ms.fail(key, "needs at least one point after the obstacle's xyz");
    if (pts.size() > kMaxMotionPoints) ms.fail(key, "more than " + std::to_string(kMaxMotionPoints) + " points");
    for (size_t i = 0; i < pts.size(); ++i) {
      m.path_W_m.push_back(
          ms.check_vec3(key + "[" + std::to_string(i) + "]", pts[i], -kMaxCoordinate_m, kMaxCoordinate_m, false));
    }
    m.speed_mps = ms.number("speed", 0.0, 0.0, kMaxObstacleSpeed_mps, true, true);
    const std::string mode = ms.choice("mode", "once", {"once", "loop", "pingpong"});
    m.mode = mode == "loop" ? ObstacleMotion::Mode::kLoop
                            : mode == "pingpong" ? ObstacleMotion::Mode::kPingpong : ObstacleMotion::Mode::kOnce;
  }
  ms.finish();
  return m;
}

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
  o.shape.motion = read_motion(s);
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

}  // namespace

void read_obstacles(Section& w, const std::string& dir, std::vector<ObstacleSpec>* out) {
  const YAML::Node obs = w.raw("obstacles");
  if (!obs || obs.IsNull()) return;
  const std::string key = w.key("obstacles");
  if (!obs.IsSequence()) w.fail(key, "expected a list of obstacles" + got(obs));
  if (obs.size() > 100000) w.fail(key, "more than 100000 obstacles");
  MeshCache meshes;
  size_t triangles = 0;
  for (size_t i = 0; i < obs.size(); ++i) {
    Section item(w.file(), key + "[" + std::to_string(i) + "]", obs[i]);
    out->push_back(read_obstacle(item, dir, &meshes));
    triangles += out->back().shape.mesh.triangles.size();
    if (triangles > limits::kMaxWorldTriangles) {
      w.fail(key + "[" + std::to_string(i) + "]", "the world's meshes have more than " +
                                                     std::to_string(limits::kMaxWorldTriangles) + " triangles in all");
    }
  }
}

}  // namespace apfsim::scenario::detail
