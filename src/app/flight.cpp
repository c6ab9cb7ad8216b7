#include "app/flight.hpp"

#include "app/flight_stack.hpp"
#include "app/run_metrics.hpp"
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

const char* run_status_name(RunStatus s) {
  switch (s) {
    case RunStatus::kReachedGoal: return "reached_goal";
    case RunStatus::kCollision: return "collision";
    case RunStatus::kTimeout: return "timeout";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kInterrupted: return "interrupted";
  }
  return "?";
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
  return planning::plan_time_optimal(s.route_W_m(), s.uav.limits, planning::ToppraOptions{}, out);
}

namespace {

planning::ApfParams apf_params(const scenario::Scenario& s, Method m) {
  planning::ApfParams p = s.apf.forces;
  if (m != Method::kModified) p.k_rr = 0.0;  // conventional and khatib: translational only
  return p;
}

planning::SupervisorConfig supervisor_config(const scenario::Scenario& s, Method m) {
  planning::SupervisorConfig c;
  c.command = s.apf.command;
  c.velocity_gain = s.apf.velocity_gain;
  c.saturation = s.apf.velocity_saturation;
  c.v_max_mps = s.uav.limits.v_max_mps;
  c.f_threshold = s.apf.forces.f_threshold;
  c.f_threshold_off = s.apf.f_threshold_off_value();
  c.ground = s.ground;
  c.min_altitude_m = s.apf.min_altitude_m;
  c.attraction = m == Method::kKhatib;
  c.k_att_per_s = s.apf.k_att;
  c.att_max_mps = s.apf.att_max_mps;
  return c;
}

Vec3 rpy_of(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return Vec3(roll, pitch, yaw);
}

}  // namespace

namespace {

bool finite_state(const VehicleState& s) {
  return s.p_W_m.allFinite() && s.v_W_mps.allFinite() && s.q_WB.coeffs().allFinite() && s.w_B_radps.allFinite();
}

}  // namespace

