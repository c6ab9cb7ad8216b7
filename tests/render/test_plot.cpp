#include "render/plot.hpp"
#include "render_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace apfsim::render {
namespace {

using testing::near_color;
using testing::PixelNear;
using testing::temp_path;

Shape box(const Vec2& c, const Vec2& size, double yaw) {
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.box_size_m = Vec3(size.x(), size.y(), 3.0);
  s.X_WS.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  s.X_WS.translation() = Vec3(c.x(), c.y(), 1.5);
  return s;
}

Shape cylinder(const Vec2& c, double r) {
  Shape s;
  s.kind = Shape::Kind::kCylinder;
  s.radius_m = r;
  s.height_m = 4;
  s.X_WS.translation() = Vec3(c.x(), c.y(), 2);
  return s;
}

XyPlotSpec sample_xy() {
  XyPlotSpec s;
  s.title = "s1_wall — modified — reached_goal";
  s.world.obstacles.push_back(box(Vec2(10, -4), Vec2(6, 1), kPi / 4));
  s.world.obstacles.push_back(cylinder(Vec2(4, -6), 1.5));
  for (int i = 0; i <= 100; ++i) {
    s.planned.emplace_back(0.2 * i, 0.0);
    s.flown.emplace_back(0.2 * i, 5.0);
    s.flown_active.push_back(i < 50 ? 1 : 0);
  }
  s.start = Vec2(0, 0);
  s.goal = Vec2(20, 0);
  return s;
}

Pixel px(const Image& img, const PlotFrame& f, const Vec2& d) {
  const Vec2 p = f.to_pixel(d);
  return img.at(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())));
}

TEST(PlotFrame, MappingIsConsistent) {
  PlotFrame f;
  f.left_px = 100;
  f.top_px = 50;
  f.width_px = 800;
  f.height_px = 400;
  f.x_min = -10;
  f.x_max = 10;
  f.y_min = 0;
  f.y_max = 5;
  EXPECT_TRUE(f.to_pixel(Vec2(-10, 5)).isApprox(Vec2(100, 50)));
  EXPECT_TRUE(f.to_pixel(Vec2(10, 0)).isApprox(Vec2(900, 450)));
  EXPECT_TRUE(f.to_pixel(Vec2(0, 2.5)).isApprox(Vec2(500, 250)));
  const Vec2 q(321.5, 123.25);
  EXPECT_TRUE(f.to_pixel(f.to_data(q)).isApprox(q));
  EXPECT_TRUE(f.contains_pixel(Vec2(500, 250)));
  EXPECT_FALSE(f.contains_pixel(Vec2(50, 250)));
}

TEST(XyPlot, MarkersLandOnTheMappedPixelWithEqualAspect) {
  XyPlotSpec s = sample_xy();
  const Rgba magenta{1.f, 0.f, 1.f, 1.f}, cyan{0.f, 1.f, 1.f, 1.f};
  const std::vector<Vec2> spots = {Vec2(2.3, 8.1), Vec2(17.7, -7.9), Vec2(-1.3, -2.2)};
  for (const Vec2& p : spots) s.markers.push_back(XyMarker{p, magenta, 6.0, ""});
  s.markers.push_back(XyMarker{Vec2(12.0, 2.0), cyan, 4.0, "probe"});
  Image img;
  PlotFrame f;
  const Status st = render_xy_plot(s, PlotOptions{}, &img, &f);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(img.width, 1600);
  ASSERT_EQ(img.height, 1200);
  EXPECT_NEAR(f.px_per_unit_x(), f.px_per_unit_y(), 1e-9);
  for (const Vec2& p : spots) {
    const Vec2 q = f.to_pixel(p);
    ASSERT_TRUE(f.contains_pixel(q));
    EXPECT_TRUE(PixelNear(img, int(q.x()), int(q.y()), Pixel{255, 0, 255, 255}, 2)) << p.transpose();
    // Just outside the 6 px marker radius it is not magenta any more.
    EXPECT_FALSE(near_color(img.at(int(q.x()) + 9, int(q.y())), Pixel{255, 0, 255, 255}, 40));
  }
  EXPECT_TRUE(near_color(px(img, f, Vec2(12.0, 2.0)), Pixel{0, 255, 255, 255}, 2));
  // Up is +y: a point with larger y is higher on the image.
  EXPECT_LT(f.to_pixel(Vec2(0, 5)).y(), f.to_pixel(Vec2(0, 0)).y());
  EXPECT_LT(f.to_pixel(Vec2(0, 0)).x(), f.to_pixel(Vec2(5, 0)).x());
  // Everything is inside the shown range.
  EXPECT_LE(f.x_min, -1.3);
  EXPECT_GE(f.x_max, 20.0);
  EXPECT_LE(f.y_min, -7.9);
  EXPECT_GE(f.y_max, 8.1);
}

