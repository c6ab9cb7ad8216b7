// Log rows, summary JSON and the oscillation rule.
#include "app/flight.hpp"
#include "app/json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace apfsim::app {

bool detect_oscillation(const std::vector<LogRow>& log, const scenario::Scenario& s, double dt_s,
                        double* reversals) {
  *reversals = 0;
  if (log.size() < 3) return false;
  const Vec3 goal = s.goal_W_m();
  const Vec3 approach = goal - s.uav.start_W_m;
  if (approach.norm() < 1e-6) return false;
  const Vec3 u = approach.normalized();
  int activations = 0;
  int sign = 0;
  int rev = 0;
  for (size_t i = 0; i < log.size(); ++i) {
    if (log[i].apf_active && (i == 0 || !log[i - 1].apf_active)) ++activations;
    const double va = log[i].v_W_mps.dot(u);
    const int sg = va > 0.1 ? 1 : (va < -0.1 ? -1 : 0);
    if (sg != 0) {
      if (sign != 0 && sg != sign) ++rev;
      sign = sg;
    }
  }
  *reversals = rev;
  const double dist_end = (log.back().p_W_m - goal).norm();
  if (dist_end <= s.mission.goal_tolerance_m) return false;
  const double T = log.back().t_s;
  const double window = std::max(10.0, T / 3.0);
  double best_before = std::numeric_limits<double>::infinity();
  double best_after = std::numeric_limits<double>::infinity();
  for (const auto& r : log) {
    const double d = (r.p_W_m - goal).norm();
    if (r.t_s < T - window) best_before = std::min(best_before, d);
    else best_after = std::min(best_after, d);
  }
  (void)dt_s;
  const bool stalled = std::isfinite(best_before) && best_after >= best_before - 0.5;
  return activations >= 3 && rev >= 3 && stalled;
}

std::string log_csv_header() {
  return "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,roll_rad,pitch_rad,yaw_rad,"
         "sp_x_m,sp_y_m,sp_z_m,sp_vx_mps,sp_vy_mps,sp_vz_mps,sp_ax_mps2,sp_ay_mps2,sp_az_mps2,"
         "plan_x_m,plan_y_m,plan_z_m,"
         "f_rt_x,f_rt_y,f_rt_z,f_rr_x,f_rr_y,f_rr_z,f_t_x,f_t_y,f_t_z,f_t_norm,apf_active,clusters,"
         "clearance_m,phi_rad,mpc_status,sp_yaw_rad\n";
}

namespace {
void put(std::string* s, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g,", v);
  *s += buf;
}
void put3(std::string* s, const Vec3& v) {
  put(s, v.x());
  put(s, v.y());
  put(s, v.z());
}
}  // namespace

std::string log_csv_row(const LogRow& r) {
  std::string s;
  s.reserve(400);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f,", r.t_s);
  s += buf;
  put3(&s, r.p_W_m);
  put3(&s, r.v_W_mps);
  put3(&s, r.rpy_rad);
  put3(&s, r.sp_p_W_m);
  put3(&s, r.sp_v_W_mps);
  put3(&s, r.sp_a_W_mps2);
  put3(&s, r.plan_p_W_m);
  put3(&s, r.f_rt);
  put3(&s, r.f_rr);
  put3(&s, r.f_t);
  put(&s, r.f_t_norm);
  s += r.apf_active ? "1," : "0,";
  s += std::to_string(r.clusters) + ",";
  put(&s, r.clearance_m);
  put(&s, r.phi_rad);
  s += std::to_string(r.mpc_status) + ",";
  std::snprintf(buf, sizeof buf, "%.6g\n", r.sp_yaw_rad);
  s += buf;
  return s;
}

std::string summary_json(const RunSummary& s) {
  JsonWriter j;
  j.begin_object();
  j.key("scenario").value(s.scenario);
  j.key("method").value(method_name(s.method));
  j.key("seed").value(s.seed);
  j.key("status").value(run_status_name(s.status));
  j.key("reached_goal").value(s.reached_goal);
  j.key("collided").value(s.collided);
  j.key("oscillation").value(s.oscillation);
  j.key("time_to_goal_s").value(s.time_to_goal_s);
  j.key("planned_duration_s").value(s.planned_duration_s);
  j.key("sim_time_s").value(s.sim_time_s);
  j.key("path_length_m").value(s.path_length_m);
  j.key("planned_length_m").value(s.planned_length_m);
  j.key("min_clearance_m").value(s.min_clearance_m);
  j.key("max_deviation_m").value(s.max_deviation_m);
  j.key("final_distance_m").value(s.final_distance_m);
  j.key("apf_active_s").value(s.apf_active_s);
  j.key("apf_activations").value(s.apf_activations);
  j.key("returned_to_trajectory").value(s.returned_to_trajectory);
  j.key("wall_time_s").value(s.wall_time_s);
  j.key("real_time_factor").value(s.real_time_factor);
  j.key("message").value(s.message);
  j.key("time_limit_s").value(s.time_limit_s);
  j.key("collision_obstacle").value(s.collision_obstacle);
  j.key("scans").value(s.scans);
  j.key("perception_ms_per_scan").value(s.perception_ms_per_scan);
  j.key("approach_reversals").value(s.approach_reversals);
  j.end_object();
  return j.str();
}

}  // namespace apfsim::app