Status run_flight(const scenario::Scenario& s, const RunOptions& options, RunResult* out) {
  const auto wall_start = std::chrono::steady_clock::now();
  *out = RunResult{};
  RunSummary& sum = out->summary;
  sum.scenario = s.name;
  sum.method = options.method;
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
  if (Status st = sim::load_vehicle_model(s.uav.urdf, s.uav.rotors, &vehicle); !st.ok()) {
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
  planning::TrajectoryHeading heading(traj, s.route_W_m());
  planning::ApfSupervisor supervisor;
  if (Status st = supervisor.configure(supervisor_config(s, options.method), &traj, stack.reference_offsets_s());
      !st.ok()) {
    return Status::Error(st.code, s.path + ": apf: " + st.message);
  }
  std::vector<Vec3> reference;
  const Vec3 goal = s.goal_W_m();
  const double dt_c = 1.0 / s.sim.control_rate_hz;
  const int substeps = static_cast<int>(std::lround(s.sim.physics_rate_hz / s.sim.control_rate_hz));
  const int scan_every = sensing ? static_cast<int>(std::lround(s.sim.control_rate_hz / s.sensor.rate_hz)) : 0;
  const long max_ticks = static_cast<long>(std::ceil(time_limit / dt_c));
  const Mat3 R_BS = Mat3::Identity();  // lidar link axes = body axes

  std::vector<PerceivedObstacle> obstacles;
  RunMetricsConfig mc;
  mc.start_W_m = s.uav.start_W_m;
  mc.goal_W_m = goal;
  mc.goal_tolerance_m = s.mission.goal_tolerance_m;
  mc.dt_s = dt_c;
  mc.distance_to_path_m = [&traj](const Vec3& p) { return traj.path().distance_to_path_m(p); };
  RunMetrics metrics(mc);
  double perception_s = 0.0;
  out->log.reserve(static_cast<size_t>(std::min<long>(max_ticks + 1, 2'000'000)));
  sum.status = RunStatus::kTimeout;

  using Fault = FaultInjection::Kind;
  bool fault_pending = options.fault.kind != Fault::kNone;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  for (long k = 0; k <= max_ticks; ++k) {
    const double t = k * dt_c;
    const bool fault_now = fault_pending && t >= options.fault.at_s - 1e-9;
    if (fault_now) fault_pending = false;
    const VehicleState x = physics.state();
    if (!finite_state(x)) {
      sum.status = RunStatus::kDiverged;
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

    // APF supervisor: the forces at the point the cloud is seen from (or
    // the centre of mass, apf.evaluate_at), the switch and the reference.
    LogRow row;
    row.t_s = t;
    const TrajectoryPoint planned_now = traj.sample(t);
    const double phi = heading(planned_now, x.p_W_m);
    const Vec3 q_apf = s.apf.evaluate_at == scenario::ForcePoint::kCentreOfMass
                           ? x.p_W_m
                           : Vec3(x.p_W_m + x.q_WB.toRotationMatrix() * vehicle.params.p_B_lidar_m);
    const planning::ApfForces f = planning::compute_repulsive_forces(q_apf, phi, obstacles, apf);
    row.f_rt = f.f_rt;
    row.f_rr = f.f_rr;
    row.f_t = f.f_t;
    row.f_t_norm = f.f_t.norm();
    row.phi_rad = phi;
    row.clusters = static_cast<int>(obstacles.size());

    planning::SupervisorInput sin;
    sin.t_s = t;
    sin.q_W_m = x.p_W_m;
    sin.p_virtual_W_m = stack.setpoint().p_W_m;
    sin.forces = f;
    sin.goal_W_m = goal;
    const planning::SupervisorTick& decision = supervisor.tick(sin, &reference);
    row.apf_active = decision.active;
    if (fault_now && options.fault.kind == Fault::kReference) reference[0].x() = kNaN;
    stack.set_reference(reference);

    // MPC tick (100 Hz) and the PID cascade over the physics substeps.
    const Status mpc_status = stack.tick_mpc(x);
    row.mpc_status = static_cast<int>(mpc_status.code);
    const TrajectoryPoint& sp = stack.setpoint();
    row.sp_p_W_m = sp.p_W_m;
    row.sp_v_W_mps = sp.v_W_mps;
    row.sp_a_W_mps2 = sp.a_W_mps2;
    row.sp_yaw_rad = sp.yaw_rad;
    row.plan_p_W_m = planned_now.p_W_m;
    row.p_W_m = x.p_W_m;
    row.v_W_mps = x.v_W_mps;
    row.rpy_rad = rpy_of(x.q_WB);

    // Metrics of this tick.
    row.clearance_m = world.obstacles.empty() ? -1.0 : sim::distance_to_obstacles_m(world, x.p_W_m);
    MetricSample ms;
    ms.t_s = t;
    ms.p_W_m = x.p_W_m;
    ms.v_W_mps = x.v_W_mps;
    ms.apf_active = decision.active;
    if (!world.obstacles.empty()) ms.clearance_m = row.clearance_m;
    metrics.add(ms);
    if (k % static_cast<long>(std::lround(s.sim.control_rate_hz)) == 0) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = x.q_WB.toRotationMatrix();
      X.translation() = x.p_W_m;
      out->pose_history.push_back(X);
    }
    out->log.push_back(row);
    sum.sim_time_s = t;

    if (mpc_status.code == Status::Code::kNonFinite || !sp.p_W_m.allFinite() || !sp.v_W_mps.allFinite()) {
      sum.status = RunStatus::kDiverged;
      sum.message = "non-finite setpoint at t = " + std::to_string(t) + " s: " +
                    (mpc_status.ok() ? std::string("mpc: non-finite output") : mpc_status.message);
      break;
    }
    if ((x.p_W_m - goal).norm() <= s.mission.goal_tolerance_m) {
      sum.status = RunStatus::kReachedGoal;
      sum.reached_goal = true;
      sum.time_to_goal_s = t;
      break;
    }
    if (options.interrupt && options.interrupt->load()) {
      sum.status = RunStatus::kInterrupted;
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
      sum.status = RunStatus::kDiverged;
      sum.sim_time_s = physics.time_s();
      break;
    }
    if (collided) {
      sum.status = RunStatus::kCollision;
      sum.collided = true;
      const VehicleState xc = physics.state();
      sum.sim_time_s = physics.time_s();
      metrics.add_final_point(xc.p_W_m);
      sum.message = sum.collision_obstacle == -1
                        ? std::string("hit the ground")
                        : "hit world.obstacles[" + std::to_string(sum.collision_obstacle) + "]";
      break;
    }
  }

  sum.final_distance_m = metrics.final_distance_m();
  sum.path_length_m = metrics.path_length_m();
  sum.min_clearance_m = metrics.min_clearance_m();
  sum.max_deviation_m = metrics.max_deviation_m();
  sum.apf_activations = metrics.apf_activations();
  sum.apf_active_s = metrics.apf_active_s();
  sum.returned_to_trajectory = metrics.returned_to_trajectory();
  sum.oscillation = metrics.oscillation();
  sum.approach_reversals = metrics.approach_reversals();
  if (sum.scans > 0) sum.perception_ms_per_scan = 1e3 * perception_s / sum.scans;
  if (sensing) out->last_cloud = sensing->last_scan().points_W_m;

  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  sum.real_time_factor = sum.wall_time_s > 0 ? sum.sim_time_s / sum.wall_time_s : 0.0;
  return Status::Ok();
}

}  // namespace apfsim::app
