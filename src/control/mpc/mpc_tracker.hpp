// MPC trajectory tracker with a constant-snap virtual UAV (paper Sec. III-E,
// Eq. 8; after the MRS UAV system's MPC tracker).
//
// Each axis (x, y, z) is an independent ChainMpc (chain_mpc.hpp): a chain of
// four integrators with state [p, v, a, j] and input snap, discretised
// exactly, over a horizon of N steps (the first of dt_first_s, the other N-1
// of dt_rest_s). Per axis: cost q_p (p - r)^2 + q_v (v - rv)^2 + q_a a^2 +
// q_j j^2 + P s^2, hard boxes on v, a, j (at the predicted states and at
// extra points on the grid the next ticks execute) and on snap, condensed to
// a QP in the N inputs whose matrices are factored once in configure().
// A hard QP that is infeasible (start outside the limits) is re-solved
// softened (still Ok, last_softened()); a QP that fails (iteration limit,
// not finite) gives a safe fallback setpoint and kNotConverged / kNonFinite.
// chain_mpc.hpp has the derivations.
//
// This class maps the world-frame references onto the three chains, stops
// all of them on an invalid reference, and assembles the setpoint (the yaw
// is copied through: see YawTracker for a yaw chain).
#pragma once

#include "control/mpc/chain_mpc.hpp"
#include "core/types.hpp"

#include <array>
#include <vector>

namespace apfsim::control {

// Per-axis weights and limits; horizon, grid, governor, solver and
// softening settings are the MpcSharedSettings (chain_mpc.hpp).
struct MpcConfig : MpcSharedSettings {
  // Cost weights per axis (x, y, z).
  Vec3 q_position = Vec3::Constant(1.0);     // on (p - r)^2            [1/m^2]
  // On (v - rv)^2, rv = 0 unless given [s^2/m^2]: a damping weight. 0 is
  // what every flight in the README was measured with; 0.3 removes the
  // overshoot of a far step (test FarStepIsBangBangWithSaturatedVelocity)
  // and changes S1 by 0.02 s (29.09 s vs 29.07 s) and S3 by 0.1 s.
  Vec3 q_velocity = Vec3::Zero();
  Vec3 q_acceleration = Vec3::Zero();        // on a^2                  [s^4/m^2]
  Vec3 q_jerk = Vec3::Zero();                // on j^2                  [s^6/m^2]
  Vec3 p_snap = Vec3::Constant(1e-4);        // on s^2 per dt_rest_s    [s^8/m^2]

  // Box limits per axis (symmetric). v and a normally come from the scenario
  // (set_limits()). j and s suit a 9.5 kg, 1.2 m quad whose attitude loop has
  // ~6 rad/s bandwidth: 10 m/s^3 is a tilt rate of ~1 rad/s at 1 g (95 N/s of
  // thrust change vertically, far inside the 0.05 s motor lag), and 40 m/s^4
  // reverses that jerk in 0.5 s, so the setpoints stay trackable.
  Vec3 v_max_mps = Vec3::Constant(2.0);      // [m/s]   (AxisLimits default)
  Vec3 a_max_mps2 = Vec3::Constant(1.0);     // [m/s^2] (AxisLimits default)
  Vec3 j_max_mps3 = Vec3::Constant(10.0);    // [m/s^3]
  Vec3 s_max_mps4 = Vec3::Constant(40.0);    // [m/s^4]

  // Sets v_max_mps / a_max_mps2 from the scenario limits.
  void set_limits(const AxisLimits& lim) {
    v_max_mps = lim.v_max_mps;
    a_max_mps2 = lim.a_max_mps2;
  }
};

class MpcTracker {
 public:
  // Validates the config, builds and factors the condensed QPs. Not per-tick.
  Status configure(const MpcConfig& config);
  // Sets the virtual vehicle (p, v, a, j, yaw, t) and clears warm starts.
  void reset(const TrajectoryPoint& initial);
  // One 100 Hz tick: ref_p_W_m has `horizon` samples at t + dt_first +
  // i*dt_rest. Writes the virtual vehicle after dt_first into *setpoint (and
  // state()). On a bad reference (size, NaN) the vehicle is brought to a stop
  // around its current position and kInvalidInput is returned.
  Status step(const std::vector<Vec3>& ref_p_W_m, TrajectoryPoint* setpoint);
  // Same with reference velocities (used with q_velocity); same size.
  Status step(const std::vector<Vec3>& ref_p_W_m, const std::vector<Vec3>& ref_v_W_mps,
              TrajectoryPoint* setpoint);

  const TrajectoryPoint& state() const { return state_; }
  // Yaw copied into the setpoints (the MPC is translational only).
  void set_yaw(double yaw_rad) { state_.yaw_rad = yaw_rad; }
  int last_iterations() const { return last_iterations_; }  // QP iterations, all axes
  int last_iterations(int axis) const { return axis_iterations_[axis]; }
  bool last_softened() const { return last_softened_; }     // any axis used the soft QP
  const MpcConfig& config() const { return config_; }
  bool configured() const { return configured_; }
  // Time offsets of the reference samples from the current time [s].
  std::vector<double> reference_offsets_s() const;
  // Predicted positions of the last solved plan (N per axis, world frame).
  void predicted_positions(std::vector<Vec3>* out) const;

  // Exact constant-snap transition for one step of length h.
  static Eigen::Matrix4d transition(double h);
  static Eigen::Vector4d input_vector(double h);

 private:
  MpcConfig config_;
  bool configured_ = false;
  int N_ = 0;
  std::array<ChainMpc, 3> chains_;  // x, y, z
  TrajectoryPoint state_;
  int last_iterations_ = 0;
  std::array<int, 3> axis_iterations_{{0, 0, 0}};
  bool last_softened_ = false;
};

}  // namespace apfsim::control
