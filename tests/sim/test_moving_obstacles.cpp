// Moving obstacles in the physics world: kinematic Bullet bodies placed at
// their closed-form pose every step, reported by contact() like static ones,
// never paired with the static world.
#include "sim/bullet_geometry.hpp"
#include "sim/physics_world.hpp"

#include "support/kopterworx_rotors.hpp"

#include <btBulletCollisionCommon.h>
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace apfsim;

namespace {

sim::VehicleModel kopterworx() {
  sim::VehicleModel m;
  EXPECT_TRUE(sim::load_vehicle_model(sim::default_urdf_path(), test::kopterworx_rotors(), &m).ok());
  return m;
}

Shape box(const Vec3& size_m, const Vec3& xyz_m) {
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.box_size_m = size_m;
  s.X_WS = Eigen::Isometry3d(Eigen::Translation3d(xyz_m));
  return s;
}

// The largest body-frame x of the vehicle's collision geometry (level, yaw 0).
double vehicle_front_x_m(const sim::VehicleModel& m) {
  double hi = -1e9;
  for (const auto& c : m.collision) {
    const Vec3 h = c.shape.kind == Shape::Kind::kBox ? Vec3(0.5 * c.shape.box_size_m)
                   : c.shape.kind == Shape::Kind::kCylinder
                       ? Vec3(c.shape.radius_m, c.shape.radius_m, 0.5 * c.shape.height_m)
                       : Vec3::Constant(c.shape.radius_m);
    hi = std::max(hi, c.shape.X_WS.translation().x() + (c.shape.X_WS.linear().cwiseAbs() * h).x());
  }
  return hi;
}

const btCollisionObject* object_with_index(const sim::PhysicsWorld& phys, int index) {
  const auto& objs = phys.collision_world()->getCollisionObjectArray();
  for (int i = 0; i < objs.size(); ++i) {
    if (objs[i]->getUserIndex() == index) return objs[i];
  }
  return nullptr;
}

void hover(sim::PhysicsWorld* phys, int steps) {
  const std::vector<double> cmd(4, phys->hover_thrust_per_rotor_N());
  for (int i = 0; i < steps; ++i) {
    phys->set_rotor_commands(cmd);
    phys->step();
  }
}

}  // namespace

TEST(MovingObstacles, GivenBoxMovingIntoHoveringVehicleThenContactReportsItsIndexAtTheClosedFormTime) {
  const auto m = kopterworx();
  WorldGeometry w;
  w.obstacles.push_back(box(Vec3(1, 1, 1), Vec3(-30, 0, 0.5)));  // static, far away
  // A wall 1 m thick, its -x face at x = 2.6 at t = 0, coming at 1 m/s from t = 0.5 s.
  Shape wall = box(Vec3(1, 4, 2), Vec3(3.1, 0, 5));
  wall.motion.kind = ObstacleMotion::Kind::kVelocity;
  wall.motion.velocity_W_mps = Vec3(-1, 0, 0);
  wall.motion.start_time_s = 0.5;
  w.obstacles.push_back(wall);
  sim::PhysicsWorld phys(m, w, {});
  phys.reset(Vec3(0, 0, 5), 0.0);
  const double front_x = vehicle_front_x_m(m);
  ASSERT_GT(front_x, 0.3);
  ASSERT_LT(front_x, 1.0);
  const double t_expected = 0.5 + (2.6 - front_x) / 1.0;
  const std::vector<double> cmd(4, phys.hover_thrust_per_rotor_N());
  double t_contact = -1.0;
  for (int i = 0; i < 4000 && t_contact < 0.0; ++i) {
    phys.set_rotor_commands(cmd);
    phys.step();
    const sim::ContactInfo c = phys.contact();
    if (c.in_contact) {
      t_contact = phys.time_s();
      EXPECT_EQ(c.obstacle_index, 1);
      EXPECT_NEAR(c.p_W_m.x(), front_x, 0.02);
    }
  }
  ASSERT_GT(t_contact, 0.0) << "no contact";
  std::printf("contact at t = %.4f s, closed form %.4f s\n", t_contact, t_expected);
  EXPECT_NEAR(t_contact, t_expected, 0.005);  // five steps
  // The vehicle hovered in place until then.
  EXPECT_LT(std::abs(phys.state().p_W_m.x()), 5e-3);
}

TEST(MovingObstacles, GivenVehicleFarFromMovingObstaclesThenNoContactAndNoPairs) {
  const auto m = kopterworx();
  WorldGeometry w;
  w.obstacles.push_back(box(Vec3(2, 2, 2), Vec3(20, 0, 0.9)));  // static, sunk into the ground
  // Sunk into the ground too and sliding through the static box: still no
  // pair (kinematic objects are tested against the vehicle only).
  Shape slider = box(Vec3(2, 2, 2), Vec3(16, 0, 0.9));
  slider.motion.kind = ObstacleMotion::Kind::kPath;
  slider.motion.path_W_m = {Vec3(24, 0, 0.9), Vec3(24, 8, 0.9)};
  slider.motion.speed_mps = 4.0;
  slider.motion.mode = ObstacleMotion::Mode::kLoop;
  w.obstacles.push_back(slider);
  Shape ball;
  ball.kind = Shape::Kind::kSphere;
  ball.radius_m = 1.0;
  ball.X_WS = Eigen::Isometry3d(Eigen::Translation3d(-10, 10, 0.5));
  ball.motion.kind = ObstacleMotion::Kind::kVelocity;
  ball.motion.velocity_W_mps = Vec3(0, 3, 0);
  w.obstacles.push_back(ball);
  sim::PhysicsWorld phys(m, w, {});
  phys.reset(Vec3(0, 0, 5), 0.0);
  const std::vector<double> cmd(4, phys.hover_thrust_per_rotor_N());
  for (int i = 0; i < 3000; ++i) {
    phys.set_rotor_commands(cmd);
    phys.step();
    ASSERT_FALSE(phys.contact().in_contact) << "step " << i;
    ASSERT_EQ(phys.contact_manifolds(), 0) << "step " << i;
  }
  EXPECT_LT((phys.state().p_W_m - Vec3(0, 0, 5)).norm(), 3e-3);
}

