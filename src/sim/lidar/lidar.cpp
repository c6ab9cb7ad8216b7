#include "sim/lidar/lidar.hpp"

#include <cmath>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if APFSIM_HAS_SIMD_LEVELS
#include <immintrin.h>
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

  // Ray i's column, floor((i + 0.5) / channels), exact for fewer than 2^51
  // rays (the quotient is at least 0.5 / channels from an integer).
  size_t column(std::uint32_t i) const { return static_cast<size_t>((static_cast<double>(i) + 0.5) * per_channel); }
  // Writes return k's ring, range and object (all but its point) and
  // returns its range [m], with its ray's column and channel in *col, *ch.
  double head(size_t k, size_t* col, size_t* ch) const {
    const std::uint32_t i = ray[k];
    *col = column(i);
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

// returns_without_noise's rays from..n-1, one at a time, after the kept
// returns before them: every ray is written, the count advances by the test.
size_t returns_one_by_one(const float* range, const int* object, size_t from, size_t n, double range_max,
                          std::uint32_t* ret, size_t kept) {
  for (size_t i = from; i < n; ++i) {
    ret[kept] = static_cast<std::uint32_t>(i);
    kept += static_cast<size_t>(static_cast<int>(object[i] != kNoHit) & static_cast<int>(in_range(range[i], range_max)));
  }
  return kept;
}

// The rays i < n with a return (a hit, its range in (0, range_max]) into
// ret, in ray order; returns their count. ret has room for n + 16: every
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
    kept += static_cast<size_t>((0x4332322132212110ull >> (4 * m)) & 0xF);  // m's bits set
  }
#endif
  return returns_one_by_one(range, object, i, n, range_max, ret, kept);
}

#if APFSIM_HAS_SIMD_LEVELS
APFSIM_AVX512_WARNINGS_OFF
// returns_without_noise with AVX-512F, 16 rays a step: the same tests (the
// range in double, ordered compares as C's), the kept lanes' indices
// compressed in a register (a compress to memory is slow on some CPUs) and
// stored whole.
APFSIM_TARGET_AVX512 size_t returns_without_noise_avx512(const float* range, const int* object, size_t n,
                                                         double range_max, std::uint32_t* ret) {
  size_t kept = 0, i = 0;
  const __m512d zero = _mm512_setzero_pd(), top = _mm512_set1_pd(range_max);
  const __m512i no_hit = _mm512_set1_epi32(kNoHit);
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  for (; i + 16 <= n; i += 16) {
    const __m512 r = _mm512_loadu_ps(range + i);
    const __m512d lo = _mm512_cvtps_pd(_mm512_castps512_ps256(r));
    const __m512d hi = _mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(r), 1)));
    const unsigned hit = _mm512_cmpneq_epi32_mask(_mm512_loadu_si512(object + i), no_hit);
    const unsigned in_lo = _mm512_cmp_pd_mask(lo, zero, _CMP_GT_OQ) & _mm512_cmp_pd_mask(lo, top, _CMP_LE_OQ);
    const unsigned in_hi = _mm512_cmp_pd_mask(hi, zero, _CMP_GT_OQ) & _mm512_cmp_pd_mask(hi, top, _CMP_LE_OQ);
    const auto m = static_cast<__mmask16>((in_lo | (in_hi << 8)) & hit);
    const __m512i idx = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(i)), lane);
    _mm512_storeu_si512(ret + kept, _mm512_maskz_compress_epi32(m, idx));
    kept += static_cast<size_t>(__builtin_popcount(m));
  }
  return returns_one_by_one(range, object, i, n, range_max, ret, kept);
}

