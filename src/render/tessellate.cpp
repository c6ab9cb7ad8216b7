#include "render/tessellate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfsim::render {
namespace {

Eigen::Vector3f to_f(const Vec3& v) { return v.cast<float>(); }

void push_tri(TriangleSoup* out, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& na, const Vec3& nb,
              const Vec3& nc) {
  out->positions.push_back(to_f(a));
  out->positions.push_back(to_f(b));
  out->positions.push_back(to_f(c));
  out->normals.push_back(to_f(na));
  out->normals.push_back(to_f(nb));
  out->normals.push_back(to_f(nc));
}

bool pose_finite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

void append_box_local(const Vec3& size, const Eigen::Isometry3d& X, TriangleSoup* out, std::vector<Vec3>* edges) {
  const Vec3 h = 0.5 * size;
  const Mat3 R = X.linear();
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int s = -1; s <= 1; s += 2) {
      Vec3 ctr = Vec3::Zero();
      ctr[a] = s * h[a];
      Vec3 u = Vec3::Zero(), v = Vec3::Zero();
      u[b] = h[b];
      v[c] = h[c];
      Vec3 n = Vec3::Zero();
      n[a] = s;
      Vec3 q[4] = {ctr - u - v, ctr + u - v, ctr + u + v, ctr - u + v};
      if (s < 0) std::swap(q[1], q[3]);
      for (Vec3& p : q) p = X * p;
      const Vec3 nw = R * n;
      push_tri(out, q[0], q[1], q[2], nw, nw, nw);
      push_tri(out, q[0], q[2], q[3], nw, nw, nw);
    }
  }
  if (edges) {
    for (int i = 0; i < 8; ++i) {
      for (int a = 0; a < 3; ++a) {
        const int j = i | (1 << a);
        if (j == i) continue;
        Vec3 pi, pj;
        for (int k = 0; k < 3; ++k) {
          pi[k] = ((i >> k) & 1) ? h[k] : -h[k];
          pj[k] = ((j >> k) & 1) ? h[k] : -h[k];
        }
        edges->push_back(X * pi);
        edges->push_back(X * pj);
      }
    }
  }
}

void append_cylinder_local(double r, double hgt, int segs, const Eigen::Isometry3d& X, TriangleSoup* out,
                           std::vector<Vec3>* edges) {
  segs = std::max(segs, 3);
  const double hz = 0.5 * hgt;
  const Mat3 R = X.linear();
  const Vec3 up = R * Vec3::UnitZ();
  const Vec3 top_c = X * Vec3(0, 0, hz), bot_c = X * Vec3(0, 0, -hz);
  for (int i = 0; i < segs; ++i) {
    const double a0 = 2.0 * kPi * i / segs, a1 = 2.0 * kPi * (i + 1) / segs;
    const Vec3 d0(std::cos(a0), std::sin(a0), 0.0), d1(std::cos(a1), std::sin(a1), 0.0);
    const Vec3 b0 = X * (r * d0 - Vec3(0, 0, hz)), b1 = X * (r * d1 - Vec3(0, 0, hz));
    const Vec3 t0 = X * (r * d0 + Vec3(0, 0, hz)), t1 = X * (r * d1 + Vec3(0, 0, hz));
    const Vec3 n0 = R * d0, n1 = R * d1;
    push_tri(out, b0, b1, t1, n0, n1, n1);
    push_tri(out, b0, t1, t0, n0, n1, n0);
    push_tri(out, top_c, t0, t1, up, up, up);
    push_tri(out, bot_c, b1, b0, -up, -up, -up);
    if (edges) {
      edges->push_back(t0);
      edges->push_back(t1);
      edges->push_back(b0);
      edges->push_back(b1);
    }
  }
}