TEST(XyPlot, FootprintsPathsAndMarkersHaveTheirColours) {
  const XyPlotSpec s = sample_xy();
  Image img;
  PlotFrame f;
  ASSERT_TRUE(render_xy_plot(s, PlotOptions{}, &img, &f).ok());
  const Pixel obstacle = px(img, f, Vec2(4, -6));  // cylinder centre
  EXPECT_LT(obstacle.r, 200);
  EXPECT_NEAR(obstacle.r, obstacle.g, 12);  // grey fill
  // Rotated box: inside along its long (45 deg) axis, outside along world x.
  const Vec2 c(10, -4), along(std::cos(kPi / 4), std::sin(kPi / 4));
  EXPECT_TRUE(near_color(px(img, f, c + 2.5 * along), obstacle, 3));
  // (Probes avoid the grid lines at multiples of the tick step.)
  for (const Vec2& out : {Vec2(c + 2.3 * Vec2(along.x(), -along.y())), Vec2(c + Vec2(2.3, 0.1))}) {
    const Pixel p = px(img, f, out);
    EXPECT_FALSE(near_color(p, obstacle, 10)) << out.transpose();
    EXPECT_GT(p.r, 215) << out.transpose();
  }
  // Flown path: active half in the highlight colour (red), the rest blue.
  const Pixel act = px(img, f, Vec2(4.1, 5.0)), inact = px(img, f, Vec2(15.1, 5.0));
  EXPECT_GT(act.r, 180);
  EXPECT_LT(act.b, 80);
  EXPECT_GT(inact.b, 150);
  EXPECT_LT(inact.r, 80);
  // Start (green circle) and goal (yellow star) at their mapped pixels.
  const Pixel start = px(img, f, s.start), goal = px(img, f, s.goal);
  EXPECT_GT(start.g, 140);
  EXPECT_LT(start.r, 80);
  EXPECT_GT(goal.r, 200);
  EXPECT_GT(goal.g, 150);
  EXPECT_LT(goal.b, 60);
  // Plot-area background away from everything is white; margin too.
  EXPECT_TRUE(near_color(img.at(5, 600), Pixel{255, 255, 255, 255}, 0));
}

// Swept footprints (moving obstacles): one faint, uniform fill where any of
// them lies, between the white background and the obstacle grey; overlaps
// are not darker (their union is filled once).
TEST(XyPlot, SweptFootprintsAreOneFaintUniformFill) {
  XyPlotSpec s = sample_xy();
  for (int i = 0; i <= 20; ++i) s.swept.obstacles.push_back(cylinder(Vec2(16.0, -8.0 + 0.2 * i), 1.0));
  Image img;
  PlotFrame f;
  ASSERT_TRUE(render_xy_plot(s, PlotOptions{}, &img, &f).ok());
  const Pixel obstacle = px(img, f, Vec2(4, -6));
  const Pixel one = px(img, f, Vec2(16.0, -8.9));    // inside the first footprint only
  const Pixel many = px(img, f, Vec2(16.1, -5.9));   // inside about ten of them
  const Pixel outside = px(img, f, Vec2(18.1, -5.9));
  EXPECT_TRUE(near_color(one, many, 1));
  EXPECT_LT(one.r, 250);
  EXPECT_GT(one.r, obstacle.r + 20);
  EXPECT_GT(outside.r, 250);
}

