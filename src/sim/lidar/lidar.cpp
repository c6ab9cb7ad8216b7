#include "sim/lidar/lidar.hpp"

#include <cmath>
#include <stdexcept>

namespace apfsim::sim {

namespace {

// A hit's (noisy) range is a return when it lies in (0, max].
inline bool in_range(double r, double range_max) { return r > 0.0 && r <= range_max; }

// The returns Lidar::scan keeps without noise.
size_t count_returns(const RayHits& hits, double range_max) {
  const float* range = hits.range_m.data();
  const int* object = hits.object.data();
  size_t count = 0;
  for (size_t i = 0; i < hits.range_m.size(); ++i) {
    count += static_cast<size_t>(object[i] != kNoHit && in_range(range[i], range_max));
  }
  return count;
}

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
  // Sized for the returns kept before the hot loop, which writes by index
  // rather than pushing. Without noise the returns are counted first (the
  // loop's own test), so that the vectors change size by the difference
  // from the last scan instead of growing to every ray, zero-filled, and
  // shrinking back (about 290 KB of zeroes a scan in an open world); with
  // noise they are sized for every ray and cut after the loop.
  const size_t n = hits_.range_m.size();
  const double range_max = config_.range_max_m;
  const size_t size = noisy ? n : count_returns(hits_, range_max);
  out->points_W_m.resize(size);
  out->ring.resize(size);
  out->range_m.resize(size);
  out->object.resize(size);

  std::normal_distribution<double> noise(0.0, noisy ? config_.noise_std_m : 1.0);
  // Plain pointers: writes through out's vectors could otherwise alias
  // everything the loop reads, and every data() would be reloaded per ray.
  // The directions are rebuilt from the pattern's factors (exactly its
  // directions_S()), which stay in cache where the directions would not.
  const double* cos_el = pattern_.cos_elevation().data();
  const double* sin_el = pattern_.sin_elevation().data();
  const double* cos_az = pattern_.cos_azimuth().data();
  const double* sin_az = pattern_.sin_azimuth().data();
  const float* range = hits_.range_m.data();
  const int* object = hits_.object.data();
  Eigen::Vector3f* points = out->points_W_m.data();
  std::uint16_t* ring = out->ring.data();
  float* range_out = out->range_m.data();
  int* object_out = out->object.data();
  const size_t channels = static_cast<size_t>(pattern_.channels());
  const size_t columns = n / channels;  // the pattern's columns: a hit per ray
  size_t kept = 0;
  for (size_t col = 0, i = 0; col < columns; ++col) {
    for (size_t ch = 0; ch < channels; ++ch, ++i) {
      if (object[i] == kNoHit) continue;
      double r = range[i];
      if (noisy) r += noise(*rng);
      if (!in_range(r, range_max)) continue;
      const Vec3 d(cos_el[ch] * cos_az[col], cos_el[ch] * sin_az[col], sin_el[ch]);
      const Vec3 p = p_W_m + r * (R_WS * d);
      points[kept] = p.cast<float>();
      ring[kept] = static_cast<std::uint16_t>(ch);
      range_out[kept] = static_cast<float>(r);
      object_out[kept] = object[i];
      ++kept;
    }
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
