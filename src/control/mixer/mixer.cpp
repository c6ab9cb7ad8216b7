#include "control/mixer/mixer.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfsim::control {

namespace {
// Replaces non-finite parts of the demand by zero: collective F [N], torque tau [N m, B].
Status sanitize_demand(double* F, Vec3* tau) {
  if (std::isfinite(*F) && tau->allFinite()) return Status::Ok();
  // Report the error; the output is still a valid thrust vector.
  *F = std::isfinite(*F) ? *F : 0.0;
  *tau = tau->allFinite() ? *tau : Vec3::Zero();
  return Status::Error(Status::Code::kNonFinite, "mixer: non-finite demand");
}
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

double Mixer::roll_pitch_stage(const Patterns& u, double F, double* shift) const {
  // Whether F uF + k_rp urp + k_y uy fits with some shift; the shift interval [N].
  auto fits = [&](double k_rp, double k_y, double* dmin, double* dmax) {
    RotorVector b = u.F * F + k_rp * u.rp + k_y * u.y;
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
  *shift = std::clamp(0.0, dmin, dmax);
  return k_rp;
}

double Mixer::yaw_stage(const Patterns& u, double F, double shift, double k_rp) const {
  const int n = num_rotors();
  // Whether yaw scale k_y fits the rotor limits at this shift and roll/pitch scale.
  auto fits_yaw = [&](double k_y) {
    RotorVector b = u.F * (F + shift) + k_rp * u.rp + k_y * u.y;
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
  return k_y;
}

bool Mixer::clip_thrusts(const RotorVector& base, std::vector<double>* thrust_N) const {
  const int n = num_rotors();
  bool clipped = false;
  for (int i = 0; i < n; ++i) {
    const double t = std::clamp(base(i), lo_(i), hi_(i));
    clipped = clipped || std::abs(t - base(i)) > 1e-9;
    (*thrust_N)[i] = t;
  }
  return clipped;
}

Status Mixer::mix(double collective_N, const Vec3& torque_B_Nm, MixerOutput* out) const {
  if (out == nullptr) return Status::Error(Status::Code::kInvalidInput, "mixer: null output");
  const int n = num_rotors();
  out->thrust_N.assign(n, 0.0);
  if (n == 0) return Status::Error(Status::Code::kInvalidInput, "mixer: not configured");
  double F = collective_N;
  Vec3 tau = torque_B_Nm;
  Status status = sanitize_demand(&F, &tau);

  Patterns u;
  u.F.resize(n);
  u.rp.resize(n);
  u.y.resize(n);
  RotorVector base(n);
  u.F = Binv_.col(0);
  u.rp = Binv_.col(1) * tau.x() + Binv_.col(2) * tau.y();
  u.y = Binv_.col(3) * tau.z();

  // Stage 1: roll/pitch at the largest scale that fits with some shift.
  double shift = 0.0;
  const double k_rp = roll_pitch_stage(u, F, &shift);
  // Stage 2: yaw at the largest scale that fits at this shift.
  const double k_y = yaw_stage(u, F, shift, k_rp);
  // Stage 3: final clip (numerical safety).
  base = u.F * (F + shift) + k_rp * u.rp + k_y * u.y;
  const bool clipped = clip_thrusts(base, &out->thrust_N);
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
