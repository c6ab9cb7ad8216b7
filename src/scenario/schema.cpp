#include "scenario/schema.hpp"

#include "scenario/rotors.hpp"
#include "scenario/yaml_section.hpp"

#include <cmath>
#include <sstream>

namespace apfsim::scenario {

namespace {

using Kind = KeySpec::Kind;
using Value = KeySpec::Value;
using limits::kMaxCoordinate_m;

Value to_value(double v) { return v; }
Value to_value(int v) { return static_cast<std::int64_t>(v); }
Value to_value(std::uint64_t v) { return static_cast<std::int64_t>(v); }
Value to_value(bool v) { return v; }
Value to_value(const std::string& v) { return v; }
Value to_value(const Vec3& v) { return v; }
Value to_value(const std::optional<double>& v) { return v; }

void assign(double& d, const Value& v) { d = std::get<double>(v); }
void assign(int& d, const Value& v) { d = static_cast<int>(std::get<std::int64_t>(v)); }
void assign(std::uint64_t& d, const Value& v) { d = static_cast<std::uint64_t>(std::get<std::int64_t>(v)); }
void assign(bool& d, const Value& v) { d = std::get<bool>(v); }
void assign(std::string& d, const Value& v) { d = std::get<std::string>(v); }
void assign(Vec3& d, const Value& v) { d = std::get<Vec3>(v); }
void assign(std::optional<double>& d, const Value& v) { d = std::get<std::optional<double>>(v); }

// The names of a choice key's enum values, as written in a file.
template <class E>
using Names = std::vector<std::pair<E, const char*>>;

template <class E>
std::vector<std::string> names_of(const Names<E>& t) {
  std::vector<std::string> out;
  for (const auto& [e, n] : t) out.push_back(n);
  return out;
}
template <class E>
std::string name_of(const Names<E>& t, E e) {
  for (const auto& [v, n] : t) {
    if (v == e) return n;
  }
  return "?";
}
template <class E>
E value_of(const Names<E>& t, const std::string& name) {
  for (const auto& [v, n] : t) {
    if (name == n) return v;
  }
  return t.front().first;  // unreachable: the loader accepts only the names
}

const Names<YawMode>& yaw_names() {
  static const Names<YawMode> t{{YawMode::kFixed, "fixed"}, {YawMode::kFollow, "follow"}};
  return t;
}
const Names<planning::ReplanPolicy>& replan_names() {
  using P = planning::ReplanPolicy;
  static const Names<P> t = [] {  // the names planning/replan/replanner.hpp gives them
    Names<P> n;
    for (P p : {P::kNever, P::kAfterApf}) n.push_back({p, planning::replan_policy_name(p)});
    return n;
  }();
  return t;
}

const Names<planning::ApfCommand>& command_names() {
  using C = planning::ApfCommand;
  static const Names<C> t = [] {  // the names planning/apf/supervisor.hpp gives them
    Names<C> n;
    for (C c : {C::kVelocity, C::kVelocityCorrection, C::kGoalPoint, C::kCorrection}) {
      n.emplace_back(c, planning::apf_command_name(c));
    }
    return n;
  }();
  return t;
}
const Names<ForcePoint>& force_point_names() {
  static const Names<ForcePoint> t{{ForcePoint::kSensor, "sensor"}, {ForcePoint::kCentreOfMass, "centre_of_mass"}};
  return t;
}
const Names<ObstaclePoint>& obstacle_point_names() {
  static const Names<ObstaclePoint> t{{ObstaclePoint::kNearest, "nearest"}, {ObstaclePoint::kCentroid, "centroid"}};
  return t;
}
const Names<planning::VelocitySaturation>& saturation_names() {
  using V = planning::VelocitySaturation;
  static const Names<V> t{{V::kPerAxis, "per_axis"}, {V::kDirection, "direction"}};
  return t;
}
const Names<ClusteringBackend>& backend_names() {
  static const Names<ClusteringBackend> t{{ClusteringBackend::kFast, "fast"}, {ClusteringBackend::kPcl, "pcl"}};
  return t;
}
const Names<RayCasterKind>& raycaster_names() {
  static const Names<RayCasterKind> t{{RayCasterKind::kEmbree, "embree"}, {RayCasterKind::kBullet, "bullet"}};
  return t;
}

// A choice key on an enum member: CHOICE(apf.supervisor.command, command_names) gives
// the names, the getter and the setter.
#define CHOICE(expr, table)                                                            \
  names_of(table()), [](const Scenario& s) -> Value { return name_of(table(), s.expr); }, \
      [](Scenario& s, const Value& v) { s.expr = value_of(table(), std::get<std::string>(v)); }

// The member a key reads and writes, named once: FIELD(apf.forces.k_rt) gives the
// getter and the setter of Scenario::apf.k_rt.
#define FIELD(expr)                                                            \
  [](const Scenario& s) -> Value { return to_value(s.expr); },                 \
      [](Scenario& s, const Value& v) { assign(s.expr, v); }

struct Builder {
  std::vector<KeySpec> keys;
  std::string section;

