// Log rows (log.csv).
#include "app/flight.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace apfsim::app {

namespace {
std::string log_csv_header_fixed() {
  return "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,roll_rad,pitch_rad,yaw_rad,"
         "sp_x_m,sp_y_m,sp_z_m,sp_vx_mps,sp_vy_mps,sp_vz_mps,sp_ax_mps2,sp_ay_mps2,sp_az_mps2,"
         "plan_x_m,plan_y_m,plan_z_m,"
         "f_rt_x,f_rt_y,f_rt_z,f_rr_x,f_rr_y,f_rr_z,f_t_x,f_t_y,f_t_z,f_t_norm,apf_active,clusters,"
         "clearance_m,phi_rad,mpc_status,sp_yaw_rad,plan\n";
}
}  // namespace

std::string log_csv_header(const std::vector<std::string>& diagnostic_names) {
  std::string h = log_csv_header_fixed();
  if (diagnostic_names.empty()) return h;
  h.pop_back();  // the newline
  for (const std::string& n : diagnostic_names) h += ",m_" + n;
  return h + "\n";
}

namespace {
// The log's format strings are compiled (FMT_COMPILE): the same text as the
// run-time parse gives, without parsing it again for every one of the 100
// rows a simulated second.
void put(std::string* s, double v) { fmt::format_to(std::back_inserter(*s), FMT_COMPILE("{:.6g},"), v); }
void put3(std::string* s, const Vec3& v) {
  put(s, v.x());
  put(s, v.y());
  put(s, v.z());
}
}  // namespace

std::string obstacles_csv(const std::vector<ObstacleSample>& rows) {
  std::string csv = "t_s,obstacle,x_m,y_m,z_m\n";
  for (const ObstacleSample& o : rows) {
    csv += fmt::format("{:.2f},{},{:.10g},{:.10g},{:.10g}\n", o.t_s, o.obstacle, o.p_W_m.x(), o.p_W_m.y(), o.p_W_m.z());
  }
  return csv;
}

std::string tracks_csv(const std::vector<TrackSample>& rows) {
  std::string csv = "t_s,track,cx_m,cy_m,cz_m,vx_mps,vy_mps,vz_mps,points\n";
  for (const TrackSample& r : rows) {
    csv += fmt::format("{:.2f},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{}\n", r.t_s, r.track, r.c_W_m.x(),
                       r.c_W_m.y(), r.c_W_m.z(), r.v_W_mps.x(), r.v_W_mps.y(), r.v_W_mps.z(), r.points);
  }
  return csv;
}

std::string plans_csv(const std::vector<ReplanRecord>& plans) {
  std::string csv = "plan,t_start_s,t_s,x_m,y_m,z_m\n";
  for (const ReplanRecord& p : plans) {
    for (size_t i = 0; i < p.points_W_m.size(); ++i) {
      const double t = std::min(static_cast<double>(i) / kPlanSampleRate_hz, p.duration_s);
      const Vec3& q = p.points_W_m[i];
      csv += fmt::format("{},{:.2f},{:.2f},{:.6g},{:.6g},{:.6g}\n", p.plan, p.t_start_s, t, q.x(), q.y(), q.z());
    }
  }
  return csv;
}

std::string log_csv_row(const LogRow& r) {
  std::string s;
  s.reserve(400);
  fmt::format_to(std::back_inserter(s), FMT_COMPILE("{:.2f},"), r.t_s);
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
  fmt::format_to(std::back_inserter(s), FMT_COMPILE("{:.6g},{}"), r.sp_yaw_rad, r.plan);
  for (double d : r.diagnostics) fmt::format_to(std::back_inserter(s), FMT_COMPILE(",{:.6g}"), d);
  s += '\n';
  return s;
}

}  // namespace apfsim::app
