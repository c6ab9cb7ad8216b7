// render_demo OUT_DIR [WIDTH HEIGHT]: writes scene.png, xy.png, forces.png and compare.png
// for a synthetic wall + cylinders + sphere + mesh scenario, for looking at.
#include "render/plot.hpp"
#include "render/scene.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace apfsim;
using namespace apfsim::render;

namespace {

Shape box(const Vec3& c, const Vec3& size, double yaw) {
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.box_size_m = size;
  s.X_WS = Eigen::Isometry3d::Identity();
  s.X_WS.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  s.X_WS.translation() = c;
  return s;
}

Shape cylinder(const Vec2& c, double r, double h) {
  Shape s;
  s.kind = Shape::Kind::kCylinder;
  s.radius_m = r;
  s.height_m = h;
  s.X_WS = Eigen::Isometry3d::Identity();
  s.X_WS.translation() = Vec3(c.x(), c.y(), 0.5 * h);
  return s;
}

Shape sphere(const Vec3& c, double r) {
  Shape s;
  s.kind = Shape::Kind::kSphere;
  s.radius_m = r;
  s.X_WS = Eigen::Isometry3d::Identity();
  s.X_WS.translation() = c;
  return s;
}

// Non-convex L-shaped prism as a triangle mesh (polygon extruded along z).
Shape l_prism(const Vec2& c, double yaw, double h) {
  const std::vector<Vec2> poly = {{0, 0}, {4, 0}, {4, 1.2}, {1.2, 1.2}, {1.2, 3.5}, {0, 3.5}};
  TriangleMesh m;
  const int n = static_cast<int>(poly.size());
  for (int z = 0; z < 2; ++z) {
    for (const Vec2& p : poly) m.vertices_m.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(z * h));
  }
  // Caps: the polygon is star-shaped from vertex 0 except the reflex part, so
  // use an explicit triangulation.
  const int tri[4][3] = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}};
  for (const auto& t : tri) {
    m.triangles.emplace_back(n + t[0], n + t[1], n + t[2]);  // top, ccw from above
    m.triangles.emplace_back(t[0], t[2], t[1]);              // bottom
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.emplace_back(i, j, n + j);
    m.triangles.emplace_back(i, n + j, n + i);
  }
  Shape s;
  s.kind = Shape::Kind::kMesh;
  s.mesh = m;
  s.source = "demo:l_prism";
  s.X_WS = Eigen::Isometry3d::Identity();
  s.X_WS.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  s.X_WS.translation() = Vec3(c.x(), c.y(), 0.0);
  return s;
}