void append_sphere_local(double r, int stacks, int slices, const Eigen::Isometry3d& X, TriangleSoup* out) {
  stacks = std::max(stacks, 2);
  slices = std::max(slices, 3);
  const Mat3 R = X.linear();
  auto dir = [&](int i, int j) {
    const double th = kPi * i / stacks;  // from +z down
    const double ph = 2.0 * kPi * j / slices;
    return Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const Vec3 d00 = dir(i, j), d01 = dir(i, j + 1), d10 = dir(i + 1, j), d11 = dir(i + 1, j + 1);
      const Vec3 p00 = X * (r * d00), p01 = X * (r * d01), p10 = X * (r * d10), p11 = X * (r * d11);
      if (i != 0) push_tri(out, p00, p10, p01, R * d00, R * d10, R * d01);
      if (i != stacks - 1) push_tri(out, p01, p10, p11, R * d01, R * d10, R * d11);
    }
  }
}

double cross2(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

std::vector<Vec2> circle_poly(const Vec2& c, double r, int segs) {
  std::vector<Vec2> poly;
  segs = std::max(segs, 8);
  poly.reserve(static_cast<std::size_t>(segs));
  for (int i = 0; i < segs; ++i) {
    const double a = 2.0 * kPi * i / segs;
    poly.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
  }
  return poly;
}

void soup_to_mesh(const TriangleSoup& s, TriangleMesh* m) {
  for (std::size_t k = 0; k + 2 < s.positions.size(); k += 3) {
    const int base = static_cast<int>(m->vertices_m.size());
    for (int i = 0; i < 3; ++i) m->vertices_m.push_back(s.positions[k + static_cast<std::size_t>(i)]);
    m->triangles.emplace_back(base, base + 1, base + 2);
  }
}

}  // namespace

Status append_mesh(const TriangleMesh& mesh, const Eigen::Isometry3d& X, TriangleSoup* out) {
  if (!out) return Status::Error(Status::Code::kInvalidInput, "append_mesh: null output");
  if (!pose_finite(X)) return Status::Error(Status::Code::kNonFinite, "append_mesh: non-finite pose");
  const int nv = static_cast<int>(mesh.vertices_m.size());
  for (const auto& v : mesh.vertices_m) {
    if (!v.allFinite()) return Status::Error(Status::Code::kNonFinite, "append_mesh: non-finite vertex");
  }
  for (const auto& t : mesh.triangles) {
    if (t.minCoeff() < 0 || t.maxCoeff() >= nv) {
      return Status::Error(Status::Code::kInvalidInput, "append_mesh: triangle index out of range (" +
                                                            std::to_string(nv) + " vertices)");
    }
  }
  out->positions.reserve(out->positions.size() + 3 * mesh.triangles.size());
  out->normals.reserve(out->normals.size() + 3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const Vec3 a = X * mesh.vertices_m[static_cast<std::size_t>(t[0])].cast<double>();
    const Vec3 b = X * mesh.vertices_m[static_cast<std::size_t>(t[1])].cast<double>();
    const Vec3 c = X * mesh.vertices_m[static_cast<std::size_t>(t[2])].cast<double>();
    Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    if (!(len > 1e-15)) continue;  // degenerate triangle
    n /= len;
    push_tri(out, a, b, c, n, n, n);
  }
  return Status::Ok();
}

Status tessellate_shape(const Shape& shape, const TessellationOptions& opt, TriangleSoup* out,
                        std::vector<Vec3>* edges) {
  if (!out) return Status::Error(Status::Code::kInvalidInput, "tessellate_shape: null output");
  if (!pose_finite(shape.X_WS)) return Status::Error(Status::Code::kNonFinite, "tessellate_shape: non-finite pose");
  switch (shape.kind) {
    case Shape::Kind::kBox:
      if (!shape.box_size_m.allFinite() || !(shape.box_size_m.minCoeff() > 0.0)) {
        return Status::Error(Status::Code::kInvalidInput, "tessellate_shape: box size must be positive and finite");
      }
      append_box_local(shape.box_size_m, shape.X_WS, out, edges);
      return Status::Ok();
    case Shape::Kind::kCylinder:
      if (!(shape.radius_m > 0.0) || !(shape.height_m > 0.0) || !std::isfinite(shape.radius_m) ||
          !std::isfinite(shape.height_m)) {
        return Status::Error(Status::Code::kInvalidInput,
                             "tessellate_shape: cylinder radius and height must be positive and finite");
      }
      append_cylinder_local(shape.radius_m, shape.height_m, opt.cylinder_segments, shape.X_WS, out, edges);
      return Status::Ok();
    case Shape::Kind::kSphere:
      if (!(shape.radius_m > 0.0) || !std::isfinite(shape.radius_m)) {
        return Status::Error(Status::Code::kInvalidInput, "tessellate_shape: sphere radius must be positive and finite");
      }
      append_sphere_local(shape.radius_m, opt.sphere_stacks, opt.sphere_slices, shape.X_WS, out);
      return Status::Ok();
    case Shape::Kind::kMesh:
      return append_mesh(shape.mesh, shape.X_WS, out);
  }
  return Status::Error(Status::Code::kInvalidInput, "tessellate_shape: unknown shape kind");
}

