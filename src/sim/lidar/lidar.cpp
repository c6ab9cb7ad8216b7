#include "sim/lidar/lidar.hpp"

#include <cmath>
#include <stdexcept>

namespace apfsim::sim {

Lidar::Lidar(const LidarConfig& config, std::shared_ptr<RayCaster> caster)
    : config_(config), pattern_(config), caster_(std::move(caster)) {
  if (!caster_) throw std::invalid_argument("Lidar: null ray caster");
  caster_->set_layout(pattern_.channels());
}

void Lidar::scan(const Vec3& p_W_m, const Mat3& R_WS, std::mt19937_64* rng, LidarScan* out) {
  const bool noisy = config_.noise_std_m > 0.0;
  if (noisy && rng == nullptr) throw std::invalid_argument("Lidar::scan: noise is on but rng is null");
  caster_->cast_scan(p_W_m, R_WS, pattern_, config_.range_max_m, &hits_);

  out->origin_W_m = p_W_m;
  out->rays = pattern_.rays();
  // Sized once for every ray and cut to the returns kept: written by index,
  // not pushed, in this hot loop.
  const size_t n = hits_.range_m.size();
  out->points_W_m.resize(n);
  out->ring.resize(n);
  out->range_m.resize(n);
  out->object.resize(n);

  std::normal_distribution<double> noise(0.0, noisy ? config_.noise_std_m : 1.0);
  const auto& dirs = pattern_.directions_S();
  const size_t channels = static_cast<size_t>(pattern_.channels());
  size_t kept = 0;
  for (size_t i = 0; i < n; ++i) {
    if (hits_.object[i] == kNoHit) continue;
    double r = hits_.range_m[i];
    if (noisy) r += noise(*rng);
    if (!(r > 0.0 && r <= config_.range_max_m)) continue;
    const Vec3 p = p_W_m + r * (R_WS * dirs[i]);
    out->points_W_m[kept] = p.cast<float>();
    out->ring[kept] = static_cast<std::uint16_t>(i % channels);
    out->range_m[kept] = static_cast<float>(r);
    out->object[kept] = hits_.object[i];
    ++kept;
  }
  out->points_W_m.resize(kept);
  out->ring.resize(kept);
  out->range_m.resize(kept);
  out->object.resize(kept);
  out->hits = static_cast<int>(out->points_W_m.size());
}

LidarScan Lidar::scan(const Vec3& p_W_m, const Mat3& R_WS, std::mt19937_64* rng) {
  LidarScan s;
  scan(p_W_m, R_WS, rng, &s);
  return s;
}

}  // namespace apfsim::sim
