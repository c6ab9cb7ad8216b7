#include "render/gl_context.hpp"
#include "render/scene.hpp"
#include "render/tessellate.hpp"
#include "render_test_util.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

namespace apfsim::render {
namespace {

using testing::near_color;
using testing::pinhole;
using testing::PixelNear;
using testing::temp_path;

constexpr int kW = 320, kH = 240;

Shape make_box(const Vec3& c, const Vec3& size, double yaw = 0.0) {
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.box_size_m = size;
  s.X_WS.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  s.X_WS.translation() = c;
  return s;
}

Shape make_sphere(const Vec3& c, double r) {
  Shape s;
  s.kind = Shape::Kind::kSphere;
  s.radius_m = r;
  s.X_WS.translation() = c;
  return s;
}

SceneRenderOptions plain_options(int ss) {
  SceneRenderOptions o;
  o.width = kW;
  o.height = kH;
  o.supersample = ss;
  o.draw_edges = false;
  o.draw_axes = false;
  return o;
}

Pixel background_pixel(const SceneRenderOptions& o) { return to_pixel(o.background); }

bool is_red(const Pixel& p) { return p.r > 60 && p.r > 2 * p.g + 10 && p.r > 2 * p.b + 10; }
bool is_green(const Pixel& p) { return p.g > 60 && p.g > 2 * p.r + 10 && p.g > 2 * p.b + 10; }

// Signed distance of q inside a ccw convex polygon (positive inside).
double inside_distance(const std::vector<Vec2>& poly, const Vec2& q) {
  double d = 1e300;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    const Vec2 e = (b - a).normalized();
    d = std::min(d, e.x() * (q.y() - a.y()) - e.y() * (q.x() - a.x()));
  }
  return d;
}

class SceneRender : public ::testing::TestWithParam<int> {};

// One red box, no ground: every pixel well inside the projected box is red,
// every pixel well outside is exactly background.
TEST_P(SceneRender, BoxProjectsWhereThePinholeModelSays) {
  const int ss = GetParam();
  SceneSpec spec;
  spec.world.ground = false;
  spec.world.obstacles.push_back(make_box(Vec3(1.0, 0.5, 1.0), Vec3(1.5, 2.0, 1.2), 0.3));
  spec.obstacle_colors.push_back(Rgba{0.9f, 0.1f, 0.1f, 1.f});
  Camera cam;
  cam.eye = Vec3(-7, -3, 4);
  cam.target = Vec3(0.5, 0.5, 1);
  cam.up = Vec3::UnitZ();
  cam.fov_y_deg = 50;
  const SceneRenderOptions opt = plain_options(ss);
  Image img;
  const Status st = render_scene(spec, cam, opt, &img);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(img.width, kW);
  ASSERT_EQ(img.height, kH);

  Vec3 lo, hi;
  ASSERT_TRUE(shape_world_aabb(spec.world.obstacles[0], &lo, &hi));
  std::vector<Vec2> proj;
  const Vec3 h = 0.5 * spec.world.obstacles[0].box_size_m;
  for (int i = 0; i < 8; ++i) {
    const Vec3 local((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
    proj.push_back(pinhole(cam.eye, cam.target, cam.up, cam.fov_y_deg, kW, kH, spec.world.obstacles[0].X_WS * local));
  }
  const auto hull = convex_hull(proj);
  ASSERT_GE(hull.size(), 4u);
  const Pixel bg = background_pixel(opt);
  int inside = 0, outside = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const double d = inside_distance(hull, Vec2(x + 0.5, y + 0.5));
      if (d > 1.5) {
        ++inside;
        ASSERT_TRUE(is_red(img.at(x, y))) << "inside pixel " << x << "," << y;
      } else if (d < -1.5) {
        ++outside;
        ASSERT_TRUE(PixelNear(img, x, y, bg, 2));
      }
    }
  }
  EXPECT_GT(inside, 1500);
  EXPECT_GT(outside, 30000);
}

INSTANTIATE_TEST_SUITE_P(Supersample, SceneRender, ::testing::Values(1, 2));

TEST(Scene, VisibleFacesAreShadedDifferently) {
  SceneSpec spec;
  spec.world.ground = false;
  spec.world.obstacles.push_back(make_box(Vec3(0, 0, 0), Vec3(2, 2, 2)));
  spec.obstacle_colors.push_back(Rgba{0.8f, 0.8f, 0.8f, 1.f});
  Camera cam;
  cam.eye = Vec3(-6, -4, 5);
  cam.target = Vec3::Zero();
  const SceneRenderOptions opt = plain_options(1);
  Image img;
  ASSERT_TRUE(render_scene(spec, cam, opt, &img).ok());
  auto at = [&](const Vec3& p) {
    const Vec2 q = pinhole(cam.eye, cam.target, cam.up, cam.fov_y_deg, kW, kH, p);
    return img.at(static_cast<int>(q.x()), static_cast<int>(q.y()));
  };
  const Pixel top = at(Vec3(0, 0, 1)), front = at(Vec3(0, -1, 0)), side = at(Vec3(-1, 0, 0));
  // Three visible faces, three clearly different grey levels, none clipped.
  EXPECT_GT(std::abs(top.r - front.r), 12);
  EXPECT_GT(std::abs(top.r - side.r), 12);
  EXPECT_GT(std::abs(front.r - side.r), 12);
  for (const Pixel& p : {top, front, side}) {
    EXPECT_LT(p.r, 250);
    EXPECT_GT(p.r, 40);
  }
}

TEST(Scene, SphereSilhouetteCentreAndRadius) {
  SceneSpec spec;
  spec.world.ground = false;
  const Vec3 c(0.6, -0.4, 1.3);
  const double r = 1.0;
  spec.world.obstacles.push_back(make_sphere(c, r));
  Camera cam;
  cam.eye = Vec3(-8, 0, 1);
  cam.target = Vec3(0, 0, 1);
  cam.fov_y_deg = 40;
  const SceneRenderOptions opt = plain_options(2);
  Image img;
  ASSERT_TRUE(render_scene(spec, cam, opt, &img).ok());
  const Pixel bg = background_pixel(opt);
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const Pixel p = img.at(x, y);
      // Coverage-weighted (anti-aliased edges count partially).
      const double w = std::clamp((std::abs(p.r - bg.r) + std::abs(p.g - bg.g) + std::abs(p.b - bg.b)) / 60.0, 0.0, 1.0);
      sx += w * (x + 0.5);
      sy += w * (y + 0.5);
      n += w;
    }
  }
  ASSERT_GT(n, 100);
  const Vec2 centre = pinhole(cam.eye, cam.target, cam.up, cam.fov_y_deg, kW, kH, c);
  EXPECT_NEAR(sx / n, centre.x(), 1.5);
  EXPECT_NEAR(sy / n, centre.y(), 1.5);
  const double d = (c - cam.eye).norm();
  const double focal = 0.5 * kH / std::tan(0.5 * cam.fov_y_deg * kPi / 180.0);
  const double r_px = focal * r / std::sqrt(d * d - r * r);
  EXPECT_NEAR(n, kPi * r_px * r_px, 0.06 * kPi * r_px * r_px);
}

