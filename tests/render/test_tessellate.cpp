#include "render/tessellate.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace apfsim::render {
namespace {

Eigen::Isometry3d pose(const Vec3& t, double yaw, double roll = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
  X.translation() = t;
  return X;
}

double polygon_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

bool inside_triangle(const std::vector<Vec2>& t, const Vec2& q) {
  for (int i = 0; i < 3; ++i) {
    const Vec2& a = t[static_cast<std::size_t>(i)];
    const Vec2& b = t[static_cast<std::size_t>((i + 1) % 3)];
    if ((b.x() - a.x()) * (q.y() - a.y()) - (b.y() - a.y()) * (q.x() - a.x()) < 0) return false;
  }
  return true;
}

bool in_union(const std::vector<std::vector<Vec2>>& polys, const Vec2& q) {
  for (const auto& t : polys) {
    if (t.size() == 3 && inside_triangle(t, q)) return true;
  }
  return false;
}

// All normals unit length and pointing away from the shape centre.
void expect_outward(const TriangleSoup& s, const Vec3& centre) {
  ASSERT_EQ(s.positions.size(), s.normals.size());
  ASSERT_EQ(s.positions.size() % 3, 0u);
  for (std::size_t k = 0; k < s.positions.size(); k += 3) {
    const Vec3 c = (s.positions[k] + s.positions[k + 1] + s.positions[k + 2]).cast<double>() / 3.0;
    for (int i = 0; i < 3; ++i) {
      const Vec3 n = s.normals[k + static_cast<std::size_t>(i)].cast<double>();
      EXPECT_NEAR(n.norm(), 1.0, 1e-5);
      EXPECT_GT(n.dot(c - centre), 0.0) << "triangle " << k / 3;
    }
    // Winding agrees with the normal (counter-clockwise seen from outside).
    const Vec3 a = s.positions[k].cast<double>(), b = s.positions[k + 1].cast<double>(),
               d = s.positions[k + 2].cast<double>();
    EXPECT_GT((b - a).cross(d - a).dot(s.normals[k].cast<double>()), 0.0) << "triangle " << k / 3;
  }
}

TEST(Tessellate, BoxHasTwelveOutwardTrianglesInsideItsBounds) {
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.box_size_m = Vec3(2, 4, 6);
  s.X_WS = pose(Vec3(1, 2, 3), 0.4, 0.2);
  TriangleSoup soup;
  std::vector<Vec3> edges;
  ASSERT_TRUE(tessellate_shape(s, TessellationOptions{}, &soup, &edges).ok());
  EXPECT_EQ(soup.triangle_count(), 12u);
  EXPECT_EQ(edges.size(), 24u);
  expect_outward(soup, Vec3(1, 2, 3));
  for (const auto& p : soup.positions) {
    const Vec3 local = s.X_WS.inverse() * p.cast<double>();
    EXPECT_NEAR(std::abs(local.x()), 1.0, 1e-5);
    EXPECT_NEAR(std::abs(local.y()), 2.0, 1e-5);
    EXPECT_NEAR(std::abs(local.z()), 3.0, 1e-5);
  }
}

TEST(Tessellate, CylinderAndSphereAreOutwardAndOnTheSurface) {
  Shape c;
  c.kind = Shape::Kind::kCylinder;
  c.radius_m = 0.7;
  c.height_m = 3.0;
  c.X_WS = pose(Vec3(-2, 1, 1.5), 0.3);
  TriangleSoup soup;
  ASSERT_TRUE(tessellate_shape(c, TessellationOptions{}, &soup).ok());
  EXPECT_EQ(soup.triangle_count(), 4u * 48u);
  expect_outward(soup, Vec3(-2, 1, 1.5));

  Shape s;
  s.kind = Shape::Kind::kSphere;
  s.radius_m = 1.3;
  s.X_WS = pose(Vec3(4, 5, 6), 0.0);
  TriangleSoup ss;
  ASSERT_TRUE(tessellate_shape(s, TessellationOptions{}, &ss).ok());
  EXPECT_GT(ss.triangle_count(), 500u);
  for (const auto& p : ss.positions) EXPECT_NEAR((p.cast<double>() - Vec3(4, 5, 6)).norm(), 1.3, 1e-5);
  expect_outward(ss, Vec3(4, 5, 6));
}

TEST(Tessellate, InvalidShapesReturnErrors) {
  TriangleSoup soup;
  Shape b;
  b.kind = Shape::Kind::kBox;
  b.box_size_m = Vec3(1, 0, 1);
  EXPECT_FALSE(tessellate_shape(b, TessellationOptions{}, &soup).ok());
  Shape c;
  c.kind = Shape::Kind::kCylinder;
  c.radius_m = -1;
  EXPECT_FALSE(tessellate_shape(c, TessellationOptions{}, &soup).ok());
  Shape s;
  s.kind = Shape::Kind::kSphere;
  s.radius_m = std::nan("");
  EXPECT_FALSE(tessellate_shape(s, TessellationOptions{}, &soup).ok());
  Shape p;
  p.X_WS.translation() = Vec3(std::nan(""), 0, 0);
  EXPECT_EQ(tessellate_shape(p, TessellationOptions{}, &soup).code, Status::Code::kNonFinite);
  Shape m;
  m.kind = Shape::Kind::kMesh;
  m.mesh.vertices_m = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0)};
  m.mesh.triangles = {Eigen::Vector3i(0, 1, 2)};
  const Status st = tessellate_shape(m, TessellationOptions{}, &soup);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("out of range"), std::string::npos);
  EXPECT_EQ(soup.triangle_count(), 0u);
  EXPECT_FALSE(tessellate_shape(b, TessellationOptions{}, nullptr).ok());
}

