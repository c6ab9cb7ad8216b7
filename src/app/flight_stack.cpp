#include "app/flight_stack.hpp"

#include <cmath>

namespace apfsim::app {

Status FlightStack::configure(const scenario::Scenario& s, const VehicleParams& vehicle) {
  control::MpcConfig mc = s.mpc;
  mc.set_limits(s.uav.limits);
  if (Status st = mpc_.configure(mc); !st.ok()) return Status::Error(st.code, "mpc: " + st.message);
  yaw_follow_ = s.uav.yaw_mode == scenario::YawMode::kFollow;
  if (yaw_follow_) {
    control::YawTrackerConfig yc;
    yc.horizon = s.mpc.horizon;
    yc.dt_first_s = s.mpc.dt_first_s;
    yc.dt_rest_s = s.mpc.dt_rest_s;
    yc.yaw_rate_max_radps = s.uav.yaw_rate_max_radps;
    yc.yaw_acc_max_radps2 = s.uav.yaw_acc_max_radps2;
    if (Status st = yaw_.configure(yc); !st.ok()) return Status::Error(st.code, "uav.yaw: " + st.message);
  }
  control::PidCascadeConfig pc;
  pc.position_period_s = 1.0 / s.sim.control_rate_hz;
  if (Status st = pid_.configure(vehicle, pc); !st.ok()) return Status::Error(st.code, "pid: " + st.message);
  offsets_s_ = mpc_.reference_offsets_s();
  ref_.assign(offsets_s_.size(), Vec3::Zero());
  control_dt_s_ = 1.0 / s.sim.control_rate_hz;
  mix_.thrust_N.assign(vehicle.rotors.size(), vehicle.mass_kg * kGravity_mps2 / vehicle.rotors.size());
  return Status::Ok();
}

void FlightStack::reset(const VehicleState& state, double yaw_rad) {
  yaw_rad_ = yaw_rad;
  heading_ref_rad_ = yaw_rad;
  if (yaw_follow_) yaw_.reset(yaw_rad);
  TrajectoryPoint p;
  p.p_W_m = state.p_W_m;
  p.yaw_rad = yaw_rad;
  mpc_.reset(p);
  mpc_.set_yaw(yaw_rad);
  pid_.reset();
  setpoint_ = p;
  for (auto& r : ref_) r = state.p_W_m;
}

void FlightStack::set_reference(const std::vector<Vec3>& ref_W_m) { ref_ = ref_W_m; }

Status FlightStack::tick_mpc(const VehicleState& state) {
  const Status st = mpc_.step(ref_, &setpoint_);
  if (yaw_follow_) {
    const Vec2 v_xy = setpoint_.v_W_mps.head<2>();
    if (v_xy.allFinite() && v_xy.norm() > kFollowMinSpeed_mps) heading_ref_rad_ = std::atan2(v_xy.y(), v_xy.x());
    control::YawSetpoint ys;
    yaw_.step(heading_ref_rad_, &ys);
    yaw_rad_ = ys.yaw_rad;
  }
  setpoint_.yaw_rad = yaw_rad_;
  const Status sp = pid_.update_position(state, setpoint_, control_dt_s_);
  return st.ok() ? sp : st;
}

Status FlightStack::tick_attitude(const VehicleState& state, double dt_s) {
  return pid_.update_attitude(state, dt_s, &mix_);
}

}  // namespace apfsim::app
