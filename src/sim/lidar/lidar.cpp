#include "sim/lidar/lidar.hpp"

#include <cmath>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace apfsim::sim {

namespace {

// A hit's (noisy) range is a return when it lies in (0, max].
inline bool in_range(double r, double range_max) { return r > 0.0 && r <= range_max; }

// Pass 2's per-return work: point, ring, range and object of return k.
struct ReturnWriter {
  const double *cos_el, *sin_el, *cos_az, *sin_az;  // the pattern's factors
  const std::uint32_t* ray;                         // per return
  const double* noisy_range;                        // per return, or null
  const float* range;                               // per ray
  const int* object;                                // per ray
  size_t channels;
  double per_channel;  // 1 / channels
  Eigen::Vector3f* points;
  std::uint16_t* ring;
  float* range_out;
  int* object_out;

  // Writes return k's ring, range and object (all but its point) and
  // returns its range [m], with its ray's column and channel in *col, *ch.
  // The column is floor((ray + 0.5) / channels), exact for fewer than 2^51
  // rays (the quotient is at least 0.5 / channels from an integer).
  double head(size_t k, size_t* col, size_t* ch) const {
    const std::uint32_t i = ray[k];
    *col = static_cast<size_t>((static_cast<double>(i) + 0.5) * per_channel);
    *ch = i - *col * channels;
    const double r = noisy_range ? noisy_range[k] : static_cast<double>(range[i]);
    ring[k] = static_cast<std::uint16_t>(*ch);
    range_out[k] = static_cast<float>(r);
    object_out[k] = object[i];
    return r;
  }
  void one(size_t k, const Vec3& o_W, const Mat3& R) const {
    size_t col = 0, ch = 0;
    const double r = head(k, &col, &ch);
    const Vec3 d = ScanPattern::direction_S(cos_el[ch], sin_el[ch], cos_az[col], sin_az[col]);
    const Vec3 p = o_W + r * (R * d);
    points[k] = p.cast<float>();
  }
#if defined(__SSE2__)
  // Returns k and k + 1 at once: direction_S's products, then the
  // operations Eigen makes of o + r * (R * d) for each: r folded into R,
  // rows x and y summed (a + b) + c and row z a + (b + c)
  // (Lidar.ScanKeepsExactly... compares the two bit for bit).
  void two(size_t k, const Vec3& o_W, const Mat3& R) const {
    size_t col0 = 0, ch0 = 0, col1 = 0, ch1 = 0;
    const double r0 = head(k, &col0, &ch0);
    const double r1 = head(k + 1, &col1, &ch1);
    const __m128d r = _mm_set_pd(r1, r0);
    const __m128d ce = _mm_set_pd(cos_el[ch1], cos_el[ch0]);
    const __m128d d[3] = {_mm_mul_pd(ce, _mm_set_pd(cos_az[col1], cos_az[col0])),
                          _mm_mul_pd(ce, _mm_set_pd(sin_az[col1], sin_az[col0])), _mm_set_pd(sin_el[ch1], sin_el[ch0])};
    alignas(16) float xyz[3][4];
    for (int row = 0; row < 3; ++row) {
      __m128d term[3];
      for (int j = 0; j < 3; ++j) term[j] = _mm_mul_pd(_mm_mul_pd(r, _mm_set1_pd(R(row, j))), d[j]);
      const __m128d sum = row < 2 ? _mm_add_pd(_mm_add_pd(term[0], term[1]), term[2])
                                  : _mm_add_pd(term[0], _mm_add_pd(term[1], term[2]));
      _mm_store_ps(xyz[row], _mm_cvtpd_ps(_mm_add_pd(_mm_set1_pd(o_W(row)), sum)));
    }
    points[k] = Eigen::Vector3f(xyz[0][0], xyz[1][0], xyz[2][0]);
    points[k + 1] = Eigen::Vector3f(xyz[0][1], xyz[1][1], xyz[2][1]);
  }
#endif
};

// The rays i < n with a return (a hit, its range in (0, range_max]) into
// ret, in ray order; returns their count. ret has room for n + 3: every
// step writes whole, the count advances by the rays kept. With SSE2, four
// rays a step: the tests as in_range makes them (the range in double), and
// the kept lanes' indices from a table of the 16 masks.
size_t returns_without_noise(const float* range, const int* object, size_t n, double range_max, std::uint32_t* ret) {
  size_t kept = 0, i = 0;
#if defined(__SSE2__)
  alignas(16) static constexpr std::int32_t kLanes[16][4] = {
      {0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {2, 0, 0, 0}, {0, 2, 0, 0}, {1, 2, 0, 0}, {0, 1, 2, 0},
      {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0}, {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};
  const __m128d zero = _mm_setzero_pd(), top = _mm_set1_pd(range_max);
  const __m128i no_hit = _mm_set1_epi32(kNoHit);
  for (; i + 4 <= n; i += 4) {
    const __m128 r = _mm_loadu_ps(range + i);
    const __m128d lo = _mm_cvtps_pd(r), hi = _mm_cvtps_pd(_mm_movehl_ps(r, r));
    const int in = _mm_movemask_pd(_mm_and_pd(_mm_cmpgt_pd(lo, zero), _mm_cmple_pd(lo, top))) |
                   (_mm_movemask_pd(_mm_and_pd(_mm_cmpgt_pd(hi, zero), _mm_cmple_pd(hi, top))) << 2);
    const __m128i o = _mm_loadu_si128(reinterpret_cast<const __m128i*>(object + i));
    const int hit = ~_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(o, no_hit))) & 0xF;
    const int m = in & hit;
    const __m128i idx = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(i)), _mm_load_si128(reinterpret_cast<const __m128i*>(kLanes[m])));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(ret + kept), idx);
    kept += static_cast<size_t>(__builtin_popcount(static_cast<unsigned>(m)));
  }
