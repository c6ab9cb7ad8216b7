// The on-board stack between the planner and the rotors: the MPC tracker
// (100 Hz, virtual vehicle = setpoint) and the PID cascade (position and
// velocity at 100 Hz, attitude, rates and mixer at the physics rate).
#pragma once

#include "control/mixer/mixer.hpp"
#include "control/mpc/mpc_tracker.hpp"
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

  // Next MPC horizon follows the trajectory sampled at t + offsets.
  void set_trajectory_reference(const planning::Trajectory* traj, double t_s);
  // Next MPC horizon moves from the virtual vehicle's position along v (m/s).
  void set_velocity_reference(const Vec3& v_W_mps);

  // One 100 Hz tick: MPC step, then the position loop on the new setpoint.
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
};

}  // namespace apfsim::app
