#include "sim/physics_world.hpp"

#include "support/kopterworx_rotors.hpp"

#include <gtest/gtest.h>

using namespace apfsim;

namespace {
sim::VehicleModel kopterworx() {
  sim::VehicleModel m;
  EXPECT_TRUE(sim::load_vehicle_model(sim::default_urdf_path(), test::kopterworx_rotors(), &m).ok());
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

TEST(Physics, StaticObstaclesRestingOnTheGroundMakeNoContactPairs) {
  // Regression: obstacles were added in the default filter group, so a mesh
  // or box touching the ground box was a permanent narrow-phase pair (GJK/EPA
  // every step; the maze ran at 1x real time).
  const auto m = kopterworx();
  WorldGeometry w;
  Shape box;
  box.kind = Shape::Kind::kBox;
  box.box_size_m = Vec3(2, 2, 2);
  box.X_WS = Eigen::Translation3d(20, 0, 0.9) * Eigen::Isometry3d::Identity();  // sunk into the ground
  w.obstacles.push_back(box);
  Shape mesh;
  mesh.kind = Shape::Kind::kMesh;
  for (int i = 0; i < 8; ++i) mesh.mesh.vertices_m.emplace_back(i & 1 ? 1.f : -1.f, i & 2 ? 1.f : -1.f, i & 4 ? 1.f : -1.f);
  for (const auto& t : {Eigen::Vector3i(0, 2, 3), Eigen::Vector3i(0, 3, 1), Eigen::Vector3i(4, 5, 7), Eigen::Vector3i(4, 7, 6)}) {
    mesh.mesh.triangles.push_back(t);
  }
  mesh.X_WS = Eigen::Translation3d(-20, 0, 0.5) * Eigen::Isometry3d::Identity();
  w.obstacles.push_back(mesh);
  sim::PhysicsWorld phys(m, w, {});
  phys.reset(Vec3(0, 0, 5), 0.0);
  const std::vector<double> hover(4, phys.hover_thrust_per_rotor_N());
  for (int i = 0; i < 50; ++i) {
    phys.set_rotor_commands(hover);
    phys.step();
  }
  EXPECT_EQ(phys.contact_manifolds(), 0);
  EXPECT_FALSE(phys.contact().in_contact);
}

// The floating origin (physics_world.hpp): a flight far from the world's
// origin is the flight near it, shifted. Same commands from a start on the
// grid (90112 = 352 x 256 m) and from the origin: the far states are the
// near ones plus the offset, bit for bit (Bullet's float sees the same
// numbers); the ground moved with the start (WorldGeometry::ground_centre_W_m).
TEST(FloatingOrigin, AFlightFarFromTheOriginIsTheFlightNearItBitForBit) {
  const auto m = kopterworx();
  const Vec3 offset(90112.0, -90112.0, 0.0);
  WorldGeometry near_w, far_w;
  far_w.ground_centre_W_m = offset;
  sim::PhysicsWorld near_p(m, near_w, {}), far_p(m, far_w, {});
  near_p.reset(Vec3(1.5, -2.25, 0.6), 0.4);
  far_p.reset(offset + Vec3(1.5, -2.25, 0.6), 0.4);
  EXPECT_EQ(far_p.origin_W_m(), offset);
  EXPECT_TRUE(near_p.origin_W_m().isZero(0.0));
  std::vector<double> cmd(4, near_p.hover_thrust_per_rotor_N());
  bool touched = false;
  for (int i = 0; i < 3000; ++i) {
    cmd[i % 4] = near_p.hover_thrust_per_rotor_N() * (i < 1500 ? 1.02 : 0.6);  // tilt, climb, then drop to the ground
    near_p.set_rotor_commands(cmd);
    far_p.set_rotor_commands(cmd);
    near_p.step();
    far_p.step();
    const VehicleState a = near_p.state(), b = far_p.state();
    ASSERT_EQ(b.p_W_m - offset, a.p_W_m) << "step " << i;
    ASSERT_EQ(b.v_W_mps, a.v_W_mps) << "step " << i;
    ASSERT_EQ(near_p.contact().in_contact, far_p.contact().in_contact) << "step " << i;
    touched |= far_p.contact().in_contact;
  }
  EXPECT_TRUE(touched);  // the far ground is there too
}

// Leaving kRecentre_m of the origin moves it by whole grid cells; the
// state does not jump, and the motion keeps its resolution.
TEST(FloatingOrigin, GivenTheVehicleFliesPastTheRecentreDistanceThenTheOriginFollowsWithoutAJump) {
  const auto m = kopterworx();
  WorldGeometry w;
  w.ground = false;
  sim::PhysicsWorld p(m, w, {});
  p.reset(Vec3(0, 0, 50), 0.0);
  const std::vector<double> hover(4, p.hover_thrust_per_rotor_N());
  Vec3 last = p.state().p_W_m;
  int moves = 0;
  Vec3 origin = p.origin_W_m();
  for (int i = 0; i < 40000; ++i) {  // 40 s at 30 m/s: 1200 m, past 512 and 768 + 512
    p.set_velocity(Vec3(30.0, 0.0, 0.0), Vec3::Zero());
    p.set_rotor_commands(hover);
    p.step();
    const Vec3 x = p.state().p_W_m;
    ASSERT_NEAR(x.x() - last.x(), 0.03, 1e-4) << "step " << i;
    last = x;
    if (p.origin_W_m() != origin) {
      ++moves;
      EXPECT_EQ(std::fmod(p.origin_W_m().x(), kOriginGrid_m), 0.0);
      EXPECT_LE(std::abs(x.x() - p.origin_W_m().x()), 0.5 * kOriginGrid_m + 1.0);
      origin = p.origin_W_m();
    }
  }
  EXPECT_GE(moves, 2);
  EXPECT_NEAR(last.x(), 1200.0, 0.5);
}