  KeySpec& add(KeySpec k) {
    k.section = section;
    keys.push_back(std::move(k));
    return keys.back();
  }
  KeySpec& number(const std::string& key, const std::string& unit, double lo, double hi, bool lo_open,
                  const std::string& meaning, std::function<Value(const Scenario&)> get,
                  std::function<void(Scenario&, const Value&)> set) {
    KeySpec k;
    k.key = key;
    k.kind = Kind::kNumber;
    k.unit = unit;
    k.lo = lo;
    k.hi = hi;
    k.lo_open = lo_open;
    k.meaning = meaning;
    k.get = std::move(get);
    k.set = std::move(set);
    return add(std::move(k));
  }
  KeySpec& integer(const std::string& key, const std::string& unit, double lo, double hi, const std::string& meaning,
                   std::function<Value(const Scenario&)> get, std::function<void(Scenario&, const Value&)> set) {
    KeySpec& k = number(key, unit, lo, hi, false, meaning, std::move(get), std::move(set));
    k.kind = Kind::kInteger;
    return k;
  }
  KeySpec& vec3(const std::string& key, const std::string& unit, double lo, double hi, bool lo_open,
                const std::string& meaning, std::function<Value(const Scenario&)> get,
                std::function<void(Scenario&, const Value&)> set) {
    KeySpec& k = number(key, unit, lo, hi, lo_open, meaning, std::move(get), std::move(set));
    k.kind = Kind::kVec3;
    return k;
  }
  KeySpec& axes(const std::string& key, const std::string& unit, double lo, double hi, bool lo_open,
                const std::string& meaning, std::function<Value(const Scenario&)> get,
                std::function<void(Scenario&, const Value&)> set) {
    KeySpec& k = number(key, unit, lo, hi, lo_open, meaning, std::move(get), std::move(set));
    k.kind = Kind::kAxes;
    return k;
  }
  KeySpec& boolean(const std::string& key, const std::string& meaning, std::function<Value(const Scenario&)> get,
                   std::function<void(Scenario&, const Value&)> set) {
    KeySpec& k = number(key, "", 0, 0, false, meaning, std::move(get), std::move(set));
    k.kind = Kind::kBool;
    return k;
  }
  KeySpec& text(const std::string& key, const std::string& meaning, std::function<Value(const Scenario&)> get,
                std::function<void(Scenario&, const Value&)> set) {
    KeySpec& k = number(key, "", 0, 0, false, meaning, std::move(get), std::move(set));
    k.kind = Kind::kString;
    return k;
  }
  KeySpec& choice(const std::string& key, const std::string& meaning, std::vector<std::string> choices,
                  std::function<Value(const Scenario&)> get, std::function<void(Scenario&, const Value&)> set) {
    KeySpec& k = number(key, "", 0, 0, false, meaning, std::move(get), std::move(set));
    k.kind = Kind::kChoice;
    k.choices = std::move(choices);
    return k;
  }
  KeySpec& custom(const std::string& key, const std::string& type_doc, const std::string& unit,
                  const std::string& default_doc, const std::string& meaning) {
    KeySpec k;
    k.key = key;
    k.kind = Kind::kCustom;
    k.type_doc = type_doc;
    k.unit = unit;
    k.default_doc = default_doc;
    k.meaning = meaning;
    return add(std::move(k));
  }
};

void top_keys(Builder& b) {
  b.custom("name", "string", "", "(required)", "the scenario's name: a run directory name, no path separators, at most 128 bytes");
  b.text("description", "free text", FIELD(description));
  b.integer("seed", "", 0, 9007199254740992.0, "drives every random thing (sensor noise, world.random)", FIELD(seed));
  {
    KeySpec& k = b.number("time_limit", "s", 0.0, 1e6, true, "simulated time limit; default 3 x planned duration + 30",
                          FIELD(time_limit_s));
    k.kind = Kind::kOptionalNumber;
    k.default_doc = "3 T + 30";
  }
}

void uav_keys(Builder& b) {
  b.custom("urdf", "file path", "", "assets/kopterworx/kopterworx.urdf", "the vehicle (URDF, needs a `lidar` link); relative to the scenario file");
  b.vec3("start", "m", -kMaxCoordinate_m, kMaxCoordinate_m, false, "start position; world frame x forward/east, y left/north, z up",
         FIELD(uav.start_W_m))
      .required = true;
  b.number("start_yaw", "rad", -4 * kPi, 4 * kPi, false, "initial heading", FIELD(uav.start_yaw_rad));
  b.vec3("v_max", "m/s", 0.0, 50.0, true, "per-axis velocity limits (TOPP-RA, MPC, APF saturation)",
         FIELD(uav.limits.v_max_mps))
      .required = true;
  b.vec3("a_max", "m/s^2", 0.0, 50.0, true, "per-axis acceleration limits (TOPP-RA, MPC)", FIELD(uav.limits.a_max_mps2))
      .required = true;
  b.choice("yaw", "follow: heading along the commanded horizontal velocity; fixed: start_yaw",
           CHOICE(uav.yaw_mode, yaw_names));
  b.number("yaw_rate_max", "rad/s", 0.0, 100.0, true, "the paper's psi_dot_max (its value is not given)",
           FIELD(uav.yaw_rate_max_radps));
  b.number("yaw_acc_max", "rad/s^2", 0.0, 1000.0, true, "the paper's psi_ddot_max (its value is not given)",
           FIELD(uav.yaw_acc_max_radps2));
}

void mission_keys(Builder& b) {
  b.custom("waypoints", "list of [x, y, z]", "m", "(required)", "one or more, flown in order from start; the last is the goal");
  b.number("goal_tolerance", "m", 0.0, 100.0, true, "the run ends as reached_goal inside this distance",
           FIELD(mission.goal_tolerance_m));
  b.choice("replan", "never: resume at x(t_k + t_o), the paper; after_apf: an extension, re-plan after a long avoidance",
           CHOICE(mission.replan, replan_names));
  b.number("replan_distance", "m", 0.0, 1e4, false,
           "after_apf: re-plan when the APF switches off farther than this from x(t_k + t_o)",
           FIELD(mission.replan_distance_m));
}

void world_keys(Builder& b) {
  b.boolean("ground", "plane z = 0: collides, is seen, is removed before clustering", FIELD(ground));
  b.custom("obstacles", "list of shapes", "m, rad", "[]", "box, cylinder, sphere or mesh, each optionally with `motion`; see \"Scenario files\"");
  b.custom("random", "mapping", "", "none", "generated obstacles; see \"Randomized worlds\"");
}

void sensor_keys(Builder& b) {
  b.boolean("enabled", "false: fly blind (no scans, no APF)", FIELD(sensor.enabled));
  b.number("range_max", "m", 0.0, 1000.0, true, "maximum range", FIELD(sensor.range_max_m));
  b.number("fov_h_deg", "deg", 0.0, 360.0, true, "horizontal field of view, centred on the vehicle's forward axis",
           FIELD(sensor.fov_h_deg));
  b.number("fov_v_deg", "deg", 0.0, 180.0, false, "vertical field of view, symmetric; channels spread evenly over it",
           FIELD(sensor.fov_v_deg));
  b.integer("channels", "", 1, 1024, "laser channels (rings)", FIELD(sensor.channels));
  b.number("azimuth_step_deg", "deg", 0.0, 360.0, true, "horizontal resolution", FIELD(sensor.azimuth_step_deg));
  b.number("rate_hz", "Hz", 0.0, 100.0, true, "scan rate; must divide sim.control_rate_hz", FIELD(sensor.rate_hz));
  b.number("noise_std", "m", 0.0, 10.0, false, "Gaussian range noise (seeded)", FIELD(sensor.noise_std_m));
}

void apf_keys(Builder& b) {
  b.number("k_rt", "", 0.0, 1e9, false, "translational gain (Table I)", FIELD(apf.forces.k_rt));
  b.number("k_rr", "", 0.0, 1e9, false, "rotational gain (Table I; ignored by conventional and khatib)", FIELD(apf.forces.k_rr));
  b.number("d0", "m", 0.0, 1000.0, true, "influence distance (Table I)", FIELD(apf.forces.d0_m));
  b.number("cluster_tolerance", "m", 0.0, 100.0, true, "Euclidean clustering tolerance, c_tolerance (Table I)",
           FIELD(perception.tolerance_m));
  b.number("f_threshold", "", 0.0, 1e9, true, "the APF flies while |F_t| >= this (Table I)", FIELD(apf.forces.f_threshold));
  {
    KeySpec& k = b.number("f_threshold_off", "", 0.0, 1e9, true,
                          "hysteresis (an extension): the APF switches off below this; at most f_threshold",
                          FIELD(apf.f_threshold_off));
    k.kind = Kind::kOptionalNumber;
    k.default_doc = "f_threshold";
    k.resolved = [](const Scenario& s) -> Value { return s.apf.f_threshold_off_value(); };
  }
  b.choice("command", "how F_t becomes motion (see \"The APF supervisor\")", CHOICE(apf.supervisor.command, command_names));
  b.choice("evaluate_at", "the point q of Eqs. 3 and 6", CHOICE(apf.evaluate_at, force_point_names));
  b.choice("obstacle_point", "the point q_o of each cluster in Eqs. 3 and 6", CHOICE(apf.forces.obstacle_point, obstacle_point_names));
  b.number("d_min", "m", 0.0, 10.0, true, "floor on d in the force laws (never NaN)", FIELD(apf.forces.d_min_m));
  b.number("velocity_gain", "(m/s) or m per unit of F_t", 0.0, 1e6, true, "scales F_t in the command; 1 is literal",
           FIELD(apf.supervisor.velocity_gain));
  b.choice("velocity_saturation", "how a velocity command is kept within v_max", CHOICE(apf.supervisor.saturation, saturation_names));
  b.number("min_altitude", "m", 0.0, 1e4, false, "the APF never commands a descent below this height (0: off)",
           FIELD(apf.supervisor.min_altitude_m));
  b.number("k_att", "(m/s)/m", 0.0, 1e6, false, "khatib only: attractive gain", FIELD(apf.supervisor.k_att_per_s));
  b.number("att_max", "m/s", 0.0, 100.0, true, "khatib only: attractive saturation", FIELD(apf.supervisor.att_max_mps));
  b.number("lookahead_s", "s", 0.0, 60.0, false,
           "extension, not the paper: q_o moved along the cluster's tracked velocity by this (0: static)",
           FIELD(apf.lookahead_s));
}

void perception_keys(Builder& b) {
  b.choice("backend", "clustering: fast, or pcl (the reference; same partition, ~250x slower)",
           CHOICE(perception.backend, backend_names));
  b.number("ground_height", "m", 0.0, 100.0, false, "returns below this height are ground and removed",
           FIELD(perception.ground_height_m));
  b.number("voxel", "m", 0.0, 10.0, false, "voxel filter leaf (0: off)", FIELD(perception.voxel_m));
  b.integer("min_points", "", 1, 100000000, "clusters with fewer points are dropped, as PCL does",
            FIELD(perception.min_points));
  b.integer("max_points", "", 1, 100000000, "clusters with more points are dropped; at least min_points",
            FIELD(perception.max_points));
  b.number("track_gate", "m", 0.0, 100.0, true, "tracking: a cluster joins the nearest predicted track within this",
           FIELD(perception.tracking.gate_m));
  b.number("track_accel_std", "m/s^2", 0.0, 1000.0, true, "tracking: the constant-velocity filter's acceleration noise",
           FIELD(perception.tracking.process_accel_mps2));
  b.number("track_centroid_std", "m", 0.0, 100.0, true, "tracking: centroid measurement noise",
           FIELD(perception.tracking.measurement_std_m));
  b.integer("track_max_misses", "scans", 0, 1000, "tracking: scans a track survives without a cluster",
            FIELD(perception.tracking.max_misses));
}

void sim_keys(Builder& b) {
  b.number("physics_rate_hz", "Hz", 0.0, 100000.0, true, "Bullet step rate; an integer multiple of control_rate_hz",
           FIELD(sim.physics_rate_hz));
  b.number("control_rate_hz", "Hz", 0.0, 10000.0, true, "MPC, position loop, APF supervisor, log rate",
           FIELD(sim.control_rate_hz));
  b.choice("raycaster", "LiDAR back end: embree, or bullet (the reference; same hits within 1 cm)",
           CHOICE(sim.raycaster, raycaster_names));
}

void mpc_keys(Builder& b) {
  b.integer("horizon", "steps", 2, 200, "the first dt_first, the rest dt_rest", FIELD(mpc.horizon));
  b.number("dt_first", "s", 0.0, 1.0, true, "first step; must equal 1 / sim.control_rate_hz", FIELD(mpc.dt_first_s));
  b.number("dt_rest", "s", 0.0, 5.0, true, "the other steps", FIELD(mpc.dt_rest_s));
  b.axes("q_position", "1/m^2", 0.0, 1e9, true, "Sec. III-E's Q on position error", FIELD(mpc.q_position));
  b.axes("q_velocity", "s^2/m^2", 0.0, 1e9, false,
         "Sec. III-E's Q on velocity (the reference velocity is 0: a damping weight)", FIELD(mpc.q_velocity));
  b.axes("q_acceleration", "s^4/m^2", 0.0, 1e9, false, "Sec. III-E's Q on acceleration", FIELD(mpc.q_acceleration));
  b.axes("q_jerk", "s^6/m^2", 0.0, 1e9, false, "Sec. III-E's Q on jerk", FIELD(mpc.q_jerk));
  b.axes("p_snap", "s^8/m^2", 0.0, 1e9, true, "Sec. III-E's P on snap (the input), per dt_rest step", FIELD(mpc.p_snap))
      .alias = "r_snap";
  b.vec3("j_max", "m/s^3", 0.0, 1e4, true, "hard jerk limits", FIELD(mpc.j_max_mps3));
  b.vec3("s_max", "m/s^4", 0.0, 1e5, true, "hard snap limits", FIELD(mpc.s_max_mps4));
}

std::vector<KeySpec> build() {
  Builder b;
  b.section = "";
  top_keys(b);
  b.section = "uav";
  uav_keys(b);
  b.section = "mission";
  mission_keys(b);
  b.section = "world";
  world_keys(b);
  b.section = "sensor";
  sensor_keys(b);
  b.section = "apf";
  apf_keys(b);
  b.section = "perception";
  perception_keys(b);
  b.section = "sim";
  sim_keys(b);
  b.section = "mpc";
  mpc_keys(b);
  return b.keys;
}

#undef FIELD
#undef CHOICE

std::string range_doc(const KeySpec& k) {
  using detail::fmt;
  switch (k.kind) {
    case Kind::kNumber:
    case Kind::kOptionalNumber:
    case Kind::kVec3:
    case Kind::kAxes:
      return std::string(k.lo_open ? "(" : "[") + fmt(k.lo) + ", " + fmt(k.hi) + "]";
    case Kind::kInteger:
      return "[" + fmt(k.lo) + ", " + fmt(k.hi) + "]";
    case Kind::kChoice: {
      std::string s;
      for (size_t i = 0; i < k.choices.size(); ++i) s += (i ? " \\| " : "") + k.choices[i];
      return s;
    }
    default:
      return "";
  }
}

std::string type_doc(const KeySpec& k) {
  switch (k.kind) {
    case Kind::kNumber: return "number";
    case Kind::kOptionalNumber: return "number (optional)";
    case Kind::kInteger: return "integer";
    case Kind::kBool: return "boolean";
    case Kind::kString: return "string";
    case Kind::kChoice: return "choice";
    case Kind::kVec3: return "[x, y, z]";
    case Kind::kAxes: return "number or [x, y, z]";
    case Kind::kCustom: return k.type_doc;
  }
  return "";
}

std::string default_doc(const KeySpec& k) {
  using detail::fmt;
  if (k.required) return "(required)";
  if (!k.default_doc.empty()) return k.default_doc;
  static const Scenario defaults{};
  const Value v = k.get(defaults);
  if (const double* d = std::get_if<double>(&v)) return fmt(*d);
  if (const std::int64_t* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const std::string* s = std::get_if<std::string>(&v)) return s->empty() ? "\"\"" : *s;
  if (const Vec3* p = std::get_if<Vec3>(&v); p != nullptr && k.kind == Kind::kAxes && axes_equal(*p)) {
    return fmt(p->x());
  }
  if (const Vec3* p = std::get_if<Vec3>(&v)) return "[" + fmt(p->x()) + ", " + fmt(p->y()) + ", " + fmt(p->z()) + "]";
  return "none";
}

}  // namespace

const std::vector<KeySpec>& scenario_keys() {
  static const std::vector<KeySpec> keys = build();
  return keys;
}

std::vector<const KeySpec*> section_keys(const std::string& section) {
  std::vector<const KeySpec*> out;
  for (const KeySpec& k : scenario_keys()) {
    if (k.section == section) out.push_back(&k);
  }
  return out;
}

std::string schema_markdown() {
  std::ostringstream o;
  o << "| key | type | unit | default | range | meaning |\n";
  o << "|---|---|---|---|---|---|\n";
  for (const KeySpec& k : scenario_keys()) {
    o << "| `" << k.path() << "` | " << type_doc(k) << " | " << k.unit << " | " << default_doc(k) << " | "
      << range_doc(k) << " | " << k.meaning;
    if (!k.alias.empty()) o << " (its older name `" << k.alias << "` is still read)";
    o << " |\n";
  }
  return o.str();
}

std::string schema_reference_markdown() {
  return schema_markdown() +
         "\n**Rotor constants:** `rotors.yaml` beside the `uav.urdf` file holds what URDF cannot express. It is "
         "read with the same checks as a scenario file:\n\n" +
         rotor_schema_markdown();
}

}  // namespace apfsim::scenario
