// Log rows and the summary JSON.
#include "app/flight.hpp"
#include "app/json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace apfsim::app {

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
