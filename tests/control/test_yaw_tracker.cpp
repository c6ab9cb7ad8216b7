// Tests of the yaw MPC chain (YawTracker on ChainMpc): rate-limited steps
// against the closed-form minimum time, the short way round across +-pi,
// limits in a seeded random sweep, non-finite references, config checks,
// exact re-centring of the continuous yaw, and that one ChainMpc is exactly
// one MpcTracker axis.
#include "control/mpc/chain_mpc.hpp"
#include "control/mpc/mpc_tracker.hpp"
#include "control/mpc/yaw_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace apfsim::control {
namespace {

constexpr double kDeg = kPi / 180.0;
constexpr double kTick_s = 0.01;
// Limits hold at the 10 ms points up to solver tolerance (1e-9 row units);
// this leaves room for rounding and the near slack of a softened tick.
constexpr double kLimitTol = 1e-6;
// "Converged": heading error below this [rad].
constexpr double kConverged_rad = 0.01;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Signed heading change from a to b, the short way [rad].
double turn(double a_rad, double b_rad) { return wrap_angle_rad(b_rad - a_rad); }

bool in_wrapped_range(double yaw_rad) { return yaw_rad >= -kPi && yaw_rad < kPi; }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct YawRun {
  std::vector<YawSetpoint> log;
  int not_ok = 0;
  int softened = 0;
  double max_rate = 0.0;  // max |yaw rate| [rad/s]
  double max_acc = 0.0;   // max |yaw acceleration| [rad/s^2]
  bool finite = true;
  bool wrapped = true;    // every output in [-pi, pi)
};

template <typename RefFn>
YawRun run(YawTracker* y, RefFn ref, int ticks) {
  YawRun r;
  for (int k = 0; k < ticks; ++k) {
    YawSetpoint sp;
    if (!y->step(ref(k), &sp).ok()) ++r.not_ok;
    if (y->last_softened()) ++r.softened;
    r.finite = r.finite && std::isfinite(sp.yaw_rad) && std::isfinite(sp.yaw_rate_radps) &&
               std::isfinite(sp.yaw_acc_radps2);
    r.wrapped = r.wrapped && in_wrapped_range(sp.yaw_rad);
    r.max_rate = std::max(r.max_rate, std::abs(sp.yaw_rate_radps));
    r.max_acc = std::max(r.max_acc, std::abs(sp.yaw_acc_radps2));
    r.log.push_back(sp);
  }
  return r;
}

TEST(YawTracker, GivenQuarterTurnStepWhenRateLimitedThenTakesAtLeastTheClosedFormTimeAndConverges) {
  YawTrackerConfig c;
  c.yaw_rate_max_radps = 0.5;
  c.yaw_acc_max_radps2 = 1.0;
  YawTracker y;
  ASSERT_TRUE(y.configure(c).ok());
  y.reset(0.0);
  const double target = 90.0 * kDeg;
  const YawRun r = run(&y, [&](int) { return target; }, 1500);
  EXPECT_EQ(r.not_ok, 0);
  EXPECT_EQ(r.softened, 0);
  EXPECT_TRUE(r.finite);
  // Closed form: at |rate| <= v the turn takes at least (pi/2)/v = pi s; the
  // first tick within kConverged_rad comes no earlier than (pi/2 - tol)/v
  // plus v/(2 a), the time lost accelerating from rest at |acc| <= a.
  const double v = c.yaw_rate_max_radps, a = c.yaw_acc_max_radps2;
  const double t_rate_bound_s = target / v;
  const double t_min_s = (target - kConverged_rad) / v + v / (2.0 * a);
  int first_in = -1;
  for (int k = 0; k < static_cast<int>(r.log.size()); ++k) {
    if (std::abs(turn(r.log[k].yaw_rad, target)) < kConverged_rad) {
      first_in = k;
      break;
    }
  }
  ASSERT_GE(first_in, 0) << "never converged";
  const double t_in_s = (first_in + 1) * kTick_s;
  EXPECT_GE(t_in_s, t_rate_bound_s);
  EXPECT_GE(t_in_s, t_min_s);
  EXPECT_LT(t_in_s, 2.0 * t_min_s) << "rate-limited, not sluggish";
  // Once in, it stays in (no overshoot out of the band) and settles.
  for (size_t k = first_in; k < r.log.size(); ++k) {
    ASSERT_LT(std::abs(turn(r.log[k].yaw_rad, target)), kConverged_rad) << "tick " << k;
  }
  EXPECT_LT(std::abs(turn(r.log.back().yaw_rad, target)), 1e-6);
  EXPECT_LT(std::abs(r.log.back().yaw_rate_radps), 1e-6);
  // The limits hold, and the rate limit is what shapes the turn.
  EXPECT_LE(r.max_rate, v + kLimitTol);
  EXPECT_LE(r.max_acc, a + kLimitTol);
  EXPECT_GT(r.max_rate, v - 1e-3);
}

TEST(YawTracker, GivenHeadingNearPlusPiWhenReferenceIsAcrossPiThenTurnsTheShortWayThroughPi) {
  for (const double dir : {+1.0, -1.0}) {
    // dir +1: +170 deg -> -170 deg is +20 deg through +-180; dir -1: mirrored.
    YawTracker y;
    ASSERT_TRUE(y.configure(YawTrackerConfig{}).ok());
    const double start = dir * 170.0 * kDeg, target = -dir * 170.0 * kDeg;
    y.reset(start);
    const YawRun r = run(&y, [&](int) { return target; }, 800);
    EXPECT_EQ(r.not_ok, 0);
    EXPECT_TRUE(r.wrapped);
    double total = 0.0, prev = start;
    bool crossed = false;
    for (const YawSetpoint& sp : r.log) {
      EXPECT_GE(dir * sp.yaw_rate_radps, -kLimitTol) << "turning the long way";
      const double step = turn(prev, sp.yaw_rad);
      // Seamless: no tick moves farther than the rate limit allows, even
      // when the wrapped output jumps from +pi to -pi.
      EXPECT_LE(std::abs(step), YawTrackerConfig{}.yaw_rate_max_radps * kTick_s + kLimitTol);
      crossed = crossed || std::abs(sp.yaw_rad - prev) > kPi;
      total += step;
      prev = sp.yaw_rad;
    }
    EXPECT_TRUE(crossed);
    EXPECT_NEAR(total, dir * 20.0 * kDeg, 1e-6) << "not 340 deg";
    EXPECT_NEAR(y.continuous_yaw_rad(), dir * 190.0 * kDeg, 1e-6);
    EXPECT_LT(std::abs(turn(r.log.back().yaw_rad, target)), 1e-6);
  }
}

TEST(YawTracker, GivenExactlyOppositeReferenceWhenTrackedThenTurnsOneWayWithoutDithering) {
  YawTracker y;
  ASSERT_TRUE(y.configure(YawTrackerConfig{}).ok());
  y.reset(0.0);
  const YawRun r = run(&y, [](int) { return kPi; }, 1500);
  EXPECT_EQ(r.not_ok, 0);
  // The tie goes to -pi (wrap_angle_rad's range), and once moving the
  // reference stays on that side.
  for (const YawSetpoint& sp : r.log) EXPECT_LE(sp.yaw_rate_radps, kLimitTol);
  EXPECT_NEAR(y.continuous_yaw_rad(), -kPi, 1e-6);
  EXPECT_LT(std::abs(turn(r.log.back().yaw_rad, kPi)), 1e-6);
}

TEST(YawTracker, GivenSeededRandomReferencesAndLimitsWhenTrackedThenLimitsHoldAndOutputIsWrapped) {
  int total_soft = 0;
  for (const std::uint64_t seed : {11u, 22u, 33u, 44u, 55u, 66u, 77u, 88u}) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    YawTrackerConfig c;
    c.yaw_rate_max_radps = 0.2 + 2.8 * u(rng);
    c.yaw_acc_max_radps2 = 0.2 + 2.8 * u(rng);
    c.yaw_jerk_max_radps3 = 1.0 + 19.0 * u(rng);
    c.yaw_snap_max_radps4 = 5.0 + 75.0 * u(rng);
    c.q_yaw = 0.2 + 5.0 * u(rng);
    c.q_yaw_rate = 0.5 * u(rng);
    YawTracker y;
    ASSERT_TRUE(y.configure(c).ok());
    y.reset(2.0 * kPi * (u(rng) - 0.5));
    // Piecewise references re-drawn every 0.2..3 s: headings of any
    // representation (up to +-4 turns), far-off multiples, and spins.
    const int ticks = 4000;
    std::vector<double> ref(ticks);
    double value = 0.0, rate = 0.0;
    for (int k = 0; k < ticks;) {
      const int kind = static_cast<int>(4.0 * u(rng));
      value = kind == 2 ? 1e4 * (u(rng) - 0.5) : 8.0 * kPi * (u(rng) - 0.5);
      rate = kind == 3 ? 6.0 * (u(rng) - 0.5) : 0.0;
      const int len = 20 + static_cast<int>(280.0 * u(rng));
      for (int i = 0; i < len && k < ticks; ++i, ++k) ref[k] = value + rate * i * kTick_s;
    }
    const YawRun r = run(&y, [&](int k) { return ref[k]; }, ticks);
    ASSERT_TRUE(r.finite) << "seed " << seed;
    EXPECT_TRUE(r.wrapped) << "seed " << seed;
    EXPECT_EQ(r.not_ok, 0) << "seed " << seed;
    EXPECT_LE(r.max_rate, c.yaw_rate_max_radps + kLimitTol) << "seed " << seed;
    EXPECT_LE(r.max_acc, c.yaw_acc_max_radps2 + kLimitTol) << "seed " << seed;
    // Jerk through the acceleration: per tick a+ - a = j h + s h^2 / 2.
    const double dacc_max = c.yaw_jerk_max_radps3 * kTick_s +
                            c.yaw_snap_max_radps4 * kTick_s * kTick_s / 2.0 + kLimitTol;
    for (size_t k = 1; k < r.log.size(); ++k) {
      ASSERT_LE(std::abs(r.log[k].yaw_acc_radps2 - r.log[k - 1].yaw_acc_radps2), dacc_max)
          << "seed " << seed << " tick " << k;
      ASSERT_LE(std::abs(turn(r.log[k - 1].yaw_rad, r.log[k].yaw_rad)),
                c.yaw_rate_max_radps * kTick_s + kLimitTol)
          << "seed " << seed << " tick " << k;
    }
    EXPECT_LE(std::abs(y.continuous_yaw_rad()), YawTracker::kRecentreAbove_rad);
    total_soft += r.softened;
  }
  RecordProperty("softened_ticks", total_soft);
}

