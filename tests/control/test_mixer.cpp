// Mixer tests: allocation round trips (X, +, hexa), saturation bounds and
// priorities, sign conventions, invalid layouts.
#include "control/mixer/mixer.hpp"
#include "quad_sim.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace apfsim::control {
namespace {

using testing::make_quad;

void expect_round_trip(const VehicleParams& v, unsigned seed) {
  Mixer m;
  ASSERT_TRUE(m.configure(v.rotors).ok());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const double F = 93.0 + 20.0 * u(rng);
    const Vec3 tau(3.0 * u(rng), 3.0 * u(rng), 0.5 * u(rng));
    MixerOutput out;
    ASSERT_TRUE(m.mix(F, tau, &out).ok());
    EXPECT_FALSE(out.saturated);
    const Eigen::Vector4d w = m.wrench(out.thrust_N);
    EXPECT_NEAR(w(0), F, 1e-9);
    EXPECT_LT((w.tail<3>() - tau).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(out.collective_N, F, 1e-9);
    EXPECT_LT((out.torque_B_Nm - tau).norm(), 1e-9);
  }
}

TEST(Mixer, RoundTripXConfiguration) { expect_round_trip(make_quad(true), 1); }
TEST(Mixer, RoundTripPlusConfiguration) { expect_round_trip(make_quad(false), 2); }

TEST(Mixer, RoundTripHexacopterPseudoInverse) {
  VehicleParams v = make_quad(true);
  v.rotors.clear();
  for (int i = 0; i < 6; ++i) {
    RotorParams r;
    const double ang = i * kPi / 3.0;
    r.p_B_m = Vec3(0.5 * std::cos(ang), 0.5 * std::sin(ang), 0.0);
    r.spin_dir = (i % 2 == 0) ? 1 : -1;
    v.rotors.push_back(r);
  }
  expect_round_trip(v, 3);
  // Minimum-norm: the pseudo-inverse spreads pure collective evenly.
  Mixer m;
  ASSERT_TRUE(m.configure(v.rotors).ok());
  MixerOutput out;
  ASSERT_TRUE(m.mix(120.0, Vec3::Zero(), &out).ok());
  for (double t : out.thrust_N) EXPECT_NEAR(t, 20.0, 1e-9);
}

TEST(Mixer, HoverThrustIsWeightOverFour) {
  for (bool x : {true, false}) {
    VehicleParams v = make_quad(x);
    Mixer m;
    ASSERT_TRUE(m.configure(v.rotors).ok());
    MixerOutput out;
    ASSERT_TRUE(m.mix(v.mass_kg * kGravity_mps2, Vec3::Zero(), &out).ok());
    for (double t : out.thrust_N) EXPECT_NEAR(t, v.mass_kg * kGravity_mps2 / 4.0, 1e-9);
  }
}

TEST(Mixer, SignConventions) {
  VehicleParams v = make_quad(false);  // 0 front, 1 back, 2 left, 3 right
  Mixer m;
  ASSERT_TRUE(m.configure(v.rotors).ok());
  MixerOutput out;
  // +roll (about +x, right side down... torque +x lifts the left (+y) side).
  ASSERT_TRUE(m.mix(93.0, Vec3(1.0, 0, 0), &out).ok());
  EXPECT_GT(out.thrust_N[2], out.thrust_N[3]);
  // +pitch (about +y) lifts the back (-x) side.
  ASSERT_TRUE(m.mix(93.0, Vec3(0, 1.0, 0), &out).ok());
  EXPECT_GT(out.thrust_N[1], out.thrust_N[0]);
  // +yaw torque: clockwise rotors (spin -1, reaction +z) push harder.
  ASSERT_TRUE(m.mix(93.0, Vec3(0, 0, 0.5), &out).ok());
  EXPECT_GT(out.thrust_N[2], out.thrust_N[0]);
  EXPECT_GT(out.thrust_N[3], out.thrust_N[1]);
}

TEST(Mixer, SaturationKeepsThrustsInBounds) {
  for (bool x : {true, false}) {
    VehicleParams v = make_quad(x);
    Mixer m;
    ASSERT_TRUE(m.configure(v.rotors).ok());
    std::mt19937 rng(x ? 10 : 11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int saturated = 0;
    for (int k = 0; k < 2000; ++k) {
      const double F = 150.0 + 200.0 * u(rng);  // -50 .. 350 N
      const Vec3 tau(60.0 * u(rng), 60.0 * u(rng), 10.0 * u(rng));
      MixerOutput out;
      ASSERT_TRUE(m.mix(F, tau, &out).ok());
      for (double t : out.thrust_N) {
        EXPECT_GE(t, 0.0);
        EXPECT_LE(t, 60.0);
        EXPECT_TRUE(std::isfinite(t));
      }
      if (out.saturated) ++saturated;
      // Delivered torque is a scaled-down version of the demand, never reversed.
      EXPECT_GE(out.roll_pitch_scale, 0.0);
      EXPECT_LE(out.roll_pitch_scale, 1.0);
      EXPECT_GE(out.yaw_scale, 0.0);
      EXPECT_LE(out.yaw_scale, 1.0);
      EXPECT_GE(out.torque_B_Nm.head<2>().dot(tau.head<2>()), -1e-9);
    }
    EXPECT_GT(saturated, 1000);
  }
}

TEST(Mixer, RollPitchHasPriorityOverYaw) {
  VehicleParams v = make_quad(true);
  Mixer m;
  ASSERT_TRUE(m.configure(v.rotors).ok());
  const double F = 93.2;
  const Vec3 tau(12.0, -6.0, 3.0);  // yaw demand far beyond the yaw authority
  MixerOutput out;
  ASSERT_TRUE(m.mix(F, tau, &out).ok());
  EXPECT_TRUE(out.saturated);
  EXPECT_DOUBLE_EQ(out.roll_pitch_scale, 1.0);
  EXPECT_LT(out.yaw_scale, 1.0);
  EXPECT_GT(out.yaw_scale, 0.0);
  EXPECT_NEAR(out.torque_B_Nm.x(), tau.x(), 1e-9);
  EXPECT_NEAR(out.torque_B_Nm.y(), tau.y(), 1e-9);
  EXPECT_NEAR(out.collective_N, F, 1e-9);  // collective kept
  EXPECT_GT(out.torque_B_Nm.z(), 0.0);
}

TEST(Mixer, CollectiveMovesToMakeRoomForRollPitch) {
  VehicleParams v = make_quad(true);
  Mixer m;
  ASSERT_TRUE(m.configure(v.rotors).ok());
  const double F = 230.0;               // near the 240 N maximum
  const Vec3 tau(8.0, 0.0, 0.0);        // needs +-27 N of differential thrust
  MixerOutput out;
  ASSERT_TRUE(m.mix(F, tau, &out).ok());
  EXPECT_DOUBLE_EQ(out.roll_pitch_scale, 1.0);
  EXPECT_LT(out.collective_shift_N, 0.0);
  EXPECT_NEAR(out.torque_B_Nm.x(), 8.0, 1e-9);
  // Roll torque beyond any shift: scaled, thrusts spanning [0, max].
  ASSERT_TRUE(m.mix(120.0, Vec3(40.0, 0, 0), &out).ok());
  EXPECT_LT(out.roll_pitch_scale, 1.0);
  double tmin = 1e9, tmax = -1e9;
  for (double t : out.thrust_N) {
    tmin = std::min(tmin, t);
    tmax = std::max(tmax, t);
  }
  EXPECT_NEAR(tmin, 0.0, 1e-6);
  EXPECT_NEAR(tmax, 60.0, 1e-6);
}

TEST(Mixer, RejectsDegenerateLayouts) {
  VehicleParams v = make_quad(true);
  Mixer m;
  std::vector<RotorParams> three(v.rotors.begin(), v.rotors.begin() + 3);
  EXPECT_FALSE(m.configure(three).ok());
  std::vector<RotorParams> same = v.rotors;
  for (auto& r : same) r.spin_dir = 1;  // no yaw authority
  EXPECT_FALSE(m.configure(same).ok());
  std::vector<RotorParams> line = v.rotors;
  for (auto& r : line) r.p_B_m.y() = 0.0;  // no roll authority
  EXPECT_FALSE(m.configure(line).ok());
  MixerOutput out;
  ASSERT_TRUE(m.configure(v.rotors).ok());
  EXPECT_FALSE(m.mix(std::nan(""), Vec3::Zero(), &out).ok());
  for (double t : out.thrust_N) EXPECT_TRUE(std::isfinite(t));
}

}  // namespace
}  // namespace apfsim::control
