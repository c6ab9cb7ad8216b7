// Per-tick code must not allocate once set up: counts heap allocations
// around steady MPC ticks (incl. soft re-solves) and cascade steps.
#include "control/mpc/mpc_tracker.hpp"
#include "control/pid/pid_cascade.hpp"
#include "quad_sim.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>

// Interpose malloc/calloc/realloc (glibc): catches operator new and Eigen's
// heap allocations alike. Not with sanitizers (they own malloc): skipped.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define APFSIM_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define APFSIM_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef APFSIM_COUNT_ALLOCATIONS
#define APFSIM_COUNT_ALLOCATIONS 1
#endif

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#if APFSIM_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
}
#define SKIP_IF_NOT_COUNTING() (void)0
#else
#define SKIP_IF_NOT_COUNTING() GTEST_SKIP() << "allocation counting disabled under sanitizers"
#endif

namespace apfsim::control {
namespace {

TEST(NoAllocation, CounterSeesEigenAllocations) {
  SKIP_IF_NOT_COUNTING();
  const long before = g_allocations.load();
  Eigen::VectorXd v(1000);
  v.setOnes();
  EXPECT_GT(g_allocations.load() - before, 0);
  EXPECT_EQ(v.sum(), 1000.0);
}

TEST(NoAllocation, SteadyMpcTicks) {
  SKIP_IF_NOT_COUNTING();
  MpcTracker m;
  ASSERT_TRUE(m.configure(MpcConfig{}).ok());
  m.reset(TrajectoryPoint{});
  std::vector<Vec3> ref(40);
  const std::vector<double> off = m.reference_offsets_s();
  TrajectoryPoint sp;
  auto fill = [&](double t) {
    for (int i = 0; i < 40; ++i) {
      const double ti = t + off[i];
      ref[i] = Vec3(3.0 * std::sin(0.4 * ti), 20.0 * std::cos(0.05 * ti), 0.5 * ti);
    }
  };
  for (int k = 0; k < 300; ++k) {
    fill(k * 0.01);
    ASSERT_TRUE(m.step(ref, &sp).ok());
  }
  const long before = g_allocations.load();
  for (int k = 300; k < 1300; ++k) {
    fill(k * 0.01);
    ASSERT_TRUE(m.step(ref, &sp).ok());
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  // Softened ticks (start outside the limits) and a far jump, cold.
  TrajectoryPoint bad;
  bad.v_W_mps = Vec3(4.0, 0.0, -3.0);
  bad.a_W_mps2 = Vec3(0.0, 2.0, 0.0);
  m.reset(bad);
  std::fill(ref.begin(), ref.end(), Vec3(100.0, -50.0, 20.0));
  const long before_soft = g_allocations.load();
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(m.step(ref, &sp).ok());
  EXPECT_EQ(g_allocations.load() - before_soft, 0);
}

TEST(NoAllocation, CascadeSteps) {
  SKIP_IF_NOT_COUNTING();
  const VehicleParams v = testing::make_quad(true);
  PidCascade c;
  ASSERT_TRUE(c.configure(v).ok());
  VehicleState s;
  s.q_WB = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitY()));
  TrajectoryPoint sp;
  sp.p_W_m = Vec3(3, 0, 1);
  sp.j_W_mps3 = Vec3(1, 0, 0);
  MixerOutput out;
  ASSERT_TRUE(c.update(0.0, s, sp, 0.001, &out).ok());
  const long before = g_allocations.load();
  for (int k = 1; k < 2000; ++k) {
    ASSERT_TRUE(c.update(k * 0.001, s, sp, 0.001, &out).ok());
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace apfsim::control
