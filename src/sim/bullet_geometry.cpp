#include "sim/bullet_geometry.hpp"

#include <btBulletCollisionCommon.h>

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

BulletStaticGeometry::BulletStaticGeometry(const WorldGeometry& geometry, btCollisionWorld* world)
    : world_(world) {
  auto add = [&](std::unique_ptr<btCollisionShape> shape, const btTransform& X, int index) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape.get());
    obj->setWorldTransform(X);
    obj->setUserIndex(index);
    // Static: never tested against other static objects (the ground and a
    // mesh resting on it would otherwise be a permanent contact pair).
    obj->setCollisionFlags(obj->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    world_->addCollisionObject(obj.get(), btBroadphaseProxy::StaticFilter,
                               btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    raw_objects_.push_back(obj.get());
    shapes_.push_back(std::move(shape));
    objects_.push_back(std::move(obj));
  };

  if (geometry.ground) {
    // A thick box rather than btStaticPlaneShape: ray tests and contacts are
    // better conditioned, and 1 km covers any scenario.
    auto ground = std::make_unique<btBoxShape>(btVector3(1000, 1000, 1));
    ground->setMargin(0.0);
    btTransform X;
    X.setIdentity();
    X.setOrigin(btVector3(0, 0, -1));
    add(std::move(ground), X, -1);
  }

  for (size_t i = 0; i < geometry.obstacles.size(); ++i) {
    const Shape& s = geometry.obstacles[i];
    std::unique_ptr<btCollisionShape> shape;
    switch (s.kind) {
      case Shape::Kind::kBox: {
        const Vec3 h = 0.5 * s.box_size_m;
        shape = std::make_unique<btBoxShape>(btVector3(h.x(), h.y(), h.z()));
        shape->setMargin(0.0);
        break;
      }
      case Shape::Kind::kCylinder: {
        shape = std::make_unique<btCylinderShapeZ>(
            btVector3(s.radius_m, s.radius_m, 0.5 * s.height_m));
        shape->setMargin(0.0);
        break;
      }
      case Shape::Kind::kSphere: {
        shape = std::make_unique<btSphereShape>(s.radius_m);
        break;
      }
      case Shape::Kind::kMesh: {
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
            static_cast<int>(s.mesh.vertices_m.size()), data->vertices.data(),
            3 * sizeof(btScalar));
        auto mesh_shape = std::make_unique<btBvhTriangleMeshShape>(data->array.get(), true);
        mesh_shape->setMargin(0.0);
        shape = std::move(mesh_shape);
        meshes_.push_back(std::move(data));
        break;
      }
    }
    add(std::move(shape), to_bt(s.X_WS), static_cast<int>(i));
  }
}

BulletStaticGeometry::~BulletStaticGeometry() {
  for (auto* obj : raw_objects_) world_->removeCollisionObject(obj);
}

}  // namespace apfsim::sim
