#include "render/scene.hpp"

#include "render/cairo_util.hpp"
#include "render/gl_context.hpp"
#include "render/tessellate.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

namespace apfsim::render {
namespace {

constexpr double kAutoAzimuthDeg = -112.0;   // eye direction from target, about +z, from +x
constexpr double kAutoElevationDeg = 36.0;   // above the horizon
constexpr double kAutoFovDeg = 40.0;

Rgba default_obstacle_color(Shape::Kind k) {
  switch (k) {
    case Shape::Kind::kBox: return Rgba{0.78f, 0.66f, 0.54f, 1.f};
    case Shape::Kind::kCylinder: return Rgba{0.42f, 0.60f, 0.82f, 1.f};
    case Shape::Kind::kSphere: return Rgba{0.50f, 0.76f, 0.48f, 1.f};
    case Shape::Kind::kMesh: return Rgba{0.72f, 0.60f, 0.82f, 1.f};
  }
  return Rgba{0.7f, 0.7f, 0.7f, 1.f};
}

struct Bounds {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -Vec3::Constant(std::numeric_limits<double>::infinity());
  void add(const Vec3& p) {
    if (!p.allFinite()) return;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool valid() const { return (lo.array() <= hi.array()).all(); }
};

double mesh_radius(const TriangleMesh& m) {
  double r = 0.0;
  for (const auto& v : m.vertices_m) {
    if (v.allFinite()) r = std::max(r, static_cast<double>(v.norm()));
  }
  return r;
}

std::array<Vec3, 8> corners(const Vec3& lo, const Vec3& hi) {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) c[static_cast<std::size_t>(i)] = Vec3((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  return c;
}

// Ground grid rectangle [x0, x1] x [y0, y1] snapped to the major spacing.
struct Grid {
  double x0 = -5, x1 = 5, y0 = -5, y1 = 5, minor = 1, major = 5;
};

Grid make_grid(const SceneSpec& spec) {
  Grid g;
  Vec3 lo, hi;
  if (!scene_bounds(spec, false, &lo, &hi)) {
    lo = Vec3(-5, -5, 0);
    hi = Vec3(5, 5, 1);
  }
  const double ext = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const double margin = std::max(3.0, 0.15 * ext);
  ground_grid_spacing(ext + 2 * margin, &g.minor, &g.major);
  g.x0 = std::floor((lo.x() - margin) / g.major) * g.major;
  g.x1 = std::ceil((hi.x() + margin) / g.major) * g.major;
  g.y0 = std::floor((lo.y() - margin) / g.major) * g.major;
  g.y1 = std::ceil((hi.y() + margin) / g.major) * g.major;
  return g;
}

void gl_color(const Rgba& c) { glColor4f(c.r, c.g, c.b, c.a); }
void gl_color(const Rgba& c, float a) { glColor4f(c.r, c.g, c.b, a); }

void draw_soup(const TriangleSoup& s, std::size_t first_tri, std::size_t n_tri) {
  if (n_tri == 0) return;
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, sizeof(Eigen::Vector3f), s.positions.data());
  glNormalPointer(GL_FLOAT, sizeof(Eigen::Vector3f), s.normals.data());
  glDrawArrays(GL_TRIANGLES, static_cast<GLint>(3 * first_tri), static_cast<GLsizei>(3 * n_tri));
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
}

void draw_line_pairs(const std::vector<Vec3>& pairs) {
  glBegin(GL_LINES);
  for (const Vec3& p : pairs) glVertex3d(p.x(), p.y(), p.z());
  glEnd();
}

void setup_lights(const Camera& cam) {
  const Vec3 f = (cam.target - cam.eye).normalized();
  const Vec3 s = f.cross(Vec3::UnitZ()).norm() > 1e-6 ? f.cross(Vec3::UnitZ()).normalized() : Vec3::UnitX();
  // Key light: from above, behind the camera and to its left, so the faces a
  // viewer sees get three distinct shades (top, front, side).
  const Vec3 key = (0.75 * Vec3::UnitZ() - 0.45 * f - 0.45 * s).normalized();
  const Vec3 fill = (0.3 * Vec3::UnitZ() + 0.6 * s - 0.2 * f).normalized();
  const GLfloat key_pos[4] = {static_cast<GLfloat>(key.x()), static_cast<GLfloat>(key.y()),
                              static_cast<GLfloat>(key.z()), 0.f};
  const GLfloat fill_pos[4] = {static_cast<GLfloat>(fill.x()), static_cast<GLfloat>(fill.y()),
                               static_cast<GLfloat>(fill.z()), 0.f};
  const GLfloat key_diffuse[4] = {0.68f, 0.68f, 0.66f, 1.f};
  const GLfloat fill_diffuse[4] = {0.18f, 0.19f, 0.22f, 1.f};
  const GLfloat ambient[4] = {0.34f, 0.34f, 0.36f, 1.f};
  const GLfloat zero[4] = {0.f, 0.f, 0.f, 1.f};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glLightfv(GL_LIGHT0, GL_POSITION, key_pos);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, key_diffuse);
  glLightfv(GL_LIGHT0, GL_AMBIENT, zero);
  glLightfv(GL_LIGHT0, GL_SPECULAR, zero);
  glLightfv(GL_LIGHT1, GL_POSITION, fill_pos);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
  glLightfv(GL_LIGHT1, GL_AMBIENT, zero);
  glLightfv(GL_LIGHT1, GL_SPECULAR, zero);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_COLOR_MATERIAL);
  const GLfloat no_spec[4] = {0.f, 0.f, 0.f, 1.f};
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, no_spec);
  glEnable(GL_NORMALIZE);
}