TEST(YawTracker, GivenNonFiniteReferenceWhenSteppedThenHoldsHeadingReturnsNonFiniteAndRecovers) {
  YawTracker y;
  ASSERT_TRUE(y.configure(YawTrackerConfig{}).ok());
  // At rest: the heading is held exactly.
  y.reset(1.0);
  YawSetpoint sp;
  for (const double bad : {kNaN, kInf, -kInf}) {
    EXPECT_EQ(y.step(bad, &sp).code, Status::Code::kNonFinite);
    EXPECT_NEAR(sp.yaw_rad, 1.0, 1e-12);
    EXPECT_NEAR(sp.yaw_rate_radps, 0.0, 1e-12);
  }
  // Turning: the rotation is brought to a stop within the limits.
  const YawRun spin_up = run(&y, [](int) { return 2.5; }, 150);
  ASSERT_GT(spin_up.log.back().yaw_rate_radps, 0.5);
  const YawTrackerConfig& c = y.config();
  for (int k = 0; k < 600; ++k) {
    ASSERT_EQ(y.step(kNaN, &sp).code, Status::Code::kNonFinite);
    ASSERT_TRUE(std::isfinite(sp.yaw_rad) && std::isfinite(sp.yaw_rate_radps) &&
                std::isfinite(sp.yaw_acc_radps2));
    EXPECT_LE(std::abs(sp.yaw_rate_radps), c.yaw_rate_max_radps + kLimitTol);
    EXPECT_LE(std::abs(sp.yaw_acc_radps2), c.yaw_acc_max_radps2 + kLimitTol);
  }
  EXPECT_LT(std::abs(sp.yaw_rate_radps), 1e-4);
  const double held = sp.yaw_rad;
  EXPECT_EQ(y.step(kNaN, &sp).code, Status::Code::kNonFinite);
  EXPECT_NEAR(sp.yaw_rad, held, 1e-5);
  // The next finite reference recovers.
  const double target = -2.0;
  const YawRun back = run(&y, [&](int) { return target; }, 1200);
  EXPECT_EQ(back.not_ok, 0);
  EXPECT_TRUE(back.finite);
  EXPECT_LT(std::abs(turn(back.log.back().yaw_rad, target)), 1e-6);
  // A non-finite reset is refused the same way: yaw 0 at rest.
  EXPECT_EQ(y.reset(kNaN).code, Status::Code::kNonFinite);
  EXPECT_EQ(y.setpoint().yaw_rad, 0.0);
  EXPECT_TRUE(y.step(0.5, &sp).ok());
}

