#include "sim/bullet_geometry.hpp"

#include <btBulletCollisionCommon.h>
#include <btBulletDynamicsCommon.h>

namespace apfsim::sim {

struct BulletStaticGeometry::MeshData {
  std::vector<btScalar> vertices;
  std::vector<int> indices;
  std::unique_ptr<btTriangleIndexVertexArray> array;
};

namespace {

btTransform to_bt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.rotation();
  btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  const Eigen::Vector3d t = X.translation();
  return btTransform(basis, btVector3(t.x(), t.y(), t.z()));
}

}  // namespace

void BulletStaticGeometry::add_static(std::unique_ptr<btCollisionShape> shape, const Eigen::Isometry3d& X_W,
                                      int index) {
  auto obj = std::make_unique<btCollisionObject>();
  obj->setCollisionShape(shape.get());
  obj->setWorldTransform(to_bt(X_W));
  statics_.push_back({obj.get(), X_W});
  obj->setUserIndex(index);
  // Static: never tested against other static objects (the ground and a
  // mesh resting on it would otherwise be a permanent contact pair).
  obj->setCollisionFlags(obj->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
  world_->addCollisionObject(obj.get(), btBroadphaseProxy::StaticFilter,
                             btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
  raw_objects_.push_back(obj.get());
  shapes_.push_back(std::move(shape));
  objects_.push_back(std::move(obj));
}

// Moving: a kinematic rigid body (a btRigidBody, so that a dynamics world
// derives its velocity from the per-step poses and the solver pushes the
// vehicle with it), tested against neither static nor kinematic objects.
void BulletStaticGeometry::add_moving(std::unique_ptr<btCollisionShape> shape, const Shape& s, int index) {
  btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape.get());
  info.m_startWorldTransform = to_bt(pose_at(s, 0.0));
  auto obj = std::make_unique<btRigidBody>(info);
  obj->setUserIndex(index);
  // Mass 0 made it static: kinematic instead.
  obj->setCollisionFlags((obj->getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT) |
                         btCollisionObject::CF_KINEMATIC_OBJECT);
  obj->setActivationState(DISABLE_DEACTIVATION);
  world_->addCollisionObject(
      obj.get(), btBroadphaseProxy::KinematicFilter,
      btBroadphaseProxy::AllFilter ^ (btBroadphaseProxy::StaticFilter | btBroadphaseProxy::KinematicFilter));
  Moving m;
  m.object = obj.get();
  m.pose_only.X_WS = s.X_WS;
  m.pose_only.motion = s.motion;
  moving_.push_back(std::move(m));
  raw_objects_.push_back(obj.get());
  shapes_.push_back(std::move(shape));
  objects_.push_back(std::move(obj));
}

std::unique_ptr<btCollisionShape> BulletStaticGeometry::make_shape(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kBox: {
      const Vec3 h = 0.5 * s.box_size_m;
      auto shape = std::make_unique<btBoxShape>(btVector3(h.x(), h.y(), h.z()));
      shape->setMargin(0.0);
      return shape;
    }
    case Shape::Kind::kCylinder: {
      auto shape = std::make_unique<btCylinderShapeZ>(btVector3(s.radius_m, s.radius_m, 0.5 * s.height_m));
      shape->setMargin(0.0);
      return shape;
    }
    case Shape::Kind::kSphere:
      return std::make_unique<btSphereShape>(s.radius_m);
    case Shape::Kind::kMesh:
      break;
  }
  auto data = std::make_unique<MeshData>();
  data->vertices.reserve(s.mesh.vertices_m.size() * 3);
  for (const auto& v : s.mesh.vertices_m) {
    data->vertices.push_back(v.x());
    data->vertices.push_back(v.y());
    data->vertices.push_back(v.z());
  }
  data->indices.reserve(s.mesh.triangles.size() * 3);
  for (const auto& t : s.mesh.triangles) {
    data->indices.push_back(t.x());
    data->indices.push_back(t.y());
    data->indices.push_back(t.z());
  }
  data->array = std::make_unique<btTriangleIndexVertexArray>(
      static_cast<int>(s.mesh.triangles.size()), data->indices.data(), 3 * sizeof(int),
      static_cast<int>(s.mesh.vertices_m.size()), data->vertices.data(), 3 * sizeof(btScalar));
  auto mesh_shape = std::make_unique<btBvhTriangleMeshShape>(data->array.get(), true);
  mesh_shape->setMargin(0.0);
  meshes_.push_back(std::move(data));
  return mesh_shape;
}

BulletStaticGeometry::BulletStaticGeometry(const WorldGeometry& geometry, btCollisionWorld* world)
    : world_(world) {
  if (geometry.ground) {
    // A thick box rather than btStaticPlaneShape: ray tests and contacts are
    // better conditioned, and 1 km covers any scenario.
    auto ground = std::make_unique<btBoxShape>(btVector3(1000, 1000, 1));
    ground->setMargin(0.0);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Vec3(geometry.ground_centre_W_m.x(), geometry.ground_centre_W_m.y(), -1);
    add_static(std::move(ground), X, -1);
  }
  for (size_t i = 0; i < geometry.obstacles.size(); ++i) {
    const Shape& s = geometry.obstacles[i];
    if (s.motion.moving()) {
      add_moving(make_shape(s), s, static_cast<int>(i));
    } else {
      add_static(make_shape(s), s.X_WS, static_cast<int>(i));
    }
  }
}

void BulletStaticGeometry::set_time(double t_s) {
  t_s_ = t_s;
  for (const Moving& m : moving_) {
    const Vec3 p_W_m = pose_at(m.pose_only, t_s).translation() - origin_W_m_;
    m.object->getWorldTransform().setOrigin(btVector3(static_cast<btScalar>(p_W_m.x()),
                                                      static_cast<btScalar>(p_W_m.y()),
                                                      static_cast<btScalar>(p_W_m.z())));
    world_->updateSingleAabb(m.object);
  }
}

void BulletStaticGeometry::set_origin(const Vec3& origin_W_m) {
  const Vec3 shift = origin_W_m - origin_W_m_;
  origin_W_m_ = origin_W_m;
  for (const Static& st : statics_) {
    Eigen::Isometry3d X = st.X_W;
    X.translation() -= origin_W_m_;
    st.object->setWorldTransform(to_bt(X));
    world_->updateSingleAabb(st.object);
  }
  for (const Moving& m : moving_) {
    // The previous-step pose moves with the frame: the velocity Bullet
    // derives from the two stays what it was.
    btTransform prev = m.object->getInterpolationWorldTransform();
    prev.setOrigin(prev.getOrigin() - btVector3(static_cast<btScalar>(shift.x()), static_cast<btScalar>(shift.y()),
                                                static_cast<btScalar>(shift.z())));
    m.object->setInterpolationWorldTransform(prev);
  }
  set_time(t_s_);
}

BulletStaticGeometry::~BulletStaticGeometry() {
  for (auto* obj : raw_objects_) world_->removeCollisionObject(obj);
}

}  // namespace apfsim::sim