void draw_polyline(const Polyline3& l, int ss) {
  if (l.points.size() < 1) return;
  const float w = std::max(0.5f, l.width_px) * static_cast<float>(ss);
  gl_color(l.color);
  if (l.color.a < 1.f) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  }
  if (l.points.size() >= 2) {
    glLineWidth(w);
    if (l.dashed) {
      // 12 on / 4 off bits, each bit ~1.2 line widths long.
      const long factor = std::lround(1.2f * std::max(1.f, l.width_px)) * ss;
      glLineStipple(static_cast<GLint>(std::clamp(factor, 1L, 256L)), 0x0FFF);
      glEnable(GL_LINE_STIPPLE);
    }
    glBegin(GL_LINE_STRIP);
    for (const Vec3& p : l.points) {
      if (p.allFinite()) glVertex3d(p.x(), p.y(), p.z());
    }
    glEnd();
    glDisable(GL_LINE_STIPPLE);
  }
  // Round joints (and a dot for a single point).
  if (!l.dashed || l.points.size() == 1) {
    glPointSize(w);
    glEnable(GL_POINT_SMOOTH);
    glBegin(GL_POINTS);
    for (const Vec3& p : l.points) {
      if (p.allFinite()) glVertex3d(p.x(), p.y(), p.z());
    }
    glEnd();
    glDisable(GL_POINT_SMOOTH);
  }
  glDisable(GL_BLEND);
}

void draw_axes(double len, int ss) {
  const Vec3 o(0, 0, 0.0);
  const std::array<Vec3, 3> dirs = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  const std::array<Rgba, 3> cols = {Rgba{0.85f, 0.1f, 0.1f, 1.f}, Rgba{0.1f, 0.65f, 0.1f, 1.f},
                                    Rgba{0.1f, 0.2f, 0.9f, 1.f}};
  glLineWidth(3.f * static_cast<float>(ss));
  for (std::size_t i = 0; i < 3; ++i) {
    gl_color(cols[i]);
    const Vec3 e = o + len * dirs[i];
    glBegin(GL_LINES);
    glVertex3d(o.x(), o.y(), o.z());
    glVertex3d(e.x(), e.y(), e.z());
    glEnd();
  }
}

}  // namespace