TEST(YawTracker, GivenInvalidConfigWhenConfiguredThenRejectedWithTheFieldNamed) {
  struct Case {
    const char* field;
    void (*set)(YawTrackerConfig*, double);
    std::vector<double> bad;
  };
  const std::vector<double> non_positive = {0.0, -1.0, kNaN, kInf, -kInf};
  const std::vector<Case> cases = {
      {"q_yaw", [](YawTrackerConfig* c, double v) { c->q_yaw = v; }, non_positive},
      {"p_snap", [](YawTrackerConfig* c, double v) { c->p_snap = v; }, non_positive},
      {"q_yaw_rate", [](YawTrackerConfig* c, double v) { c->q_yaw_rate = v; },
       {-1.0, -1e-12, kNaN, kInf}},
      {"yaw_rate_max_radps", [](YawTrackerConfig* c, double v) { c->yaw_rate_max_radps = v; },
       non_positive},
      {"yaw_acc_max_radps2", [](YawTrackerConfig* c, double v) { c->yaw_acc_max_radps2 = v; },
       non_positive},
      {"yaw_jerk_max_radps3", [](YawTrackerConfig* c, double v) { c->yaw_jerk_max_radps3 = v; },
       non_positive},
      {"yaw_snap_max_radps4", [](YawTrackerConfig* c, double v) { c->yaw_snap_max_radps4 = v; },
       non_positive},
      {"dt_first_s", [](YawTrackerConfig* c, double v) { c->dt_first_s = v; }, non_positive},
      {"dt_rest_s", [](YawTrackerConfig* c, double v) { c->dt_rest_s = v; }, non_positive},
      {"horizon", [](YawTrackerConfig* c, double v) { c->horizon = static_cast<int>(v); },
       {1.0, 0.0, -5.0, 201.0}},
  };
  YawTracker y;
  for (const Case& k : cases) {
    for (double v : k.bad) {
      YawTrackerConfig c;
      k.set(&c, v);
      const Status s = y.configure(c);
      EXPECT_EQ(s.code, Status::Code::kInvalidInput) << k.field << " = " << v;
      EXPECT_NE(s.message.find(k.field), std::string::npos) << s.message;
      EXPECT_FALSE(y.configured());
    }
  }
  YawSetpoint sp;
  EXPECT_EQ(y.step(0.3, &sp).code, Status::Code::kInvalidInput);
  YawTrackerConfig zero_damping;
  zero_damping.q_yaw_rate = 0.0;  // allowed: no damping
  EXPECT_TRUE(y.configure(zero_damping).ok());
  EXPECT_TRUE(y.configure(YawTrackerConfig{}).ok());
  EXPECT_TRUE(y.configured());
}

