#include "sim/lidar/lidar.hpp"

#include <cmath>
#include <stdexcept>

namespace apfsim::sim {

namespace {

// A hit's (noisy) range is a return when it lies in (0, max].
inline bool in_range(double r, double range_max) { return r > 0.0 && r <= range_max; }

}  // namespace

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
  const size_t n = hits_.range_m.size();
  const size_t channels = static_cast<size_t>(pattern_.channels());
  const double range_max = config_.range_max_m;

  // Pass 1: the rays with a return, in ray order. Without noise,
  // branch-free: every ray is written and the count advances by the test
  // (one spare slot). With noise, a draw for every ray that hit, in ray
  // order, and the noisy range kept beside the ray.
  returns_.resize(n + 1);
  std::uint32_t* ret = returns_.data();
  const float* range = hits_.range_m.data();
  const int* object = hits_.object.data();
  size_t kept = 0;
  if (noisy) {
    noisy_range_.resize(n);
    std::normal_distribution<double> noise(0.0, config_.noise_std_m);
    for (size_t i = 0; i < n; ++i) {
      if (object[i] == kNoHit) continue;
      const double r = range[i] + noise(*rng);
      if (!in_range(r, range_max)) continue;
      noisy_range_[kept] = r;
      ret[kept++] = static_cast<std::uint32_t>(i);
    }
  } else {
    for (size_t i = 0; i < n; ++i) {
      ret[kept] = static_cast<std::uint32_t>(i);
      kept += static_cast<size_t>(static_cast<int>(object[i] != kNoHit) & static_cast<int>(in_range(range[i], range_max)));
    }
  }

  // Pass 2: the points. A ray's direction is rebuilt from the pattern's
  // factors (exactly its directions_S()), which stay in cache where the
  // directions (24 bytes a ray) would not. Its column is
  // floor((ray + 0.5) / channels), exact for fewer than 2^51 rays (the
  // quotient is at least 0.5 / channels from an integer). Plain pointers:
  // writes through out's vectors could otherwise alias everything the loop
  // reads.
  out->points_W_m.resize(kept);
  out->ring.resize(kept);
  out->range_m.resize(kept);
  out->object.resize(kept);
  const double* cos_el = pattern_.cos_elevation().data();
  const double* sin_el = pattern_.sin_elevation().data();
  const double* cos_az = pattern_.cos_azimuth().data();
  const double* sin_az = pattern_.sin_azimuth().data();
  const double* noisy_range = noisy_range_.data();
  Eigen::Vector3f* points = out->points_W_m.data();
  std::uint16_t* ring = out->ring.data();
  float* range_out = out->range_m.data();
  int* object_out = out->object.data();
  const Vec3 o_W = p_W_m;
  const Mat3 R = R_WS;
  const double per_channel = 1.0 / static_cast<double>(channels);
  for (size_t k = 0; k < kept; ++k) {
    const std::uint32_t i = ret[k];
    const auto col = static_cast<size_t>((static_cast<double>(i) + 0.5) * per_channel);
    const size_t ch = i - col * channels;
    const double r = noisy ? noisy_range[k] : static_cast<double>(range[i]);
    const Vec3 d(cos_el[ch] * cos_az[col], cos_el[ch] * sin_az[col], sin_el[ch]);
    const Vec3 p = o_W + r * (R * d);
    points[k] = p.cast<float>();
    ring[k] = static_cast<std::uint16_t>(ch);
    range_out[k] = static_cast<float>(r);
    object_out[k] = object[i];
  }
  out->hits = static_cast<int>(kept);
}

LidarScan Lidar::scan(const Vec3& p_W_m, const Mat3& R_WS, std::mt19937_64* rng) {
  LidarScan s;
  scan(p_W_m, R_WS, rng, &s);
  return s;
}

}  // namespace apfsim::sim
