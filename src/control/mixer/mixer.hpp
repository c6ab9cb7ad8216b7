// Control allocation for multirotors: collective thrust + body torques ->
// per-rotor thrusts.
//
// Rotor model (same as the physics, see core/types.hpp): rotor i at p_B_m
// pushes T_i along body +z and, spinning with spin_dir = +1
// (counter-clockwise seen from above), exerts the reaction torque -z:
//   tau_z,i = -spin_dir_i * drag_torque_coeff_m_i * T_i.
// Wrench [F; tau_x; tau_y; tau_z] = B T with column i of B
//   [1; y_i; -x_i; -spin_dir_i * c_i]
// (tau = p x (0, 0, T)). The mixer uses the pseudo-inverse B+ = B'(BB')^-1.
//
// Saturation (thrust in [min_thrust_N, thrust_max_N] per rotor), priorities
// roll/pitch > collective > yaw:
//   1. roll/pitch torque at full scale if some collective shift fits it,
//      else the largest scale k_rp in [0, 1] that fits; the collective shift
//      is the feasible one closest to zero;
//   2. yaw torque at the largest scale k_yaw in [0, 1] that fits without
//      moving the collective further;
//   3. final clip (numerical safety).
// The shift only moves along B+ e_F, which changes the collective only.
#pragma once

#include "core/types.hpp"

#include <Eigen/Core>

#include <vector>

namespace apfsim::control {

struct MixerConfig {
  double min_thrust_N = 0.0;  // per-rotor lower bound (idle) [N]
};

struct MixerOutput {
  std::vector<double> thrust_N;        // per rotor, within [min, thrust_max]
  double collective_N = 0.0;           // achieved collective thrust [N]
  Vec3 torque_B_Nm = Vec3::Zero();     // achieved body torque [N m]
  double roll_pitch_scale = 1.0;       // fraction of the roll/pitch torque delivered
  double yaw_scale = 1.0;              // fraction of the yaw torque delivered
  double collective_shift_N = 0.0;     // collective change made to fit roll/pitch [N]
  bool saturated = false;              // any of the above differs from the demand
};

class Mixer {
 public:
  static constexpr int kMaxRotors = 16;
  using Allocation = Eigen::Matrix<double, 4, Eigen::Dynamic>;
  using AllocationPinv = Eigen::Matrix<double, Eigen::Dynamic, 4>;

  // Builds B and B+ from the rotors. Fails if the rotors cannot produce an
  // arbitrary wrench (e.g. fewer than 4 rotors or all spinning one way).
  Status configure(const std::vector<RotorParams>& rotors, const MixerConfig& config = {});

  // Collective thrust [N] and body torque [N m] -> per-rotor thrusts.
  Status mix(double collective_N, const Vec3& torque_B_Nm, MixerOutput* out) const;

  // Wrench [F; tau] produced by the given rotor thrusts.
  Eigen::Vector4d wrench(const std::vector<double>& thrust_N) const;

  const Allocation& allocation() const { return B_; }
  const AllocationPinv& allocation_pinv() const { return Binv_; }
  int num_rotors() const { return static_cast<int>(B_.cols()); }
  double max_collective_N() const { return max_collective_N_; }

 private:
  // Per-rotor vector, at most kMaxRotors (no heap).
  using RotorVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRotors, 1>;
  // Rotor thrust patterns of the demand: F per N of collective [-], rp and y
  // for the demanded roll/pitch and yaw torques [N].
  struct Patterns {
    RotorVector F, rp, y;
  };

  // Interval of collective shifts d with lo <= base + d * uF <= hi.
  bool shift_interval(const Eigen::Ref<const Eigen::VectorXd>& base, double* dmin,
                      double* dmax) const;
  // Steps of mix(), in order.
  // Stage 1: roll/pitch scale (1 or the largest that fits) and the shift closest to 0 [N].
  double roll_pitch_stage(const Patterns& u, double F, double* shift) const;
  // Stage 2: yaw scale (1 or the largest that fits without moving the collective).
  double yaw_stage(const Patterns& u, double F, double shift, double k_rp) const;
  // Stage 3: clips base into [lo, hi] per rotor into *thrust_N [N]; true if any moved.
  bool clip_thrusts(const RotorVector& base, std::vector<double>* thrust_N) const;

  MixerConfig config_;
  Allocation B_;
  AllocationPinv Binv_;
  Eigen::VectorXd lo_, hi_;
  double max_collective_N_ = 0.0;
};

}  // namespace apfsim::control
