// Minimal rigid-body quadcopter for closed-loop controller tests (RK4).
// Same rotor model as the physics layer: thrust along body +z at each rotor
// hub, first-order motor lag, yaw reaction torque -spin_dir * c * T, linear
// drag F = -c .* v (world axes), gravity -z.
#pragma once

#include "core/types.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

namespace apfsim::control::testing {

// 9.5 kg, ~1.2 m quad; arms of 0.42 m, X or + layout.
inline VehicleParams make_quad(bool x_config) {
  VehicleParams v;
  v.mass_kg = 9.5;
  v.inertia_B_kgm2 = Eigen::Vector3d(0.5, 0.5, 0.9).asDiagonal();
  const double L = 0.42;
  const double d = L / std::sqrt(2.0);
  v.rotors.resize(4);
  if (x_config) {
    v.rotors[0].p_B_m = Vec3(d, -d, 0.05);   // front right
    v.rotors[1].p_B_m = Vec3(-d, d, 0.05);   // back left
    v.rotors[2].p_B_m = Vec3(d, d, 0.05);    // front left
    v.rotors[3].p_B_m = Vec3(-d, -d, 0.05);  // back right
  } else {
    v.rotors[0].p_B_m = Vec3(L, 0, 0.05);
    v.rotors[1].p_B_m = Vec3(-L, 0, 0.05);
    v.rotors[2].p_B_m = Vec3(0, L, 0.05);
    v.rotors[3].p_B_m = Vec3(0, -L, 0.05);
  }
  v.rotors[0].spin_dir = 1;
  v.rotors[1].spin_dir = 1;
  v.rotors[2].spin_dir = -1;
  v.rotors[3].spin_dir = -1;
  for (auto& r : v.rotors) {
    r.thrust_max_N = 60.0;
    r.time_constant_s = 0.05;
    r.drag_torque_coeff_m = 0.016;
  }
  return v;
}

class QuadSim {
 public:
  explicit QuadSim(const VehicleParams& p) : p_(p), thrust_(p.rotors.size(), 0.0) {}

  VehicleState state;
  const std::vector<double>& rotor_thrust() const { return thrust_; }
  void set_rotor_thrust(double t) { std::fill(thrust_.begin(), thrust_.end(), t); }

  void step(const std::vector<double>& cmd, double dt) {
    const int n = static_cast<int>(thrust_.size());
    X x = pack();
    std::vector<double> c(n);
    for (int i = 0; i < n; ++i) {
      c[i] = std::clamp(i < static_cast<int>(cmd.size()) ? cmd[i] : 0.0, 0.0, p_.rotors[i].thrust_max_N);
    }
    const X k1 = deriv(x, c);
    const X k2 = deriv(x + 0.5 * dt * k1, c);
    const X k3 = deriv(x + 0.5 * dt * k2, c);
    const X k4 = deriv(x + dt * k3, c);
    x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    unpack(x);
  }

 private:
  using X = Eigen::VectorXd;  // p(3) v(3) q(4: w x y z) w(3) T(n)

  X pack() const {
    X x(13 + thrust_.size());
    x.segment<3>(0) = state.p_W_m;
    x.segment<3>(3) = state.v_W_mps;
    x(6) = state.q_WB.w();
    x(7) = state.q_WB.x();
    x(8) = state.q_WB.y();
    x(9) = state.q_WB.z();
    x.segment<3>(10) = state.w_B_radps;
    for (size_t i = 0; i < thrust_.size(); ++i) x(13 + i) = thrust_[i];
    return x;
  }
  void unpack(const X& x) {
    state.p_W_m = x.segment<3>(0);
    state.v_W_mps = x.segment<3>(3);
    state.q_WB = Quat(x(6), x(7), x(8), x(9)).normalized();
    state.w_B_radps = x.segment<3>(10);
    for (size_t i = 0; i < thrust_.size(); ++i) thrust_[i] = x(13 + i);
  }
  X deriv(const X& x, const std::vector<double>& cmd) const {
    const int n = static_cast<int>(thrust_.size());
    X d = X::Zero(x.size());
    const Quat q = Quat(x(6), x(7), x(8), x(9)).normalized();
    const Vec3 v = x.segment<3>(3);
    const Vec3 w = x.segment<3>(10);
    double F = 0.0;
    Vec3 tau = Vec3::Zero();
    for (int i = 0; i < n; ++i) {
      const double T = x(13 + i);
      const RotorParams& r = p_.rotors[i];
      F += T;
      tau += r.p_B_m.cross(Vec3(0, 0, T));
      tau.z() += -static_cast<double>(r.spin_dir) * r.drag_torque_coeff_m * T;
      d(13 + i) = (cmd[i] - T) / r.time_constant_s;
    }
    const Vec3 f_W = q * Vec3(0, 0, F) - Vec3(0, 0, p_.mass_kg * kGravity_mps2) -
                     p_.linear_drag_Nspm.cwiseProduct(v);
    d.segment<3>(0) = v;
    d.segment<3>(3) = f_W / p_.mass_kg;
    const Quat qd = q * Quat(0.0, w.x(), w.y(), w.z());
    d(6) = 0.5 * qd.w();
    d(7) = 0.5 * qd.x();
    d(8) = 0.5 * qd.y();
    d(9) = 0.5 * qd.z();
    const Mat3& J = p_.inertia_B_kgm2;
    d.segment<3>(10) = J.ldlt().solve(tau - w.cross(J * w));
    return d;
  }

  VehicleParams p_;
  std::vector<double> thrust_;
};

}  // namespace apfsim::control::testing