bool shape_world_aabb(const Shape& shape, Vec3* mn, Vec3* mx) {
  if (!pose_finite(shape.X_WS)) return false;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  auto add = [&](const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  Vec3 h = Vec3::Zero();
  switch (shape.kind) {
    case Shape::Kind::kBox:
      h = 0.5 * shape.box_size_m;
      break;
    case Shape::Kind::kCylinder:
      h = Vec3(shape.radius_m, shape.radius_m, 0.5 * shape.height_m);
      break;
    case Shape::Kind::kSphere: {
      const Vec3 c = shape.X_WS.translation();
      if (!std::isfinite(shape.radius_m) || shape.radius_m <= 0.0) return false;
      *mn = c - Vec3::Constant(shape.radius_m);
      *mx = c + Vec3::Constant(shape.radius_m);
      return true;
    }
    case Shape::Kind::kMesh:
      for (const auto& v : shape.mesh.vertices_m) {
        if (v.allFinite()) add(shape.X_WS * v.cast<double>());
      }
      if (!(lo.array() <= hi.array()).all()) return false;
      *mn = lo;
      *mx = hi;
      return true;
  }
  if (!h.allFinite() || !(h.minCoeff() > 0.0)) return false;
  for (int i = 0; i < 8; ++i) {
    add(shape.X_WS * Vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z()));
  }
  *mn = lo;
  *mx = hi;
  return true;
}

