#include "app/flight.hpp"

#include "app/flight_stack.hpp"
#include "app/json.hpp"
#include "app/sensing.hpp"
#include "sim/clearance.hpp"
#include "sim/physics_world.hpp"
#include "sim/vehicle_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace apfsim::app {

bool parse_method(const std::string& s, Method* out) {
  if (s == "modified") *out = Method::kModified;
  else if (s == "conventional") *out = Method::kConventional;
  else if (s == "khatib") *out = Method::kKhatib;
  else return false;
  return true;
}

bool parse_fault(const std::string& text, FaultInjection* out, std::string* err) {
  const size_t at = text.find('@');
  const std::string kind = text.substr(0, at);
  FaultInjection f;
  if (kind == "state") f.kind = FaultInjection::Kind::kVehicleState;
  else if (kind == "reference") f.kind = FaultInjection::Kind::kReference;
  else if (kind == "attitude") f.kind = FaultInjection::Kind::kAttitude;
  else {
    *err = "'" + text + "': the kind must be state, reference or attitude (KIND@SECONDS)";
    return false;
  }
  if (at == std::string::npos) {
    *err = "'" + text + "': missing @SECONDS (KIND@SECONDS, e.g. state@2.5)";
    return false;
  }
  const std::string num = text.substr(at + 1);
  char* end = nullptr;
  const double t = num.empty() ? std::nan("") : std::strtod(num.c_str(), &end);
  if (num.empty() || end != num.c_str() + num.size() || !std::isfinite(t) || t < 0.0) {
    *err = "'" + text + "': the time must be a finite number of seconds >= 0";
    return false;
  }
  f.at_s = t;
  *out = f;
  return true;
}

std::string method_name(Method m) {
  switch (m) {
    case Method::kModified: return "modified";
    case Method::kConventional: return "conventional";
    case Method::kKhatib: return "khatib";
  }
  return "?";
}

Status plan_scenario(const scenario::Scenario& s, planning::Trajectory* out) {
  std::vector<Vec3> points{s.uav.start_W_m};
  points.insert(points.end(), s.mission.waypoints_W_m.begin(), s.mission.waypoints_W_m.end());
  return planning::plan_time_optimal(points, s.uav.limits, planning::ToppraOptions{}, out);
}

namespace {

// Control ticks between evaluations of the distance to the planned path.
constexpr int kDeviationEvery = 5;

planning::ApfParams apf_params(const scenario::Scenario& s, Method m) {
  planning::ApfParams p;
  p.k_rt = s.apf.k_rt;
  p.k_rr = (m == Method::kModified) ? s.apf.k_rr : 0.0;  // conventional and khatib: translational only
  p.d0_m = s.apf.d0_m;
  p.f_threshold = s.apf.f_threshold;
  p.d_min_m = s.apf.d_min_m;
  p.obstacle_point = s.apf.obstacle_point == "centroid" ? planning::ApfParams::ObstaclePoint::kCentroid
                                                        : planning::ApfParams::ObstaclePoint::kNearest;
  return p;
}

Vec3 rpy_of(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return Vec3(roll, pitch, yaw);
}

}  // namespace

Vec3 saturate_velocity(const Vec3& v_W_mps, const Vec3& v_max_mps, bool keep_direction) {
  if (!keep_direction) return v_W_mps.cwiseMax(-v_max_mps).cwiseMin(v_max_mps);
  double scale = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(v_W_mps[i]) > v_max_mps[i]) scale = std::min(scale, v_max_mps[i] / std::abs(v_W_mps[i]));
  }
  return scale * v_W_mps;
}

namespace {

bool finite_state(const VehicleState& s) {
  return s.p_W_m.allFinite() && s.v_W_mps.allFinite() && s.q_WB.coeffs().allFinite() && s.w_B_radps.allFinite();
}

// Heading of the planned trajectory at time t: its horizontal velocity
// direction; where that is zero (at rest at the ends), the direction from
// the vehicle to the next waypoint not yet reached along the path.
class HeadingSource {
 public:
  HeadingSource(const scenario::Scenario& s, const planning::Trajectory& traj) : traj_(traj) {
    points_.push_back(s.uav.start_W_m);
    points_.insert(points_.end(), s.mission.waypoints_W_m.begin(), s.mission.waypoints_W_m.end());
    double acc = 0;
    chord_.push_back(0);
    for (size_t i = 1; i < points_.size(); ++i) {
      acc += (points_[i] - points_[i - 1]).norm();
      chord_.push_back(acc);
    }
  }
  double operator()(const TrajectoryPoint& tp, const Vec3& q_W_m) const {
    const double t_s = tp.t_s;
    const Vec2 vxy = tp.v_W_mps.head<2>();
    if (vxy.norm() > 1e-3) return std::atan2(vxy.y(), vxy.x());
    const double s = (t_s >= traj_.duration_s()) ? chord_.back() + 1 : traj_.s_at(t_s);
    size_t k = points_.size() - 1;
    for (size_t i = 1; i < points_.size(); ++i) {
      if (chord_[i] > s + 1e-9) {
        k = i;
        break;
      }
    }
    const Vec2 d = (points_[k] - q_W_m).head<2>();
    if (d.norm() < 1e-6) return last_;
    last_ = std::atan2(d.y(), d.x());
    return last_;
  }