TEST(Scene, NearBoxOccludesFarBoxWhateverTheDrawOrder) {
  for (int order = 0; order < 2; ++order) {
    SceneSpec spec;
    spec.world.ground = false;
    const Shape near_box = make_box(Vec3(-2, 0, 1), Vec3(0.5, 1, 1));
    const Shape far_box = make_box(Vec3(3, 0, 1), Vec3(0.5, 4, 4));
    const Rgba green{0.1f, 0.8f, 0.1f, 1.f}, red{0.9f, 0.1f, 0.1f, 1.f};
    if (order == 0) {
      spec.world.obstacles = {near_box, far_box};
      spec.obstacle_colors = {green, red};
    } else {
      spec.world.obstacles = {far_box, near_box};
      spec.obstacle_colors = {red, green};
    }
    Camera cam;
    cam.eye = Vec3(-10, 0, 1);
    cam.target = Vec3(0, 0, 1);
    Image img;
    ASSERT_TRUE(render_scene(spec, cam, plain_options(1), &img).ok());
    const Vec2 centre = pinhole(cam.eye, cam.target, cam.up, cam.fov_y_deg, kW, kH, Vec3(-2, 0, 1));
    EXPECT_TRUE(is_green(img.at(int(centre.x()), int(centre.y())))) << "order " << order;
    const Vec2 above = pinhole(cam.eye, cam.target, cam.up, cam.fov_y_deg, kW, kH, Vec3(2.75, 0, 2.5));
    EXPECT_TRUE(is_red(img.at(int(above.x()), int(above.y())))) << "order " << order;
  }
}

