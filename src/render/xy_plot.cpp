// The X-Y path plot (paper Figs. 3, 5-7) and the multi-path comparison over
// the same obstacles: both become one XyScene (layers of polylines, obstacle
// footprints, start, goal, waypoints, markers) drawn by render_xy_scene().
#include "render/plot.hpp"

#include "render/cairo_util.hpp"
#include "render/chart.hpp"
#include "render/tessellate.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace apfsim::render {

using namespace detail;  // the chart toolkit (render/chart.hpp)
using detail::set_color;

namespace {

struct XyLayer {
  std::vector<Vec2> pts;
  std::vector<std::uint8_t> mask;
  bool use_mask = false;
  Rgba color;
  double width = 3.0;  // at k = 1
  Stroke stroke = Stroke::kSolid;
};

struct XyScene {
  std::string title;
  const WorldGeometry* world = nullptr;
  const WorldGeometry* swept = nullptr;  // may be null
  std::string obstacle_label = "obstacle", swept_label;
  std::vector<XyLayer> layers;
  std::vector<LegendEntry> legend;  // path entries (obstacles/start/goal added later)
  Vec2 start = Vec2::Zero(), goal = Vec2::Zero();
  bool show_start_goal = true;
  std::vector<Vec2> waypoints;
  std::vector<XyMarker> markers;
};

using Polygons = std::vector<std::vector<Vec2>>;

// Data range shown, padded.
struct DataBox {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
};

const Rgba kObstacleFill{0.66f, 0.67f, 0.71f, 1.f};
const Rgba kObstacleEdge{0.33f, 0.34f, 0.40f, 1.f};
const Rgba kSwept{0.66f, 0.67f, 0.71f, 0.32f};
const Rgba kPlanned{0.15f, 0.15f, 0.17f, 1.f};
const Rgba kReplanned{0.05f, 0.55f, 0.35f, 1.f};
const Rgba kFlown{0.10f, 0.36f, 0.82f, 1.f};
const Rgba kActive{0.90f, 0.22f, 0.08f, 1.f};
const Rgba kStart{0.10f, 0.68f, 0.22f, 1.f};
const Rgba kStartEdge{0.05f, 0.25f, 0.08f, 1.f};
const Rgba kGoal{0.95f, 0.75f, 0.05f, 1.f};
const Rgba kGoalEdge{0.45f, 0.3f, 0.0f, 1.f};
const Rgba kWaypoint{1.f, 1.f, 1.f, 1.f};

Polygons world_footprints(const WorldGeometry& world) {
  Polygons polys;
  for (const Shape& sh : world.obstacles) {
    for (auto& p : shape_footprint_xy(sh)) polys.push_back(std::move(p));
  }
  return polys;
}

// Bounds of everything drawn (a 10 m square when empty), padded.
DataBox data_box(const XyScene& sc, const Polygons& polys) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto add = [&](const Vec2& p) {
    if (!p.allFinite()) return;
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  };
  for (const auto& poly : polys) for (const Vec2& p : poly) add(p);
  for (const auto& l : sc.layers) for (const Vec2& p : l.pts) add(p);
  if (sc.show_start_goal) {
    add(sc.start);
    add(sc.goal);
  }
  for (const Vec2& p : sc.waypoints) add(p);
  for (const auto& m : sc.markers) add(m.p);
  if (!(x0 <= x1)) {
    x0 = -5;
    x1 = 5;
    y0 = -5;
    y1 = 5;
  }
  const double ext = std::max({x1 - x0, y1 - y0, 1.0});
  const double pad = std::max(0.5, 0.06 * ext);
  return DataBox{x0 - pad, x1 + pad, y0 - pad, y1 + pad};
}

// Layout with equal aspect: two passes so the left margin fits the labels.
Axes layout_equal_aspect(cairo_t* cr, const Style& st, const PlotOptions& opt, bool has_title, const DataBox& b) {
  Axes a;
  PlotFrame& f = a.f;
  a.ylw = 3.0 * st.tick_fs;
  for (int pass = 0; pass < 2; ++pass) {
    place_plot_area(st, opt, a.ylw, has_title, &f);
    const double scale = std::min(f.width_px / (b.x1 - b.x0), f.height_px / (b.y1 - b.y0));
    const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
    f.x_min = cx - 0.5 * f.width_px / scale;
    f.x_max = cx + 0.5 * f.width_px / scale;
    f.y_min = cy - 0.5 * f.height_px / scale;
    f.y_max = cy + 0.5 * f.height_px / scale;
    // Same tick step on both axes (equal aspect).
    const int tx = tick_target(f.width_px, st.k, 150.0), ty = tick_target(f.height_px, st.k, 110.0);
    a.xt = nice_ticks(f.x_min, f.x_max, tx);
    a.yt = nice_ticks(f.y_min, f.y_max, ty);
    if (a.xt.size() >= 2 && a.yt.size() >= 2) {
      const double step = std::max(a.xt[1] - a.xt[0], a.yt[1] - a.yt[0]);
      a.xt = nice_ticks(f.x_min, f.x_max, std::max(2, static_cast<int>((f.x_max - f.x_min) / step)));
      a.yt = nice_ticks(f.y_min, f.y_max, std::max(2, static_cast<int>((f.y_max - f.y_min) / step)));
    }
    a.ylw = max_tick_label_width(cr, a.yt, st);
  }
  return a;
}

