// Tests of the constant-snap MPC tracker: model exactness, steady-state
// tracking, ramps, bang-bang steps, limits in a seeded random sweep,
// softening after an out-of-limits reset, bad input.
#include "control/mpc/mpc_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace apfsim::control {
namespace {

using RefFn = std::function<Vec3(double)>;

std::vector<Vec3> sample(const MpcTracker& m, const RefFn& f, double t) {
  std::vector<Vec3> r;
  for (double off : m.reference_offsets_s()) r.push_back(f(t + off));
  return r;
}

struct RunStats {
  double max_v[3] = {0, 0, 0}, max_a[3] = {0, 0, 0}, max_j[3] = {0, 0, 0}, max_s[3] = {0, 0, 0};
  int not_ok = 0;
  int softened = 0;
  bool finite = true;
  TrajectoryPoint last;
};

RunStats run(MpcTracker* m, const RefFn& f, int ticks, double t0 = 0.0,
             std::vector<TrajectoryPoint>* log = nullptr) {
  RunStats st;
  TrajectoryPoint prev = m->state();
  const double dt = m->config().dt_first_s;
  for (int k = 0; k < ticks; ++k) {
    TrajectoryPoint sp;
    Status s = m->step(sample(*m, f, t0 + k * dt), &sp);
    if (!s.ok()) ++st.not_ok;
    if (m->last_softened()) ++st.softened;
    st.finite = st.finite && sp.p_W_m.allFinite() && sp.v_W_mps.allFinite() &&
                sp.a_W_mps2.allFinite() && sp.j_W_mps3.allFinite();
    for (int i = 0; i < 3; ++i) {
      st.max_v[i] = std::max(st.max_v[i], std::abs(sp.v_W_mps(i)));
      st.max_a[i] = std::max(st.max_a[i], std::abs(sp.a_W_mps2(i)));
      st.max_j[i] = std::max(st.max_j[i], std::abs(sp.j_W_mps3(i)));
      st.max_s[i] = std::max(st.max_s[i], std::abs(sp.j_W_mps3(i) - prev.j_W_mps3(i)) / dt);
    }
    if (log) log->push_back(sp);
    prev = sp;
  }
  st.last = prev;
  return st;
}

TEST(MpcModel, TransitionIsExactForConstantSnap) {
  // Composition: two steps h1, h2 equal one step h1 + h2 for the free motion,
  // and B matches a fine numerical integration of constant snap.
  const double h1 = 0.01, h2 = 0.2;
  Eigen::Matrix4d A12 = MpcTracker::transition(h2) * MpcTracker::transition(h1);
  EXPECT_LT((A12 - MpcTracker::transition(h1 + h2)).cwiseAbs().maxCoeff(), 1e-15);
  Eigen::Vector4d x(0.3, -1.0, 0.5, 2.0), y = x;
  const double s = 7.0;
  const int n = 200000;
  const double dt = h2 / n;
  for (int i = 0; i < n; ++i) {  // midpoint-exact for polynomials: RK4 of the chain
    auto f = [&](const Eigen::Vector4d& q) { return Eigen::Vector4d(q(1), q(2), q(3), s); };
    Eigen::Vector4d k1 = f(y), k2 = f(y + 0.5 * dt * k1), k3 = f(y + 0.5 * dt * k2),
                    k4 = f(y + dt * k3);
    y += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  Eigen::Vector4d exact = MpcTracker::transition(h2) * x + MpcTracker::input_vector(h2) * s;
  EXPECT_LT((exact - y).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(MpcTracker, RejectsInvalidConfig) {
  MpcTracker m;
  MpcConfig c;
  c.horizon = 1;
  EXPECT_FALSE(m.configure(c).ok());
  c = MpcConfig{};
  c.dt_rest_s = -0.2;
  EXPECT_FALSE(m.configure(c).ok());
  c = MpcConfig{};
  c.v_max_mps.x() = 0.0;
  EXPECT_FALSE(m.configure(c).ok());
  c = MpcConfig{};
  c.p_snap.y() = std::nan("");
  EXPECT_FALSE(m.configure(c).ok());
  EXPECT_TRUE(m.configure(MpcConfig{}).ok());
}

TEST(MpcTracker, ReferenceOffsetsMatchHorizon) {
  MpcTracker m;
  ASSERT_TRUE(m.configure(MpcConfig{}).ok());
  auto off = m.reference_offsets_s();
  ASSERT_EQ(off.size(), 40u);
  EXPECT_NEAR(off[0], 0.01, 1e-12);
  EXPECT_NEAR(off[1], 0.21, 1e-12);
  EXPECT_NEAR(off[39], 0.01 + 39 * 0.2, 1e-9);
}

TEST(MpcTracker, ConstantReferenceReachesZeroError) {
  MpcTracker m;
  ASSERT_TRUE(m.configure(MpcConfig{}).ok());
  TrajectoryPoint init;
  init.p_W_m = Vec3(1.0, -2.0, 3.0);
  m.reset(init);
  const Vec3 target(1.5, -2.4, 3.3);
  RunStats st = run(&m, [&](double) { return target; }, 1500);
  EXPECT_EQ(st.not_ok, 0);
  EXPECT_LT((st.last.p_W_m - target).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(st.last.v_W_mps.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(st.last.a_W_mps2.cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT(st.last.j_W_mps3.cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_NEAR(st.last.t_s, 15.0, 1e-9);
}

TEST(MpcTracker, RampBelowVmaxHasSmallLag) {
  MpcTracker m;
  ASSERT_TRUE(m.configure(MpcConfig{}).ok());
  m.reset(TrajectoryPoint{});
  const Vec3 vel(1.2, -0.6, 0.3);  // below v_max = 2
  auto ref = [&](double t) { return Vec3(vel * t); };
  std::vector<TrajectoryPoint> log;
  RunStats st = run(&m, ref, 1500, 0.0, &log);
  EXPECT_EQ(st.not_ok, 0);
  double max_err = 0.0;
  for (size_t k = 500; k < log.size(); ++k) {  // after 5 s of catching up
    max_err = std::max(max_err, (log[k].p_W_m - ref(log[k].t_s)).norm());
  }
  EXPECT_LT(max_err, 0.01);
  EXPECT_LT((log.back().v_W_mps - vel).norm(), 1e-3);
}

TEST(MpcTracker, RampWithVelocityReferenceHasNoLag) {
  MpcTracker m;
  ASSERT_TRUE(m.configure(MpcConfig{}).ok());
  const Vec3 vel(1.5, 0.0, -0.5);
  TrajectoryPoint init;
  init.v_W_mps = vel;  // start on the ramp
  m.reset(init);
  double max_err = 0.0;
  for (int k = 0; k < 1000; ++k) {
    std::vector<Vec3> rp, rv;
    for (double off : m.reference_offsets_s()) {
      rp.push_back(vel * (k * 0.01 + off));
      rv.push_back(vel);
    }
    TrajectoryPoint sp;
    ASSERT_TRUE(m.step(rp, rv, &sp).ok());
    max_err = std::max(max_err, (sp.p_W_m - vel * sp.t_s).norm());
  }
  EXPECT_LT(max_err, 1e-6);
}

// The overshoot of a far step at the default q_velocity = 0 (the weight every
// flight uses): about 0.21 m on a 20 m step; the damping weight 0.3 removes it
// (FarStepIsBangBangWithSaturatedVelocity).
TEST(MpcTracker, FarStepAtTheDefaultVelocityWeightOvershootsByDecimetres) {
  MpcTracker m;
  MpcConfig c;
  ASSERT_EQ(c.q_velocity, Vec3::Zero());
  c.v_max_mps = Vec3(2.0, 2.0, 1.0);
  c.a_max_mps2 = Vec3(1.0, 1.0, 0.8);
  ASSERT_TRUE(m.configure(c).ok());
  m.reset(TrajectoryPoint{});
  const Vec3 target(20.0, 0.0, 8.0);
  std::vector<TrajectoryPoint> log;
  RunStats st = run(&m, [&](double) { return target; }, 2500, 0.0, &log);
  EXPECT_EQ(st.not_ok, 0);
  EXPECT_NEAR(st.max_v[0], 2.0, 1e-6);
  double max_p = 0.0;
  for (const auto& sp : log) max_p = std::max(max_p, sp.p_W_m.x());
  EXPECT_GT(max_p - 20.0, 0.1);
  EXPECT_LT(max_p - 20.0, 0.3);
  EXPECT_LT((st.last.p_W_m - target).norm(), 1e-3);
}

TEST(MpcTracker, FarStepIsBangBangWithSaturatedVelocity) {
  MpcTracker m;
  MpcConfig c;
  c.q_velocity = Vec3::Constant(0.3);  // the damping weight
  c.v_max_mps = Vec3(2.0, 2.0, 1.0);
  c.a_max_mps2 = Vec3(1.0, 1.0, 0.8);
  ASSERT_TRUE(m.configure(c).ok());
  m.reset(TrajectoryPoint{});
  const Vec3 target(20.0, 0.0, 8.0);
  std::vector<TrajectoryPoint> log;
  RunStats st = run(&m, [&](double) { return target; }, 2500, 0.0, &log);
  EXPECT_EQ(st.not_ok, 0);
  EXPECT_EQ(st.softened, 0);
  // |v| saturates at v_max (and never exceeds it), a reaches +-a_max.
  EXPECT_NEAR(st.max_v[0], 2.0, 1e-6);
  EXPECT_NEAR(st.max_v[2], 1.0, 1e-6);
  EXPECT_NEAR(st.max_a[0], 1.0, 1e-6);
  EXPECT_NEAR(st.max_a[2], 0.8, 1e-6);
  int saturated_ticks = 0;
  double max_p = 0.0;
  for (const auto& sp : log) {
    if (std::abs(sp.v_W_mps.x() - 2.0) < 1e-3) ++saturated_ticks;
    max_p = std::max(max_p, sp.p_W_m.x());
  }
  EXPECT_GT(saturated_ticks, 500);  // > 5 s cruising at v_max of the ~11 s transfer
  EXPECT_LT(max_p - 20.0, 0.05);    // little overshoot
  EXPECT_LT((st.last.p_W_m - target).norm(), 1e-4);
  // Fast: close to the time-optimal transfer (20 m at 2 m/s, 1 m/s^2: ~12 s).
  double t_arrive = -1.0;
  for (const auto& sp : log) {
    if (t_arrive < 0 && std::abs(sp.p_W_m.x() - 20.0) < 0.1) t_arrive = sp.t_s;
  }
  EXPECT_GT(t_arrive, 11.0);
  EXPECT_LT(t_arrive, 14.0);
}

TEST(MpcTracker, AxesAreIndependent) {
  MpcTracker m;
  ASSERT_TRUE(m.configure(MpcConfig{}).ok());
  m.reset(TrajectoryPoint{});
  RunStats st = run(&m, [](double t) { return Vec3(std::sin(t), 0.0, 0.0); }, 500);
  EXPECT_EQ(st.max_v[1], 0.0);
  EXPECT_EQ(st.max_v[2], 0.0);
  EXPECT_GT(st.max_v[0], 0.3);
}

TEST(MpcTracker, RandomReferenceSweepRespectsLimits) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int total_not_ok = 0, total_soft = 0;
  for (int trial = 0; trial < 24; ++trial) {
    MpcConfig c;
    c.v_max_mps = Vec3(0.5 + 3.0 * u(rng), 0.5 + 3.0 * u(rng), 0.3 + 1.5 * u(rng));
    c.a_max_mps2 = Vec3(0.5 + 2.5 * u(rng), 0.5 + 2.5 * u(rng), 0.3 + 1.5 * u(rng));
    MpcTracker m;
    ASSERT_TRUE(m.configure(c).ok());
    m.reset(TrajectoryPoint{});
    const int kind = trial % 4;
    // Piecewise references: re-drawn every 1..4 s.
    std::vector<std::pair<double, Vec3>> knots;  // (time, value)
    Vec3 base = Vec3::Zero(), vel = Vec3::Zero();
    double t = 0.0;
    while (t < 40.0) {
      Vec3 r(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      if (kind == 0) base = 10.0 * r;            // steps
      if (kind == 1) vel = 4.0 * r;              // ramps (some above v_max)
      if (kind == 2) base += 2.0 * r;            // random walk
      if (kind == 3) base = 200.0 * r;           // far-away jumps
      knots.push_back({t, base});
      t += 1.0 + 3.0 * u(rng);
    }
    auto ref = [&](double tt) {
      Vec3 b = knots.front().second;
      double tk = 0.0;
      for (const auto& kn : knots) {
        if (kn.first <= tt) {
          b = kn.second;
          tk = kn.first;
        }
      }
      return kind == 1 ? Vec3(b + vel * (tt - tk)) : b;
    };
    RunStats st = run(&m, ref, 4000);
    ASSERT_TRUE(st.finite) << "trial " << trial;
    const double tol = 1e-6;
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(st.max_v[i], c.v_max_mps(i) + tol) << "trial " << trial << " axis " << i;
      EXPECT_LE(st.max_a[i], c.a_max_mps2(i) + tol) << "trial " << trial << " axis " << i;
      EXPECT_LE(st.max_j[i], c.j_max_mps3(i) + tol) << "trial " << trial << " axis " << i;
      EXPECT_LE(st.max_s[i], c.s_max_mps4(i) * (1 + 1e-9) + tol) << "trial " << trial;
    }
    total_not_ok += st.not_ok;
    total_soft += st.softened;
  }
  EXPECT_EQ(total_not_ok, 0);
  RecordProperty("softened_ticks", total_soft);
}

TEST(MpcTracker, OutOfLimitsResetIsSoftenedAndRecovers) {
  MpcTracker m;
  ASSERT_TRUE(m.configure(MpcConfig{}).ok());  // v_max 2, a_max 1, j_max 10
  TrajectoryPoint init;
  init.v_W_mps = Vec3(3.5, -2.5, 0.0);
  init.a_W_mps2 = Vec3(2.0, 0.0, -1.5);
  init.j_W_mps3 = Vec3(0.0, 15.0, 0.0);
  m.reset(init);
  TrajectoryPoint sp;
  std::vector<Vec3> ref(40, Vec3::Zero());
  Status s = m.step(ref, &sp);
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_TRUE(m.last_softened());
  // Continuous: no jump of the virtual state.
  EXPECT_LT((sp.v_W_mps - init.v_W_mps).norm(), 0.05);
  // Back inside the limits within a few seconds, and then it stays inside.
  std::vector<TrajectoryPoint> log;
  RunStats st = run(&m, [](double) { return Vec3::Zero(); }, 1500, 0.01, &log);
  EXPECT_TRUE(st.finite);
  EXPECT_EQ(st.not_ok, 0);
  for (size_t k = 400; k < log.size(); ++k) {
    EXPECT_LE(log[k].v_W_mps.cwiseAbs().maxCoeff(), 2.0 + 1e-6);
    EXPECT_LE(log[k].a_W_mps2.cwiseAbs().maxCoeff(), 1.0 + 1e-6);
    EXPECT_LE(log[k].j_W_mps3.cwiseAbs().maxCoeff(), 10.0 + 1e-6);
  }
  EXPECT_LT(st.last.p_W_m.norm(), 1e-3);  // still converges to the reference
}

TEST(MpcTracker, InvalidReferenceStopsVehicle) {
  MpcTracker m;
  ASSERT_TRUE(m.configure(MpcConfig{}).ok());
  TrajectoryPoint init;
  init.v_W_mps = Vec3(1.0, 0.0, 0.0);
  m.reset(init);
  TrajectoryPoint sp;
  std::vector<Vec3> short_ref(10, Vec3::Zero());
  EXPECT_EQ(m.step(short_ref, &sp).code, Status::Code::kInvalidInput);
  std::vector<Vec3> nan_ref(40, Vec3(std::nan(""), 0, 0));
  for (int k = 0; k < 800; ++k) {
    EXPECT_EQ(m.step(nan_ref, &sp).code, Status::Code::kNonFinite);
  }
  EXPECT_TRUE(sp.p_W_m.allFinite());
  EXPECT_LT(sp.v_W_mps.norm(), 1e-3);
}

TEST(MpcTracker, IterationLimitStillGivesSafeSetpoint) {
  MpcTracker m;
  MpcConfig c;
  c.max_qp_iterations = 2;
  ASSERT_TRUE(m.configure(c).ok());
  m.reset(TrajectoryPoint{});
  RunStats st = run(&m, [](double t) { return t < 5 ? Vec3(50, -30, 10) : Vec3(-40, 0, 0); }, 1500);
  EXPECT_TRUE(st.finite);
  EXPECT_GT(st.not_ok, 0);  // the limit is really hit
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(st.max_v[i], c.v_max_mps(i) + 1e-6);
    EXPECT_LE(st.max_a[i], c.a_max_mps2(i) + 1e-6);
    EXPECT_LE(st.max_j[i], c.j_max_mps3(i) + 1e-6);
    EXPECT_LE(st.max_s[i], c.s_max_mps4(i) * (1 + 1e-9) + 1e-6);
  }
}

TEST(MpcTracker, PredictedPlanStartsAtState) {
  MpcTracker m;
  ASSERT_TRUE(m.configure(MpcConfig{}).ok());
  m.reset(TrajectoryPoint{});
  TrajectoryPoint sp;
  std::vector<Vec3> ref(40, Vec3(1, 2, 3));
  ASSERT_TRUE(m.step(ref, &sp).ok());
  std::vector<Vec3> pred;
  m.predicted_positions(&pred);
  ASSERT_EQ(pred.size(), 40u);
  EXPECT_LT((pred[0] - sp.p_W_m).norm(), 1e-9);  // first predicted state = applied
  EXPECT_LT((pred[39] - Vec3(1, 2, 3)).norm(), 0.05);
}

}  // namespace
}  // namespace apfsim::control