TEST(Scene, LinesPointsAndGhostsAreDrawn) {
  SceneSpec spec;
  spec.world.ground = false;
  Polyline3 l;
  l.points = {Vec3(-3, 0, 2), Vec3(3, 0, 2)};
  l.color = Rgba{1.f, 0.f, 0.f, 1.f};
  l.width_px = 6;
  spec.lines.push_back(l);
  spec.points = {Vec3(0, 0, -1.0)};
  spec.point_color = Rgba{0.f, 0.f, 1.f, 1.f};
  spec.point_size_px = 8;
  Eigen::Isometry3d ghost = Eigen::Isometry3d::Identity(), final_pose = Eigen::Isometry3d::Identity();
  ghost.translation() = Vec3(-2.5, 0, 0);
  final_pose.translation() = Vec3(2.5, 0, 0);
  spec.vehicle_poses = {ghost, final_pose};
  spec.vehicle_mesh.vertices_m = {Eigen::Vector3f(-0.4f, -0.4f, 0), Eigen::Vector3f(0.4f, -0.4f, 0),
                                  Eigen::Vector3f(0.4f, 0.4f, 0), Eigen::Vector3f(-0.4f, 0.4f, 0)};
  spec.vehicle_mesh.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
  spec.vehicle_color = Rgba{0.f, 0.f, 0.f, 1.f};
  spec.ghost_alpha = 0.3f;
  Camera cam;
  cam.eye = Vec3(0, -10, 0.5);
  cam.target = Vec3(0, 0, 0.5);
  cam.up = Vec3::UnitZ();
  const SceneRenderOptions opt = plain_options(2);
  Image img;
  ASSERT_TRUE(render_scene(spec, cam, opt, &img).ok());
  auto px = [&](const Vec3& p) {
    const Vec2 q = pinhole(cam.eye, cam.target, cam.up, cam.fov_y_deg, kW, kH, p);
    return img.at(int(q.x()), int(q.y()));
  };
  EXPECT_TRUE(near_color(px(Vec3(1, 0, 2)), Pixel{255, 0, 0, 255}, 8));
  EXPECT_TRUE(near_color(px(Vec3(0, 0, -1)), Pixel{0, 0, 255, 255}, 8));
  // Edge-on square seen from the side is thin: look at it from above instead.
  cam.eye = Vec3(0, -0.01, 10);
  cam.target = Vec3(0, 0, 0);
  cam.up = Vec3::UnitY();
  spec.lines.clear();
  spec.points.clear();
  ASSERT_TRUE(render_scene(spec, cam, opt, &img).ok());
  const Pixel bg = background_pixel(opt);
  const Pixel g = px(Vec3(-2.5, 0, 0)), f = px(Vec3(2.5, 0, 0));
  EXPECT_LT(f.r, 40);  // final pose solid black (ambient-lit black stays black)
  EXPECT_LT(g.r, bg.r - 30);  // ghost darkens the background...
  EXPECT_GT(g.r, f.r + 60);   // ...but is clearly see-through
}