#endif
  for (; i < n; ++i) {
    ret[kept] = static_cast<std::uint32_t>(i);
    kept += static_cast<size_t>(static_cast<int>(object[i] != kNoHit) & static_cast<int>(in_range(range[i], range_max)));
  }
  return kept;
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
  const size_t n = hits_.range_m.size();
  const size_t channels = static_cast<size_t>(pattern_.channels());
  const double range_max = config_.range_max_m;

  // Pass 1: the rays with a return, in ray order. Without noise,
  // branch-free: every ray is written and the count advances by the test
  // (one spare slot). With noise, a draw for every ray that hit, in ray
  // order, and the noisy range kept beside the ray.
  returns_.resize(n + 4);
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
    kept = returns_without_noise(range, object, n, range_max, ret);
  }

  // Pass 2: the points. A ray's direction is rebuilt from the pattern's
  // factors (exactly its directions_S()), which stay in cache where the
  // directions (24 bytes a ray) would not. Plain pointers: writes through
  // out's vectors could otherwise alias everything the loop reads.
  out->points_W_m.resize(kept);
  out->ring.resize(kept);
  out->range_m.resize(kept);
  out->object.resize(kept);
  const ReturnWriter w{pattern_.cos_elevation().data(), pattern_.sin_elevation().data(),
                       pattern_.cos_azimuth().data(),   pattern_.sin_azimuth().data(),
                       ret,                             noisy ? noisy_range_.data() : nullptr,
                       range,                           object,
                       channels,                        1.0 / static_cast<double>(channels),
                       out->points_W_m.data(),          out->ring.data(),
                       out->range_m.data(),             out->object.data()};
  const Vec3 o_W = p_W_m;
  const Mat3 R = R_WS;
  size_t k = 0;
#if defined(__SSE2__)
  for (; k + 2 <= kept; k += 2) w.two(k, o_W, R);
#endif
  for (; k < kept; ++k) w.one(k, o_W, R);
  out->hits = static_cast<int>(kept);
}

LidarScan Lidar::scan(const Vec3& p_W_m, const Mat3& R_WS, std::mt19937_64* rng) {
  LidarScan s;
  scan(p_W_m, R_WS, rng, &s);
  return s;
}

}  // namespace apfsim::sim