TEST(YawTracker, GivenContinuousYawPastTheThresholdWhenSpinningThenRecentredExactlyWithoutAJump) {
  const double two_pi = 2.0 * kPi;
  // reset() re-centres too, exactly: a far-off start and its fmod give the
  // same bits from then on.
  {
    YawTracker far, near;
    ASSERT_TRUE(far.configure(YawTrackerConfig{}).ok());
    ASSERT_TRUE(near.configure(YawTrackerConfig{}).ok());
    const double start = 1e6 + 0.3;
    far.reset(start);
    near.reset(std::fmod(start, two_pi));
    EXPECT_TRUE(same_bits(far.continuous_yaw_rad(), near.continuous_yaw_rad()));
    for (int k = 0; k < 500; ++k) {
      YawSetpoint a, b;
      ASSERT_TRUE(far.step(-2.0 + 0.01 * k, &a).ok());
      ASSERT_TRUE(near.step(-2.0 + 0.01 * k, &b).ok());
      ASSERT_TRUE(same_bits(a.yaw_rad, b.yaw_rad) &&
                  same_bits(a.yaw_rate_radps, b.yaw_rate_radps) &&
                  same_bits(a.yaw_acc_radps2, b.yaw_acc_radps2))
          << "tick " << k;
    }
  }
  // Spinning across the threshold: the continuous yaw stays bounded, the
  // output has no jump, and the motion is the one a tracker started at the
  // re-centred value makes (up to rounding of the larger numbers before).
  YawTracker spin, twin;
  ASSERT_TRUE(spin.configure(YawTrackerConfig{}).ok());
  ASSERT_TRUE(twin.configure(YawTrackerConfig{}).ok());
  const double start = YawTracker::kRecentreAbove_rad - 1.0;
  spin.reset(start);
  twin.reset(std::fmod(start, two_pi));
  ASSERT_EQ(spin.setpoint().yaw_rad, twin.setpoint().yaw_rad);
  double prev_psi = spin.continuous_yaw_rad();
  double prev_yaw = spin.setpoint().yaw_rad;
  int recentred = 0;
  for (int k = 0; k < 600; ++k) {
    YawSetpoint a, b;
    // Always a quarter turn ahead: a steady spin at the rate limit.
    ASSERT_TRUE(spin.step(prev_yaw + 0.5 * kPi, &a).ok());
    ASSERT_TRUE(twin.step(prev_yaw + 0.5 * kPi, &b).ok());
    const double psi = spin.continuous_yaw_rad();
    ASSERT_LE(std::abs(psi), YawTracker::kRecentreAbove_rad);
    const double moved = turn(prev_yaw, a.yaw_rad);
    if (psi < prev_psi - 1.0) {
      ++recentred;
      // By a whole number of turns.
      const double turns = (prev_psi + moved - psi) / two_pi;
      EXPECT_NEAR(turns, std::round(turns), 1e-9);
    } else {
      EXPECT_NEAR(psi - prev_psi, moved, 1e-9);
    }
    EXPECT_LE(std::abs(moved), 1.0 * kTick_s + kLimitTol) << "tick " << k;
    // Same motion up to the solver tolerance (the QP of the far-off tracker
    // sees different rounding before the re-centring).
    EXPECT_NEAR(turn(b.yaw_rad, a.yaw_rad), 0.0, kLimitTol) << "tick " << k;
    EXPECT_NEAR(a.yaw_rate_radps, b.yaw_rate_radps, kLimitTol) << "tick " << k;
    prev_psi = psi;
    prev_yaw = a.yaw_rad;
  }
  EXPECT_EQ(recentred, 1);
  EXPECT_LT(std::abs(prev_psi), 2.0 * two_pi);
}