 private:
  const planning::Trajectory& traj_;
  std::vector<Vec3> points_;
  std::vector<double> chord_;
  mutable double last_ = 0.0;
};

}  // namespace

Status run_flight(const scenario::Scenario& s, const RunOptions& options, RunResult* out) {
  const auto wall_start = std::chrono::steady_clock::now();
  *out = RunResult{};
  RunSummary& sum = out->summary;
  sum.scenario = s.name;
  sum.method = method_name(options.method);
  sum.seed = s.seed;

  // Plan.
  if (Status st = plan_scenario(s, &out->trajectory); !st.ok()) {
    return Status::Error(st.code, s.path + ": mission.waypoints: planning failed: " + st.message);
  }
  const planning::Trajectory& traj = out->trajectory;
  sum.planned_duration_s = traj.duration_s();
  sum.planned_length_m = traj.path().arc_length_m();
  out->planned_samples = traj.sample_uniform(s.sim.control_rate_hz);
  const double time_limit = s.time_limit_s ? *s.time_limit_s : 3.0 * traj.duration_s() + 30.0;
  out->resolved_time_limit_s = time_limit;
  sum.time_limit_s = time_limit;

  // Vehicle and world.
  sim::VehicleModel vehicle;
  if (Status st = sim::load_vehicle_model(s.uav.urdf, &vehicle); !st.ok()) {
    return Status::Error(st.code, s.path + ": uav.urdf: " + st.message);
  }
  const WorldGeometry world = s.world();
  sim::PhysicsConfig pc;
  pc.rate_hz = s.sim.physics_rate_hz;
  sim::PhysicsWorld physics(vehicle, world, pc);
  physics.reset(s.uav.start_W_m, s.uav.start_yaw_rad);

  std::unique_ptr<Sensing> sensing;
  if (s.sensor.enabled) {
    if (Status st = Sensing::create(s, &physics, &sensing); !st.ok()) {
      return Status::Error(st.code, s.path + ": " + st.message);
    }
  }

  FlightStack stack;
  if (Status st = stack.configure(s, vehicle.params); !st.ok()) {
    return Status::Error(st.code, s.path + ": " + st.message);
  }
  stack.reset(physics.state(), s.uav.start_yaw_rad);

  const planning::ApfParams apf = apf_params(s, options.method);
  const HeadingSource heading(s, traj);
  const Vec3 goal = s.goal_W_m();
  const double dt_c = 1.0 / s.sim.control_rate_hz;
  const int substeps = static_cast<int>(std::lround(s.sim.physics_rate_hz / s.sim.control_rate_hz));
  const int scan_every = sensing ? static_cast<int>(std::lround(s.sim.control_rate_hz / s.sensor.rate_hz)) : 0;
  const long max_ticks = static_cast<long>(std::ceil(time_limit / dt_c));
  const Mat3 R_BS = Mat3::Identity();  // lidar link axes = body axes

  std::vector<PerceivedObstacle> obstacles;
  double min_clearance = std::numeric_limits<double>::infinity();
  double perception_s = 0.0;
  bool was_active = false;
  Vec3 prev_p = s.uav.start_W_m;
  out->log.reserve(static_cast<size_t>(std::min<long>(max_ticks + 1, 2'000'000)));
  sum.status = "timeout";

  const bool saturate_direction = s.apf.velocity_saturation == "direction";
  using Fault = FaultInjection::Kind;
  bool fault_pending = options.fault.kind != Fault::kNone;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  for (long k = 0; k <= max_ticks; ++k) {
    const double t = k * dt_c;
    const bool fault_now = fault_pending && t >= options.fault.at_s - 1e-9;
    if (fault_now) fault_pending = false;
    const VehicleState x = physics.state();
    if (!finite_state(x)) {
      sum.status = "diverged";
      sum.message = "non-finite vehicle state at t = " + std::to_string(t) + " s";
      break;
    }

    // Perception at the sensor rate, from the moving vehicle.
    if (sensing && k % scan_every == 0) {
      const auto t0 = std::chrono::steady_clock::now();
      const Mat3 R_WB = x.q_WB.toRotationMatrix();
      const Vec3 p_lidar = x.p_W_m + R_WB * vehicle.params.p_B_lidar_m;
      obstacles = sensing->scan(p_lidar, R_WB * R_BS);
      perception_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (options.on_cloud) options.on_cloud(sum.scans, t, sensing->last_scan().points_W_m);
      ++sum.scans;
    }

    // APF supervisor.
    LogRow row;
    row.t_s = t;
    const TrajectoryPoint planned_now = traj.sample(t);
    const double phi = heading(planned_now, x.p_W_m);
    const planning::ApfForces f = planning::compute_repulsive_forces(x.p_W_m, phi, obstacles, apf);
    row.f_rt = f.f_rt;
    row.f_rr = f.f_rr;
    row.f_t = f.f_t;
    row.f_t_norm = f.f_t.norm();
    row.phi_rad = phi;
    row.clusters = static_cast<int>(obstacles.size());

    Vec3 v_cmd = Vec3::Zero();
    bool active = false;
    if (options.method == Method::kKhatib) {
      // Classic APF: the field alone flies the vehicle.
      active = true;
      v_cmd = planning::attractive_force(x.p_W_m, goal, s.apf.k_att, s.apf.att_max_mps) + f.f_t;
    } else {
      active = planning::apf_active(f, apf);
      v_cmd = f.f_t;
    }
    row.apf_active = active;
    if (active) {
      // F_t as a velocity command (m/s), saturated at v_max.
      v_cmd = saturate_velocity(s.apf.velocity_gain * v_cmd, s.uav.limits.v_max_mps, saturate_direction);
      // Altitude floor: the ground is removed from the clusters, so nothing
      // in the field stops a descent. Below min_altitude (or about to cross
      // it within 1 s) the commanded descent rate is limited to reach the
      // floor, never to pass it.
      if (s.ground && v_cmd.z() < 0.0) {
        const double room_m = stack.setpoint().p_W_m.z() - s.apf.min_altitude_m;
        v_cmd.z() = std::max(v_cmd.z(), std::min(0.0, room_m / 1.0));
      }
      stack.set_velocity_reference(v_cmd);
      if (!was_active) ++sum.apf_activations;
      sum.apf_active_s += dt_c;
    } else {
      stack.set_trajectory_reference(&traj, t);
    }
    if (fault_now && options.fault.kind == Fault::kReference) {
      stack.set_velocity_reference(Vec3(kNaN, 0.0, 0.0));
    }
    was_active = active;

    // MPC tick (100 Hz) and the PID cascade over the physics substeps.
    const Status mpc_status = stack.tick_mpc(x);
    row.mpc_status = static_cast<int>(mpc_status.code);
    const TrajectoryPoint& sp = stack.setpoint();
    row.sp_p_W_m = sp.p_W_m;
    row.sp_v_W_mps = sp.v_W_mps;
    row.sp_a_W_mps2 = sp.a_W_mps2;
    row.plan_p_W_m = planned_now.p_W_m;
    row.p_W_m = x.p_W_m;
    row.v_W_mps = x.v_W_mps;
    row.rpy_rad = rpy_of(x.q_WB);

    // Metrics of this tick.
    if (!world.obstacles.empty()) {
      const double c = sim::distance_to_obstacles_m(world, x.p_W_m);
      min_clearance = std::min(min_clearance, c);
      row.clearance_m = c;
    } else {
      row.clearance_m = -1;
    }
    // Deviation from the planned path, at 20 Hz (the nearest-point search
    // is the costliest part of the metrics; 5 cm of travel at 1 m/s).
    if (k % kDeviationEvery == 0) {
      sum.max_deviation_m = std::max(sum.max_deviation_m, traj.path().distance_to_path_m(x.p_W_m));
    }
    sum.path_length_m += (x.p_W_m - prev_p).norm();
    prev_p = x.p_W_m;
    if (k % static_cast<long>(std::lround(s.sim.control_rate_hz)) == 0) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = x.q_WB.toRotationMatrix();
      X.translation() = x.p_W_m;
      out->pose_history.push_back(X);
    }
    out->log.push_back(row);
    sum.sim_time_s = t;

    if (mpc_status.code == Status::Code::kNonFinite || !sp.p_W_m.allFinite() || !sp.v_W_mps.allFinite()) {
      sum.status = "diverged";
      sum.message = "non-finite setpoint at t = " + std::to_string(t) + " s: " +
                    (mpc_status.ok() ? std::string("mpc: non-finite output") : mpc_status.message);
      break;
    }
    if ((x.p_W_m - goal).norm() <= s.mission.goal_tolerance_m) {
      sum.status = "reached_goal";
      sum.reached_goal = true;
      sum.time_to_goal_s = t;
      break;
    }
    if (options.interrupt && options.interrupt->load()) {
      sum.status = "interrupted";
      sum.message = "interrupted by a signal";
      break;
    }
    if (k == max_ticks) break;

    if (fault_now && options.fault.kind == Fault::kVehicleState) {
      physics.set_velocity(Vec3(kNaN, kNaN, kNaN), x.w_B_radps);
    }
    bool collided = false, attitude_diverged = false;
    for (int i = 0; i < substeps; ++i) {
      VehicleState xi = physics.state();
      if (fault_now && i == 0 && options.fault.kind == Fault::kAttitude) xi.w_B_radps.x() = kNaN;
      const Status att = stack.tick_attitude(xi, physics.dt_s());
      if (att.code == Status::Code::kNonFinite && finite_state(xi)) {
        // A finite state in, a non-finite demand out: the controller itself.
        sum.message = "non-finite attitude control at t = " + std::to_string(physics.time_s()) + " s: " + att.message;
        attitude_diverged = true;
        break;
      }
      if (!finite_state(xi)) {
        sum.message = "non-finite vehicle state at t = " + std::to_string(physics.time_s()) + " s (attitude loop: " +
                      att.message + ")";
        attitude_diverged = true;
        break;
      }
      physics.set_rotor_commands(stack.rotor_commands_N());
      physics.step();
      const sim::ContactInfo ci = physics.contact();
      if (ci.in_contact) {
        collided = true;
        sum.collision_obstacle = ci.obstacle_index;
        break;
      }
    }
    if (attitude_diverged) {
      sum.status = "diverged";
      sum.sim_time_s = physics.time_s();
      break;
    }
    if (collided) {
      sum.status = "collision";
      sum.collided = true;
      const VehicleState xc = physics.state();
      sum.sim_time_s = physics.time_s();
      sum.path_length_m += (xc.p_W_m - prev_p).norm();
      prev_p = xc.p_W_m;
      sum.message = sum.collision_obstacle == -1
                        ? std::string("hit the ground")
                        : "hit world.obstacles[" + std::to_string(sum.collision_obstacle) + "]";
      break;
    }
  }

  sum.final_distance_m = (prev_p - goal).norm();
  if (!world.obstacles.empty() && std::isfinite(min_clearance)) sum.min_clearance_m = min_clearance;
  if (sum.scans > 0) sum.perception_ms_per_scan = 1e3 * perception_s / sum.scans;
  if (sensing) out->last_cloud = sensing->last_scan().points_W_m;

  // Returned to the trajectory: after the last APF deactivation, within
  // 0.5 m of the planned path for at least 2 s before the end of the run.
  {
    long last_off = -1;
    for (long i = 1; i < static_cast<long>(out->log.size()); ++i) {
      if (out->log[i - 1].apf_active && !out->log[i].apf_active) last_off = i;
    }
    if (last_off >= 0 && sum.apf_activations > 0) {
      double run_s = 0.0, best = 0.0;
      for (size_t i = static_cast<size_t>(last_off); i < out->log.size(); i += kDeviationEvery) {
        if (traj.path().distance_to_path_m(out->log[i].p_W_m) <= 0.5) {
          run_s += kDeviationEvery * dt_c;
          best = std::max(best, run_s);
        } else {
          run_s = 0.0;
        }
      }
      sum.returned_to_trajectory = best >= 2.0;
    }
  }
  sum.oscillation = detect_oscillation(out->log, s, dt_c, &sum.approach_reversals);

  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  sum.real_time_factor = sum.wall_time_s > 0 ? sum.sim_time_s / sum.wall_time_s : 0.0;
  return Status::Ok();
}

}  // namespace apfsim::app