TEST(XyPlot, PlannedIsDashed) {
  XyPlotSpec s;
  for (int i = 0; i <= 200; ++i) s.planned.emplace_back(0.1 * i, 0.0);
  s.show_start_goal = false;
  Image img;
  PlotFrame f;
  ASSERT_TRUE(render_xy_plot(s, PlotOptions{}, &img, &f).ok());
  const int y = int(f.to_pixel(Vec2(0, 0)).y());
  const int x0 = int(f.to_pixel(Vec2(2, 0)).x()), x1 = int(f.to_pixel(Vec2(18, 0)).x());
  int dark = 0, light = 0;
  for (int x = x0; x < x1; ++x) {
    if (img.at(x, y).r < 100) ++dark;
    else if (img.at(x, y).r > 200) ++light;
  }
  EXPECT_GT(dark, (x1 - x0) / 4);
  EXPECT_GT(light, (x1 - x0) / 5);
}

TEST(ComparePlot, EachPathHasItsColour) {
  ComparePlotSpec c;
  c.title = "compare";
  c.world.obstacles.push_back(box(Vec2(10, 0), Vec2(1, 8), 0));
  XyPath a, b;
  a.label = "modified";
  b.label = "conventional";
  for (int i = 0; i <= 100; ++i) {
    a.points.emplace_back(0.2 * i, 6.0);
    b.points.emplace_back(0.09 * i, -0.0);
  }
  a.active.assign(101, 0);
  for (int i = 20; i < 40; ++i) a.active[std::size_t(i)] = 1;
  b.color = Rgba{0.f, 0.8f, 0.f, 1.f};
  c.paths = {a, b};
  c.start = Vec2(0, 0);
  c.goal = Vec2(20, 0);
  Image img;
  PlotFrame f;
  ASSERT_TRUE(render_compare_plot(c, PlotOptions{}, &img, &f).ok());
  const Pixel pa = px(img, f, Vec2(15.05, 6.0)), pb = px(img, f, Vec2(5.05, 0.0));
  EXPECT_GT(pa.b, 150);  // palette 0 is blue
  EXPECT_LT(pa.r, 80);
  EXPECT_TRUE(near_color(pb, Pixel{0, 204, 0, 255}, 3));
  // Active halo: just beside the active stretch the colour is a light tint,
  // beside an inactive stretch it is white.
  const double off = 4.0 / f.px_per_unit_y();  // path half-width 1.75 px, halo 5.6 px
  const Pixel halo = px(img, f, Vec2(6.3, 6.0 + off)), none = px(img, f, Vec2(15.3, 6.0 + off));
  EXPECT_LT(halo.r, 245);
  EXPECT_TRUE(near_color(none, Pixel{255, 255, 255, 255}, 3));
}

