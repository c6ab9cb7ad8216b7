// MPC heading tracker: the fourth, yaw, chain of the virtual UAV (the
// paper's vehicle state [q, psi] with yaw-rate and yaw-acceleration limits;
// as the MRS UAV system's MPC tracker does it).
//
// One ChainMpc (chain_mpc.hpp) with state [psi, psi_dot, psi_ddot, psi_dddot]
// and input yaw snap, the same horizon, exact constant-snap model, hard
// boxes (here |psi_dot| <= yaw_rate_max, |psi_ddot| <= yaw_acc_max, jerk,
// snap), softened re-solve, fallback and reference governor as each
// translational axis of MpcTracker. Cost over the horizon:
//   q_yaw (psi_i - r)^2 + q_yaw_rate psi_dot_i^2 + p_snap w_k s_k^2.
// The rate term damps as MpcConfig::q_velocity does (same default): a 90 deg
// step at 0.5 rad/s arrives about 1 s later than with q_yaw_rate = 0, but
// without the 0.025 rad overshoot.
//
// Angles: the chain runs on a continuous (unwrapped) yaw psi. Each tick the
// reference heading is unwrapped to the representation nearest the current
// psi, r = psi + wrap(ref - psi), so the vehicle always turns the short way
// (a reference exactly opposite is taken as -pi, i.e. clockwise) and
// crossing +-pi is seamless: only the output is wrapped. The output is
// wrap(fmod(psi, 2 pi)); fmod is exact, so re-centring psi by multiples of
// 2 pi (done exactly with fmod when |psi| > kRecentreAbove_rad) changes no
// bit of that tick's output, and the plan (inputs only) and warm start stay
// valid. Later ticks plan with smaller numbers, so they differ from a
// never-re-centred run only at rounding / solver-tolerance level.
//
// Per-tick code does not allocate once configured (except to build an error
// message) and never throws.
#pragma once

#include "control/mpc/chain_mpc.hpp"
#include "core/types.hpp"

#include <Eigen/Core>

namespace apfsim::control {

struct YawTrackerConfig {
  int horizon = 40;           // N, prediction steps (as MpcConfig)
  double dt_first_s = 0.01;   // first step = control period [s]
  double dt_rest_s = 0.2;     // remaining N-1 steps [s]

  double q_yaw = 1.0;       // on (psi - psi_ref)^2          [1/rad^2]
  double q_yaw_rate = 0.3;  // on psi_dot^2 (damping, >= 0)  [s^2/rad^2]
  double p_snap = 1e-4;     // on yaw snap^2 per dt_rest_s    [s^8/rad^2]

  // Symmetric box limits (psi_dot_max, psi_ddot_max of the paper; jerk and
  // snap keep the yaw setpoints smooth for the attitude loop).
  double yaw_rate_max_radps = 1.0;    // [rad/s]
  double yaw_acc_max_radps2 = 1.0;    // [rad/s^2]
  double yaw_jerk_max_radps3 = 5.0;   // [rad/s^3]
  double yaw_snap_max_radps4 = 20.0;  // [rad/s^4]
};

// One yaw setpoint: heading, rate and acceleration of the virtual vehicle.
struct YawSetpoint {
  double yaw_rad = 0.0;          // world-frame heading about z, in [-pi, pi)
  double yaw_rate_radps = 0.0;   // d/dt yaw
  double yaw_acc_radps2 = 0.0;   // d^2/dt^2 yaw
};

class YawTracker {
 public:
  // The continuous yaw is re-centred (exactly) when |psi| exceeds this [rad].
  static constexpr double kRecentreAbove_rad = 1e3;

  // Validates the config, builds and factors the QPs. Not per-tick. Keeps
  // the current yaw (reset() may come first).
  Status configure(const YawTrackerConfig& config);
  // Sets the virtual yaw at rest (rate, acceleration, jerk 0) and clears the
  // plan. A non-finite yaw_rad resets to 0 and returns kNonFinite.
  Status reset(double yaw_rad);
  // One 100 Hz tick towards the desired heading yaw_ref_rad (any finite
  // value; held over the horizon). Writes the virtual yaw after dt_first
  // into *out (may be null) and setpoint(). A non-finite reference holds the
  // current heading (brings the rotation to a stop) and returns kNonFinite;
  // the output is never NaN.
  Status step(double yaw_ref_rad, YawSetpoint* out);

  const YawSetpoint& setpoint() const { return setpoint_; }
  // The unwrapped yaw the chain runs on [rad] (|.| <= kRecentreAbove_rad
  // after every tick).
  double continuous_yaw_rad() const { return chain_.state()(0); }
  int last_iterations() const { return chain_.last_iterations(); }
  bool last_softened() const { return chain_.last_softened(); }
  const YawTrackerConfig& config() const { return config_; }
  bool configured() const { return configured_; }

 private:
  // Re-centres the chain's yaw if needed and refreshes setpoint_.
  void publish();

  YawTrackerConfig config_;
  bool configured_ = false;
  ChainMpc chain_;
  Eigen::VectorXd ref_;  // unwrapped reference, one per horizon sample
  YawSetpoint setpoint_;
};

}  // namespace apfsim::control