TEST(Tessellate, WorldAabbOfYawedBox) {
  Shape b;
  b.kind = Shape::Kind::kBox;
  b.box_size_m = Vec3(2, 2, 1);
  b.X_WS = pose(Vec3(10, 0, 0.5), kPi / 4);
  Vec3 lo, hi;
  ASSERT_TRUE(shape_world_aabb(b, &lo, &hi));
  EXPECT_NEAR(lo.x(), 10 - std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(hi.y(), std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(lo.z(), 0.0, 1e-9);
  EXPECT_NEAR(hi.z(), 1.0, 1e-9);
  Shape empty_mesh;
  empty_mesh.kind = Shape::Kind::kMesh;
  EXPECT_FALSE(shape_world_aabb(empty_mesh, &lo, &hi));
}

TEST(Footprint, YawedBoxIsTheRotatedRectangle) {
  Shape b;
  b.kind = Shape::Kind::kBox;
  b.box_size_m = Vec3(6, 1, 3);
  b.X_WS = pose(Vec3(2, -1, 1.5), kPi / 4);
  const auto fp = shape_footprint_xy(b);
  ASSERT_EQ(fp.size(), 1u);
  ASSERT_EQ(fp[0].size(), 4u);
  EXPECT_NEAR(polygon_area(fp[0]), 6.0, 1e-9);  // ccw -> positive
  const Vec2 along(std::cos(kPi / 4), std::sin(kPi / 4));
  for (const Vec2& v : fp[0]) {
    const Vec2 d = v - Vec2(2, -1);
    EXPECT_NEAR(std::abs(d.dot(along)), 3.0, 1e-9);
  }
}

TEST(Footprint, VerticalCylinderAndSphereAreCircles) {
  Shape c;
  c.kind = Shape::Kind::kCylinder;
  c.radius_m = 2.0;
  c.X_WS = pose(Vec3(5, 5, 1), 1.0);
  const auto fp = shape_footprint_xy(c, 360);
  ASSERT_EQ(fp.size(), 1u);
  EXPECT_NEAR(polygon_area(fp[0]), kPi * 4.0, 0.01);
  for (const Vec2& v : fp[0]) EXPECT_NEAR((v - Vec2(5, 5)).norm(), 2.0, 1e-9);
  // Lying on its side: a rectangle-ish hull of length = height.
  Shape lying = c;
  lying.height_m = 6.0;
  lying.X_WS = pose(Vec3(0, 0, 2), 0.0, kPi / 2);  // axis along world -y
  const auto fl = shape_footprint_xy(lying, 64);
  ASSERT_EQ(fl.size(), 1u);
  EXPECT_NEAR(polygon_area(fl[0]), 4.0 * 6.0, 0.05);
  Shape s;
  s.kind = Shape::Kind::kSphere;
  s.radius_m = 1.0;
  EXPECT_NEAR(polygon_area(shape_footprint_xy(s, 720)[0]), kPi, 1e-3);
}

TEST(Footprint, NonConvexMeshKeepsItsNotch) {
  // L-shaped prism: the notch at (3, 3) must not be covered.
  const std::vector<Vec2> poly = {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}};
  Shape m;
  m.kind = Shape::Kind::kMesh;
  for (int z = 0; z < 2; ++z) {
    for (const Vec2& p : poly) m.mesh.vertices_m.emplace_back(float(p.x()), float(p.y()), float(z));
  }
  const int tri[4][3] = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}};
  for (const auto& t : tri) {
    m.mesh.triangles.emplace_back(6 + t[0], 6 + t[1], 6 + t[2]);
    m.mesh.triangles.emplace_back(t[0], t[2], t[1]);
  }
  for (int i = 0; i < 6; ++i) {
    m.mesh.triangles.emplace_back(i, (i + 1) % 6, 6 + (i + 1) % 6);
    m.mesh.triangles.emplace_back(i, 6 + (i + 1) % 6, 6 + i);
  }
  m.X_WS = pose(Vec3(10, 0, 0), 0.0);
  const auto fp = shape_footprint_xy(m);
  EXPECT_EQ(fp.size(), 8u);  // caps only; vertical walls project to nothing
  for (const auto& t : fp) EXPECT_GT(polygon_area(t), 0.0);
  EXPECT_TRUE(in_union(fp, Vec2(10.5, 3.5)));
  EXPECT_TRUE(in_union(fp, Vec2(13.5, 0.5)));
  EXPECT_FALSE(in_union(fp, Vec2(13, 3)));
  EXPECT_FALSE(in_union(fp, Vec2(9.5, 0.5)));
  TriangleSoup soup;
  ASSERT_TRUE(tessellate_shape(m, TessellationOptions{}, &soup).ok());
  EXPECT_EQ(soup.triangle_count(), 20u);
}

TEST(Footprint, ConvexHull) {
  const auto h = convex_hull({{0, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}, {1, 0}, {0, 0}});
  ASSERT_EQ(h.size(), 4u);
  EXPECT_NEAR(polygon_area(h), 4.0, 1e-12);
  EXPECT_EQ(convex_hull({{1, 1}}).size(), 1u);
  EXPECT_TRUE(convex_hull({}).empty());
}

TEST(Tessellate, DefaultVehicleIsQuadrotorSized) {
  const TriangleMesh m = default_vehicle_mesh();
  ASSERT_FALSE(m.empty());
  Eigen::Vector3f lo = m.vertices_m[0], hi = m.vertices_m[0];
  for (const auto& v : m.vertices_m) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  EXPECT_NEAR(hi.x() - lo.x(), 1.2, 0.05);
  EXPECT_NEAR(hi.y() - lo.y(), 1.2, 0.05);
  EXPECT_NEAR(hi.z() - lo.z(), 0.45, 0.02);
  TriangleSoup soup;
  EXPECT_TRUE(append_mesh(m, Eigen::Isometry3d::Identity(), &soup).ok());
}

}  // namespace
}  // namespace apfsim::render