void append_polygon_path(cairo_t* cr, const PlotFrame& f, const std::vector<Vec2>& poly) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 p = f.to_pixel(poly[i]);
    if (i == 0) cairo_move_to(cr, p.x(), p.y());
    else cairo_line_to(cr, p.x(), p.y());
  }
  cairo_close_path(cr);
}

// The swept footprints as one faint fill (non-zero winding: their union,
// uniformly translucent).
void draw_swept(cairo_t* cr, const PlotFrame& f, const Polygons& swept) {
  if (swept.empty()) return;
  cairo_new_path(cr);
  for (const auto& poly : swept) append_polygon_path(cr, f, poly);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  set_color(cr, kSwept);
  cairo_fill(cr);
}

// Filled footprints (non-zero winding), then the outlines of the convex
// (primitive) footprints; mesh triangles unstroked.
void draw_obstacles(cairo_t* cr, const Style& st, const PlotFrame& f, const Polygons& polys,
                    const WorldGeometry& world) {
  if (polys.empty()) return;
  cairo_new_path(cr);
  for (const auto& poly : polys) append_polygon_path(cr, f, poly);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  set_color(cr, kObstacleFill);
  cairo_fill(cr);
  cairo_new_path(cr);
  for (const Shape& sh : world.obstacles) {
    if (sh.kind == Shape::Kind::kMesh) continue;
    for (const auto& poly : shape_footprint_xy(sh)) append_polygon_path(cr, f, poly);
  }
  set_color(cr, kObstacleEdge);
  cairo_set_line_width(cr, 1.6 * st.line);
  cairo_stroke(cr);
}

// Waypoints, start, goal and the extra markers, on top of the paths.
void draw_symbols(cairo_t* cr, const Style& st, const PlotFrame& f, const XyScene& sc) {
  for (const Vec2& w : sc.waypoints) {
    if (!w.allFinite()) continue;
    const Vec2 p = f.to_pixel(w);
    cairo_new_path(cr);
    draw_symbol(cr, LegendEntry::Kind::kSquare, p.x(), p.y(), 7 * st.k, kWaypoint, kPlanned, 2.0 * st.line);
  }
  if (sc.show_start_goal) {
    if (sc.start.allFinite()) {
      const Vec2 p = f.to_pixel(sc.start);
      cairo_new_path(cr);
      draw_symbol(cr, LegendEntry::Kind::kCircle, p.x(), p.y(), 11 * st.k, kStart, kStartEdge, 2.0 * st.line);
    }
    if (sc.goal.allFinite()) {
      const Vec2 p = f.to_pixel(sc.goal);
      cairo_new_path(cr);
      draw_symbol(cr, LegendEntry::Kind::kStar, p.x(), p.y(), 13 * st.k, kGoal, kGoalEdge, 2.0 * st.line);
    }
  }
  for (const XyMarker& m : sc.markers) {
    if (!m.p.allFinite()) continue;
    const Vec2 p = f.to_pixel(m.p);
    cairo_new_path(cr);
    cairo_arc(cr, p.x(), p.y(), std::max(0.5, m.radius_px), 0, 2 * kPi);
    set_color(cr, m.color);
    cairo_fill(cr);
  }
}

// Obstacles, paths and symbols, clipped to the plot area.
void draw_data(cairo_t* cr, const Style& st, const PlotFrame& f, const XyScene& sc, const Polygons& polys,
               const Polygons& swept) {
  cairo_save(cr);
  cairo_rectangle(cr, f.left_px, f.top_px, f.width_px, f.height_px);
  cairo_clip(cr);
  draw_swept(cr, f, swept);
  draw_obstacles(cr, st, f, polys, *sc.world);
  for (const XyLayer& l : sc.layers) {
    stroke_polyline(cr, f, l.pts, l.use_mask ? &l.mask : nullptr, l.color, l.width * st.k, l.stroke);
  }
  draw_symbols(cr, st, f, sc);
  cairo_restore(cr);
}

