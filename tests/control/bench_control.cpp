// Benchmarks of the control layer. BM_MpcTick is the budgeted one: one MPC
// tick (all three axes, warm-started) in steady tracking of a moving
// reference must stay below 100 us.
#include "control/mixer/mixer.hpp"
#include "control/mpc/mpc_tracker.hpp"
#include "control/pid/pid_cascade.hpp"
#include "control/qp/dense_qp.hpp"
#include "control/qp/row_extent_product.hpp"
#include "quad_sim.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

namespace {

using namespace apfsim;
using namespace apfsim::control;

// Smooth 3D reference, up to ~1.8 m/s and ~0.8 m/s^2 (inside the limits).
Vec3 moving_ref(double t) {
  return Vec3(6.0 * std::sin(0.3 * t), 3.0 * std::sin(0.6 * t), 5.0 + 1.5 * std::sin(0.25 * t));
}

void fill_ref(const MpcTracker& m, double t, std::vector<Vec3>* r,
              const std::function<Vec3(double)>& f) {
  const std::vector<double> off = m.reference_offsets_s();
  r->resize(off.size());
  for (size_t i = 0; i < off.size(); ++i) (*r)[i] = f(t + off[i]);
}

void BM_MpcTick(benchmark::State& state) {
  MpcTracker m;
  MpcConfig c;
  c.v_max_mps = Vec3(2.0, 2.0, 1.0);
  c.a_max_mps2 = Vec3(1.5, 1.5, 1.0);
  if (!m.configure(c).ok()) state.SkipWithError("configure failed");
  TrajectoryPoint init;
  init.p_W_m = moving_ref(0.0);
  m.reset(init);
  std::vector<Vec3> ref;
  TrajectoryPoint sp;
  double t = 0.0;
  for (int k = 0; k < 500; ++k, t += 0.01) {  // reach steady tracking
    fill_ref(m, t, &ref, moving_ref);
    m.step(ref, &sp);
  }
  long iterations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fill_ref(m, t, &ref, moving_ref);  // the caller's sampling is not the tracker's cost
    state.ResumeTiming();
    m.step(ref, &sp);
    benchmark::DoNotOptimize(sp);
    iterations += m.last_iterations();
    t += 0.01;
  }
  state.counters["qp_it_per_tick"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_MpcTick)->Unit(benchmark::kMicrosecond);

// Same, sampling the reference inside the timed region (what a caller pays).
void BM_MpcTickWithSampling(benchmark::State& state) {
  MpcTracker m;
  MpcConfig c;
  c.v_max_mps = Vec3(2.0, 2.0, 1.0);
  c.a_max_mps2 = Vec3(1.5, 1.5, 1.0);
  if (!m.configure(c).ok()) state.SkipWithError("configure failed");
  TrajectoryPoint init;
  init.p_W_m = moving_ref(0.0);
  m.reset(init);
  std::vector<Vec3> ref;
  TrajectoryPoint sp;
  double t = 0.0;
  for (int k = 0; k < 500; ++k, t += 0.01) {
    fill_ref(m, t, &ref, moving_ref);
    m.step(ref, &sp);
  }
  for (auto _ : state) {
    fill_ref(m, t, &ref, moving_ref);
    m.step(ref, &sp);
    benchmark::DoNotOptimize(sp);
    t += 0.01;
  }
}
BENCHMARK(BM_MpcTickWithSampling)->Unit(benchmark::kMicrosecond);

// Cruising at v_max towards a far target on all three axes (many active rows).
void BM_MpcTickSaturated(benchmark::State& state) {
  MpcTracker m;
  if (!m.configure(MpcConfig{}).ok()) state.SkipWithError("configure failed");
  m.reset(TrajectoryPoint{});
  std::vector<Vec3> ref(40, Vec3(1e4, -1e4, 1e4));
  TrajectoryPoint sp;
  for (int k = 0; k < 500; ++k) m.step(ref, &sp);
  long iterations = 0;
  for (auto _ : state) {
    m.step(ref, &sp);
    benchmark::DoNotOptimize(sp);
    iterations += m.last_iterations();
  }
  state.counters["qp_it_per_tick"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_MpcTickSaturated)->Unit(benchmark::kMicrosecond);

// Worst case: first tick after reset() with a far-away jump on all axes.
void BM_MpcColdFarJump(benchmark::State& state) {
  MpcTracker m;
  if (!m.configure(MpcConfig{}).ok()) state.SkipWithError("configure failed");
  std::vector<Vec3> ref(40, Vec3(80.0, -60.0, 30.0));
  TrajectoryPoint sp;
  long iterations = 0;
  for (auto _ : state) {
    m.reset(TrajectoryPoint{});
    m.step(ref, &sp);
    benchmark::DoNotOptimize(sp);
    iterations += m.last_iterations();
  }
  state.counters["qp_it_per_tick"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_MpcColdFarJump)->Unit(benchmark::kMicrosecond);

// Dense QP alone: 40 variables, 160 general rows, random, cold start.
void BM_QpRandomCold(benchmark::State& state) {
  std::mt19937 rng(3);
  std::normal_distribution<double> nd(0.0, 1.0);
  const int n = 40, m = 160;
  Eigen::MatrixXd M(n, n), A(m, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = nd(rng);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = nd(rng);
  Eigen::MatrixXd H = M * M.transpose() + n * Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd g(n), lb = Eigen::VectorXd::Constant(n, -0.3), ub = Eigen::VectorXd::Constant(n, 0.3);
  for (int i = 0; i < n; ++i) g(i) = 30.0 * nd(rng);
  Eigen::VectorXd lA = Eigen::VectorXd::Constant(m, -1.0), uA = Eigen::VectorXd::Constant(m, 1.0);
  DenseQpSolver s;
  s.setup(H, A);
  QpResult r;
  long iterations = 0;
  for (auto _ : state) {
    s.solve(g, lb, ub, lA, uA, &r, false);
    benchmark::DoNotOptimize(r.x.data());
    iterations += r.iterations;
  }
  state.counters["qp_it"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_QpRandomCold)->Unit(benchmark::kMicrosecond);

// One 1 kHz cascade step (attitude loop + mixer; position loop every 10th).
void BM_PidCascadeStep(benchmark::State& state) {
  const VehicleParams v = testing::make_quad(true);
  PidCascade c;
  if (!c.configure(v).ok()) state.SkipWithError("configure failed");
  VehicleState s;
  s.p_W_m = Vec3(0.1, -0.2, 5.0);
  s.q_WB = Quat(Eigen::AngleAxisd(0.05, Vec3::UnitX()));
  TrajectoryPoint sp;
  sp.p_W_m = Vec3(0, 0, 5);
  MixerOutput out;
  double t = 0.0;
  for (auto _ : state) {
    c.update(t, s, sp, 0.001, &out);
    benchmark::DoNotOptimize(out.thrust_N.data());
    t += 0.001;
  }
}
BENCHMARK(BM_PidCascadeStep)->Unit(benchmark::kNanosecond);

void BM_MixerSaturated(benchmark::State& state) {
  Mixer m;
  m.configure(testing::make_quad(true).rotors);
  MixerOutput out;
  for (auto _ : state) {
    m.mix(200.0, Vec3(25.0, -10.0, 4.0), &out);
    benchmark::DoNotOptimize(out.thrust_N.data());
  }
}
BENCHMARK(BM_MixerSaturated)->Unit(benchmark::kNanosecond);

}  // namespace

// The MPC's constraint product A x (most_violated_row): Eigen's dense
// product against RowExtentProduct, on a 275 x 40 staircase shaped as the
// default chain's rows (per quantity v, a, j: 19 points 10 ms apart in the
// second step, 15 at 50 ms up to 1.21 s and the 40 predicted states,
// sorted by time; then 53 intersample rows). Arg 0: Eigen, 1: row extents.
static void BM_ConstraintProduct(benchmark::State& state) {
  std::vector<double> t;
  for (int i = 1; i <= 19; ++i) t.push_back(0.01 + 0.01 * i);
  for (int i = 1; i <= 15; ++i) t.push_back(0.21 + 0.05 * i + 0.001);
  for (int i = 0; i < 40; ++i) t.push_back(0.01 + 0.2 * i);
  std::sort(t.begin(), t.end());
  auto inputs_before = [](double ti) { return std::min(40, 1 + static_cast<int>(std::ceil((ti - 0.01) / 0.2 - 1e-9))); };
  std::vector<int> len;
  for (int q = 0; q < 3; ++q) {
    for (double ti : t) len.push_back(inputs_before(ti));
  }
  for (int i = 0; i < 53; ++i) len.push_back(inputs_before(t[static_cast<size_t>(21 + i)]));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  apfsim::control::RowExtentProduct::RowMatrix A =
      apfsim::control::RowExtentProduct::RowMatrix::Zero(static_cast<Eigen::Index>(len.size()), 40);
  for (Eigen::Index r = 0; r < A.rows(); ++r) {
    for (int j = 0; j < len[static_cast<size_t>(r)]; ++j) A(r, j) = u(rng);
  }
  apfsim::control::RowExtentProduct p;
  p.setup(A);
  Eigen::VectorXd x = Eigen::VectorXd::NullaryExpr(40, [&] { return u(rng); });
  Eigen::VectorXd y(A.rows());
  const bool extents = state.range(0) == 1;
  for (auto _ : state) {
    if (extents) {
      p.apply(A, x, &y);
    } else {
      y.noalias() = A * x;
    }
    benchmark::DoNotOptimize(y.data());
    x(0) += 1e-12;
  }
  state.counters["multiplications"] = static_cast<double>(extents ? p.multiplications() : A.size());
}
BENCHMARK(BM_ConstraintProduct)->Arg(0)->Arg(1)->Unit(benchmark::kNanosecond);

BENCHMARK_MAIN();
