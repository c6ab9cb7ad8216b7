#include "control/mixer/mixer.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfsim::control {

namespace {
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, Mixer::kMaxRotors, 1>;  // no heap
}  // namespace

Status Mixer::configure(const std::vector<RotorParams>& rotors, const MixerConfig& config) {
  B_.resize(4, 0);
  Binv_.resize(0, 4);
  const int n = static_cast<int>(rotors.size());
  if (n < 4 || n > kMaxRotors) {
    return Status::Error(Status::Code::kInvalidInput, "mixer: need 4..16 rotors");
  }
  if (!std::isfinite(config.min_thrust_N) || config.min_thrust_N < 0.0) {
    return Status::Error(Status::Code::kInvalidInput, "mixer: min_thrust_N must be >= 0");
  }
  Allocation B(4, n);
  Eigen::VectorXd lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    const RotorParams& r = rotors[i];
    if (!r.p_B_m.allFinite() || !std::isfinite(r.drag_torque_coeff_m) ||
        !(r.thrust_max_N > config.min_thrust_N) || !std::isfinite(r.thrust_max_N) ||
        (r.spin_dir != 1 && r.spin_dir != -1)) {
      return Status::Error(Status::Code::kInvalidInput, "mixer: invalid rotor parameters");
    }
    B(0, i) = 1.0;
    B(1, i) = r.p_B_m.y();
    B(2, i) = -r.p_B_m.x();
    B(3, i) = -static_cast<double>(r.spin_dir) * r.drag_torque_coeff_m;
    lo(i) = config.min_thrust_N;
    hi(i) = r.thrust_max_N;
  }
  const Eigen::Matrix4d BBt = B * B.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(BBt);
  const double ev_max = es.eigenvalues().maxCoeff();
  const double ev_min = es.eigenvalues().minCoeff();
  if (!(ev_min > 1e-10 * std::max(1.0, ev_max))) {
    return Status::Error(Status::Code::kInvalidInput,
                         "mixer: allocation matrix is rank deficient (rotor layout cannot "
                         "produce all of thrust, roll, pitch and yaw)");
  }
  B_ = B;
  Binv_ = B.transpose() * BBt.inverse();
  lo_ = lo;
  hi_ = hi;
  config_ = config;
  // Largest collective with zero torque (scale the pure-collective pattern).
  const Eigen::VectorXd uF = Binv_.col(0);
  double fmax = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    if (uF(i) > 1e-12) fmax = std::min(fmax, hi(i) / uF(i));
  }
  max_collective_N_ = std::isfinite(fmax) ? fmax : 0.0;
  return Status::Ok();
}

bool Mixer::shift_interval(const Eigen::Ref<const Eigen::VectorXd>& base, double* dmin,
                           double* dmax) const {
  double a = -std::numeric_limits<double>::infinity();
  double b = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < base.size(); ++i) {
    const double u = Binv_(i, 0);
    if (std::abs(u) < 1e-12) {
      if (base(i) < lo_(i) - 1e-12 || base(i) > hi_(i) + 1e-12) return false;
      continue;
    }
    double l = (lo_(i) - base(i)) / u;
    double h = (hi_(i) - base(i)) / u;
    if (l > h) std::swap(l, h);
    a = std::max(a, l);
    b = std::min(b, h);
  }
  *dmin = a;
  *dmax = b;
  return a <= b + 1e-12;
}

Eigen::Vector4d Mixer::wrench(const std::vector<double>& thrust_N) const {
  Eigen::Vector4d w = Eigen::Vector4d::Zero();
  if (static_cast<int>(thrust_N.size()) != B_.cols()) return w;
  for (int i = 0; i < B_.cols(); ++i) w += B_.col(i) * thrust_N[i];
  return w;
}

Status Mixer::mix(double collective_N, const Vec3& torque_B_Nm, MixerOutput* out) const {
  if (out == nullptr) return Status::Error(Status::Code::kInvalidInput, "mixer: null output");
  const int n = num_rotors();
  out->thrust_N.assign(n, 0.0);
  if (n == 0) return Status::Error(Status::Code::kInvalidInput, "mixer: not configured");
  Status status = Status::Ok();
  double F = collective_N;
  Vec3 tau = torque_B_Nm;
  if (!std::isfinite(F) || !tau.allFinite()) {
    // Replace the non-finite parts by zero (torque) / zero (collective) and
    // report the error; the output is still a valid thrust vector.
    F = std::isfinite(F) ? F : 0.0;
    tau = tau.allFinite() ? tau : Vec3::Zero();
    status = Status::Error(Status::Code::kNonFinite, "mixer: non-finite demand");
  }

  Vec uF(n), urp(n), uy(n), base(n);
  uF = Binv_.col(0);
  urp = Binv_.col(1) * tau.x() + Binv_.col(2) * tau.y();
  uy = Binv_.col(3) * tau.z();

  // Stage 1: roll/pitch at the largest scale that fits with some shift.
  auto fits = [&](double k_rp, double k_y, double* dmin, double* dmax) {
    Vec b = uF * F + k_rp * urp + k_y * uy;
    return shift_interval(b, dmin, dmax);
  };
  double dmin = 0.0, dmax = 0.0;
  double k_rp = 1.0;
  if (!fits(1.0, 0.0, &dmin, &dmax)) {
    double lo = 0.0, hi = 1.0;
    if (!fits(0.0, 0.0, &dmin, &dmax)) {
      hi = 0.0;  // not even the collective fits: clip below
    }
    for (int it = 0; it < 40 && hi > 0.0; ++it) {
      const double mid = 0.5 * (lo + hi);
      double a, b;
      if (fits(mid, 0.0, &a, &b)) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    k_rp = lo;
    if (!fits(k_rp, 0.0, &dmin, &dmax)) {
      dmin = dmax = 0.0;
    }
  }
  const double shift = std::clamp(0.0, dmin, dmax);

  // Stage 2: yaw at the largest scale that fits at this shift.
  auto fits_yaw = [&](double k_y) {
    Vec b = uF * (F + shift) + k_rp * urp + k_y * uy;
    for (int i = 0; i < n; ++i) {
      if (b(i) < lo_(i) - 1e-9 || b(i) > hi_(i) + 1e-9) return false;
    }
    return true;
  };
  double k_y = 1.0;
  if (!fits_yaw(1.0)) {
    double lo = 0.0, hi = 1.0;
    if (!fits_yaw(0.0)) hi = 0.0;
    for (int it = 0; it < 40 && hi > 0.0; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (fits_yaw(mid)) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    k_y = lo;
  }
  base = uF * (F + shift) + k_rp * urp + k_y * uy;
  bool clipped = false;
  for (int i = 0; i < n; ++i) {
    const double t = std::clamp(base(i), lo_(i), hi_(i));
    clipped = clipped || std::abs(t - base(i)) > 1e-9;
    out->thrust_N[i] = t;
  }
  const Eigen::Vector4d w = wrench(out->thrust_N);
  out->collective_N = w(0);
  out->torque_B_Nm = w.tail<3>();
  out->roll_pitch_scale = k_rp;
  out->yaw_scale = k_y;
  out->collective_shift_N = shift;
  out->saturated = clipped || k_rp < 1.0 || k_y < 1.0 || std::abs(shift) > 1e-9;
  return status;
}

}  // namespace apfsim::control