std::vector<LegendEntry> legend_entries(const XyScene& sc, const Style& st, bool has_obstacles, bool has_swept) {
  std::vector<LegendEntry> legend;
  if (has_obstacles) legend.push_back({LegendEntry::Kind::kPatch, kObstacleFill, kObstacleEdge, 0, sc.obstacle_label});
  if (has_swept) legend.push_back({LegendEntry::Kind::kPatch, kSwept, kSwept, 0, sc.swept_label});
  for (const auto& e : sc.legend) {
    LegendEntry x = e;
    x.width *= st.k;
    legend.push_back(x);
  }
  if (!sc.waypoints.empty()) legend.push_back({LegendEntry::Kind::kSquare, kWaypoint, kPlanned, 0, "waypoint"});
  if (sc.show_start_goal) {
    legend.push_back({LegendEntry::Kind::kCircle, kStart, kStartEdge, 0, "start"});
    legend.push_back({LegendEntry::Kind::kStar, kGoal, kGoalEdge, 0, "goal"});
  }
  for (const auto& m : sc.markers) {
    if (!m.label.empty()) legend.push_back({LegendEntry::Kind::kCircle, m.color, m.color, 0, m.label});
  }
  return legend;
}

// Obstacle coverage: sample points of a footprint's bounding box that fall
// inside the footprint polygon.
void add_footprint_coverage(const std::vector<Vec2>& poly, const Style& st, const PlotFrame& f,
                            std::vector<Vec2>* occ) {
  if (poly.size() < 3) return;
  Vec2 lo = poly[0], hi = poly[0];
  for (const Vec2& p : poly) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec2 plo = f.to_pixel(Vec2(lo.x(), hi.y())), phi = f.to_pixel(Vec2(hi.x(), lo.y()));
  const double step = std::max(6.0 * st.k, 2.0);
  for (double py = plo.y(); py <= phi.y(); py += step) {
    for (double px = plo.x(); px <= phi.x(); px += step) {
      const Vec2 d = f.to_data(Vec2(px, py));
      bool inside = true;
      for (std::size_t i = 0; i < poly.size() && inside; ++i) {
        const Vec2& a = poly[i];
        const Vec2& c = poly[(i + 1) % poly.size()];
        if ((c.x() - a.x()) * (d.y() - a.y()) - (c.y() - a.y()) * (d.x() - a.x()) < 0) inside = false;
      }
      if (inside) occ->emplace_back(px, py);
    }
  }
}

// Pixels the legend should avoid: path points, obstacle coverage, and start,
// goal and markers weighted heavily.
std::vector<Vec2> legend_occupancy(const XyScene& sc, const Style& st, const PlotFrame& f, const Polygons& polys,
                                   const Polygons& swept) {
  std::vector<Vec2> occ;
  for (const auto& l : sc.layers) for (const Vec2& p : l.pts) if (p.allFinite()) occ.push_back(f.to_pixel(p));
  for (const auto& poly : polys) add_footprint_coverage(poly, st, f, &occ);
  for (const auto& poly : swept) add_footprint_coverage(poly, st, f, &occ);
  if (sc.show_start_goal) {
    for (int i = 0; i < 200; ++i) {
      occ.push_back(f.to_pixel(sc.start));
      occ.push_back(f.to_pixel(sc.goal));
    }
  }
  for (const XyMarker& m : sc.markers) {
    if (m.p.allFinite()) occ.insert(occ.end(), 200, f.to_pixel(m.p));
  }
  return occ;
}

Status render_xy_scene_impl(const XyScene& sc, const PlotOptions& opt, Image* out, PlotFrame* frame_out) {
  if (!out) return Status::Error(Status::Code::kInvalidInput, "plot: null output image");
  Canvas cv;
  Status s = open_canvas(opt, &cv);
  if (!s.ok()) return s;
  cairo_t* cr = cv.cr;
  const Style st = make_style(opt);

  const Polygons polys = world_footprints(*sc.world);
  const Polygons swept = sc.swept ? world_footprints(*sc.swept) : Polygons{};
  Polygons all = polys;
  all.insert(all.end(), swept.begin(), swept.end());
  const Axes a = layout_equal_aspect(cr, st, opt, !sc.title.empty(), data_box(sc, all));
  const PlotFrame& f = a.f;

  draw_title(cr, st, opt, sc.title);
  draw_grid(cr, st, f, a.xt, a.yt);
  draw_data(cr, st, f, sc, polys, swept);
  draw_frame_ticks_labels(cr, st, f, a.xt, a.yt, "x [m]", "y [m]", a.ylw);

  const std::vector<LegendEntry> legend = legend_entries(sc, st, !polys.empty(), !swept.empty());
  if (!legend.empty()) {
    const LegendBox b = measure_legend(cr, st, legend);
    draw_legend(cr, st, legend, place_legend(f, b, 14 * st.k, legend_occupancy(sc, st, f, polys, swept)), b);
  }

  s = close_canvas(&cv, out);
  if (!s.ok()) return s;
  if (frame_out) *frame_out = f;
  return Status::Ok();
}

