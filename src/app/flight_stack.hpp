// The on-board stack between the planner and the rotors: the MPC tracker
// (100 Hz, virtual vehicle = setpoint) and the PID cascade (position and
// velocity at 100 Hz, attitude, rates and mixer at the physics rate).
#pragma once

#include "control/mixer/mixer.hpp"
#include "control/mpc/mpc_tracker.hpp"
#include "control/mpc/yaw_tracker.hpp"
#include "control/pid/pid_cascade.hpp"
#include "planning/toppra/trajectory.hpp"
#include "scenario/scenario.hpp"

#include <vector>

namespace apfsim::app {

class FlightStack {
 public:
  Status configure(const scenario::Scenario& s, const VehicleParams& vehicle);
  // The vehicle at rest: the virtual vehicle starts where the real one is.
  void reset(const VehicleState& state, double yaw_rad);

  // The next MPC horizon reference: one position per reference_offsets_s()
  // sample (the APF supervisor fills it).
  void set_reference(const std::vector<Vec3>& ref_W_m);
  const std::vector<double>& reference_offsets_s() const { return offsets_s_; }

  // One 100 Hz tick: MPC step, the yaw setpoint (uav.yaw), then the position
  // loop on the new setpoint.
  Status tick_mpc(const VehicleState& state);
  // One physics-rate tick of the attitude loop and the mixer. A non-finite
  // input gives Status::Code::kNonFinite (and finite, safe rotor commands).
  Status tick_attitude(const VehicleState& state, double dt_s);

  const TrajectoryPoint& setpoint() const { return setpoint_; }
  const std::vector<double>& rotor_commands_N() const { return mix_.thrust_N; }
  const std::vector<Vec3>& horizon_reference() const { return ref_; }

 private:
  control::MpcTracker mpc_;
  control::PidCascade pid_;
  std::vector<double> offsets_s_;
  std::vector<Vec3> ref_;
  TrajectoryPoint setpoint_;
  control::MixerOutput mix_;
  double yaw_rad_ = 0.0;
  double control_dt_s_ = 0.01;
  // uav.yaw: follow. The heading reference is the direction of the MPC
  // setpoint's horizontal velocity, held below kFollowMinSpeed_mps.
  static constexpr double kFollowMinSpeed_mps = 0.2;
  bool yaw_follow_ = false;
  control::YawTracker yaw_;
  double heading_ref_rad_ = 0.0;
};

}  // namespace apfsim::app
