#include "sim/physics_world.hpp"

#include <gtest/gtest.h>

using namespace apfsim;

namespace {
sim::VehicleModel kopterworx() {
  sim::VehicleModel m;
  EXPECT_TRUE(sim::load_vehicle_model(sim::default_urdf_path(), &m).ok());
  return m;
}
}  // namespace

TEST(Physics, HoverThrustHoldsTheVehicleAtRest) {
  const auto m = kopterworx();
  WorldGeometry w;
  sim::PhysicsWorld phys(m, w, {});
  phys.reset(Vec3(0, 0, 5), 0.3);
  const std::vector<double> hover(4, phys.hover_thrust_per_rotor_N());
  EXPECT_NEAR(hover[0] * 4, 9.5 * kGravity_mps2, 1e-9);
  for (int i = 0; i < 2000; ++i) {
    phys.set_rotor_commands(hover);
    phys.step();
  }
  const VehicleState s = phys.state();
  EXPECT_NEAR(phys.time_s(), 2.0, 1e-9);
  // Bullet is single precision: allow a millimetre of drift in 2 s.
  EXPECT_LT((s.p_W_m - Vec3(0, 0, 5)).norm(), 2e-3);
  EXPECT_LT(s.v_W_mps.norm(), 2e-3);
  EXPECT_NEAR(Eigen::AngleAxisd(s.q_WB).angle(), 0.3, 1e-4);
  EXPECT_FALSE(phys.contact().in_contact);
}

TEST(Physics, FreeFallMatchesGravityAndHitsTheGround) {
  const auto m = kopterworx();
  WorldGeometry w;
  sim::PhysicsWorld phys(m, w, {});
  phys.reset(Vec3(0, 0, 3), 0.0);
  const std::vector<double> off(4, 0.0);
  phys.set_rotor_commands(off);
  // Motor lag: thrust decays with tau = 0.05 s; after 0.3 s it is ~0.25%.
  // Just check the fall is close to g and that the ground contact is seen.
  bool contact = false;
  double t_contact = 0;
  for (int i = 0; i < 3000 && !contact; ++i) {
    phys.step();
    const auto c = phys.contact();
    if (c.in_contact) {
      contact = true;
      t_contact = phys.time_s();
      EXPECT_EQ(c.obstacle_index, -1);
    }
  }
  ASSERT_TRUE(contact);
  // Skids bottom at z = -0.225 below the CoM: fall height 2.775 m, about
  // sqrt(2 h / g) = 0.752 s plus the motor spin-down delay (~0.05 s) and drag.
  EXPECT_GT(t_contact, 0.74);
  EXPECT_LT(t_contact, 0.86);
}

TEST(Physics, DifferentialThrustYawsTheRightWay) {
  const auto m = kopterworx();
  WorldGeometry w;
  sim::PhysicsWorld phys(m, w, {});
  phys.reset(Vec3(0, 0, 5), 0.0);
  // More thrust on the clockwise rotors: their reaction torque is about +z.
  std::vector<double> cmd(4);
  for (size_t i = 0; i < 4; ++i) {
    cmd[i] = phys.hover_thrust_per_rotor_N() + (m.params.rotors[i].spin_dir < 0 ? 2.0 : -2.0);
  }
  for (int i = 0; i < 500; ++i) {
    phys.set_rotor_commands(cmd);
    phys.step();
  }
  EXPECT_GT(phys.state().w_B_radps.z(), 0.05);
  EXPECT_NEAR(phys.state().w_B_radps.x(), 0.0, 1e-3);
}
