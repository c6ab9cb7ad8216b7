// Benchmarks of the simulated LiDAR back ends and the two clusterers, on one
// scene: 32 obstacles (boxes, cylinders, spheres, one 1152-triangle torus
// mesh) and the ground, one VLP-16 scan (28,800 rays) from (0, 0, 2).
#include "perception/clustering.hpp"
#include "sim/lidar/bullet_ray_caster.hpp"
#include "sim/lidar/embree_ray_caster.hpp"
#include "sim/lidar/lidar.hpp"
#include "../lidar/test_worlds.hpp"

#include <benchmark/benchmark.h>

namespace apfsim {
namespace {

const WorldGeometry& world() {
  static const WorldGeometry w = testing::mixed_world(7, 32);
  return w;
}
const Vec3 kSensor(0, 0, 2);

// The scan all clustering benchmarks use (Embree back end, no noise).
const sim::LidarScan& scan() {
  static const sim::LidarScan s = [] {
    sim::Lidar lidar(sim::LidarConfig{}, std::make_shared<sim::EmbreeRayCaster>(world()));
    return lidar.scan(kSensor, Mat3::Identity());
  }();
  return s;
}

// Arg 0: closed-form narrowphase (default, the reference); 1: Bullet's own
// convex casts (approximate, see tests/lidar).
void BM_ScanBullet(benchmark::State& state) {
  testing::BulletWorld bw(world());
  sim::BulletRayCaster::Options o;
  o.narrowphase = state.range(0) == 0 ? sim::BulletRayCaster::Narrowphase::kExact
                                      : sim::BulletRayCaster::Narrowphase::kBullet;
  sim::Lidar lidar(sim::LidarConfig{}, std::make_shared<sim::BulletRayCaster>(&bw.world, o));
  sim::LidarScan s;
  for (auto _ : state) {
    lidar.scan(kSensor, Mat3::Identity(), nullptr, &s);
    benchmark::DoNotOptimize(s.points_W_m.data());
  }
  state.SetLabel(state.range(0) == 0 ? "exact narrowphase" : "bullet narrowphase");
  state.counters["rays"] = s.rays;
  state.counters["hits"] = s.hits;
}
BENCHMARK(BM_ScanBullet)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_ScanEmbree(benchmark::State& state) {
  const auto mode = static_cast<sim::EmbreeRayCaster::Mode>(state.range(0));
  sim::Lidar lidar(sim::LidarConfig{}, std::make_shared<sim::EmbreeRayCaster>(world(), mode));
  sim::LidarScan s;
  for (auto _ : state) {
    lidar.scan(kSensor, Mat3::Identity(), nullptr, &s);
    benchmark::DoNotOptimize(s.points_W_m.data());
  }
  state.SetLabel(mode == sim::EmbreeRayCaster::Mode::kSingle   ? "rtcIntersect1"
                 : mode == sim::EmbreeRayCaster::Mode::kStream ? "rtcIntersect1M"
                                                               : "rtcIntersect16");
  state.counters["rays"] = s.rays;
  state.counters["hits"] = s.hits;
}
BENCHMARK(BM_ScanEmbree)
    ->Arg(static_cast<int>(sim::EmbreeRayCaster::Mode::kSingle))
    ->Arg(static_cast<int>(sim::EmbreeRayCaster::Mode::kStream))
    ->Arg(static_cast<int>(sim::EmbreeRayCaster::Mode::kPacket16))
    ->Unit(benchmark::kMillisecond);

// Arg: voxel leaf in mm (0 = raw scan). Default ClusteringConfig otherwise
// (ground removal 0.3 m, tolerance 1 m, min 5 points). Times include
// preprocessing and the per-cluster summaries.
template <perception::ClusteringBackend B>
void BM_Cluster(benchmark::State& state) {
  perception::ClusteringConfig cfg;
  cfg.voxel_m = static_cast<double>(state.range(0)) * 1e-3;
  const auto& s = scan();
  size_t clusters = 0;
  for (auto _ : state) {
    const auto obs = perception::cluster(s.points_W_m, s.origin_W_m, cfg, B);
    clusters = obs.size();
    benchmark::DoNotOptimize(obs.data());
  }
  state.counters["scan_points"] = static_cast<double>(s.points_W_m.size());
  state.counters["clustered_points"] = static_cast<double>(perception::preprocess(s.points_W_m, cfg).size());
  state.counters["clusters"] = static_cast<double>(clusters);
}
void BM_ClusterPcl(benchmark::State& state) { BM_Cluster<perception::ClusteringBackend::kPcl>(state); }
void BM_ClusterFast(benchmark::State& state) { BM_Cluster<perception::ClusteringBackend::kFast>(state); }
BENCHMARK(BM_ClusterPcl)->Arg(0)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClusterFast)->Arg(0)->Arg(200)->Unit(benchmark::kMillisecond);

// Euclidean extraction alone on the preprocessed (ground-removed) raw scan.
template <perception::ClusteringBackend B>
void BM_Extract(benchmark::State& state) {
  const auto pts = perception::preprocess(scan().points_W_m, perception::ClusteringConfig{});
  for (auto _ : state) {
    auto c = perception::euclidean_clusters(pts, 1.0, 5, 1000000, B);
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["points"] = static_cast<double>(pts.size());
}
void BM_ExtractPcl(benchmark::State& state) { BM_Extract<perception::ClusteringBackend::kPcl>(state); }
void BM_ExtractFast(benchmark::State& state) { BM_Extract<perception::ClusteringBackend::kFast>(state); }
BENCHMARK(BM_ExtractPcl)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExtractFast)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace apfsim

BENCHMARK_MAIN();