std::vector<Vec2> convex_hull(std::vector<Vec2> pts) {
  pts.erase(std::remove_if(pts.begin(), pts.end(), [](const Vec2& p) { return !p.allFinite(); }), pts.end());
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  for (const Vec2& p : pts) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    const Vec2& p = pts[i - 1];
    while (k >= t && cross2(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  h.resize(k - 1);
  return h;
}

std::vector<std::vector<Vec2>> shape_footprint_xy(const Shape& shape, int circle_segments) {
  std::vector<std::vector<Vec2>> polys;
  if (!pose_finite(shape.X_WS)) return polys;
  const Vec2 c = shape.X_WS.translation().head<2>();
  switch (shape.kind) {
    case Shape::Kind::kBox: {
      const Vec3 h = 0.5 * shape.box_size_m;
      if (!h.allFinite() || !(h.minCoeff() > 0.0)) return polys;
      std::vector<Vec2> pts;
      for (int i = 0; i < 8; ++i) {
        pts.push_back((shape.X_WS * Vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                         (i & 4) ? h.z() : -h.z()))
                          .head<2>());
      }
      auto hull = convex_hull(pts);
      if (hull.size() >= 3) polys.push_back(std::move(hull));
      return polys;
    }
    case Shape::Kind::kSphere:
      if (!(shape.radius_m > 0.0) || !std::isfinite(shape.radius_m)) return polys;
      polys.push_back(circle_poly(c, shape.radius_m, circle_segments));
      return polys;
    case Shape::Kind::kCylinder: {
      if (!(shape.radius_m > 0.0) || !(shape.height_m > 0.0) || !std::isfinite(shape.radius_m) ||
          !std::isfinite(shape.height_m)) {
        return polys;
      }
      const Vec3 axis = shape.X_WS.linear().col(2);
      if (std::abs(axis.z()) > 1.0 - 1e-9) {
        polys.push_back(circle_poly(c, shape.radius_m, circle_segments));
        return polys;
      }
      std::vector<Vec2> pts;
      for (int i = 0; i < circle_segments; ++i) {
        const double a = 2.0 * kPi * i / circle_segments;
        for (int s = -1; s <= 1; s += 2) {
          pts.push_back((shape.X_WS * Vec3(shape.radius_m * std::cos(a), shape.radius_m * std::sin(a),
                                           0.5 * s * shape.height_m))
                            .head<2>());
        }
      }
      auto hull = convex_hull(pts);
      if (hull.size() >= 3) polys.push_back(std::move(hull));
      return polys;
    }
    case Shape::Kind::kMesh: {
      const auto& m = shape.mesh;
      const int nv = static_cast<int>(m.vertices_m.size());
      std::vector<Vec2> w(m.vertices_m.size());
      for (std::size_t i = 0; i < m.vertices_m.size(); ++i) w[i] = (shape.X_WS * m.vertices_m[i].cast<double>()).head<2>();
      for (const auto& t : m.triangles) {
        if (t.minCoeff() < 0 || t.maxCoeff() >= nv) continue;
        Vec2 a = w[static_cast<std::size_t>(t[0])], b = w[static_cast<std::size_t>(t[1])],
             d = w[static_cast<std::size_t>(t[2])];
        if (!a.allFinite() || !b.allFinite() || !d.allFinite()) continue;
        const double area = cross2(a, b, d);
        if (std::abs(area) < 1e-12) continue;
        if (area < 0) std::swap(b, d);
        polys.push_back({a, b, d});
      }
      return polys;
    }
  }
  return polys;
}

TriangleMesh default_vehicle_mesh() {
  TriangleSoup s;
  const TessellationOptions opt;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  // Central body and a nose block (shows the heading, body +x).
  append_box_local(Vec3(0.42, 0.32, 0.16), X, &s, nullptr);
  X.translation() = Vec3(0.26, 0.0, 0.0);
  append_box_local(Vec3(0.12, 0.12, 0.10), X, &s, nullptr);
  // Arms along the diagonals, rotor discs at the hubs.
  const double hub = 0.42;
  for (int k = 0; k < 4; ++k) {
    const double a = kPi / 4.0 + k * kPi / 2.0;
    Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
    A.linear() = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
    A.translation() = Vec3(0.5 * hub * std::sqrt(2.0) * std::cos(a), 0.5 * hub * std::sqrt(2.0) * std::sin(a), 0.04);
    append_box_local(Vec3(hub * std::sqrt(2.0), 0.05, 0.04), A, &s, nullptr);
    Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
    P.translation() = Vec3(hub * std::sqrt(2.0) * std::cos(a), hub * std::sqrt(2.0) * std::sin(a), 0.09);
    append_cylinder_local(0.03, 0.08, 12, P * Eigen::Translation3d(0, 0, -0.03), &s, nullptr);
    append_cylinder_local(0.17, 0.015, opt.cylinder_segments, P, &s, nullptr);
  }
  // LiDAR mast and puck on top (the paper's VLP-16), top at z = +0.225.
  X.translation() = Vec3(0.0, 0.0, 0.12);
  append_box_local(Vec3(0.04, 0.04, 0.08), X, &s, nullptr);
  X.translation() = Vec3(0.0, 0.0, 0.189);
  append_cylinder_local(0.052, 0.072, 24, X, &s, nullptr);
  // Landing skids.
  for (int sy = -1; sy <= 1; sy += 2) {
    Eigen::Isometry3d L = Eigen::Isometry3d::Identity();
    L.translation() = Vec3(0.0, sy * 0.2, -0.21);
    append_box_local(Vec3(0.7, 0.03, 0.03), L, &s, nullptr);
    for (int sx = -1; sx <= 1; sx += 2) {
      Eigen::Isometry3d V = Eigen::Isometry3d::Identity();
      V.translation() = Vec3(sx * 0.18, sy * 0.18, -0.13);
      append_box_local(Vec3(0.025, 0.025, 0.16), V, &s, nullptr);
    }
  }
  TriangleMesh m;
  soup_to_mesh(s, &m);
  return m;
}

}  // namespace apfsim::render