void ground_grid_spacing(double extent_m, double* minor_m, double* major_m) {
  double mi = 1.0, ma = 5.0;
  if (!(extent_m <= 60.0)) {  // also NaN
    mi = 1.0;
    ma = 10.0;
  }
  if (extent_m > 150.0) {
    mi = 10.0;
    ma = 50.0;
  }
  if (extent_m > 1500.0) {
    mi = 100.0;
    ma = 500.0;
  }
  if (!std::isfinite(extent_m)) {
    mi = 1.0;
    ma = 5.0;
  }
  if (minor_m) *minor_m = mi;
  if (major_m) *major_m = ma;
}

bool scene_bounds(const SceneSpec& spec, bool include_points, Vec3* min_W, Vec3* max_W) {
  Bounds b;
  for (const Shape& s : spec.world.obstacles) {
    Vec3 lo, hi;
    if (shape_world_aabb(s, &lo, &hi)) {
      b.add(lo);
      b.add(hi);
    }
  }
  for (const Polyline3& l : spec.lines) {
    for (const Vec3& p : l.points) b.add(p);
  }
  if (!spec.vehicle_poses.empty()) {
    const double r = spec.vehicle_mesh.empty() ? 0.65 : mesh_radius(spec.vehicle_mesh);
    for (const auto& X : spec.vehicle_poses) {
      if (!X.matrix().allFinite()) continue;
      b.add(X.translation() - Vec3::Constant(r));
      b.add(X.translation() + Vec3::Constant(r));
    }
  }
  if (include_points) {
    for (const Vec3& p : spec.points) b.add(p);
  }
  if (!b.valid()) return false;
  if (min_W) *min_W = b.lo;
  if (max_W) *max_W = b.hi;
  return true;
}

namespace {

// Points the auto camera must keep in view: each obstacle's box corners,
// (subsampled) line points, vehicle boxes.
std::vector<Vec3> framing_points(const SceneSpec& spec) {
  std::vector<Vec3> pts;
  for (const Shape& sh : spec.world.obstacles) {
    Vec3 lo, hi;
    if (shape_world_aabb(sh, &lo, &hi)) {
      for (const Vec3& c : corners(lo, hi)) pts.push_back(c);
    }
  }
  for (const Polyline3& l : spec.lines) {
    const std::size_t stride = std::max<std::size_t>(1, l.points.size() / 256);
    for (std::size_t i = 0; i < l.points.size(); i += stride) {
      if (l.points[i].allFinite()) pts.push_back(l.points[i]);
    }
    if (!l.points.empty() && l.points.back().allFinite()) pts.push_back(l.points.back());
  }
  const double r = spec.vehicle_mesh.empty() ? 0.65 : mesh_radius(spec.vehicle_mesh);
  const std::size_t stride = std::max<std::size_t>(1, spec.vehicle_poses.size() / 64);
  for (std::size_t i = 0; i < spec.vehicle_poses.size(); ++i) {
    if (i % stride != 0 && i + 1 != spec.vehicle_poses.size()) continue;
    const auto& X = spec.vehicle_poses[i];
    if (!X.matrix().allFinite()) continue;
    for (const Vec3& c : corners(X.translation() - Vec3::Constant(r), X.translation() + Vec3::Constant(r))) {
      pts.push_back(c);
    }
  }
  return pts;
}

}  // namespace