Status render_xy_scene(const XyScene& sc, const PlotOptions& opt, Image* out, PlotFrame* frame_out) {
  try {
    return render_xy_scene_impl(sc, opt, out, frame_out);
  } catch (const std::exception& e) {
    return Status::Error(Status::Code::kInternal, std::string("plot: ") + e.what());
  }
}

// What the X-Y and the compare plots share: title, world, swept
// footprints, labels and the planned path.
template <class Spec>
XyScene scene_base(const Spec& spec) {
  XyScene sc;
  sc.title = spec.title;
  sc.world = &spec.world;
  sc.swept = &spec.swept;
  sc.obstacle_label = spec.obstacle_label;
  sc.swept_label = spec.swept_label;
  if (!spec.planned.empty()) {
    sc.layers.push_back({spec.planned, {}, false, kPlanned, 2.6, Stroke::kDashed});
    sc.legend.push_back({LegendEntry::Kind::kDashed, kPlanned, kPlanned, 2.6, spec.planned_label});
  }
  for (const std::vector<Vec2>& r : spec.replanned) {
    sc.layers.push_back({r, {}, false, kReplanned, 2.8, Stroke::kDotted});
  }
  if (!spec.replanned.empty()) {
    sc.legend.push_back({LegendEntry::Kind::kDotted, kReplanned, kReplanned, 2.8, spec.replanned_label});
  }
  return sc;
}

template <class Spec>
void scene_symbols(const Spec& spec, XyScene* sc) {
  sc->start = spec.start;
  sc->goal = spec.goal;
  sc->show_start_goal = spec.show_start_goal;
  sc->waypoints = spec.waypoints;
  sc->markers = spec.markers;
}

}  // namespace

Status render_xy_plot(const XyPlotSpec& spec, const PlotOptions& opt, Image* out, PlotFrame* frame) {
  try {
    XyScene sc = scene_base(spec);
    if (!spec.flown.empty()) {
      sc.layers.push_back({spec.flown, {}, false, kFlown, 3.6, Stroke::kSolid});
      sc.legend.push_back({LegendEntry::Kind::kLine, kFlown, kFlown, 3.6, spec.flown_label});
      if (any_true(spec.flown_active)) {
        sc.layers.push_back({spec.flown, spec.flown_active, true, kActive, 3.6, Stroke::kSolid});
        sc.legend.push_back({LegendEntry::Kind::kLine, kActive, kActive, 3.6, spec.flown_label + ", " + spec.active_label});
      }
    }
    scene_symbols(spec, &sc);
    return render_xy_scene(sc, opt, out, frame);
  } catch (const std::exception& e) {
    return Status::Error(Status::Code::kInternal, std::string("plot: ") + e.what());
  }
}

Status render_compare_plot(const ComparePlotSpec& spec, const PlotOptions& opt, Image* out, PlotFrame* frame) {
  try {
    XyScene sc = scene_base(spec);
    bool any_active = false;
    for (std::size_t i = 0; i < spec.paths.size(); ++i) {
      const XyPath& p = spec.paths[i];
      const Rgba c = p.color ? *p.color : palette(i);
      const double w = std::isfinite(p.width_px) && p.width_px > 0 ? p.width_px : 3.5;
      if (any_true(p.active)) {
        any_active = true;
        sc.layers.push_back({p.points, p.active, true, Rgba{c.r, c.g, c.b, 0.28f}, 3.2 * w, Stroke::kSolid});
      }
      sc.layers.push_back({p.points, {}, false, c, w, p.dashed ? Stroke::kDashed : Stroke::kSolid});
      sc.legend.push_back({p.dashed ? LegendEntry::Kind::kDashed : LegendEntry::Kind::kLine, c, c, w,
                           p.label.empty() ? "path " + std::to_string(i + 1) : p.label});
    }
    if (any_active) {
      sc.legend.push_back({LegendEntry::Kind::kHalo, Rgba{0.3f, 0.3f, 0.3f, 0.28f}, Rgba{}, 10.0, "APF active"});
    }
    scene_symbols(spec, &sc);
    return render_xy_scene(sc, opt, out, frame);
  } catch (const std::exception& e) {
    return Status::Error(Status::Code::kInternal, std::string("plot: ") + e.what());
  }
}

// ---------------------------------------------------------------- PNG

Status write_xy_plot_png(const std::string& path, const XyPlotSpec& spec, const PlotOptions& opt, PlotFrame* frame) {
  Image img;
  Status s = render_xy_plot(spec, opt, &img, frame);
  return s.ok() ? write_png(path, img) : s;
}

Status write_compare_plot_png(const std::string& path, const ComparePlotSpec& spec, const PlotOptions& opt,
                              PlotFrame* frame) {
  Image img;
  Status s = render_compare_plot(spec, opt, &img, frame);
  return s.ok() ? write_png(path, img) : s;
}

}  // namespace apfsim::render