TEST(Scene, AutoCameraKeepsEverythingInView) {
  SceneSpec spec;
  spec.world.obstacles.push_back(make_box(Vec3(15, 0, 3), Vec3(1, 16, 6)));
  spec.world.obstacles.push_back(make_sphere(Vec3(34, 2.5, 2), 1.5));
  spec.world.obstacles.push_back(make_box(Vec3(7, -12, 1), Vec3(2, 2, 2), 0.5));
  Polyline3 l;
  for (int i = 0; i <= 40; ++i) l.points.emplace_back(i, 5.0 * std::sin(i / 6.0), 2.0);
  spec.lines.push_back(l);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vec3(40, 0, 2);
  spec.vehicle_poses.push_back(X);
  for (double aspect : {4.0 / 3.0, 1.0, 2.0, 0.6}) {
    const int w = 400, h = static_cast<int>(400 / aspect);
    const Camera cam = auto_camera(spec, static_cast<double>(w) / h);
    ASSERT_TRUE(validate_camera(cam).ok());
    EXPECT_GT(cam.eye.z(), cam.target.z());  // elevated
    std::vector<Vec3> pts(l.points);
    for (const Shape& s : spec.world.obstacles) {
      Vec3 lo, hi;
      ASSERT_TRUE(shape_world_aabb(s, &lo, &hi));
      for (int i = 0; i < 8; ++i) pts.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    }
    pts.push_back(X.translation());
    double xmin = 1e9, xmax = -1e9;
    for (const Vec3& p : pts) {
      const Vec2 q = pinhole(cam.eye, cam.target, cam.up, cam.fov_y_deg, w, h, p);
      EXPECT_GE(q.x(), 0.0);
      EXPECT_LE(q.x(), w);
      EXPECT_GE(q.y(), 0.0);
      EXPECT_LE(q.y(), h);
      xmin = std::min(xmin, q.x());
      xmax = std::max(xmax, q.x());
    }
    // ...and does not waste the frame: the content spans most of one axis.
    EXPECT_GT(xmax - xmin, 0.5 * w);
  }
  // Empty scene: still a valid camera.
  EXPECT_TRUE(validate_camera(auto_camera(SceneSpec{}, 4.0 / 3.0)).ok());
  EXPECT_TRUE(validate_camera(auto_camera(SceneSpec{}, std::nan(""))).ok());
}

TEST(Scene, EmptyWorldWithGroundShowsAGrid) {
  SceneSpec spec;  // ground only
  SceneRenderOptions opt = plain_options(1);
  Image img;
  ASSERT_TRUE(render_scene(spec, auto_camera(spec, double(kW) / kH), opt, &img).ok());
  const Pixel bg = background_pixel(opt);
  int ground = 0, dark = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const Pixel p = img.at(x, y);
      if (!near_color(p, bg, 3)) ++ground;
      if (p.r < 200) ++dark;  // grid lines are darker than the ground
    }
  }
  EXPECT_GT(ground, kW * kH / 3);
  EXPECT_GT(dark, 200);
}

TEST(Scene, DegenerateInputsStillRender) {
  SceneSpec spec;
  spec.world.ground = false;
  Polyline3 empty, one, nan_line;
  one.points = {Vec3(1, 1, 1)};
  nan_line.points = {Vec3(0, 0, 0), Vec3(std::nan(""), 0, 0), Vec3(1, 0, 0)};
  spec.lines = {empty, one, nan_line};
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation() = Vec3(std::nan(""), 0, 0);
  spec.vehicle_poses = {bad};
  spec.points = {Vec3(std::nan(""), 1, 1)};
  Image img;
  const Camera cam = auto_camera(spec, double(kW) / kH);
  ASSERT_TRUE(validate_camera(cam).ok());
  const Status st = render_scene(spec, cam, plain_options(1), &img);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(img.width, kW);
  // One point only, no ground, no obstacles.
  SceneSpec dot;
  dot.world.ground = false;
  dot.lines = {one};
  ASSERT_TRUE(render_scene(dot, auto_camera(dot, double(kW) / kH), plain_options(2), &img).ok());
}