// Eight points' x, y and z (xyz[0..2]) as the 24 floats of eight Vector3f
// at out: output float m is x, y or z (m % 3) of point m / 3, taken from the
// lanes of (x | y) and z.
APFSIM_TARGET_AVX512 APFSIM_INLINE_ALWAYS void store_points_avx512(const __m256 xyz[3], float* out) {
  const __m512i first = _mm512_setr_epi32(0, 8, 16, 1, 9, 17, 2, 10, 18, 3, 11, 19, 4, 12, 20, 5);
  const __m512i second = _mm512_setr_epi32(13, 21, 6, 14, 22, 7, 15, 23, 0, 0, 0, 0, 0, 0, 0, 0);
  const __m512 xy = _mm512_castpd_ps(
      _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_castps_pd(xyz[0])), _mm256_castps_pd(xyz[1]), 1));
  const __m512 z = _mm512_castps256_ps512(xyz[2]);
  _mm512_storeu_ps(out, _mm512_permutex2var_ps(xy, first, z));
  _mm256_storeu_ps(out + 16, _mm512_castps512_ps256(_mm512_permutex2var_ps(xy, second, z)));
}

// The azimuth factors of eight returns' columns `col` (col0 and col7 the
// first and last): a permute of the eight columns from col0 where they lie
// within them, else gathers.
APFSIM_TARGET_AVX512 APFSIM_INLINE_ALWAYS void azimuth_factors_avx512(const ReturnWriter& w, __m256i col, size_t col0,
                                                                    size_t col7, size_t columns, __m512d* ca,
                                                                    __m512d* sa) {
  if (col7 - col0 < 8 && col0 + 8 <= columns) {
    const __m512i rel = _mm512_cvtepu32_epi64(_mm256_sub_epi32(col, _mm256_set1_epi32(static_cast<int>(col0))));
    *ca = _mm512_permutexvar_pd(rel, _mm512_loadu_pd(w.cos_az + col0));
    *sa = _mm512_permutexvar_pd(rel, _mm512_loadu_pd(w.sin_az + col0));
  } else {
    *ca = _mm512_i32gather_pd(col, w.cos_az, 8);
    *sa = _mm512_i32gather_pd(col, w.sin_az, 8);
  }
}

