// The vector instruction sets a few hot loops are built for, beside the
// baseline x86-64 (SSE2) build, and which one a CPU runs.
//
// A loop built for several levels (the Embree packets' fill, the LiDAR's
// returns and points, the clustering's point filter)
// does the same IEEE operations in the same order at every level: the
// project builds with -ffp-contract=off (no fused multiply-add, which
// AVX-512F carries), and no level reassociates a sum. Every level gives
// the baseline's results bit for bit; the tests compare each level the CPU
// has against the baseline (e.g. Lidar.EveryVectorLevelGivesTheBaselineScan).
#pragma once

#include <cstdlib>
#include <string_view>

namespace apfsim {

enum class SimdLevel {
  kBaseline = 0,  // x86-64's SSE2 (or any other CPU)
  kAvx2 = 1,      // 8 floats, 4 doubles
  kAvx512 = 2,    // AVX-512F (with BMI2): 16 floats, 8 doubles
};

// The best level this CPU runs (checked once, by cpuid).
inline SimdLevel simd_supported() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  static const SimdLevel level = [] {
    __builtin_cpu_init();
    if (!__builtin_cpu_supports("popcnt")) return SimdLevel::kBaseline;
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("bmi2")) return SimdLevel::kAvx512;
    if (__builtin_cpu_supports("avx2")) return SimdLevel::kAvx2;
    return SimdLevel::kBaseline;
  }();
  return level;
#else
  return SimdLevel::kBaseline;
#endif
}

// `wanted`, or the best level the CPU runs if that is lower (a level the
// CPU lacks would stop the process on its first instruction).
inline SimdLevel simd_clamp(SimdLevel wanted) {
  const SimdLevel top = simd_supported();
  return static_cast<int>(wanted) <= static_cast<int>(top) ? wanted : top;
}

// The level named `name` ("baseline", "avx2" or "avx512"); false if it is
// none of them.
inline bool simd_from_name(const char* name, SimdLevel* level) {
  const std::string_view n = name == nullptr ? std::string_view() : std::string_view(name);
  if (n == "baseline") *level = SimdLevel::kBaseline;
  else if (n == "avx2") *level = SimdLevel::kAvx2;
  else if (n == "avx512") *level = SimdLevel::kAvx512;
  else return false;
  return true;
}

// The level the loops run at unless told otherwise: $APFSIM_SIMD (read once)
// if it names a level, clamped to the CPU's best, else the CPU's best. For
// measuring or checking the other levels on one machine; the results are
// the same at every level. (`apfsim` refuses a value that names no level.)
inline SimdLevel simd_default() {
  static const SimdLevel level = [] {
    SimdLevel wanted = SimdLevel::kBaseline;
    if (simd_from_name(std::getenv("APFSIM_SIMD"), &wanted)) return simd_clamp(wanted);
    return simd_supported();
  }();
  return level;
}

inline const char* simd_name(SimdLevel level) {
  switch (level) {
    case SimdLevel::kAvx512:
      return "avx512";
    case SimdLevel::kAvx2:
      return "avx2";
    case SimdLevel::kBaseline:
      break;
  }
  return "baseline";
}

}  // namespace apfsim

// APFSIM_TARGET_AVX2 / APFSIM_TARGET_AVX512: the attribute that builds one
// function for that level, with POPCNT (and BMI2 for AVX-512), which every
// CPU of that level has (empty where there is no such level; the dispatch
// then never picks it).
// A loop need not be built for every level: one without an AVX2 build runs
// its baseline there.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define APFSIM_HAS_SIMD_LEVELS 1
#define APFSIM_TARGET_AVX2 __attribute__((target("avx2,popcnt")))
#define APFSIM_TARGET_AVX512 __attribute__((target("avx512f,popcnt,bmi2")))
#else
#define APFSIM_HAS_SIMD_LEVELS 0
#define APFSIM_TARGET_AVX2
#define APFSIM_TARGET_AVX512
#endif
// Around AVX-512 code: GCC 12's AVX-512 intrinsics start from
// _mm512_undefined_*, which it then reports as maybe uninitialized (GCC bug
// 105593, fixed in 13).
#if defined(__GNUC__) && !defined(__clang__)
#define APFSIM_AVX512_WARNINGS_OFF \
  _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"")
#define APFSIM_AVX512_WARNINGS_ON _Pragma("GCC diagnostic pop")
#else
#define APFSIM_AVX512_WARNINGS_OFF
#define APFSIM_AVX512_WARNINGS_ON
#endif
// A helper a level's function must take in whole (GCC does not inline
// across target attributes by itself as readily).
#define APFSIM_INLINE_ALWAYS inline __attribute__((always_inline))
