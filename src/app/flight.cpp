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
#include <memory>
#include <optional>

namespace apfsim::app {

Status plan_scenario(const scenario::Scenario& s, planning::Trajectory* out) {
  return planning::plan_time_optimal(s.route_W_m(), s.uav.limits, planning::ToppraOptions{}, out);
}

namespace {

// The scenario's supervisor section, with the members other sections decide
// (the attraction is the khatib method's own: planning/method/apf_method.cpp).
planning::SupervisorConfig supervisor_config(const scenario::Scenario& s) {
  planning::SupervisorConfig c = s.apf.supervisor;
  c.v_max_mps = s.uav.limits.v_max_mps;
  c.f_threshold = s.apf.forces.f_threshold;
  c.f_threshold_off = s.apf.f_threshold_off_value();
  c.ground = s.ground;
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

namespace {

using Fault = FaultInjection::Kind;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One run: set up once (plan, vehicle, world, sensing, flight stack,
// supervisor), then one tick per control period until the run ends.
class FlightLoop {
 public:
  FlightLoop(const scenario::Scenario& s, const RunOptions& options, RunResult* out)
      : s_(s), options_(options), out_(out), sum_(out->summary) {}

  Status setup();
  void run();
  void finish();

 private:
  enum class Next { kContinue, kStop };

  Status plan();
  // Every 10th point of traj.sample_uniform(control rate) and its end, without keeping the rest.
  void planned_path(const planning::Trajectory& traj);
  Status build_world();
  Status configure_controllers();
  RunMetricsConfig metrics_config() const;
  Next tick(long k);
  void perceive(long k, double t, const VehicleState& x);
  // The forces at the point the cloud is seen from (or the centre of mass,
  // apf.evaluate_at), the supervisor's switch and the MPC reference.
  bool supervise(double t, const VehicleState& x, bool fault_now, LogRow* row);
  planning::MethodContext method_context() const;
  // The observation the method sees this tick.
  const planning::MethodObservation& observe(double t, const VehicleState& x, const TrajectoryPoint& planned,
                                             double phi);
  void log_tick(long k, double t, const VehicleState& x, const TrajectoryPoint& planned, bool active,
                const Status& mpc_status, LogRow* row);
  // Diverged, reached the goal, interrupted, or out of time: kStop.
  Next check_end(long k, double t, const VehicleState& x, const Status& mpc_status);
  // The PID cascade over the physics substeps of one control period.
  Next step_physics(const VehicleState& x, bool fault_now);
  // The supervisor re-planned this tick: the heading follows the new plan, the run records it.
  void adopt_replan(const planning::SupervisorTick& decision);

  const scenario::Scenario& s_;
  const RunOptions& options_;
  RunResult* out_;
  RunSummary& sum_;
  std::chrono::steady_clock::time_point wall_start_ = std::chrono::steady_clock::now();

  sim::VehicleModel vehicle_;
  WorldGeometry world_;
  std::unique_ptr<sim::PhysicsWorld> physics_;
  std::unique_ptr<Sensing> sensing_;
  FlightStack stack_;
  std::unique_ptr<planning::AvoidanceMethod> method_;  // the --method, from the registry
  planning::MethodObservation obs_;
  std::vector<Vec3> route_;  // start followed by the waypoints
  std::optional<planning::TrajectoryHeading> heading_;
  planning::ApfSupervisor supervisor_;
  planning::Replanner replanner_;  // mission.replan (never: only watches the waypoints)
  std::optional<RunMetrics> metrics_;
  BoundedSeries series_;
  std::optional<sim::ClearanceIndex> clearance_;  // over world_

  std::vector<Vec3> reference_;
  std::vector<PerceivedObstacle> obstacles_;
  Vec3 goal_ = Vec3::Zero();
  double dt_c_ = 0.01;
  int substeps_ = 1;
  int scan_every_ = 0;
  long max_ticks_ = 0;
  bool moving_ = false;          // the world has moving obstacles: obstacles.csv
  long obstacle_log_every_ = 10;  // ticks between obstacles.csv rows (10 Hz)
  double perception_s_ = 0.0;
  std::vector<float> scan_s_;  // each scan's wall time, for the median (4 bytes a scan)
  bool fault_pending_ = false;
  const Mat3 R_BS_ = Mat3::Identity();  // lidar link axes = body axes
};

Status FlightLoop::plan() {
  if (Status st = plan_scenario(s_, &out_->trajectory); !st.ok()) {
    return Status::Error(st.code, s_.path + ": mission.waypoints: planning failed: " + st.message);
  }
  const planning::Trajectory& traj = out_->trajectory;
  sum_.planned_duration_s = traj.duration_s();
  sum_.planned_length_m = traj.path().arc_length_m();
  planned_path(traj);
  const double time_limit = s_.time_limit_s ? *s_.time_limit_s : 3.0 * traj.duration_s() + 30.0;
  out_->resolved_time_limit_s = time_limit;
  sum_.time_limit_s = time_limit;
  return Status::Ok();
}

void FlightLoop::planned_path(const planning::Trajectory& traj) {
  // Every 10th point of the control-rate grid, and the end.
  for (const auto& p : traj.sample_uniform(s_.sim.control_rate_hz, 10)) out_->planned_path_W_m.push_back(p.p_W_m);
}

Status FlightLoop::build_world() {
  if (Status st = sim::load_vehicle_model(s_.uav.urdf, s_.uav.rotors, &vehicle_); !st.ok()) {
    return Status::Error(st.code, s_.path + ": uav.urdf: " + st.message);
  }
  world_ = s_.world();
  clearance_.emplace(world_);
  sim::PhysicsConfig pc;
  pc.rate_hz = s_.sim.physics_rate_hz;
  physics_ = std::make_unique<sim::PhysicsWorld>(vehicle_, world_, pc);
  physics_->reset(s_.uav.start_W_m, s_.uav.start_yaw_rad);
  if (s_.sensor.enabled) {
    if (Status st = Sensing::create(s_, physics_.get(), &sensing_); !st.ok()) {
      return Status::Error(st.code, s_.path + ": " + st.message);
    }
  }
  return Status::Ok();
}

Status FlightLoop::configure_controllers() {
  if (Status st = stack_.configure(s_, vehicle_.params); !st.ok()) {
    return Status::Error(st.code, s_.path + ": " + st.message);
  }
  stack_.reset(physics_->state(), s_.uav.start_yaw_rad);
  const planning::MethodInfo* info = planning::find_method(method_name(options_.method));
  if (info == nullptr) {
    return Status::Error(Status::Code::kInvalidInput, "no method named " + method_name(options_.method));
  }
  method_ = info->factory();
  if (Status st = method_->reset(method_context()); !st.ok()) {
    return Status::Error(st.code, s_.path + ": apf: " + st.message);
  }
  out_->diagnostic_names = method_->diagnostic_names();
  heading_.emplace(out_->trajectory, route_);
  if (Status st = supervisor_.configure(supervisor_config(s_), &out_->trajectory,
                                        stack_.reference_offsets_s());
      !st.ok()) {
    return Status::Error(st.code, s_.path + ": apf: " + st.message);
  }
  planning::ReplanConfig rc;
  rc.policy = s_.mission.replan;
  rc.distance_m = s_.mission.replan_distance_m;
  rc.waypoint_tolerance_m = s_.mission.goal_tolerance_m;
  rc.limits = s_.uav.limits;
  if (Status st = replanner_.configure(rc, route_, out_->trajectory); !st.ok()) {
    return Status::Error(st.code, s_.path + ": mission: " + st.message);
  }
  supervisor_.set_replanner(&replanner_);
  return Status::Ok();
}

RunMetricsConfig FlightLoop::metrics_config() const {
  RunMetricsConfig mc;
  mc.start_W_m = s_.uav.start_W_m;
  mc.goal_W_m = goal_;
  mc.goal_tolerance_m = s_.mission.goal_tolerance_m;
  mc.dt_s = dt_c_;
  const planning::Trajectory* traj = &out_->trajectory;
  mc.distance_to_path_m = [traj](const Vec3& p) { return traj->path().distance_to_path_m(p); };
  return mc;
}

Status FlightLoop::setup() {
  sum_.scenario = s_.name;
  sum_.method = options_.method;
  sum_.seed = s_.seed;
  route_ = s_.route_W_m();
  if (Status st = plan(); !st.ok()) return st;
  if (Status st = build_world(); !st.ok()) return st;
  if (Status st = configure_controllers(); !st.ok()) return st;
  goal_ = s_.goal_W_m();
  dt_c_ = 1.0 / s_.sim.control_rate_hz;
  substeps_ = static_cast<int>(std::lround(s_.sim.physics_rate_hz / s_.sim.control_rate_hz));
  scan_every_ = sensing_ ? static_cast<int>(std::lround(s_.sim.control_rate_hz / s_.sensor.rate_hz)) : 0;
  max_ticks_ = static_cast<long>(std::ceil(out_->resolved_time_limit_s / dt_c_));
  metrics_.emplace(metrics_config());
  moving_ = has_moving_obstacles(world_);
  obstacle_log_every_ = std::max<long>(1, std::lround(s_.sim.control_rate_hz / kObstacleLogRate_hz));
  if (options_.keep_log) out_->log.reserve(static_cast<size_t>(std::min<long>(max_ticks_ + 1, 2'000'000)));
  if (options_.log_sink) options_.log_sink->begin(out_->diagnostic_names);
  out_->log_streamed = options_.log_sink != nullptr;
  sum_.status = RunStatus::kTimeout;
  fault_pending_ = options_.fault.kind != Fault::kNone;
  return Status::Ok();
}

void FlightLoop::perceive(long k, double t, const VehicleState& x) {
  if (!sensing_ || k % scan_every_ != 0) return;
  const auto t0 = std::chrono::steady_clock::now();
  const Mat3 R_WB = x.q_WB.toRotationMatrix();
  const Vec3 p_lidar = x.p_W_m + R_WB * vehicle_.params.p_B_lidar_m;
  obstacles_ = sensing_->scan(p_lidar, R_WB * R_BS_, t);
  const double scan_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  perception_s_ += scan_s;
  scan_s_.push_back(static_cast<float>(scan_s));
  if (options_.on_cloud) options_.on_cloud(sum_.scans, t, sensing_->last_scan().points_W_m);
  for (const perception::Track& tr : sensing_->tracks()) {
    if (tr.misses == 0) out_->track_log.push_back({t, tr.id, tr.p_W_m, tr.v_W_mps, tr.points});
  }
  ++sum_.scans;
}

planning::MethodContext FlightLoop::method_context() const {
  planning::MethodContext c;
  c.forces = s_.apf.forces;
  c.supervisor = supervisor_config(s_);
  c.lookahead_s = s_.apf.lookahead_s;
  c.evaluate_at_sensor = s_.apf.evaluate_at == scenario::ForcePoint::kSensor;
  c.limits = s_.uav.limits;
  c.route_W_m = route_;
  c.offsets_s = stack_.reference_offsets_s();
  c.scenario_yaml = scenario::to_resolved_yaml(s_, out_->resolved_time_limit_s);
  return c;
}

const planning::MethodObservation& FlightLoop::observe(double t, const VehicleState& x,
                                                       const TrajectoryPoint& planned, double phi) {
  planning::MethodObservation& o = obs_;
  o.t_s = t;
  o.state = x;
  o.p_sensor_W_m = x.p_W_m + x.q_WB.toRotationMatrix() * vehicle_.params.p_B_lidar_m;
  o.p_virtual_W_m = stack_.setpoint().p_W_m;
  o.plan = &supervisor_.trajectory();
  o.plan_time_s = t - supervisor_.trajectory_start_s();
  o.planned = planned;
  o.phi_rad = phi;
  o.obstacles = &obstacles_;
  o.goal_W_m = goal_;
  const long next = std::min<long>(replanner_.next_waypoint(), static_cast<long>(route_.size()));
  o.waypoints_W_m.assign(route_.begin() + next, route_.end());
  return o;
}

bool FlightLoop::supervise(double t, const VehicleState& x, bool fault_now, LogRow* row) {
  const TrajectoryPoint planned_now = supervisor_.trajectory().sample(t - supervisor_.trajectory_start_s());
  const double phi = (*heading_)(planned_now, x.p_W_m);
  const planning::MotionCommand cmd = method_->command(observe(t, x, planned_now, phi));
  if (const planning::ApfForces* f = method_->apf_forces()) {
    row->f_rt = f->f_rt;
    row->f_rr = f->f_rr;
    row->f_t = f->f_t;
    row->f_t_norm = f->f_t.norm();
  }
  if (!out_->diagnostic_names.empty()) row->diagnostics = method_->diagnostics();
  row->phi_rad = phi;
  row->clusters = static_cast<int>(obstacles_.size());

  const planning::SupervisorTick& decision =
      supervisor_.execute(t, cmd, x.p_W_m, x.v_W_mps, stack_.setpoint().p_W_m, &reference_);
  row->apf_active = decision.active;
  if (decision.replanned) adopt_replan(decision);
  row->plan = decision.plan;
  row->plan_p_W_m =
      decision.replanned ? supervisor_.trajectory().sample(decision.trajectory_time_s).p_W_m : planned_now.p_W_m;
  if (fault_now && options_.fault.kind == Fault::kReference) reference_[0].x() = kNaN;
  stack_.set_reference(reference_);
  return decision.active;
}

void FlightLoop::adopt_replan(const planning::SupervisorTick& decision) {
  const planning::Plan& p = replanner_.current();
  heading_.emplace(p.trajectory, p.points_W_m);
  ReplanRecord r;
  r.plan = decision.plan;
  r.t_start_s = p.t_start_s;
  r.requested_speed_mps = p.requested_speed_mps;
  r.start_speed_mps = p.start_speed_mps;
  r.duration_s = p.trajectory.duration_s();
  for (const TrajectoryPoint& q : p.trajectory.sample_uniform(kPlanSampleRate_hz)) r.points_W_m.push_back(q.p_W_m);
  out_->replans.push_back(std::move(r));
  ++sum_.replans;
}

void FlightLoop::log_tick(long k, double t, const VehicleState& x, const TrajectoryPoint& sp, bool active,
                          const Status& mpc_status, LogRow* row) {
  row->mpc_status = static_cast<int>(mpc_status.code);
  row->sp_p_W_m = sp.p_W_m;
  row->sp_v_W_mps = sp.v_W_mps;
  row->sp_a_W_mps2 = sp.a_W_mps2;
  row->sp_yaw_rad = sp.yaw_rad;
  row->p_W_m = x.p_W_m;
  row->v_W_mps = x.v_W_mps;
  row->rpy_rad = rpy_of(x.q_WB);
  row->clearance_m = world_.obstacles.empty() ? -1.0 : clearance_->distance_m(x.p_W_m, t);
  MetricSample ms;
  ms.t_s = t;
  ms.p_W_m = x.p_W_m;
  ms.v_W_mps = x.v_W_mps;
  ms.apf_active = active;
  if (!world_.obstacles.empty()) ms.clearance_m = row->clearance_m;
  metrics_->add(ms);
  if (k % static_cast<long>(std::lround(s_.sim.control_rate_hz)) == 0) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = x.q_WB.toRotationMatrix();
    X.translation() = x.p_W_m;
    out_->pose_history.push_back(X);
  }
  if (moving_ && k % obstacle_log_every_ == 0) {
    for (size_t i = 0; i < world_.obstacles.size(); ++i) {
      if (!world_.obstacles[i].motion.moving()) continue;
      out_->obstacle_log.push_back({t, static_cast<int>(i), pose_at(world_.obstacles[i], t).translation()});
    }
  }
  series_.add(*row);
  if (options_.log_sink) options_.log_sink->add(*row);
  if (options_.keep_log) out_->log.push_back(std::move(*row));
  sum_.sim_time_s = t;
}

FlightLoop::Next FlightLoop::check_end(long k, double t, const VehicleState& x, const Status& mpc_status) {
  if (Status ms = method_->status(); !ms.ok()) {
    sum_.status = RunStatus::kDiverged;
    sum_.message = "method " + method_name(options_.method) + " failed at t = " + std::to_string(t) + " s: " + ms.message;
    return Next::kStop;
  }
  const TrajectoryPoint& sp = stack_.setpoint();
  if (mpc_status.code == Status::Code::kNonFinite || !sp.p_W_m.allFinite() || !sp.v_W_mps.allFinite()) {
    sum_.status = RunStatus::kDiverged;
    sum_.message = "non-finite setpoint at t = " + std::to_string(t) + " s: " +
                   (mpc_status.ok() ? std::string("mpc: non-finite output") : mpc_status.message);
    return Next::kStop;
  }
  if ((x.p_W_m - goal_).norm() <= s_.mission.goal_tolerance_m) {
    sum_.status = RunStatus::kReachedGoal;
    sum_.reached_goal = true;
    sum_.time_to_goal_s = t;
    return Next::kStop;
  }
  if (options_.interrupt && options_.interrupt->load()) {
    sum_.status = RunStatus::kInterrupted;
    sum_.message = "interrupted by a signal";
    return Next::kStop;
  }
  return k == max_ticks_ ? Next::kStop : Next::kContinue;
}

FlightLoop::Next FlightLoop::step_physics(const VehicleState& x, bool fault_now) {
  sim::PhysicsWorld& physics = *physics_;
  if (fault_now && options_.fault.kind == Fault::kVehicleState) {
    physics.set_velocity(Vec3(kNaN, kNaN, kNaN), x.w_B_radps);
  }
  for (int i = 0; i < substeps_; ++i) {
    VehicleState xi = physics.state();
    if (fault_now && i == 0 && options_.fault.kind == Fault::kAttitude) xi.w_B_radps.x() = kNaN;
    const Status att = stack_.tick_attitude(xi, physics.dt_s());
    const bool controller_diverged = att.code == Status::Code::kNonFinite && finite_state(xi);
    if (controller_diverged || !finite_state(xi)) {
      // A finite state in and a non-finite demand out is the controller itself.
      sum_.message = controller_diverged
                         ? "non-finite attitude control at t = " + std::to_string(physics.time_s()) + " s: " +
                               att.message
                         : "non-finite vehicle state at t = " + std::to_string(physics.time_s()) +
                               " s (attitude loop: " + att.message + ")";
      sum_.status = RunStatus::kDiverged;
      sum_.sim_time_s = physics.time_s();
      return Next::kStop;
    }
    physics.set_rotor_commands(stack_.rotor_commands_N());
    physics.step();
    const sim::ContactInfo ci = physics.contact();
    if (ci.in_contact) {
      sum_.collision_obstacle = ci.obstacle_index;
      sum_.status = RunStatus::kCollision;
      sum_.collided = true;
      sum_.sim_time_s = physics.time_s();
      metrics_->add_final_point(physics.state().p_W_m);
      sum_.message = sum_.collision_obstacle == -1
                         ? std::string("hit the ground")
                         : "hit world.obstacles[" + std::to_string(sum_.collision_obstacle) + "]";
      return Next::kStop;
    }
  }
  return Next::kContinue;
}

FlightLoop::Next FlightLoop::tick(long k) {
  const double t = k * dt_c_;
  const bool fault_now = fault_pending_ && t >= options_.fault.at_s - 1e-9;
  if (fault_now) fault_pending_ = false;
  const VehicleState x = physics_->state();
  if (!finite_state(x)) {
    sum_.status = RunStatus::kDiverged;
    sum_.message = "non-finite vehicle state at t = " + std::to_string(t) + " s";
    return Next::kStop;
  }
  perceive(k, t, x);
  LogRow row;
  row.t_s = t;
  const bool active = supervise(t, x, fault_now, &row);
  const Status mpc_status = stack_.tick_mpc(x);  // 100 Hz
  log_tick(k, t, x, stack_.setpoint(), active, mpc_status, &row);
  if (check_end(k, t, x, mpc_status) == Next::kStop) return Next::kStop;
  return step_physics(x, fault_now);
}

void FlightLoop::run() {
  for (long k = 0; k <= max_ticks_; ++k) {
    if (tick(k) == Next::kStop) break;
  }
}

void FlightLoop::finish() {
  const RunMetrics& metrics = *metrics_;
  sum_.final_distance_m = metrics.final_distance_m();
  sum_.path_length_m = metrics.path_length_m();
  sum_.min_clearance_m = metrics.min_clearance_m();
  sum_.max_deviation_m = metrics.max_deviation_m();
  sum_.apf_activations = metrics.apf_activations();
  sum_.apf_active_s = metrics.apf_active_s();
  sum_.returned_to_trajectory = metrics.returned_to_trajectory();
  sum_.oscillation = metrics.oscillation();
  sum_.approach_reversals = metrics.approach_reversals();
  if (replanner_.failures() > 0 && sum_.message.empty()) {
    sum_.message = std::to_string(replanner_.failures()) + " re-plan(s) failed, the last: " + replanner_.last_error();
  }
  if (sum_.scans > 0) sum_.perception_ms_per_scan = 1e3 * perception_s_ / sum_.scans;
  sum_.perception_ms_per_scan_median = 1e3 * median(&scan_s_);
  if (sensing_) out_->last_cloud = sensing_->last_scan().points_W_m;
  out_->series = std::move(series_).finish();
  sum_.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  sum_.real_time_factor = sum_.wall_time_s > 0 ? sum_.sim_time_s / sum_.wall_time_s : 0.0;
}

}  // namespace

Status run_flight(const scenario::Scenario& s, const RunOptions& options, RunResult* out) {
  *out = RunResult{};
  FlightLoop loop(s, options, out);
  if (Status st = loop.setup(); !st.ok()) return st;
  loop.run();
  loop.finish();
  return Status::Ok();
}

}  // namespace apfsim::app