TEST(ForcePlot, MappingThresholdAndShading) {
  ForcePlotSpec s;
  s.title = "forces";
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.1 * i;
    s.t_s.push_back(t);
    s.fx.push_back(-std::sin(t));
    s.fy.push_back(0.5 * std::cos(t));
    s.fmag.push_back(std::hypot(s.fx.back(), s.fy.back()));
    s.active.push_back(t >= 5.0 && t < 10.0 ? 1 : 0);
  }
  s.f_threshold = 0.8;
  Image img;
  PlotFrame f;
  ASSERT_TRUE(render_force_plot(s, PlotOptions{}, &img, &f).ok());
  EXPECT_NEAR(f.x_min, 0.0, 1e-12);
  EXPECT_NEAR(f.x_max, 20.0, 1e-12);
  EXPECT_LE(f.y_min, -1.0);
  EXPECT_GE(f.y_max, 1.0);
  // Threshold: a dashed red line along y = 0.8.
  const int ty = int(std::floor(f.to_pixel(Vec2(0, 0.8)).y()));
  int red = 0;
  for (int x = int(f.left_px) + 5; x < int(f.left_px + f.width_px) - 5; ++x) {
    const Pixel p = img.at(x, ty);
    if (p.r > 180 && p.g < 90 && p.b < 90) ++red;
  }
  EXPECT_GT(red, int(f.width_px) / 5);
  // Shading: inside the active interval the background is tinted orange,
  // outside it is white (probe away from the curves, at y = -0.9 where
  // only fx gets near, at t where fx is positive).
  const Pixel in = px(img, f, Vec2(7.0, -0.95)), out = px(img, f, Vec2(13.5, -0.95));
  EXPECT_GT(in.r, 240);
  EXPECT_LT(in.b, 230);
  EXPECT_TRUE(near_color(out, Pixel{255, 255, 255, 255}, 3));
  // Curve pixels: |F| (near-black) passes through (t, fmag(t)).
  const double t = 3.0;
  const Pixel onmag = px(img, f, Vec2(t, std::hypot(std::sin(t), 0.5 * std::cos(t))));
  EXPECT_LT(onmag.r, 90);
}

TEST(Plots, PngsDecodeWithTheRequestedSize) {
  const XyPlotSpec xy = sample_xy();
  ForcePlotSpec fp;
  fp.t_s = {0, 1, 2};
  fp.fx = {0, 1, 0};
  fp.fy = {0, -1, 0};
  fp.fmag = {0, 1.4, 0};
  fp.active = {0, 1, 0};
  fp.f_threshold = 0.5;
  ComparePlotSpec cp;
  cp.world = xy.world;
  cp.paths.push_back(XyPath{"a", xy.flown, {}, std::nullopt, false, 3.5f});
  for (const auto& size : {std::pair<int, int>{1600, 1200}, {800, 600}, {640, 900}}) {
    PlotOptions o;
    o.width = size.first;
    o.height = size.second;
    const std::string p1 = temp_path("xy.png"), p2 = temp_path("forces.png"), p3 = temp_path("compare.png");
    ASSERT_TRUE(write_xy_plot_png(p1, xy, o).ok());
    ASSERT_TRUE(write_force_plot_png(p2, fp, o).ok());
    ASSERT_TRUE(write_compare_plot_png(p3, cp, o).ok());
    for (const auto& p : {p1, p2, p3}) {
      Image img;
      const Status st = read_png(p, &img);
      ASSERT_TRUE(st.ok()) << st.message;
      EXPECT_EQ(img.width, size.first);
      EXPECT_EQ(img.height, size.second);
      std::remove(p.c_str());
    }
  }
}

bool frame_finite(const PlotFrame& f) {
  return std::isfinite(f.left_px) && std::isfinite(f.top_px) && std::isfinite(f.width_px) && f.width_px > 0 &&
         std::isfinite(f.height_px) && f.height_px > 0 && std::isfinite(f.x_min) && std::isfinite(f.x_max) &&
         f.x_max > f.x_min && std::isfinite(f.y_min) && std::isfinite(f.y_max) && f.y_max > f.y_min;
}

