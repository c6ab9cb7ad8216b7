#include "sim/physics_world.hpp"

#include "sim/bullet_geometry.hpp"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>

namespace apfsim::sim {

namespace {

btVector3 bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vec3 eig(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

btTransform bt(const Eigen::Isometry3d& X) {
  const Quat q(X.linear());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), bt(Vec3(X.translation())));
}

constexpr double kShapeMargin_m = 0.004;

}  // namespace

// One dynamic body among static shapes: small pools (the defaults allocate
// and clear room for 4096 manifolds and algorithms on every world).
btDefaultCollisionConstructionInfo small_pools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 64;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  return info;
}

// Bullet's world refreshes the AABB of every object at every step, the
// static ones included (their activation state never leaves ACTIVE_TAG).
// Static objects here move only with the floating origin, and
// BulletStaticGeometry::set_origin refreshes their AABBs then; a step
// refreshes the others (the vehicle and the kinematic moving obstacles).
class StepWorld : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;
  void updateAabbs() override {
    for (int i = 0; i < m_collisionObjects.size(); ++i) {
      btCollisionObject* o = m_collisionObjects[i];
      if (!o->isStaticObject()) updateSingleAabb(o);
    }
  }
};

struct PhysicsWorld::Impl {
  btDefaultCollisionConfiguration config{small_pools()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  StepWorld world{&dispatcher, &broadphase, &solver, &config};
  std::unique_ptr<BulletStaticGeometry> statics;
  std::vector<std::unique_ptr<btCollisionShape>> child_shapes;
  std::unique_ptr<btCompoundShape> compound;
  std::unique_ptr<btDefaultMotionState> motion;
  std::unique_ptr<btRigidBody> body;
};

PhysicsWorld::PhysicsWorld(const VehicleModel& vehicle, const WorldGeometry& world, const PhysicsConfig& config)
    : impl_(std::make_unique<Impl>()), params_(vehicle.params), dt_s_(1.0 / config.rate_hz) {
  Impl& w = *impl_;
  w.world.setGravity(btVector3(0, 0, -kGravity_mps2));
  w.statics = std::make_unique<BulletStaticGeometry>(world, &w.world);

  w.compound = std::make_unique<btCompoundShape>();
  for (const auto& c : vehicle.collision) {
    std::unique_ptr<btCollisionShape> s;
    switch (c.shape.kind) {
      case Shape::Kind::kBox:
        s = std::make_unique<btBoxShape>(bt(Vec3(0.5 * c.shape.box_size_m)));
        break;
      case Shape::Kind::kCylinder:
        s = std::make_unique<btCylinderShapeZ>(
            btVector3(c.shape.radius_m, c.shape.radius_m, 0.5 * c.shape.height_m));
        break;
      case Shape::Kind::kSphere:
        s = std::make_unique<btSphereShape>(c.shape.radius_m);
        break;
      case Shape::Kind::kMesh:
        continue;  // not produced by the URDF loader
    }
    s->setMargin(kShapeMargin_m);
    w.compound->addChildShape(bt(c.shape.X_WS), s.get());
    w.child_shapes.push_back(std::move(s));
  }
  const Vec3 I = params_.inertia_B_kgm2.diagonal();
  w.motion = std::make_unique<btDefaultMotionState>();
  btRigidBody::btRigidBodyConstructionInfo info(params_.mass_kg, w.motion.get(), w.compound.get(), bt(I));
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  info.m_friction = 0.5;
  w.body = std::make_unique<btRigidBody>(info);
  w.body->setActivationState(DISABLE_DEACTIVATION);
  w.body->setFlags(w.body->getFlags() | BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
  w.body->setUserIndex(kVehicleIndex);
  w.world.addRigidBody(w.body.get());

  cmd_N_.assign(params_.rotors.size(), 0.0);
  thrust_N_.assign(params_.rotors.size(), 0.0);
  // Exact discretisation of the first-order motor lag over one step.
  for (const RotorParams& r : params_.rotors) lag_alpha_.push_back(1.0 - std::exp(-dt_s_ / r.time_constant_s));
}

PhysicsWorld::~PhysicsWorld() {
  impl_->world.removeRigidBody(impl_->body.get());
}

double PhysicsWorld::hover_thrust_per_rotor_N() const {
  return params_.mass_kg * kGravity_mps2 / static_cast<double>(params_.rotors.size());
}

Vec3 PhysicsWorld::to_world(const btVector3& p) const {
  // Origin 0 adds nothing (not even +0.0 to a -0.0): the world frame itself.
  return origin_W_m_.isZero(0.0) ? eig(p) : Vec3(eig(p) + origin_W_m_);
}

void PhysicsWorld::move_origin(const Vec3& p_W_m) {
  const Vec3 o = grid_origin_W_m(p_W_m);
  if (o == origin_W_m_) return;
  const Vec3 shift = o - origin_W_m_;
  origin_W_m_ = o;
  auto& body = *impl_->body;
  btTransform X = body.getWorldTransform();
  X.setOrigin(X.getOrigin() - bt(shift));  // exact: both on the float grid of the larger
  body.setWorldTransform(X);
  body.getMotionState()->setWorldTransform(X);
  btTransform Xi = body.getInterpolationWorldTransform();
  Xi.setOrigin(Xi.getOrigin() - bt(shift));
  body.setInterpolationWorldTransform(Xi);
  impl_->statics->set_origin(origin_W_m_);
  impl_->world.updateSingleAabb(&body);
}

void PhysicsWorld::reset(const Vec3& p_W_m, double yaw_rad) {
  move_origin(p_W_m);
  btTransform X;
  X.setIdentity();
  X.setOrigin(bt(Vec3(p_W_m - origin_W_m_)));
  X.setRotation(btQuaternion(btVector3(0, 0, 1), yaw_rad));
  auto& body = *impl_->body;
  body.setWorldTransform(X);
  body.getMotionState()->setWorldTransform(X);
  body.setLinearVelocity(btVector3(0, 0, 0));
  body.setAngularVelocity(btVector3(0, 0, 0));
  body.clearForces();
  std::fill(thrust_N_.begin(), thrust_N_.end(), hover_thrust_per_rotor_N());
  cmd_N_ = thrust_N_;
  time_s_ = 0.0;
  reset_moving_obstacles();
}

void PhysicsWorld::reset_moving_obstacles() {
  auto& statics = *impl_->statics;
  if (!statics.has_moving()) return;
  // Back to t = 0, at rest: the next step's velocity is taken from this pose.
  statics.set_time(0.0);
  for (btCollisionObject* obj : statics.objects()) {
    if (!obj->isKinematicObject()) continue;
    obj->setInterpolationWorldTransform(obj->getWorldTransform());
    if (auto* body = btRigidBody::upcast(obj)) {
      body->setLinearVelocity(btVector3(0, 0, 0));
      body->setAngularVelocity(btVector3(0, 0, 0));
    }
  }
}

void PhysicsWorld::set_velocity(const Vec3& v_W_mps, const Vec3& w_B_radps) {
  auto& body = *impl_->body;
  body.setLinearVelocity(bt(v_W_mps));
  body.setAngularVelocity(body.getWorldTransform().getBasis() * bt(w_B_radps));
}

void PhysicsWorld::set_rotor_commands(const std::vector<double>& thrust_cmd_N) {
  for (size_t i = 0; i < cmd_N_.size() && i < thrust_cmd_N.size(); ++i) {
    const double c = thrust_cmd_N[i];
    cmd_N_[i] = std::isfinite(c) ? std::clamp(c, 0.0, params_.rotors[i].thrust_max_N) : 0.0;
  }
}

void PhysicsWorld::step() {
  auto& body = *impl_->body;
  const btTransform X = body.getWorldTransform();
  const btMatrix3x3 R = X.getBasis();
  const btVector3 z_W = R.getColumn(2);
  btVector3 torque_B(0, 0, 0);
  for (size_t i = 0; i < params_.rotors.size(); ++i) {
    const RotorParams& r = params_.rotors[i];
    thrust_N_[i] += lag_alpha_[i] * (cmd_N_[i] - thrust_N_[i]);
    const btVector3 f_W = z_W * thrust_N_[i];
    body.applyForce(f_W, R * bt(r.p_B_m));
    torque_B += btVector3(0, 0, -r.spin_dir * r.drag_torque_coeff_m * thrust_N_[i]);
  }
  body.applyTorque(R * torque_B);
  const btVector3 v = body.getLinearVelocity();
  const Vec3& c = params_.linear_drag_Nspm;
  body.applyCentralForce(btVector3(-c.x() * v.x(), -c.y() * v.y(), -c.z() * v.z()));
  // Moving obstacles at their closed-form pose at the time this step ends
  // (Bullet derives their velocity over the step from the previous pose).
  const double t_end_s = time_s_ + dt_s_;
  impl_->statics->set_time(t_end_s);
  impl_->world.stepSimulation(dt_s_, 0, dt_s_);
  time_s_ = t_end_s;
  const btVector3& p = body.getWorldTransform().getOrigin();
  if (std::max({std::abs(p.x()), std::abs(p.y()), std::abs(p.z())}) > kRecentre_m) {
    move_origin(to_world(p));
  }
}

VehicleState PhysicsWorld::state() const {
  const auto& body = *impl_->body;
  const btTransform& X = body.getWorldTransform();
  VehicleState s;
  s.p_W_m = to_world(X.getOrigin());
  const btQuaternion q = X.getRotation();
  s.q_WB = Quat(q.w(), q.x(), q.y(), q.z()).normalized();
  s.v_W_mps = eig(body.getLinearVelocity());
  s.w_B_radps = s.q_WB.conjugate() * eig(body.getAngularVelocity());
  return s;
}

ContactInfo PhysicsWorld::contact() const {
  ContactInfo info;
  auto& dispatcher = impl_->dispatcher;
  const int n = dispatcher.getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* man = dispatcher.getManifoldByIndexInternal(m);
    const btCollisionObject* a = man->getBody0();
    const btCollisionObject* b = man->getBody1();
    const btCollisionObject* other = nullptr;
    if (a == impl_->body.get()) other = b;
    else if (b == impl_->body.get()) other = a;
    if (other == nullptr) continue;
    for (int k = 0; k < man->getNumContacts(); ++k) {
      const btManifoldPoint& pt = man->getContactPoint(k);
      if (pt.getDistance() <= 0.0) {
        info.in_contact = true;
        info.obstacle_index = other->getUserIndex();
        info.p_W_m = to_world(pt.getPositionWorldOnB());
        return info;
      }
    }
  }
  return info;
}

int PhysicsWorld::contact_manifolds() const { return impl_->dispatcher.getNumManifolds(); }

const btCollisionWorld* PhysicsWorld::collision_world() const { return &impl_->world; }
const btCollisionObject* PhysicsWorld::vehicle_object() const { return impl_->body.get(); }

}  // namespace apfsim::sim
