// The legacy-GL passes of the 3D scene render (scene_draw.hpp).
#include "render/scene_draw.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace apfsim::render::detail {
namespace {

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

void draw_ground_quad(const Grid& grid) {
  glColor4f(0.86f, 0.87f, 0.85f, 1.f);
  glNormal3f(0.f, 0.f, 1.f);
  glBegin(GL_QUADS);
  glVertex3d(grid.x0, grid.y0, 0.0);
  glVertex3d(grid.x1, grid.y0, 0.0);
  glVertex3d(grid.x1, grid.y1, 0.0);
  glVertex3d(grid.x0, grid.y1, 0.0);
  glEnd();
}

// Minor lines, then major lines on top.
void draw_ground_lines(const Grid& grid, int ss) {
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

void draw_points(const SceneSpec& spec, int ss) {
  if (spec.points.empty()) return;
  gl_color(spec.point_color);
  glPointSize(std::max(1.f, spec.point_size_px) * ss);
  glBegin(GL_POINTS);
  for (const Vec3& p : spec.points) {
    if (p.allFinite()) glVertex3d(p.x(), p.y(), p.z());
  }
  glEnd();
}

}  // namespace

void begin_frame(int width, int height, const Rgba& background, const Camera& camera, double z_near, double z_far) {
  glViewport(0, 0, width, height);
  glClearColor(background.r, background.g, background.b, 1.f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glShadeModel(GL_SMOOTH);

  glMatrixMode(GL_PROJECTION);
  const Eigen::Matrix4d P = perspective_matrix(camera.fov_y_deg, static_cast<double>(width) / height, z_near, z_far);
  glLoadMatrixd(P.data());  // Eigen is column-major, like GL
  glMatrixMode(GL_MODELVIEW);
  const Eigen::Matrix4d V = view_matrix(camera);
  glLoadMatrixd(V.data());
}

void draw_opaque(const SceneSpec& spec, const SceneGeometry& geo, const Grid& grid, const Camera& camera) {
  glEnable(GL_LIGHTING);
  setup_lights(camera);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.f, 1.f);
  if (spec.world.ground) draw_ground_quad(grid);
  for (const SoupRange& r : geo.ranges) {
    gl_color(r.color, 1.f);
    draw_soup(geo.obstacles, r.first, r.count);
  }
  if (!geo.vehicles.empty()) {
    gl_color(spec.vehicle_color, 1.f);
    draw_soup(geo.vehicles.back(), 0, geo.vehicles.back().triangle_count());
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDisable(GL_LIGHTING);
}

void draw_lines_and_points(const SceneSpec& spec, const SceneRenderOptions& opt, const SceneGeometry& geo,
                           const Grid& grid, int ss) {
  if (spec.world.ground) draw_ground_lines(grid, ss);
  if (opt.draw_axes) draw_axes(std::max(1.0, grid.major * 0.4), ss);
  if (opt.draw_edges && !geo.edges.empty()) {
    glColor4f(0.18f, 0.18f, 0.2f, 1.f);
    glLineWidth(1.5f * ss);
    draw_line_pairs(geo.edges);
  }
  for (const Polyline3& l : spec.lines) draw_polyline(l, ss);
  draw_points(spec, ss);
}

void draw_ghosts(const SceneSpec& spec, const SceneGeometry& geo) {
  const std::vector<TriangleSoup>& vehicles = geo.vehicles;
  if (vehicles.size() <= 1) return;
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

Status read_frame(int width, int height, Image* out) {
  glFinish();
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "%04x", static_cast<unsigned>(err));
    return Status::Error(Status::Code::kInternal, "render_scene: GL error 0x" + std::string(buf));
  }
  out->width = width;
  out->height = height;
  out->rgba.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4u, 0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, out->rgba.data());
  return Status::Ok();
}

}  // namespace apfsim::render::detail