TEST(ChainMpc, GivenTheScalarConfigOfAnAxisWhenSteppedThenBitIdenticalToThatMpcTrackerAxis) {
  MpcConfig c;
  c.v_max_mps = Vec3(1.5, 2.5, 0.7);
  c.a_max_mps2 = Vec3(0.6, 2.0, 0.5);
  c.q_acceleration = Vec3(0.0, 0.01, 0.0);
  MpcTracker m;
  ASSERT_TRUE(m.configure(c).ok());
  TrajectoryPoint init;
  init.p_W_m = Vec3(1.0, -2.0, 0.5);
  init.v_W_mps = Vec3(0.0, 3.0, 0.0);  // outside the y limit: softened ticks
  m.reset(init);
  const int ax = 1;
  ChainMpcConfig cc;
  cc.v_max = c.v_max_mps(ax);
  cc.a_max = c.a_max_mps2(ax);
  cc.q_a = c.q_acceleration(ax);
  ChainMpc chain;
  ASSERT_TRUE(chain.configure(cc).ok());
  chain.reset(Eigen::Vector4d(init.p_W_m(ax), init.v_W_mps(ax), 0.0, 0.0));
  std::vector<Vec3> ref(c.horizon);
  Eigen::VectorXd ref_ax(c.horizon);
  const std::vector<double> off = m.reference_offsets_s();
  int softened = 0;
  for (int k = 0; k < 1500; ++k) {
    for (int i = 0; i < c.horizon; ++i) {
      const double t = k * kTick_s + off[i];
      ref[i] = Vec3(0.0, t < 6.0 ? 8.0 : -3.0 + std::sin(t), 0.0);
      ref_ax(i) = ref[i](ax);
    }
    TrajectoryPoint sp;
    const Status sm = m.step(ref, &sp);
    const Status sc = chain.step(ref_ax);
    ASSERT_EQ(sm.code, sc.code) << "tick " << k;
    ASSERT_EQ(m.last_iterations(ax), chain.last_iterations());
    softened += chain.last_softened();
    const Eigen::Vector4d& x = chain.state();
    ASSERT_TRUE(same_bits(sp.p_W_m(ax), x(0)) && same_bits(sp.v_W_mps(ax), x(1)) &&
                same_bits(sp.a_W_mps2(ax), x(2)) && same_bits(sp.j_W_mps3(ax), x(3)))
        << "tick " << k;
  }
  EXPECT_GT(softened, 0);
}

}  // namespace
}  // namespace apfsim::control
