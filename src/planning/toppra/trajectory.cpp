#include "planning/toppra/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace apfsim::planning {

Trajectory Trajectory::from_grid(CubicSplinePath path, std::vector<double> s, std::vector<double> sd,
                                 std::vector<double> u, std::vector<double> t) {
  Trajectory traj;
  traj.path_ = std::move(path);
  traj.s_ = std::move(s);
  traj.sd_ = std::move(sd);
  traj.u_ = std::move(u);
  traj.t_ = std::move(t);
  if (traj.s_.empty()) {
    traj.s_ = {0.0};
    traj.sd_ = {0.0};
    traj.t_ = {0.0};
    traj.u_.clear();
  }
  return traj;
}

int Trajectory::interval_at(double t) const {
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const int i = static_cast<int>(it - t_.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(u_.size()) - 1);
}

void Trajectory::state_at(double t, double* s, double* sd, double* sdd, int* i) const {
  const double T = duration_s();
  if (!u_.empty() && t == 0.0 && sd_.front() > 0.0) {  // a start in motion (a re-plan): its own speed
    *s = 0.0;
    *sd = sd_.front();
    *sdd = u_.front();
    *i = 0;
    return;
  }
  if (u_.empty() || !(t > 0.0)) {  // before the start (or NaN): at rest at s = 0
    *s = 0.0;
    *sd = 0.0;
    *sdd = 0.0;
    *i = -1;
    return;
  }
  if (t >= T) {
    *s = s_.back();
    *sd = 0.0;
    *sdd = 0.0;
    *i = -1;
    return;
  }
  const int k = interval_at(t);
  const size_t ku = static_cast<size_t>(k);
  const double tau = t - t_[ku];
  const double uk = u_[ku];
  *s = std::clamp(s_[ku] + tau * (sd_[ku] + 0.5 * uk * tau), s_[ku], s_[ku + 1]);
  *sd = std::max(0.0, sd_[ku] + uk * tau);
  *sdd = uk;
  *i = k;
}

TrajectoryPoint Trajectory::sample(double t_s) const {
  const double T = duration_s();
  const double t = std::isnan(t_s) ? 0.0 : std::clamp(t_s, 0.0, T);
  double s = 0.0, sd = 0.0, sdd = 0.0;
  int i = -1;
  state_at(t, &s, &sd, &sdd, &i);
  TrajectoryPoint pt;
  pt.t_s = t;
  Vec3 dq, ddq;
  path_.eval(s, &pt.p_W_m, &dq, &ddq);
  if (i >= 0) {
    pt.v_W_mps = dq * sd;
    pt.a_W_mps2 = dq * sdd + ddq * (sd * sd);
    pt.j_W_mps3 = path_.d3(s) * (sd * sd * sd) + ddq * (3.0 * sd * sdd);
  }
  return pt;
}

std::vector<TrajectoryPoint> Trajectory::sample_uniform(double rate_hz, std::size_t keep_every) const {
  std::vector<TrajectoryPoint> out;
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) return out;
  keep_every = std::max<std::size_t>(1, keep_every);
  const double T = duration_s();
  const double dt = 1.0 / rate_hz;
  const auto n = static_cast<size_t>(std::floor(T / dt));
  out.reserve(n / keep_every + 2);
  for (size_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (t >= T - 1e-12 * std::max(1.0, T)) break;
    if (k % keep_every == 0) out.push_back(sample(t));
  }
  out.push_back(sample(T));
  return out;
}

double Trajectory::s_at(double t_s) const {
  const double t = std::isnan(t_s) ? 0.0 : std::clamp(t_s, 0.0, duration_s());
  double s = 0.0, sd = 0.0, sdd = 0.0;
  int i = -1;
  state_at(t, &s, &sd, &sdd, &i);
  return s;
}

double Trajectory::sd_at(double t_s) const {
  const double t = std::isnan(t_s) ? 0.0 : std::clamp(t_s, 0.0, duration_s());
  double s = 0.0, sd = 0.0, sdd = 0.0;
  int i = -1;
  state_at(t, &s, &sd, &sdd, &i);
  return sd;
}

double Trajectory::heading_rad(double t_s) const {
  const Vec3 dq = path_.d1(s_at(t_s));
  if (std::hypot(dq.x(), dq.y()) < 1e-12) return 0.0;
  return std::atan2(dq.y(), dq.x());
}

}  // namespace apfsim::planning
