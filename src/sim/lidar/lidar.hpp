// Simulated spinning LiDAR: one call produces the world-frame point cloud of
// one full scan taken from a sensor pose (no motion distortion within a scan).
#pragma once

#include "core/simd.hpp"
#include "sim/lidar/ray_caster.hpp"
#include "sim/lidar/scan_pattern.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

namespace apfsim::sim {

// Returns of one scan, in ray order (column-major firing order). Only rays
// with a return are listed.
struct LidarScan {
  Vec3 origin_W_m = Vec3::Zero();
  std::vector<Eigen::Vector3f> points_W_m;  // world frame
  std::vector<std::uint16_t> ring;          // channel (0 = lowest beam)
  std::vector<float> range_m;               // measured range (with noise)
  std::vector<int> object;                  // obstacle index or kHitGround
  int rays = 0;                             // rays cast
  int hits = 0;                             // returns kept (= points_W_m.size())
};

class Lidar {
 public:
  // Throws std::invalid_argument if the config is invalid or caster is null.
  Lidar(const LidarConfig& config, std::shared_ptr<RayCaster> caster);

  const LidarConfig& config() const { return config_; }
  const ScanPattern& pattern() const { return pattern_; }
  RayCaster& caster() { return *caster_; }

  // One scan from the sensor at p_W_m with attitude R_WS (sensor -> world; the
  // sensor tilts with the vehicle). With noise_std_m > 0 each return's range
  // gets N(0, noise_std_m) noise drawn from *rng in ray order (deterministic
  // for a given seed); rng may be null only when noise is off. A return whose
  // (noisy) range is not in (0, range_max_m] is dropped, as is every miss.
  void scan(const Vec3& p_W_m, const Mat3& R_WS, std::mt19937_64* rng, LidarScan* out);
  LidarScan scan(const Vec3& p_W_m, const Mat3& R_WS, std::mt19937_64* rng = nullptr);

  // The vector level of the scan's own loops (the returns and their
  // points): simd_default() unless set (the CPU's best, or $APFSIM_SIMD);
  // every level gives the same scan bit for bit (core/simd.hpp). Only
  // AVX-512F has its own build here: AVX2 runs the baseline's SSE2 loops.
  // Returns the level set (the one asked for, or the CPU's best if that is
  // lower). The caster has its own.
  SimdLevel set_simd(SimdLevel level);
  SimdLevel simd() const { return simd_; }

 private:
  LidarConfig config_;
  ScanPattern pattern_;
  std::shared_ptr<RayCaster> caster_;
  RayHits hits_;  // scratch
  std::vector<std::uint32_t> returns_;  // scratch: the rays with a return
  std::vector<double> noisy_range_;     // scratch: their noisy ranges [m]
  SimdLevel simd_ = simd_default();
};

}  // namespace apfsim::sim