Camera auto_camera(const SceneSpec& spec, double aspect) {
  if (!(aspect > 0.0) || !std::isfinite(aspect)) aspect = 4.0 / 3.0;
  std::vector<Vec3> pts = framing_points(spec);
  Bounds bb;
  for (const Vec3& p : pts) bb.add(p);
  Vec3 lo = bb.lo, hi = bb.hi;
  if (!bb.valid()) {
    lo = Vec3(-5, -5, 0);
    hi = Vec3(5, 5, 1);
  }
  if (spec.world.ground) lo.z() = std::min(lo.z(), 0.0);
  // Never frame less than a small box (single point, flat scene): then the
  // enlarged box itself is what must be in view.
  const Vec3 ext = hi - lo;
  const double min_ext = std::max(2.0, 0.05 * ext.maxCoeff());
  bool enlarged = !bb.valid();
  for (int i = 0; i < 3; ++i) {
    if (ext[i] < min_ext) {
      const double c = 0.5 * (lo[i] + hi[i]);
      lo[i] = c - 0.5 * min_ext;
      hi[i] = c + 0.5 * min_ext;
      enlarged = true;
    }
  }
  if (enlarged) {
    for (const Vec3& c : corners(lo, hi)) pts.push_back(c);
  }
  const double az = kAutoAzimuthDeg * kPi / 180.0, el = kAutoElevationDeg * kPi / 180.0;
  const Vec3 dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Vec3 f = -dir;
  const Vec3 s = f.cross(Vec3::UnitZ()).normalized();
  const Vec3 u = s.cross(f);
  const double tan_v = std::tan(0.5 * kAutoFovDeg * kPi / 180.0);
  const double tan_h = tan_v * aspect;
  const double margin = 0.9;
  Vec3 target = 0.5 * (lo + hi);
  double dist = 1.0;
  for (int iter = 0; iter < 4; ++iter) {
    dist = 1e-3;
    for (const Vec3& p : pts) {
      const Vec3 d = p - target;
      const double x = d.dot(s), y = d.dot(u), z = d.dot(f);
      dist = std::max(dist, std::abs(x) / (tan_h * margin) - z);
      dist = std::max(dist, std::abs(y) / (tan_v * margin) - z);
    }
    // Re-centre the projected box on the image.
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const Vec3& p : pts) {
      const Vec3 d = p - target;
      const double depth = dist + d.dot(f);
      if (depth <= 1e-9) continue;
      const double nx = d.dot(s) / depth, ny = d.dot(u) / depth;
      xmin = std::min(xmin, nx);
      xmax = std::max(xmax, nx);
      ymin = std::min(ymin, ny);
      ymax = std::max(ymax, ny);
    }
    if (xmin > xmax) break;
    target += s * (0.5 * (xmin + xmax) * dist) + u * (0.5 * (ymin + ymax) * dist);
  }
  Camera cam;
  cam.target = target;
  cam.eye = target + dist * dir;
  cam.up = Vec3::UnitZ();
  cam.fov_y_deg = kAutoFovDeg;
  return cam;
}

