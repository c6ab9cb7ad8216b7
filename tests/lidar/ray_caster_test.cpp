// Closed-form ray tests, run on both back ends.
#include "sim/lidar/bullet_ray_caster.hpp"
#include "sim/lidar/embree_ray_caster.hpp"
#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace apfsim::sim {
namespace {

using testing::box;
using testing::cylinder;
using testing::pose;
using testing::sphere;

enum class Backend { kBullet, kEmbreeSingle, kEmbreeStream, kEmbreePacket16 };

// Bullet's convex ray cast is iterative (GJK); its error on curved shapes is
// about a millimetre. Embree is analytic / exact up to float rounding.
double tolerance(Backend b) { return b == Backend::kBullet ? 5e-3 : 2e-4; }

class CasterTest : public ::testing::TestWithParam<Backend> {
 protected:
  void build(const WorldGeometry& g) {
    if (GetParam() == Backend::kBullet) {
      bullet_ = std::make_unique<testing::BulletWorld>(g);
      caster_ = std::make_unique<BulletRayCaster>(&bullet_->world);
    } else {
      const auto mode = GetParam() == Backend::kEmbreeSingle   ? EmbreeRayCaster::Mode::kSingle
                        : GetParam() == Backend::kEmbreeStream ? EmbreeRayCaster::Mode::kStream
                                                               : EmbreeRayCaster::Mode::kPacket16;
      caster_ = std::make_unique<EmbreeRayCaster>(g, mode);
    }
  }
  // Casts single rays (from, dir) and returns the hits.
  RayHits cast(const Vec3& from, const std::vector<Vec3>& dirs, double range = 100.0) {
    RayHits h;
    std::vector<Vec3> unit;
    for (const auto& d : dirs) unit.push_back(d.normalized());
    caster_->cast(from, Mat3::Identity(), unit, range, &h);
    return h;
  }
  std::unique_ptr<testing::BulletWorld> bullet_;
  std::unique_ptr<RayCaster> caster_;
};

TEST_P(CasterTest, Box) {
  WorldGeometry g;
  g.ground = false;
  g.obstacles.push_back(box(Vec3(2, 2, 2), pose(Vec3(10, 0, 1))));
  g.obstacles.push_back(box(Vec3(2, 2, 2), pose(Vec3(0, 20, 1), kPi / 4)));   // yawed 45 deg
  g.obstacles.push_back(box(Vec3(1, 4, 6), pose(Vec3(-30, 0, 3), 0.0, 0.3)));  // pitched
  build(g);
  const RayHits h = cast(Vec3(0, 0, 1), {Vec3(1, 0, 0), Vec3(1, 0.05, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0)});
  const double tol = tolerance(GetParam());
  EXPECT_EQ(h.object[0], 0);
  EXPECT_NEAR(h.range_m[0], 9.0, tol);
  EXPECT_NEAR(h.range_m[1], 9.0 / std::cos(std::atan(0.05)), tol);
  EXPECT_EQ(h.object[2], 1);
  EXPECT_NEAR(h.range_m[2], 20.0 - std::sqrt(2.0), tol);  // edge of the yawed box faces the ray
  // Pitched slab: the front face plane is x = -30 + 0.5 / cos(0.3) at its centre height 3;
  // at z = 1 the face is shifted by (3 - 1) * tan(0.3) along -x... compute exactly:
  // face normal n = R * (1,0,0) -> (cos p, 0, -sin p); plane n.(x - c) = 0.5 on the +x side.
  const double p = 0.3;
  const Vec3 n(std::cos(p), 0.0, -std::sin(p));
  const Vec3 c(-30, 0, 3), o(0, 0, 1), d(-1, 0, 0);
  const double t = (0.5 - n.dot(o - c)) / n.dot(d);
  EXPECT_EQ(h.object[3], 2);
  EXPECT_NEAR(h.range_m[3], t, tol);
}

TEST_P(CasterTest, Cylinder) {
  WorldGeometry g;
  g.ground = false;
  g.obstacles.push_back(cylinder(1.0, 4.0, pose(Vec3(10, 0, 2))));                // upright
  g.obstacles.push_back(cylinder(0.5, 2.0, pose(Vec3(0, 15, 1), 0.0, kPi / 2)));  // axis along x
  g.obstacles.push_back(cylinder(2.0, 1.0, pose(Vec3(0, -40, 1), 0.0, kPi / 2)));  // disc facing y
  build(g);
  const double b = 0.6;  // lateral offset of a ray against the upright cylinder
  const RayHits h = cast(Vec3(0, 0, 1), {Vec3(1, 0, 0), Vec3(10, b, 0), Vec3(0, 1, 0), Vec3(0, -1, 0),
                                         Vec3(10, 1.2, 0)});
  const double tol = tolerance(GetParam());
  EXPECT_EQ(h.object[0], 0);
  EXPECT_NEAR(h.range_m[0], 9.0, tol);
  // Ray (10, b, 0)/|.|: perpendicular distance from the axis is 10 sin(a) with tan(a) = b / 10.
  const double a = std::atan2(b, 10.0);
  const double perp = 10.0 * std::sin(a), along = 10.0 * std::cos(a);
  EXPECT_NEAR(h.range_m[1], along - std::sqrt(1.0 - perp * perp), tol);
  EXPECT_EQ(h.object[2], 1);
  EXPECT_NEAR(h.range_m[2], 14.5, tol);  // side of the lying cylinder
  EXPECT_EQ(h.object[3], 2);
  EXPECT_NEAR(h.range_m[3], 40.0 - 2.0, tol);  // curved side of the lying disc (radius 2)
  EXPECT_EQ(h.object[4], kNoHit);              // passes beside the upright cylinder
  EXPECT_TRUE(std::isinf(h.range_m[4]));
}

TEST_P(CasterTest, CylinderCap) {
  WorldGeometry g;
  g.ground = false;
  g.obstacles.push_back(cylinder(1.0, 2.0, pose(Vec3(10, 0, 1), 0.0, kPi / 2)));  // axis along x: caps at x = 9, 11
  g.obstacles.push_back(cylinder(1.5, 3.0, pose(Vec3(0, 0, -10))));              // below: top cap at z = -8.5
  build(g);
  const RayHits h = cast(Vec3(0, 0, 1), {Vec3(1, 0, 0), Vec3(10, 0.5, 0.3), Vec3(0.05, 0, -1)});
  const double tol = tolerance(GetParam());
  EXPECT_NEAR(h.range_m[0], 9.0, tol);
  EXPECT_NEAR(h.range_m[1], 9.0 * Vec3(10, 0.5, 0.3).norm() / 10.0, tol);
  EXPECT_EQ(h.object[2], 1);
  EXPECT_NEAR(h.range_m[2], 9.5 * Vec3(0.05, 0, -1).norm(), tol);
}

TEST_P(CasterTest, Sphere) {
  WorldGeometry g;
  g.ground = false;
  const Vec3 c(20, 3, 2);
  const double r = 1.5;
  g.obstacles.push_back(sphere(r, pose(c)));
  build(g);
  const Vec3 o(0, 0, 1);
  std::vector<Vec3> dirs;
  std::vector<double> expect;
  for (double off : {0.0, 0.5, 1.0, 1.4}) {
    // Aim at a point offset from the centre, perpendicular to the line of sight.
    const Vec3 los = (c - o).normalized();
    const Vec3 side = los.cross(Vec3::UnitZ()).normalized();
    const Vec3 d = (c + off * side - o).normalized();
    const double tc = (c - o).dot(d);
    const double perp2 = (c - o).squaredNorm() - tc * tc;
    dirs.push_back(d);
    expect.push_back(tc - std::sqrt(r * r - perp2));
  }
  const RayHits h = cast(o, dirs);
  for (size_t i = 0; i < dirs.size(); ++i) {
    EXPECT_EQ(h.object[i], 0) << i;
    EXPECT_NEAR(h.range_m[i], expect[i], tolerance(GetParam())) << i;
  }
}

TEST_P(CasterTest, MeshAndGround) {
  WorldGeometry g;
  g.ground = true;
  // Torus lying flat (axis z) centred at (0, 30, 2): major radius 2, minor 0.5.
  g.obstacles.push_back(testing::mesh(testing::make_torus(2.0, 0.5, 96, 24), pose(Vec3(0, 30, 2))));
  build(g);
  const RayHits h = cast(Vec3(0, 0, 2), {Vec3(0, 1, 0), Vec3(1, 0, -1), Vec3(0, 0, 1)});
  // Outer equator of the tube at y = 30 - 2.5; the tessellated outer equator is
  // exactly on a vertex ring (v = 0), so the flat facets are at 2.5 there.
  EXPECT_EQ(h.object[0], 0);
  EXPECT_NEAR(h.range_m[0], 27.5, 2e-3 + tolerance(GetParam()));
  EXPECT_EQ(h.object[1], kHitGround);
  EXPECT_NEAR(h.range_m[1], 2.0 * std::sqrt(2.0), tolerance(GetParam()));
  EXPECT_EQ(h.object[2], kNoHit);  // sky
}

// The ground is the plane z = 0 within 1000 m of its centre (Embree meets it
// in closed form, outside its BVH): a ray through the square's inside hits
// it at h / sin(e), one that would meet the plane beyond the square's edge
// misses, and an obstacle in front of the ground is the hit.
TEST_P(CasterTest, GroundIsThePlaneWithinItsSquareBehindAnyObstacle) {
  WorldGeometry g;
  g.ground = true;
  g.ground_centre_W_m = Vec3(-500, 0, 0);  // square x in [-1500, 500], y in [-1000, 1000]
  g.obstacles.push_back(box(Vec3(2, 2, 2), pose(Vec3(490, 10, 1))));  // faces x = 489, top z = 2
  build(g);
  const RayHits h = cast(Vec3(495, 0, 2), {Vec3(1, 0, -0.5), Vec3(1, 0, -0.1), Vec3(-1, 0, -0.1), Vec3(-6, 10, -1),
                                            Vec3(-5, 10, -3)});
  EXPECT_EQ(h.object[0], kHitGround);  // z = 0 at x = 499
  EXPECT_NEAR(h.range_m[0], 4.0 * std::sqrt(1.25), tolerance(GetParam()));
  EXPECT_EQ(h.object[1], kNoHit);  // the plane at x = 515, outside the square
  EXPECT_EQ(h.object[2], kHitGround);  // z = 0 at x = 475
  EXPECT_NEAR(h.range_m[2], 20.0 * std::sqrt(1.01), tolerance(GetParam()));
  // Towards the box (along d = (-6, 10, -1)): its face y = 9 at 0.9 d
  // (x = 489.6, z = 1.1), before the ground at 2 d.
  EXPECT_EQ(h.object[3], 0);
  EXPECT_NEAR(h.range_m[3], 0.9 * std::sqrt(137.0), tolerance(GetParam()));
  // Steeper, d = (-5, 10, -3): the ground at 2/3 d (x = 491.7, y = 6.7)
  // comes before the box.
  EXPECT_EQ(h.object[4], kHitGround);
  EXPECT_NEAR(h.range_m[4], 2.0 / 3.0 * std::sqrt(25.0 + 100.0 + 9.0), tolerance(GetParam()));
}

TEST_P(CasterTest, RangeLimit) {
  WorldGeometry g;
  g.ground = false;
  g.obstacles.push_back(box(Vec3(2, 2, 2), pose(Vec3(100.0, 0, 0))));  // face at 99 m
  g.obstacles.push_back(box(Vec3(2, 2, 2), pose(Vec3(0, 102.0, 0))));  // face at 101 m
  build(g);
  const RayHits h = cast(Vec3::Zero(), {Vec3(1, 0, 0), Vec3(0, 1, 0)});
  EXPECT_EQ(h.object[0], 0);
  EXPECT_NEAR(h.range_m[0], 99.0, 5e-3);
  EXPECT_EQ(h.object[1], kNoHit);
}

TEST_P(CasterTest, SensorRotationIsApplied) {
  WorldGeometry g;
  g.ground = false;
  g.obstacles.push_back(box(Vec3(2, 2, 2), pose(Vec3(0, 10, 0))));
  build(g);
  RayHits h;
  const Mat3 yaw90 = Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()).toRotationMatrix();
  caster_->cast(Vec3::Zero(), yaw90, {Vec3(1, 0, 0)}, 100.0, &h);
  EXPECT_EQ(h.object[0], 0);
  EXPECT_NEAR(h.range_m[0], 9.0, tolerance(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Backends, CasterTest,
                         ::testing::Values(Backend::kBullet, Backend::kEmbreeSingle, Backend::kEmbreeStream,
                                           Backend::kEmbreePacket16),
                         [](const ::testing::TestParamInfo<Backend>& i) {
                           switch (i.param) {
                             case Backend::kBullet: return std::string("Bullet");
                             case Backend::kEmbreeSingle: return std::string("EmbreeSingle");
                             case Backend::kEmbreeStream: return std::string("EmbreeStream");
                             default: return std::string("EmbreePacket16");
                           }
                         });

}  // namespace
}  // namespace apfsim::sim