TEST(Plots, DegenerateInputsGiveValidImages) {
  const double nan = std::nan("");
  std::vector<XyPlotSpec> xys(5);
  xys[1].flown = {Vec2(3, 4)};  // one point
  xys[1].flown_active = {1};
  xys[2].flown = {Vec2(nan, 1), Vec2(1, nan), Vec2(2, 2), Vec2(2, 2)};
  xys[2].flown_active = {1, 1, 1, 1, 1, 1, 1};  // longer than the path
  xys[2].start = Vec2(nan, nan);
  xys[3].world.obstacles.push_back(Shape{});  // default box only
  xys[3].show_start_goal = false;
  xys[4].planned = {Vec2(1e6, 1e6), Vec2(1e6 + 1e-9, 1e6)};
  for (std::size_t i = 0; i < xys.size(); ++i) {
    Image img;
    PlotFrame f;
    const Status st = render_xy_plot(xys[i], PlotOptions{}, &img, &f);
    ASSERT_TRUE(st.ok()) << i << ": " << st.message;
    EXPECT_EQ(img.width, 1600);
    EXPECT_TRUE(frame_finite(f)) << i;
  }
  // The single flown point is visible as a dot.
  {
    Image img;
    PlotFrame f;
    ASSERT_TRUE(render_xy_plot(xys[1], PlotOptions{}, &img, &f).ok());
    const Pixel p = px(img, f, Vec2(3, 4));
    EXPECT_FALSE(near_color(p, Pixel{255, 255, 255, 255}, 30));
  }
  std::vector<ForcePlotSpec> fps(5);
  fps[1].t_s = {1.0};  // one sample
  fps[1].fx = {0.3};
  fps[1].fy = {0.1};
  fps[1].fmag = {0.4};
  fps[1].active = {1};
  fps[2].t_s = {0, 1, 2, 3};  // ragged, non-finite
  fps[2].fx = {nan, 1};
  fps[2].fmag = {0, std::numeric_limits<double>::infinity(), 2, 3, 4, 5};
  fps[2].active = {1, 1};
  fps[2].f_threshold = nan;
  fps[3].t_s = {2, 2, 2};  // zero-length time span
  fps[3].fx = {0, 0, 0};
  fps[4].t_s = {nan, nan};
  for (std::size_t i = 0; i < fps.size(); ++i) {
    Image img;
    PlotFrame f;
    const Status st = render_force_plot(fps[i], PlotOptions{}, &img, &f);
    ASSERT_TRUE(st.ok()) << i << ": " << st.message;
    EXPECT_EQ(img.height, 1200);
    EXPECT_TRUE(frame_finite(f)) << i;
  }
  ComparePlotSpec empty;
  Image img;
  PlotFrame f;
  ASSERT_TRUE(render_compare_plot(empty, PlotOptions{}, &img, &f).ok());
  EXPECT_TRUE(frame_finite(f));
  // Tiny canvas still works.
  PlotOptions tiny;
  tiny.width = 120;
  tiny.height = 90;
  ASSERT_TRUE(render_xy_plot(sample_xy(), tiny, &img, &f).ok());
  EXPECT_EQ(img.width, 120);
}

TEST(Plots, InvalidOptionsReturnErrors) {
  Image img;
  PlotOptions o;
  o.width = 0;
  EXPECT_FALSE(render_xy_plot(XyPlotSpec{}, o, &img).ok());
  EXPECT_FALSE(render_force_plot(ForcePlotSpec{}, o, &img).ok());
  EXPECT_FALSE(render_compare_plot(ComparePlotSpec{}, PlotOptions{}, nullptr).ok());
  EXPECT_FALSE(write_xy_plot_png("/nonexistent/dir/xy.png", XyPlotSpec{}, PlotOptions{}).ok());
}

TEST(Ticks, NiceTicksAndLabels) {
  EXPECT_EQ(nice_ticks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(nice_ticks(-0.3, 1.05, 5), (std::vector<double>{-0.25, 0.0, 0.25, 0.5, 0.75, 1.0}));
  const auto t = nice_ticks(-17.3, 43.9, 6);
  ASSERT_GE(t.size(), 4u);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 10.0);
  EXPECT_TRUE(nice_ticks(1, 1, 5).empty());
  EXPECT_TRUE(nice_ticks(0, std::nan(""), 5).empty());
  EXPECT_EQ(format_tick(-0.0, 1.0), "0");
  EXPECT_EQ(format_tick(-1e-17, 0.5), "0.0");
  EXPECT_EQ(format_tick(0.25, 0.25), "0.25");
  EXPECT_EQ(format_tick(10, 5), "10");
  EXPECT_EQ(format_tick(-2.5, 2.5), "\xE2\x88\x92" "2.5");
}

}  // namespace
}  // namespace apfsim::render