// Pass 2 with AVX-512F, eight returns a step, while eight are left; returns
// the first return not written. Each return's work is ReturnWriter::two's,
// lane by lane: the column and channel, the ring, range and object, the
// direction's products and the point's sums in the same order; the points'
// x, y and z are then interleaved into the 24 floats of eight Vector3f.
// The factors and hits come from in-register permutes of the tables where
// the eight returns lie close together (up to 16 channels; eight columns;
// 16 rays), which they mostly do, and from gathers where not. `rays` and
// `columns` bound the tables.
APFSIM_TARGET_AVX512 size_t points_avx512(const ReturnWriter& w, size_t kept, size_t rays, size_t columns,
                                          const Vec3& o_W, const Mat3& R) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points are packed float triples");
  const __m512d half = _mm512_set1_pd(0.5), per_channel = _mm512_set1_pd(w.per_channel);
  const __m256i channels = _mm256_set1_epi32(static_cast<int>(w.channels));
  // The channel factors in two registers each (up to 16 channels).
  const bool few_channels = w.channels <= 16;
  alignas(64) double el[2][16] = {};
  for (size_t c = 0; few_channels && c < w.channels; ++c) {
    el[0][c] = w.cos_el[c];
    el[1][c] = w.sin_el[c];
  }
  const __m512d cos_el[2] = {_mm512_load_pd(el[0]), _mm512_load_pd(el[0] + 8)};
  const __m512d sin_el[2] = {_mm512_load_pd(el[1]), _mm512_load_pd(el[1] + 8)};
  size_t k = 0;
  for (; k + 8 <= kept; k += 8) {
    const __m256i ray = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w.ray + k));
    const __m256i col = _mm512_cvttpd_epi32(_mm512_mul_pd(_mm512_add_pd(_mm512_cvtepi32_pd(ray), half), per_channel));
    const __m256i ch = _mm256_sub_epi32(ray, _mm256_mullo_epi32(col, channels));
    const std::uint32_t i0 = w.ray[k], i7 = w.ray[k + 7];
    // The rays' hits: a permute of the 16 rays from i0 where the eight lie
    // within them, else gathers.
    const bool near_rays = i7 - i0 < 16 && i0 + 16 <= rays;
    const __m512i rel = _mm512_castsi256_si512(_mm256_sub_epi32(ray, _mm256_set1_epi32(static_cast<int>(i0))));
    const __m256i object =
        near_rays ? _mm512_castsi512_si256(_mm512_permutexvar_epi32(rel, _mm512_loadu_si512(w.object + i0)))
                  : _mm256_i32gather_epi32(w.object, ray, 4);
    __m512d r;
    __m256 r_f;
    if (w.noisy_range != nullptr) {
      r = _mm512_loadu_pd(w.noisy_range + k);
      r_f = _mm512_cvtpd_ps(r);
    } else {
      r_f = near_rays ? _mm512_castps512_ps256(_mm512_permutexvar_ps(rel, _mm512_loadu_ps(w.range + i0)))
                      : _mm256_i32gather_ps(w.range, ray, 4);
      r = _mm512_cvtps_pd(r_f);
    }
    _mm_storeu_si128(reinterpret_cast<__m128i*>(w.ring + k),
                     _mm256_castsi256_si128(_mm512_cvtepi32_epi16(_mm512_castsi256_si512(ch))));
    _mm256_storeu_ps(w.range_out + k, r_f);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(w.object_out + k), object);
    __m512d ce, se, ca, sa;
    if (few_channels) {
      const __m512i ch64 = _mm512_cvtepu32_epi64(ch);
      ce = _mm512_permutex2var_pd(cos_el[0], ch64, cos_el[1]);
      se = _mm512_permutex2var_pd(sin_el[0], ch64, sin_el[1]);
    } else {
      ce = _mm512_i32gather_pd(ch, w.cos_el, 8);
      se = _mm512_i32gather_pd(ch, w.sin_el, 8);
    }
    azimuth_factors_avx512(w, col, w.column(i0), w.column(i7), columns, &ca, &sa);
    const __m512d d[3] = {_mm512_mul_pd(ce, ca), _mm512_mul_pd(ce, sa), se};
    __m256 xyz[3];
    for (int row = 0; row < 3; ++row) {
      __m512d term[3];
      for (int j = 0; j < 3; ++j) term[j] = _mm512_mul_pd(_mm512_mul_pd(r, _mm512_set1_pd(R(row, j))), d[j]);
      const __m512d sum = row < 2 ? _mm512_add_pd(_mm512_add_pd(term[0], term[1]), term[2])
                                  : _mm512_add_pd(term[0], _mm512_add_pd(term[1], term[2]));
      xyz[row] = _mm512_cvtpd_ps(_mm512_add_pd(_mm512_set1_pd(o_W(row)), sum));
    }
    store_points_avx512(xyz, w.points[k].data());
  }
  return k;
}
APFSIM_AVX512_WARNINGS_ON
#endif

}  // namespace

SimdLevel Lidar::set_simd(SimdLevel level) {
  simd_ = simd_clamp(level);
  return simd_;
}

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
  // (16 spare slots: a vector step writes whole). With noise, a draw for every ray that hit, in ray
  // order, and the noisy range kept beside the ray.
  returns_.resize(n + 16);
  std::uint32_t* ret = returns_.data();
  const float* range = hits_.range_m.data();
  const int* object = hits_.object.data();
  size_t kept = 0;
  // The AVX-512F loops (indices in 32-bit lanes); AVX2 and the baseline
  // run the SSE2 ones.
#if APFSIM_HAS_SIMD_LEVELS
  const bool vector_512 = simd_ == SimdLevel::kAvx512 && n < (size_t{1} << 31);
#else
  const bool vector_512 = false;
#endif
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
    kept = vector_512 ? returns_without_noise_avx512(range, object, n, range_max, ret)
                      : returns_without_noise(range, object, n, range_max, ret);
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
#if APFSIM_HAS_SIMD_LEVELS
  if (vector_512) k = points_avx512(w, kept, n, static_cast<size_t>(pattern_.columns()), o_W, R);
#endif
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