bool check(const Status& s, const char* what) {
  if (!s.ok()) std::fprintf(stderr, "%s failed: %s\n", what, s.message.c_str());
  return s.ok();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR [WIDTH HEIGHT]\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  PlotOptions popt;
  SceneRenderOptions sopt;
  if (argc >= 4) {
    popt.width = sopt.width = std::atoi(argv[2]);
    popt.height = sopt.height = std::atoi(argv[3]);
  }

  WorldGeometry world;
  world.ground = true;
  world.obstacles.push_back(box(Vec3(15, 0, 3), Vec3(1.0, 16, 6), 0.0));  // the wall
  world.obstacles.push_back(cylinder(Vec2(26, 3.5), 0.8, 7));
  world.obstacles.push_back(cylinder(Vec2(29, -3), 1.0, 5));
  world.obstacles.push_back(sphere(Vec3(34, 2.5, 2.0), 1.5));
  world.obstacles.push_back(l_prism(Vec2(22, -10), 0.35, 4.0));
  world.obstacles.push_back(box(Vec3(7, -6, 1.5), Vec3(2, 3, 3), 0.6));

  const double z = 2.0;
  const Vec2 start(0, 0), goal(40, 0);
  // Planned: straight line; flown: detour around the wall's +y end.
  std::vector<Vec2> planned, flown;
  std::vector<std::uint8_t> active;
  std::vector<double> t, fx, fy, fm;
  const int N = 800;
  const double threshold = 0.2;
  for (int i = 0; i <= N; ++i) {
    const double s = static_cast<double>(i) / N;
    planned.emplace_back(40.0 * s, 0.0);
    const double x = 40.0 * s;
    const double bump = 11.0 * std::exp(-std::pow((x - 15.5) / 7.0, 2.0)) + 1.5 * std::exp(-std::pow((x - 28.0) / 3.0, 2.0));
    flown.emplace_back(x, bump);
    const double ti = 0.1 * i;
    const double g = std::exp(-std::pow((x - 12.5) / 4.0, 2.0));
    const double h = 0.3 * std::exp(-std::pow((x - 27.5) / 2.0, 2.0));
    t.push_back(ti);
    fx.push_back(-0.9 * g + 0.1 * h * std::sin(ti));
    fy.push_back(0.6 * g + h);
    fm.push_back(std::hypot(fx.back(), fy.back()));
    active.push_back(fm.back() > threshold ? 1 : 0);
  }

  // --- scene.png
  SceneSpec scene;
  scene.world = world;
  scene.title = "demo — modified APF — reached_goal";
  Polyline3 pl;
  for (const Vec2& p : planned) pl.points.emplace_back(p.x(), p.y(), z);
  pl.color = Rgba{0.15f, 0.15f, 0.17f, 1.f};
  pl.width_px = 2.5f;
  pl.dashed = true;
  Polyline3 fl;
  for (const Vec2& p : flown) fl.points.emplace_back(p.x(), p.y(), z);
  fl.color = Rgba{0.10f, 0.36f, 0.82f, 1.f};
  fl.width_px = 3.5f;
  scene.lines = {pl, fl};
  for (int i = 0; i <= N; i += 100) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    const int j = std::min(i + 1, N), k = std::max(i - 1, 0);
    const double yaw = std::atan2(flown[j].y() - flown[k].y(), flown[j].x() - flown[k].x());
    X.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    X.translation() = Vec3(flown[i].x(), flown[i].y(), z);
    scene.vehicle_poses.push_back(X);
  }
  {
    // Put the final pose mid-path so the solid vehicle is visible near the wall.
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Vec3(flown[300].x(), flown[300].y(), z);
    X.linear() = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
    scene.vehicle_poses.push_back(X);
    // A fake LiDAR scan: points on the wall face seen from there.
    for (int a = -40; a <= 40; ++a) {
      for (int e = -6; e <= 6; ++e) {
        const double yy = flown[300].y() + 0.25 * a, zz = z + 0.35 * e;
        if (std::abs(yy) <= 8.0 && zz > 0 && zz < 6) scene.points.emplace_back(14.5, yy, zz);
      }
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (!check(write_scene_png(dir + "/scene.png", scene, sopt), "scene.png")) return 1;
  const auto t1 = std::chrono::steady_clock::now();
  std::printf("scene.png %dx%d (supersample %d) in %.0f ms\n", sopt.width, sopt.height, sopt.supersample,
              std::chrono::duration<double, std::milli>(t1 - t0).count());

  // --- xy.png
  XyPlotSpec xy;
  xy.title = "demo — modified — reached_goal";
  xy.world = world;
  xy.planned = planned;
  xy.flown = flown;
  xy.flown_active = active;
  xy.start = start;
  xy.goal = goal;
  xy.waypoints = {Vec2(0, 0), Vec2(20, 0), Vec2(40, 0)};
  if (!check(write_xy_plot_png(dir + "/xy.png", xy, popt), "xy.png")) return 1;

  // --- forces.png
  ForcePlotSpec fp;
  fp.title = "demo — modified — repulsive force";
  fp.t_s = t;
  fp.fx = fx;
  fp.fy = fy;
  fp.fmag = fm;
  fp.active = active;
  fp.f_threshold = threshold;
  if (!check(write_force_plot_png(dir + "/forces.png", fp, popt), "forces.png")) return 1;

  // --- compare.png: modified vs a conventional run stuck in front of the wall.
  ComparePlotSpec cmp;
  cmp.title = "demo — modified vs conventional";
  cmp.world = world;
  cmp.planned = planned;
  XyPath mod;
  mod.label = "modified (reached goal)";
  mod.points = flown;
  mod.active = active;
  XyPath conv;
  conv.label = "conventional (local minimum)";
  for (int i = 0; i <= 600; ++i) {
    const double s = i / 600.0;
    const double x = s < 0.4 ? 12.0 * s / 0.4 : 12.0 + 0.8 * std::sin(0.25 * (i - 240)) * std::exp(-(i - 240) / 400.0) - 0.5;
    conv.points.emplace_back(x, 0.05 * std::sin(0.1 * i));
  }
  cmp.paths = {mod, conv};
  cmp.start = start;
  cmp.goal = goal;
  if (!check(write_compare_plot_png(dir + "/compare.png", cmp, popt), "compare.png")) return 1;
  std::printf("wrote %s/{scene,xy,forces,compare}.png\n", dir.c_str());
  return 0;
}
