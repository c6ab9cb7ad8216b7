// Benchmarks of the planning layer. Targets: BM_Toppra/100 < 0.1 ms,
// BM_Toppra/1000 < 1 ms (5 waypoints in 3D, spline fit included).
#include "planning/apf/apf_forces.hpp"
#include "planning/toppra/toppra.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

namespace apfsim::planning {
namespace {

const std::vector<Vec3>& five_waypoints() {
  static const std::vector<Vec3> pts = {Vec3(0, 0, 2), Vec3(8, 5, 4), Vec3(15, -3, 6), Vec3(24, 4, 3),
                                        Vec3(30, 0, 2)};
  return pts;
}

AxisLimits limits() {
  AxisLimits l;
  l.v_max_mps = Vec3(2, 2, 1);
  l.a_max_mps2 = Vec3(1, 1, 0.5);
  return l;
}

void BM_Toppra(benchmark::State& state) {
  ToppraOptions opt;
  opt.grid_intervals = static_cast<int>(state.range(0));
  const AxisLimits l = limits();
  Trajectory traj;
  for (auto _ : state) {
    const Status st = plan_time_optimal(five_waypoints(), l, opt, &traj);
    benchmark::DoNotOptimize(st.code);
    benchmark::DoNotOptimize(traj.duration_s());
  }
  state.counters["duration_s"] = traj.duration_s();
}
BENCHMARK(BM_Toppra)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

void BM_SplineFit(benchmark::State& state) {
  CubicSplinePath path;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CubicSplinePath::fit(five_waypoints(), &path).code);
  }
}
BENCHMARK(BM_SplineFit);

void BM_SampleUniform100Hz(benchmark::State& state) {
  Trajectory traj;
  plan_time_optimal(five_waypoints(), limits(), ToppraOptions{}, &traj);
  for (auto _ : state) {
    auto pts = traj.sample_uniform(100.0);
    benchmark::DoNotOptimize(pts.data());
  }
}
BENCHMARK(BM_SampleUniform100Hz)->Unit(benchmark::kMicrosecond);

void BM_DistanceToPath(benchmark::State& state) {
  CubicSplinePath path;
  CubicSplinePath::fit(five_waypoints(), &path);
  const Vec3 p(12, 4, 5);
  for (auto _ : state) benchmark::DoNotOptimize(path.distance_to_path_m(p));
}
BENCHMARK(BM_DistanceToPath)->Unit(benchmark::kMicrosecond);

void BM_ApfForces(benchmark::State& state) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-12, 12);
  std::vector<PerceivedObstacle> obs(static_cast<size_t>(state.range(0)));
  for (auto& o : obs) {
    o.centroid_W_m = Vec3(u(rng), u(rng), std::abs(u(rng)));
    o.nearest_W_m = o.centroid_W_m + Vec3(0.5, -0.3, 0.2);
  }
  const ApfParams params;
  double phi = 0.0;
  for (auto _ : state) {
    const ApfForces f = compute_repulsive_forces(Vec3(0, 0, 3), phi, obs, params);
    benchmark::DoNotOptimize(f.f_t.data());
    phi += 1e-3;
  }
}
BENCHMARK(BM_ApfForces)->Arg(20);

}  // namespace
}  // namespace apfsim::planning