TEST(Scene, InvalidInputsReturnErrors) {
  SceneSpec spec;
  Image img;
  Camera cam;
  cam.target = cam.eye;
  EXPECT_FALSE(render_scene(spec, cam, plain_options(1), &img).ok());
  cam = Camera{};
  cam.fov_y_deg = 0;
  EXPECT_FALSE(render_scene(spec, cam, plain_options(1), &img).ok());
  cam = Camera{};
  cam.up = cam.target - cam.eye;
  EXPECT_FALSE(render_scene(spec, cam, plain_options(1), &img).ok());
  SceneRenderOptions o = plain_options(1);
  o.width = 0;
  EXPECT_FALSE(render_scene(spec, Camera{}, o, &img).ok());
  EXPECT_FALSE(render_scene(spec, Camera{}, plain_options(1), nullptr).ok());
  Shape m;
  m.kind = Shape::Kind::kMesh;
  m.source = "broken.stl";
  m.mesh.vertices_m = {Eigen::Vector3f(0, 0, 0)};
  m.mesh.triangles = {Eigen::Vector3i(0, 0, 5)};
  spec.world.obstacles = {make_box(Vec3::Zero(), Vec3::Ones()), m};
  const Status st = render_scene(spec, Camera{}, plain_options(1), &img);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("obstacle 1"), std::string::npos) << st.message;
  EXPECT_NE(st.message.find("broken.stl"), std::string::npos) << st.message;
  EXPECT_FALSE(write_scene_png("/nonexistent/dir/scene.png", SceneSpec{}, plain_options(1)).ok());
}

TEST(Scene, DefaultSizePngDecodes) {
  SceneSpec spec;
  spec.world.obstacles.push_back(make_box(Vec3(5, 0, 1), Vec3(1, 6, 2)));
  Shape cyl;
  cyl.kind = Shape::Kind::kCylinder;
  cyl.radius_m = 0.5;
  cyl.height_m = 4;
  cyl.X_WS.translation() = Vec3(9, 2, 2);
  spec.world.obstacles.push_back(cyl);
  Polyline3 l;
  l.points = {Vec3(0, 0, 1.5), Vec3(12, 0, 1.5)};
  l.dashed = true;
  spec.lines.push_back(l);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vec3(2, 0, 1.5);
  spec.vehicle_poses.push_back(X);
  spec.title = "test scene";
  const std::string path = temp_path("scene.png");
  const auto t0 = std::chrono::steady_clock::now();
  const Status st = write_scene_png(path, spec, SceneRenderOptions{});
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(st.ok()) << st.message;
  std::printf("1600x1200 scene (supersample 2) rendered + written in %.0f ms\n", ms);
  Image img;
  ASSERT_TRUE(read_png(path, &img).ok());
  EXPECT_EQ(img.width, 1600);
  EXPECT_EQ(img.height, 1200);
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) ASSERT_EQ(img.rgba[i], 255);
  std::remove(path.c_str());
}

TEST(GlContext, CreatesAndRejectsBadSizes) {
  std::unique_ptr<GlContext> ctx;
  ASSERT_TRUE(create_offscreen_context(64, 32, &ctx).ok());
  EXPECT_EQ(ctx->width(), 64);
  EXPECT_EQ(ctx->height(), 32);
  EXPECT_TRUE(ctx->make_current().ok());
  EXPECT_NE(ctx->description().find("osmesa"), std::string::npos);
  std::unique_ptr<GlContext> bad;
  EXPECT_FALSE(create_offscreen_context(0, 10, &bad).ok());
  EXPECT_FALSE(create_offscreen_context(10, 10, nullptr).ok());
  EXPECT_FALSE(create_osmesa_context(100000, 10, &bad).ok());
}

TEST(Camera, ProjectToPixelMatchesPinhole) {
  Camera cam;
  cam.eye = Vec3(-5, 2, 3);
  cam.target = Vec3(1, 0, 0.5);
  cam.fov_y_deg = 55;
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(2, 1, 1), Vec3(1, -2, 3)}) {
    Vec2 q;
    ASSERT_TRUE(project_to_pixel(cam, 640, 360, p, &q));
    const Vec2 r = pinhole(cam.eye, cam.target, cam.up, cam.fov_y_deg, 640, 360, p);
    EXPECT_NEAR(q.x(), r.x(), 1e-9);
    EXPECT_NEAR(q.y(), r.y(), 1e-9);
  }
  Vec2 q;
  EXPECT_FALSE(project_to_pixel(cam, 640, 360, Vec3(-10, 3, 4), &q));  // behind the eye
  Vec2 c;
  ASSERT_TRUE(project_to_pixel(cam, 640, 360, cam.target, &c));
  EXPECT_NEAR(c.x(), 320, 1e-9);
  EXPECT_NEAR(c.y(), 180, 1e-9);
}

}  // namespace
}  // namespace apfsim::render