TEST(MovingObstacles, GivenNStepsThenThePoseIsExactlyTheClosedFormAtTheWorldTime) {
  const auto m = kopterworx();
  WorldGeometry w;
  Shape s = box(Vec3(1, 2, 3), Vec3(10, 0, 2));
  s.X_WS.linear() = Eigen::AngleAxisd(0.4, Vec3::UnitZ()).toRotationMatrix();
  s.motion.kind = ObstacleMotion::Kind::kPath;
  s.motion.path_W_m = {Vec3(10, 5, 2), Vec3(13, 5, 6)};
  s.motion.speed_mps = 1.7;
  s.motion.mode = ObstacleMotion::Mode::kPingpong;
  s.motion.start_time_s = 0.2;
  w.obstacles.push_back(s);
  sim::PhysicsWorld phys(m, w, {});
  phys.reset(Vec3(0, 0, 5), 0.0);
  const btCollisionObject* obj = object_with_index(phys, 0);
  ASSERT_NE(obj, nullptr);
  EXPECT_TRUE(obj->isKinematicObject());
  EXPECT_FALSE(obj->isStaticObject());
  const btMatrix3x3 basis0 = obj->getWorldTransform().getBasis();
  auto expect_at = [&](double t_s) {
    const Vec3 p = pose_at(s, t_s).translation();
    const btVector3& o = obj->getWorldTransform().getOrigin();
    EXPECT_EQ(o.x(), static_cast<btScalar>(p.x())) << "t " << t_s;
    EXPECT_EQ(o.y(), static_cast<btScalar>(p.y())) << "t " << t_s;
    EXPECT_EQ(o.z(), static_cast<btScalar>(p.z())) << "t " << t_s;
    EXPECT_TRUE(obj->getWorldTransform().getBasis() == basis0);
  };
  expect_at(0.0);
  for (int n : {1, 150, 1234, 5000}) {
    hover(&phys, n - static_cast<int>(std::lround(phys.time_s() / phys.dt_s())));
    expect_at(phys.time_s());
    EXPECT_EQ(obj->getActivationState(), DISABLE_DEACTIVATION);
  }
  // Bullet's velocity of the kinematic body is the step's mean velocity:
  // 1.7 m/s along the path (here in the pingpong's return leg or outward).
  const btRigidBody* body = btRigidBody::upcast(obj);
  ASSERT_NE(body, nullptr);
  EXPECT_NEAR(body->getLinearVelocity().length(), 1.7, 1e-2);
  // reset: back at t = 0.
  phys.reset(Vec3(0, 0, 5), 0.0);
  expect_at(0.0);
  hover(&phys, 10);
  expect_at(phys.time_s());
}

TEST(MovingObstacles, GivenStandaloneGeometryWhenSetTimeThenObjectsAndAabbsMove) {
  WorldGeometry w;
  w.obstacles.push_back(box(Vec3(1, 1, 1), Vec3(0, 0, 5)));
  Shape s = box(Vec3(1, 1, 1), Vec3(5, 0, 5));
  s.motion.kind = ObstacleMotion::Kind::kVelocity;
  s.motion.velocity_W_mps = Vec3(0, 0, 2);
  w.obstacles.push_back(s);
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btCollisionWorld world(&dispatcher, &broadphase, &config);
  sim::BulletStaticGeometry g(w, &world);
  EXPECT_TRUE(g.has_moving());
  g.set_time(1.5);
  const btCollisionObject* moving = g.objects()[2];  // ground, static box, moving box
  EXPECT_EQ(moving->getUserIndex(), 1);
  EXPECT_EQ(moving->getWorldTransform().getOrigin().z(), 8.0f);
  // A ray straight down at x = 5 from z = 20 meets the moving box's top at z = 8.5.
  btCollisionWorld::ClosestRayResultCallback cb(btVector3(5, 0, 20), btVector3(5, 0, -1));
  world.rayTest(btVector3(5, 0, 20), btVector3(5, 0, -1), cb);
  ASSERT_TRUE(cb.hasHit());
  EXPECT_EQ(cb.m_collisionObject->getUserIndex(), 1);
  EXPECT_NEAR(cb.m_hitPointWorld.z(), 8.5, 1e-2);
  // Its broadphase AABB moved with it (the contact threshold pads it).
  EXPECT_NEAR(moving->getBroadphaseHandle()->m_aabbMin.z(), 7.5, 0.05);
  EXPECT_NEAR(moving->getBroadphaseHandle()->m_aabbMax.z(), 8.5, 0.05);
  // The static box was not touched.
  EXPECT_EQ(g.objects()[1]->getWorldTransform().getOrigin().z(), 5.0f);
}
