// PID cascade tests, open loop and closed loop against a rigid-body
// quadcopter integrated at 1 kHz (tests/control/quad_sim.hpp).
#include "control/mpc/mpc_tracker.hpp"
#include "control/pid/pid_cascade.hpp"
#include "quad_sim.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace apfsim::control {
namespace {

using testing::make_quad;
using testing::QuadSim;

constexpr double kDt = 0.001;  // physics / attitude rate

VehicleState hover_state(const Vec3& p) {
  VehicleState s;
  s.p_W_m = p;
  return s;
}

double tilt_rad(const Quat& q) {
  return std::acos(std::clamp((q * Vec3::UnitZ()).z(), -1.0, 1.0));
}

struct Trace {
  std::vector<double> t;
  std::vector<VehicleState> state;
  std::vector<TrajectoryPoint> sp;
  bool finite = true;
  int errors = 0;
};

// Runs sim + cascade; setpoint(t) is sampled at every physics step.
Trace fly(QuadSim* sim, PidCascade* cascade, double duration_s,
          const std::function<TrajectoryPoint(double, const VehicleState&)>& setpoint) {
  Trace tr;
  MixerOutput out;
  const int steps = static_cast<int>(std::lround(duration_s / kDt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * kDt;
    const TrajectoryPoint sp = setpoint(t, sim->state);
    if (!cascade->update(t, sim->state, sp, kDt, &out).ok()) ++tr.errors;
    sim->step(out.thrust_N, kDt);
    const VehicleState& s = sim->state;
    tr.finite = tr.finite && s.p_W_m.allFinite() && s.v_W_mps.allFinite() &&
                s.q_WB.coeffs().allFinite() && s.w_B_radps.allFinite();
    if (!tr.finite) break;
    if (k % 10 == 0) {
      tr.t.push_back(t + kDt);
      tr.state.push_back(s);
      tr.sp.push_back(sp);
    }
  }
  return tr;
}

TEST(PidCascade, HoverCommandIsWeightOverFour) {
  for (bool x : {true, false}) {
    VehicleParams v = make_quad(x);
    PidCascade c;
    ASSERT_TRUE(c.configure(v).ok());
    TrajectoryPoint sp;
    sp.p_W_m = Vec3(1, 2, 3);
    MixerOutput out;
    ASSERT_TRUE(c.update(0.0, hover_state(sp.p_W_m), sp, kDt, &out).ok());
    ASSERT_EQ(out.thrust_N.size(), 4u);
    for (double t : out.thrust_N) EXPECT_NEAR(t, v.mass_kg * kGravity_mps2 / 4.0, 1e-9);
    EXPECT_LT(c.torque_command_B_Nm().norm(), 1e-12);
    EXPECT_FALSE(out.saturated);
  }
}

TEST(PidCascade, RejectsBadConfig) {
  PidCascade c;
  VehicleParams v = make_quad(true);
  PidCascadeConfig cfg;
  cfg.position.max_tilt_rad = 2.0;
  EXPECT_FALSE(c.configure(v, cfg).ok());
  v.inertia_B_kgm2(0, 0) = -1.0;
  EXPECT_FALSE(c.configure(v).ok());
  v = make_quad(true);
  v.rotors.pop_back();
  EXPECT_FALSE(c.configure(v).ok());
}

TEST(PidCascade, AttitudeErrorIsRotationVector) {
  const Quat q = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  const Quat qd = q * Quat(Eigen::AngleAxisd(0.1, Vec3::UnitX()));
  const Vec3 e = AttitudeController::attitude_error(q, qd);
  EXPECT_NEAR(e.x(), 2.0 * std::sin(0.05), 1e-12);
  EXPECT_NEAR(e.y(), 0.0, 1e-12);
  // Same attitude given with the opposite quaternion sign: same error.
  Quat qd2 = qd;
  qd2.coeffs() = -qd2.coeffs();
  EXPECT_LT((AttitudeController::attitude_error(q, qd2) - e).norm(), 1e-12);
}

TEST(PidCascade, ThrustDirectionRespectsTiltLimit) {
  VehicleParams v = make_quad(true);
  PositionController pc;
  PositionControllerConfig cfg;
  cfg.max_accel_xy_mps2 = 20.0;
  ASSERT_TRUE(pc.configure(v, cfg).ok());
  TrajectoryPoint sp;
  sp.p_W_m = Vec3(100, 0, 0);  // huge error
  sp.a_W_mps2 = Vec3(20, 0, 0);
  AttitudeTarget t;
  ASSERT_TRUE(pc.update(hover_state(Vec3::Zero()), sp, 0.01, &t).ok());
  EXPECT_TRUE(t.tilt_limited);
  EXPECT_NEAR(tilt_rad(t.q_WB), cfg.max_tilt_rad, 1e-9);
  EXPECT_GT((t.q_WB * Vec3::UnitZ()).x(), 0.0);  // tilts towards +x
}

TEST(PidCascadeClosedLoop, HoverHoldsAltitude) {
  for (bool x : {true, false}) {
    VehicleParams v = make_quad(x);
    QuadSim sim(v);
    sim.state = hover_state(Vec3(0, 0, 10));
    sim.set_rotor_thrust(v.mass_kg * kGravity_mps2 / 4.0);
    PidCascade c;
    ASSERT_TRUE(c.configure(v).ok());
    TrajectoryPoint sp;
    sp.p_W_m = Vec3(0, 0, 10);
    Trace tr = fly(&sim, &c, 10.0, [&](double, const VehicleState&) { return sp; });
    ASSERT_TRUE(tr.finite);
    EXPECT_EQ(tr.errors, 0);
    double max_dz = 0.0, max_dxy = 0.0;
    for (const auto& s : tr.state) {
      max_dz = std::max(max_dz, std::abs(s.p_W_m.z() - 10.0));
      max_dxy = std::max(max_dxy, s.p_W_m.head<2>().norm());
    }
    EXPECT_LT(max_dz, 0.01);
    EXPECT_LT(max_dxy, 0.01);
    ::testing::Test::RecordProperty(x ? "hover_x_max_dz_um" : "hover_plus_max_dz_um",
                                    static_cast<int>(max_dz * 1e6));
  }
}

// The controller believes 9.5 kg, the vehicle carries a 0.4 kg payload:
// the velocity integrator restores the altitude.
TEST(PidCascadeClosedLoop, HoverWithUnknownPayloadRecovers) {
  const VehicleParams model = make_quad(true);
  VehicleParams real = model;
  real.mass_kg += 0.4;
  QuadSim sim(real);
  sim.state = hover_state(Vec3(0, 0, 10));
  sim.set_rotor_thrust(model.mass_kg * kGravity_mps2 / 4.0);
  PidCascade c;
  ASSERT_TRUE(c.configure(model).ok());
  TrajectoryPoint sp;
  sp.p_W_m = Vec3(0, 0, 10);
  Trace tr = fly(&sim, &c, 15.0, [&](double, const VehicleState&) { return sp; });
  ASSERT_TRUE(tr.finite);
  double max_dz = 0.0, late_dz = 0.0;
  for (size_t k = 0; k < tr.t.size(); ++k) {
    const double dz = std::abs(tr.state[k].p_W_m.z() - 10.0);
    max_dz = std::max(max_dz, dz);
    if (tr.t[k] > 8.0) late_dz = std::max(late_dz, dz);
  }
  EXPECT_LT(max_dz, 0.1);
  EXPECT_LT(late_dz, 0.01);
  ::testing::Test::RecordProperty("payload_max_dz_mm", static_cast<int>(max_dz * 1000));
}

// 1 m steps along x, y and z: settle (within 5 cm) inside 5 s, < 20% overshoot.
TEST(PidCascadeClosedLoop, OneMetreStepSettlesWithin5s) {
  for (int axis = 0; axis < 3; ++axis) {
    VehicleParams v = make_quad(true);
    QuadSim sim(v);
    const Vec3 p0(0, 0, 10);
    sim.state = hover_state(p0);
    sim.set_rotor_thrust(v.mass_kg * kGravity_mps2 / 4.0);
    PidCascade c;
    ASSERT_TRUE(c.configure(v).ok());
    TrajectoryPoint sp;
    sp.p_W_m = p0 + Vec3::Unit(axis);
    Trace tr = fly(&sim, &c, 10.0, [&](double, const VehicleState&) { return sp; });
    ASSERT_TRUE(tr.finite);
    double overshoot = 0.0, last_outside = 0.0;
    for (size_t k = 0; k < tr.t.size(); ++k) {
      const double x = tr.state[k].p_W_m(axis) - p0(axis);
      overshoot = std::max(overshoot, x - 1.0);
      if ((tr.state[k].p_W_m - sp.p_W_m).norm() > 0.05) last_outside = tr.t[k];
    }
    EXPECT_LT(overshoot, 0.2) << "axis " << axis;
    EXPECT_LT(last_outside, 5.0) << "axis " << axis;
    ::testing::Test::RecordProperty("step_axis" + std::to_string(axis) + "_settle_ms",
                                    static_cast<int>(last_outside * 1000));
    ::testing::Test::RecordProperty("step_axis" + std::to_string(axis) + "_overshoot_mm",
                                    static_cast<int>(overshoot * 1000));
  }
}

TEST(PidCascadeClosedLoop, YawStepConverges) {
  VehicleParams v = make_quad(true);
  QuadSim sim(v);
  sim.state = hover_state(Vec3(0, 0, 10));
  sim.set_rotor_thrust(v.mass_kg * kGravity_mps2 / 4.0);
  PidCascade c;
  ASSERT_TRUE(c.configure(v).ok());
  TrajectoryPoint sp;
  sp.p_W_m = Vec3(0, 0, 10);
  sp.yaw_rad = 1.5;
  Trace tr = fly(&sim, &c, 8.0, [&](double, const VehicleState&) { return sp; });
  ASSERT_TRUE(tr.finite);
  const Vec3 b1 = tr.state.back().q_WB * Vec3::UnitX();
  EXPECT_NEAR(std::atan2(b1.y(), b1.x()), 1.5, 0.02);
  double max_dev = 0.0;
  for (const auto& s : tr.state) max_dev = std::max(max_dev, (s.p_W_m - sp.p_W_m).norm());
  EXPECT_LT(max_dev, 0.1);
}

// MPC (100 Hz) -> cascade (1 kHz) -> vehicle, following a moving reference.
TEST(PidCascadeClosedLoop, TracksMpcSetpointStream) {
  VehicleParams v = make_quad(true);
  QuadSim sim(v);
  const Vec3 p0(0, 0, 5);
  sim.state = hover_state(p0);
  sim.set_rotor_thrust(v.mass_kg * kGravity_mps2 / 4.0);
  PidCascade c;
  ASSERT_TRUE(c.configure(v).ok());
  MpcTracker mpc;
  MpcConfig mc;
  mc.v_max_mps = Vec3(2.0, 2.0, 1.0);
  mc.a_max_mps2 = Vec3(1.5, 1.5, 1.0);
  ASSERT_TRUE(mpc.configure(mc).ok());
  TrajectoryPoint init;
  init.p_W_m = p0;
  mpc.reset(init);
  // Lemniscate-like path at up to ~1.8 m/s plus altitude changes and a jump.
  auto ref = [&](double t) {
    Vec3 r = p0 + Vec3(6.0 * std::sin(0.3 * t), 3.0 * std::sin(0.6 * t), 1.5 * std::sin(0.25 * t));
    if (t > 25.0) r += Vec3(-4.0, 3.0, 1.0);  // sudden re-plan
    return r;
  };
  TrajectoryPoint sp = init;
  int mpc_errors = 0;
  Trace tr = fly(&sim, &c, 40.0, [&](double t, const VehicleState&) {
    if (std::lround(t / kDt) % 10 == 0) {  // 100 Hz
      std::vector<Vec3> r;
      for (double off : mpc.reference_offsets_s()) r.push_back(ref(t + off));
      if (!mpc.step(r, &sp).ok()) ++mpc_errors;
    }
    return sp;
  });
  ASSERT_TRUE(tr.finite);
  EXPECT_EQ(mpc_errors, 0);
  double max_err = 0.0, sum_err = 0.0;
  for (size_t k = 0; k < tr.t.size(); ++k) {
    const double e = (tr.state[k].p_W_m - tr.sp[k].p_W_m).norm();
    max_err = std::max(max_err, e);
    sum_err += e;
  }
  EXPECT_LT(max_err, 0.2);
  ::testing::Test::RecordProperty("max_tracking_error_mm", static_cast<int>(max_err * 1000));
  ::testing::Test::RecordProperty("mean_tracking_error_mm",
                                  static_cast<int>(sum_err / tr.t.size() * 1000));
}

TEST(PidCascadeClosedLoop, RecoversFromTiltedStartsWithoutNaN) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    VehicleParams v = make_quad(trial % 2 == 0);
    QuadSim sim(v);
    Vec3 axis(u(rng), u(rng), 0.0);
    if (axis.norm() < 1e-3) axis = Vec3::UnitX();
    const double tilt = std::abs(u(rng)) * 30.0 * kPi / 180.0;
    const double yaw = kPi * u(rng);
    sim.state = hover_state(Vec3(0, 0, 10));
    sim.state.q_WB = Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())) *
                     Quat(Eigen::AngleAxisd(tilt, axis.normalized()));
    sim.state.w_B_radps = Vec3(u(rng), u(rng), u(rng)) * 0.5;
    sim.state.v_W_mps = Vec3(u(rng), u(rng), u(rng));
    sim.set_rotor_thrust(v.mass_kg * kGravity_mps2 / 4.0);
    PidCascade c;
    ASSERT_TRUE(c.configure(v).ok());
    TrajectoryPoint sp;
    sp.p_W_m = Vec3(0, 0, 10);
    sp.yaw_rad = yaw;
    Trace tr = fly(&sim, &c, 8.0, [&](double, const VehicleState&) { return sp; });
    ASSERT_TRUE(tr.finite) << "trial " << trial;
    EXPECT_EQ(tr.errors, 0);
    EXPECT_LT(tilt_rad(tr.state.back().q_WB), 2.0 * kPi / 180.0) << "trial " << trial;
    EXPECT_LT((tr.state.back().p_W_m - sp.p_W_m).norm(), 0.1) << "trial " << trial;
    double min_z = 1e9;
    for (const auto& s : tr.state) min_z = std::min(min_z, s.p_W_m.z());
    EXPECT_GT(min_z, 8.5) << "trial " << trial;  // no big altitude loss
  }
}

TEST(PidCascade, NonFiniteInputsGiveFiniteThrusts) {
  VehicleParams v = make_quad(true);
  PidCascade c;
  ASSERT_TRUE(c.configure(v).ok());
  TrajectoryPoint sp;
  sp.p_W_m = Vec3(std::nan(""), 0, 0);
  MixerOutput out;
  EXPECT_FALSE(c.update(0.0, hover_state(Vec3::Zero()), sp, kDt, &out).ok());
  for (double t : out.thrust_N) EXPECT_TRUE(std::isfinite(t));
  VehicleState bad = hover_state(Vec3::Zero());
  bad.w_B_radps.x() = std::nan("");
  EXPECT_FALSE(c.update(0.01, bad, TrajectoryPoint{}, kDt, &out).ok());
  for (double t : out.thrust_N) EXPECT_TRUE(std::isfinite(t));
}

}  // namespace
}  // namespace apfsim::control