namespace {

Status render_scene_impl(const SceneSpec& spec, const Camera& camera, const SceneRenderOptions& opt, Image* out) {
  if (!out) return Status::Error(Status::Code::kInvalidInput, "render_scene: null output image");
  Status st = validate_camera(camera);
  if (!st.ok()) return st;
  if (opt.width <= 0 || opt.height <= 0 || opt.width > 16384 || opt.height > 16384) {
    return Status::Error(Status::Code::kInvalidInput, "render_scene: image size must be in 1..16384, got " +
                                                          std::to_string(opt.width) + "x" + std::to_string(opt.height));
  }
  int ss = std::clamp(opt.supersample, 1, 4);
  while (ss > 1 && (opt.width * ss > 8192 || opt.height * ss > 8192)) --ss;

  // Geometry, world frame.
  const TessellationOptions topt;
  TriangleSoup soup;
  std::vector<Vec3> edges;
  struct Range {
    std::size_t first, count;
    Rgba color;
  };
  std::vector<Range> ranges;
  for (std::size_t i = 0; i < spec.world.obstacles.size(); ++i) {
    const Shape& sh = spec.world.obstacles[i];
    const std::size_t first = soup.triangle_count();
    st = tessellate_shape(sh, topt, &soup, opt.draw_edges ? &edges : nullptr);
    if (!st.ok()) {
      return Status::Error(st.code, "render_scene: obstacle " + std::to_string(i) +
                                        (sh.source.empty() ? "" : " (" + sh.source + ")") + ": " + st.message);
    }
    const Rgba c = i < spec.obstacle_colors.size() ? spec.obstacle_colors[i] : default_obstacle_color(sh.kind);
    ranges.push_back(Range{first, soup.triangle_count() - first, c});
  }
  const TriangleMesh vmesh = spec.vehicle_mesh.empty() ? default_vehicle_mesh() : spec.vehicle_mesh;
  std::vector<TriangleSoup> vehicles;
  for (std::size_t i = 0; i < spec.vehicle_poses.size(); ++i) {
    TriangleSoup vs;
    if (!spec.vehicle_poses[i].matrix().allFinite()) continue;
    st = append_mesh(vmesh, spec.vehicle_poses[i], &vs);
    if (!st.ok()) return Status::Error(st.code, "render_scene: vehicle mesh: " + st.message);
    vehicles.push_back(std::move(vs));
  }

  // Depth range from everything that can be visible.
  const Grid grid = make_grid(spec);
  Bounds all;
  Vec3 lo, hi;
  if (scene_bounds(spec, true, &lo, &hi)) {
    all.add(lo);
    all.add(hi);
  }
  if (spec.world.ground) {
    all.add(Vec3(grid.x0, grid.y0, 0));
    all.add(Vec3(grid.x1, grid.y1, 0));
  }
  if (!all.valid()) {
    all.add(camera.target - Vec3::Ones());
    all.add(camera.target + Vec3::Ones());
  }
  const Vec3 fwd = (camera.target - camera.eye).normalized();
  double dmin = 1e300, dmax = -1e300;
  for (const Vec3& p : corners(all.lo, all.hi)) {
    const double d = (p - camera.eye).dot(fwd);
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
  }
  const double z_far = std::max(1.0, dmax * 1.05 + 1.0);
  const double z_near = std::max({0.02, 0.9 * dmin, z_far * 2e-5});

  const int W = opt.width * ss, H = opt.height * ss;
  std::unique_ptr<GlContext> ctx;
  st = create_offscreen_context(W, H, &ctx);
  if (!st.ok()) return st;

  glViewport(0, 0, W, H);
  glClearColor(opt.background.r, opt.background.g, opt.background.b, 1.f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glShadeModel(GL_SMOOTH);

  glMatrixMode(GL_PROJECTION);
  const Eigen::Matrix4d P = perspective_matrix(camera.fov_y_deg, static_cast<double>(W) / H, z_near, z_far);
  glLoadMatrixd(P.data());  // Eigen is column-major, like GL
  glMatrixMode(GL_MODELVIEW);
  const Eigen::Matrix4d V = view_matrix(camera);
  glLoadMatrixd(V.data());

  // --- Opaque lit geometry, pushed back slightly so lines on it win.
  glEnable(GL_LIGHTING);
  setup_lights(camera);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.f, 1.f);
  if (spec.world.ground) {
    glColor4f(0.86f, 0.87f, 0.85f, 1.f);
    glNormal3f(0.f, 0.f, 1.f);
    glBegin(GL_QUADS);
    glVertex3d(grid.x0, grid.y0, 0.0);
    glVertex3d(grid.x1, grid.y0, 0.0);
    glVertex3d(grid.x1, grid.y1, 0.0);
    glVertex3d(grid.x0, grid.y1, 0.0);
    glEnd();
  }
  for (const Range& r : ranges) {
    gl_color(r.color, 1.f);
    draw_soup(soup, r.first, r.count);
  }
  if (!vehicles.empty()) {
    gl_color(spec.vehicle_color, 1.f);
    draw_soup(vehicles.back(), 0, vehicles.back().triangle_count());
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDisable(GL_LIGHTING);

  // --- Unlit lines and points, depth-tested.
  if (spec.world.ground) {
    for (int pass = 0; pass < 2; ++pass) {
      const double step = pass == 0 ? grid.minor : grid.major;
      if (pass == 0) {
        glColor4f(0.74f, 0.75f, 0.74f, 1.f);
        glLineWidth(1.f * ss);
      } else {
        glColor4f(0.55f, 0.56f, 0.56f, 1.f);
        glLineWidth(2.f * ss);
      }
      glBegin(GL_LINES);
      const long nx = std::lround((grid.x1 - grid.x0) / step), ny = std::lround((grid.y1 - grid.y0) / step);
      for (long i = 0; i <= nx; ++i) {
        const double x = grid.x0 + static_cast<double>(i) * step;
        glVertex3d(x, grid.y0, 0.0);
        glVertex3d(x, grid.y1, 0.0);
      }
      for (long i = 0; i <= ny; ++i) {
        const double y = grid.y0 + static_cast<double>(i) * step;
        glVertex3d(grid.x0, y, 0.0);
        glVertex3d(grid.x1, y, 0.0);
      }
      glEnd();
    }
  }
  if (opt.draw_axes) draw_axes(std::max(1.0, grid.major * 0.4), ss);
  if (opt.draw_edges && !edges.empty()) {
    glColor4f(0.18f, 0.18f, 0.2f, 1.f);
    glLineWidth(1.5f * ss);
    draw_line_pairs(edges);
  }
  for (const Polyline3& l : spec.lines) draw_polyline(l, ss);
  if (!spec.points.empty()) {
    gl_color(spec.point_color);
    glPointSize(std::max(1.f, spec.point_size_px) * ss);
    glBegin(GL_POINTS);
    for (const Vec3& p : spec.points) {
      if (p.allFinite()) glVertex3d(p.x(), p.y(), p.z());
    }
    glEnd();
  }

  // --- Faint earlier vehicle poses: blended, no depth writes.
  if (vehicles.size() > 1) {
    glEnable(GL_LIGHTING);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    gl_color(spec.vehicle_color, std::clamp(spec.ghost_alpha, 0.f, 1.f));
    for (std::size_t i = 0; i + 1 < vehicles.size(); ++i) draw_soup(vehicles[i], 0, vehicles[i].triangle_count());
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glDisable(GL_LIGHTING);
  }

  glFinish();
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) {
    return Status::Error(Status::Code::kInternal, "render_scene: GL error 0x" + [&] {
      char buf[16];
      std::snprintf(buf, sizeof(buf), "%04x", static_cast<unsigned>(err));
      return std::string(buf);
    }());
  }
  Image big;
  big.width = W;
  big.height = H;
  big.rgba.assign(static_cast<std::size_t>(W) * static_cast<std::size_t>(H) * 4u, 0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, big.rgba.data());
  ctx.reset();
  flip_vertical(&big);
  for (std::size_t i = 3; i < big.rgba.size(); i += 4) big.rgba[i] = 255;
  Image res;
  st = downsample(big, ss, &res);
  if (!st.ok()) return st;
  if (!spec.title.empty()) {
    st = detail::overlay_title(&res, spec.title);
    if (!st.ok()) return st;
  }
  *out = std::move(res);
  return Status::Ok();
}

}  // namespace

Status render_scene(const SceneSpec& spec, const Camera& camera, const SceneRenderOptions& opt, Image* out) {
  try {
    return render_scene_impl(spec, camera, opt, out);
  } catch (const std::exception& e) {
    return Status::Error(Status::Code::kInternal, std::string("render_scene: ") + e.what());
  }
}

Status write_scene_png(const std::string& path, const SceneSpec& spec, const SceneRenderOptions& opt,
                       const Camera* camera) {
  const Camera cam = camera ? *camera : auto_camera(spec, opt.height > 0 ? static_cast<double>(opt.width) / opt.height : 1.0);
  Image img;
  Status st = render_scene(spec, cam, opt, &img);
  if (!st.ok()) return st;
  return write_png(path, img);
}

}  // namespace apfsim::render
