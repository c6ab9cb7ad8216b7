#include "render/plot.hpp"

#include "render/cairo_util.hpp"
#include "render/chart.hpp"
#include "render/tessellate.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace apfsim::render {

using namespace detail;  // the chart toolkit (render/chart.hpp)
using detail::draw_text;
using detail::HAlign;
using detail::set_color;
using detail::text_width;
using detail::VAlign;

Vec2 PlotFrame::to_pixel(const Vec2& d) const {
  return Vec2(left_px + (d.x() - x_min) / (x_max - x_min) * width_px,
              top_px + (y_max - d.y()) / (y_max - y_min) * height_px);
}

Vec2 PlotFrame::to_data(const Vec2& p) const {
  return Vec2(x_min + (p.x() - left_px) / width_px * (x_max - x_min),
              y_max - (p.y() - top_px) / height_px * (y_max - y_min));
}

bool PlotFrame::contains_pixel(const Vec2& p) const {
  return p.x() >= left_px && p.x() <= left_px + width_px && p.y() >= top_px && p.y() <= top_px + height_px;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> t;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return t;
  target = std::max(target, 2);
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  double step;
  if (r < 1.5) step = 1.0;
  else if (r < 2.25) step = 2.0;
  else if (r < 3.5) step = 2.5;
  else if (r < 7.5) step = 5.0;
  else step = 10.0;
  step *= mag;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (int i = 0; i < 1000; ++i) {
    const double v = first + i * step;
    if (v > hi + 1e-9 * step) break;
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return t;
}

std::string format_tick(double v, double step) {
  int dec = 0;
  if (step > 0 && std::isfinite(step)) {
    // Enough decimals to tell ticks apart (2.5 -> 1 decimal, 0.25 -> 2).
    for (dec = 0; dec < 8; ++dec) {
      const double s = step * std::pow(10.0, dec);
      if (std::abs(s - std::round(s)) < 1e-6 * std::max(1.0, s)) break;
    }
  }
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", dec, v);
  std::string s(buf);
  if (s[0] == '-' && std::strtod(buf, nullptr) == 0.0) s = s.substr(1);
  // Typographic minus.
  if (!s.empty() && s[0] == '-') s = "\xE2\x88\x92" + s.substr(1);
  return s;
}

namespace {
struct XyLayer {
  std::vector<Vec2> pts;
  std::vector<std::uint8_t> mask;
  bool use_mask = false;
  Rgba color;
  double width = 3.0;  // at k = 1
  bool dashed = false;
};

struct XyScene {
  std::string title;
  const WorldGeometry* world = nullptr;
  std::vector<XyLayer> layers;
  std::vector<LegendEntry> legend;  // path entries (obstacles/start/goal added later)
  Vec2 start = Vec2::Zero(), goal = Vec2::Zero();
  bool show_start_goal = true;
  std::vector<Vec2> waypoints;
  std::vector<XyMarker> markers;
};

const Rgba kObstacleFill{0.66f, 0.67f, 0.71f, 1.f};
const Rgba kObstacleEdge{0.33f, 0.34f, 0.40f, 1.f};
const Rgba kPlanned{0.15f, 0.15f, 0.17f, 1.f};
const Rgba kFlown{0.10f, 0.36f, 0.82f, 1.f};
const Rgba kActive{0.90f, 0.22f, 0.08f, 1.f};
const Rgba kStart{0.10f, 0.68f, 0.22f, 1.f};
const Rgba kGoal{0.95f, 0.75f, 0.05f, 1.f};
const Rgba kWaypoint{1.f, 1.f, 1.f, 1.f};


Status render_xy_scene_impl(const XyScene& sc, const PlotOptions& opt, Image* out, PlotFrame* frame_out) {
  if (!out) return Status::Error(Status::Code::kInvalidInput, "plot: null output image");
  Canvas cv;
  Status s = open_canvas(opt, &cv);
  if (!s.ok()) return s;
  cairo_t* cr = cv.cr;
  const Style st = make_style(opt);

  // Footprints and data bounds.
  std::vector<std::vector<Vec2>> polys;
  for (const Shape& sh : sc.world->obstacles) {
    for (auto& p : shape_footprint_xy(sh)) polys.push_back(std::move(p));
  }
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
  x0 -= pad;
  x1 += pad;
  y0 -= pad;
  y1 += pad;

  // Layout with equal aspect: two passes so the left margin fits the labels.
  PlotFrame f;
  std::vector<double> xt, yt;
  double ylw = 3.0 * st.tick_fs;
  for (int pass = 0; pass < 2; ++pass) {
    place_plot_area(st, opt, ylw, !sc.title.empty(), &f);
    const double scale = std::min(f.width_px / (x1 - x0), f.height_px / (y1 - y0));
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    f.x_min = cx - 0.5 * f.width_px / scale;
    f.x_max = cx + 0.5 * f.width_px / scale;
    f.y_min = cy - 0.5 * f.height_px / scale;
    f.y_max = cy + 0.5 * f.height_px / scale;
    // Same tick step on both axes (equal aspect).
    const int tx = tick_target(f.width_px, st.k, 150.0), ty = tick_target(f.height_px, st.k, 110.0);
    xt = nice_ticks(f.x_min, f.x_max, tx);
    yt = nice_ticks(f.y_min, f.y_max, ty);
    if (xt.size() >= 2 && yt.size() >= 2) {
      const double step = std::max(xt[1] - xt[0], yt[1] - yt[0]);
      xt = nice_ticks(f.x_min, f.x_max, std::max(2, static_cast<int>((f.x_max - f.x_min) / step)));
      yt = nice_ticks(f.y_min, f.y_max, std::max(2, static_cast<int>((f.y_max - f.y_min) / step)));
    }
    ylw = max_tick_label_width(cr, yt, st);
  }

  draw_title(cr, st, opt, sc.title);
  draw_grid(cr, st, f, xt, yt);

  // Data, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, f.left_px, f.top_px, f.width_px, f.height_px);
  cairo_clip(cr);
  if (!polys.empty()) {
    cairo_new_path(cr);
    for (const auto& poly : polys) {
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec2 p = f.to_pixel(poly[i]);
        if (i == 0) cairo_move_to(cr, p.x(), p.y());
        else cairo_line_to(cr, p.x(), p.y());
      }
      cairo_close_path(cr);
    }
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
    set_color(cr, kObstacleFill);
    cairo_fill(cr);
    // Outlines of the convex (primitive) footprints; mesh triangles unstroked.
    cairo_new_path(cr);
    for (const Shape& sh : sc.world->obstacles) {
      if (sh.kind == Shape::Kind::kMesh) continue;
      for (const auto& poly : shape_footprint_xy(sh)) {
        for (std::size_t i = 0; i < poly.size(); ++i) {
          const Vec2 p = f.to_pixel(poly[i]);
          if (i == 0) cairo_move_to(cr, p.x(), p.y());
          else cairo_line_to(cr, p.x(), p.y());
        }
        cairo_close_path(cr);
      }
    }
    set_color(cr, kObstacleEdge);
    cairo_set_line_width(cr, 1.6 * st.line);
    cairo_stroke(cr);
  }
  for (const XyLayer& l : sc.layers) {
    stroke_polyline(cr, f, l.pts, l.use_mask ? &l.mask : nullptr, l.color, l.width * st.k, l.dashed);
  }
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
      draw_symbol(cr, LegendEntry::Kind::kCircle, p.x(), p.y(), 11 * st.k, kStart, Rgba{0.05f, 0.25f, 0.08f, 1.f},
                  2.0 * st.line);
    }
    if (sc.goal.allFinite()) {
      const Vec2 p = f.to_pixel(sc.goal);
      cairo_new_path(cr);
      draw_symbol(cr, LegendEntry::Kind::kStar, p.x(), p.y(), 13 * st.k, kGoal, Rgba{0.45f, 0.3f, 0.0f, 1.f},
                  2.0 * st.line);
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
  cairo_restore(cr);

  draw_frame_ticks_labels(cr, st, f, xt, yt, "x [m]", "y [m]", ylw);

  // Legend.
  std::vector<LegendEntry> legend;
  if (!polys.empty()) legend.push_back({LegendEntry::Kind::kPatch, kObstacleFill, kObstacleEdge, 0, "obstacle"});
  for (const auto& e : sc.legend) {
    LegendEntry x = e;
    x.width *= st.k;
    legend.push_back(x);
  }
  if (!sc.waypoints.empty()) legend.push_back({LegendEntry::Kind::kSquare, kWaypoint, kPlanned, 0, "waypoint"});
  if (sc.show_start_goal) {
    legend.push_back({LegendEntry::Kind::kCircle, kStart, Rgba{0.05f, 0.25f, 0.08f, 1.f}, 0, "start"});
    legend.push_back({LegendEntry::Kind::kStar, kGoal, Rgba{0.45f, 0.3f, 0.0f, 1.f}, 0, "goal"});
  }
  for (const auto& m : sc.markers) {
    if (!m.label.empty()) legend.push_back({LegendEntry::Kind::kCircle, m.color, m.color, 0, m.label});
  }
  if (!legend.empty()) {
    const LegendBox b = measure_legend(cr, st, legend);
    std::vector<Vec2> occ;
    for (const auto& l : sc.layers) for (const Vec2& p : l.pts) if (p.allFinite()) occ.push_back(f.to_pixel(p));
    // Obstacle coverage: sample points of each footprint's bounding box
    // that fall inside a footprint polygon.
    for (const auto& poly : polys) {
      if (poly.size() < 3) continue;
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
          if (inside) occ.emplace_back(px, py);
        }
      }
    }
    if (sc.show_start_goal) {
      for (int i = 0; i < 200; ++i) {
        occ.push_back(f.to_pixel(sc.start));
        occ.push_back(f.to_pixel(sc.goal));
      }
    }
    for (const XyMarker& m : sc.markers) {
      if (m.p.allFinite()) occ.insert(occ.end(), 200, f.to_pixel(m.p));
    }
    draw_legend(cr, st, legend, place_legend(f, b, 14 * st.k, occ), b);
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

}  // namespace

Status render_xy_plot(const XyPlotSpec& spec, const PlotOptions& opt, Image* out, PlotFrame* frame) {
  try {
    XyScene sc;
    sc.title = spec.title;
    sc.world = &spec.world;
    if (!spec.planned.empty()) {
      sc.layers.push_back({spec.planned, {}, false, kPlanned, 2.6, true});
      sc.legend.push_back({LegendEntry::Kind::kDashed, kPlanned, kPlanned, 2.6, spec.planned_label});
    }
    if (!spec.flown.empty()) {
      sc.layers.push_back({spec.flown, {}, false, kFlown, 3.6, false});
      sc.legend.push_back({LegendEntry::Kind::kLine, kFlown, kFlown, 3.6, spec.flown_label});
      if (any_true(spec.flown_active)) {
        sc.layers.push_back({spec.flown, spec.flown_active, true, kActive, 3.6, false});
        sc.legend.push_back({LegendEntry::Kind::kLine, kActive, kActive, 3.6, spec.flown_label + ", " + spec.active_label});
      }
    }
    sc.start = spec.start;
    sc.goal = spec.goal;
    sc.show_start_goal = spec.show_start_goal;
    sc.waypoints = spec.waypoints;
    sc.markers = spec.markers;
    return render_xy_scene(sc, opt, out, frame);
  } catch (const std::exception& e) {
    return Status::Error(Status::Code::kInternal, std::string("plot: ") + e.what());
  }
}

Status render_compare_plot(const ComparePlotSpec& spec, const PlotOptions& opt, Image* out, PlotFrame* frame) {
  try {
    XyScene sc;
    sc.title = spec.title;
    sc.world = &spec.world;
    if (!spec.planned.empty()) {
      sc.layers.push_back({spec.planned, {}, false, kPlanned, 2.6, true});
      sc.legend.push_back({LegendEntry::Kind::kDashed, kPlanned, kPlanned, 2.6, spec.planned_label});
    }
    bool any_active = false;
    for (std::size_t i = 0; i < spec.paths.size(); ++i) {
      const XyPath& p = spec.paths[i];
      const Rgba c = p.color ? *p.color : palette(i);
      const double w = std::isfinite(p.width_px) && p.width_px > 0 ? p.width_px : 3.5;
      if (any_true(p.active)) {
        any_active = true;
        sc.layers.push_back({p.points, p.active, true, Rgba{c.r, c.g, c.b, 0.28f}, 3.2 * w, false});
      }
      sc.layers.push_back({p.points, {}, false, c, w, p.dashed});
      sc.legend.push_back({p.dashed ? LegendEntry::Kind::kDashed : LegendEntry::Kind::kLine, c, c, w,
                           p.label.empty() ? "path " + std::to_string(i + 1) : p.label});
    }
    if (any_active) {
      sc.legend.push_back({LegendEntry::Kind::kHalo, Rgba{0.3f, 0.3f, 0.3f, 0.28f}, Rgba{}, 10.0, "APF active"});
    }
    sc.start = spec.start;
    sc.goal = spec.goal;
    sc.show_start_goal = spec.show_start_goal;
    sc.waypoints = spec.waypoints;
    sc.markers = spec.markers;
    return render_xy_scene(sc, opt, out, frame);
  } catch (const std::exception& e) {
    return Status::Error(Status::Code::kInternal, std::string("plot: ") + e.what());
  }
}

// ---------------------------------------------------------------- forces

namespace {

Status render_force_plot_impl(const ForcePlotSpec& spec, const PlotOptions& opt, Image* out, PlotFrame* frame_out) {
  if (!out) return Status::Error(Status::Code::kInvalidInput, "plot: null output image");
  Canvas cv;
  Status s = open_canvas(opt, &cv);
  if (!s.ok()) return s;
  cairo_t* cr = cv.cr;
  const Style st = make_style(opt);
  const std::size_t n = spec.t_s.size();

  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
  for (double t : spec.t_s) {
    if (std::isfinite(t)) {
      t0 = std::min(t0, t);
      t1 = std::max(t1, t);
    }
  }
  if (!(t0 <= t1)) {
    t0 = 0;
    t1 = 1;
  } else if (t1 - t0 < 1e-9) {
    t0 -= 0.5;
    t1 += 0.5;
  }
  double v0 = 0.0, v1 = 0.0;  // always include zero
  auto addv = [&](const std::vector<double>& v) {
    for (std::size_t i = 0; i < std::min(n, v.size()); ++i) {
      if (std::isfinite(v[i]) && std::isfinite(spec.t_s[i])) {
        v0 = std::min(v0, v[i]);
        v1 = std::max(v1, v[i]);
      }
    }
  };
  addv(spec.fx);
  addv(spec.fy);
  addv(spec.fmag);
  const bool thr = std::isfinite(spec.f_threshold);
  if (thr) {
    v0 = std::min(v0, spec.f_threshold);
    v1 = std::max(v1, spec.f_threshold);
  }
  if (v1 - v0 < 1e-12) {
    v0 -= 1.0;
    v1 += 1.0;
  }
  const double vpad = 0.07 * (v1 - v0);
  v0 -= (v0 < 0 ? vpad : 0.0);
  v1 += vpad;

  PlotFrame f;
  std::vector<double> xt, yt;
  double ylw = 3.0 * st.tick_fs;
  for (int pass = 0; pass < 2; ++pass) {
    place_plot_area(st, opt, ylw, !spec.title.empty(), &f);
    f.x_min = t0;
    f.x_max = t1;
    f.y_min = v0;
    f.y_max = v1;
    xt = nice_ticks(t0, t1, tick_target(f.width_px, st.k, 150.0));
    yt = nice_ticks(v0, v1, tick_target(f.height_px, st.k, 100.0));
    ylw = max_tick_label_width(cr, yt, st);
  }

  draw_title(cr, st, opt, spec.title);
  const Rgba c_fx{0.10f, 0.36f, 0.82f, 1.f}, c_fy{0.15f, 0.62f, 0.25f, 1.f}, c_mag{0.1f, 0.1f, 0.12f, 1.f},
      c_thr{0.85f, 0.15f, 0.1f, 1.f}, c_act{1.0f, 0.62f, 0.15f, 0.22f};

  // Shaded active intervals (sample i covers [t_i, t_{i+1})).
  cairo_save(cr);
  cairo_rectangle(cr, f.left_px, f.top_px, f.width_px, f.height_px);
  cairo_clip(cr);
  bool any_act = false;
  {
    cairo_new_path(cr);
    std::size_t i = 0;
    const std::size_t na = std::min(n, spec.active.size());
    while (i < na) {
      if (!spec.active[i] || !std::isfinite(spec.t_s[i])) {
        ++i;
        continue;
      }
      const std::size_t a = i;
      while (i < na && spec.active[i] && std::isfinite(spec.t_s[i])) ++i;
      const double ta = spec.t_s[a];
      double tb;
      if (i < n && std::isfinite(spec.t_s[i])) tb = spec.t_s[i];
      else if (i >= 2 && std::isfinite(spec.t_s[i - 1]) && std::isfinite(spec.t_s[i - 2]))
        tb = spec.t_s[i - 1] + (spec.t_s[i - 1] - spec.t_s[i - 2]);
      else tb = spec.t_s[i - 1];
      const double xa = f.to_pixel(Vec2(ta, 0)).x(), xb = f.to_pixel(Vec2(tb, 0)).x();
      cairo_rectangle(cr, std::min(xa, xb), f.top_px, std::max(1.0, std::abs(xb - xa)), f.height_px);
      any_act = true;
    }
    set_color(cr, c_act);
    cairo_fill(cr);
  }
  cairo_restore(cr);

  draw_grid(cr, st, f, xt, yt);

  cairo_save(cr);
  cairo_rectangle(cr, f.left_px, f.top_px, f.width_px, f.height_px);
  cairo_clip(cr);
  // Zero line.
  {
    const double py = f.to_pixel(Vec2(0, 0)).y();
    cairo_move_to(cr, f.left_px, py);
    cairo_line_to(cr, f.left_px + f.width_px, py);
    cairo_set_source_rgb(cr, 0.6, 0.6, 0.64);
    cairo_set_line_width(cr, 1.2 * st.line);
    cairo_stroke(cr);
  }
  auto series = [&](const std::vector<double>& v) {
    std::vector<Vec2> pts;
    const std::size_t m = std::min(n, v.size());
    pts.reserve(m);
    for (std::size_t i = 0; i < m; ++i) pts.emplace_back(spec.t_s[i], v[i]);
    return pts;
  };
  if (thr) {
    stroke_polyline(cr, f, {Vec2(f.x_min, spec.f_threshold), Vec2(f.x_max, spec.f_threshold)}, nullptr, c_thr,
                    2.4 * st.k, true);
  }
  stroke_polyline(cr, f, series(spec.fmag), nullptr, c_mag, 3.2 * st.k, false);
  stroke_polyline(cr, f, series(spec.fx), nullptr, c_fx, 2.4 * st.k, false);
  stroke_polyline(cr, f, series(spec.fy), nullptr, c_fy, 2.4 * st.k, false);
  cairo_restore(cr);

  draw_frame_ticks_labels(cr, st, f, xt, yt, "t [s]", spec.y_label, ylw);

  std::vector<LegendEntry> legend = {
      {LegendEntry::Kind::kLine, c_fx, c_fx, 2.4 * st.k, "F\u209C x"},
      {LegendEntry::Kind::kLine, c_fy, c_fy, 2.4 * st.k, "F\u209C y"},
      {LegendEntry::Kind::kLine, c_mag, c_mag, 3.2 * st.k, "|F\u209C|"},
  };
  if (thr) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "F_threshold = %g", spec.f_threshold);
    legend.push_back({LegendEntry::Kind::kDashed, c_thr, c_thr, 2.4 * st.k, buf});
  }
  if (any_act) legend.push_back({LegendEntry::Kind::kPatch, Rgba{1.0f, 0.62f, 0.15f, 0.35f}, Rgba{1.0f, 0.62f, 0.15f, 0.8f}, 0, spec.active_label});
  const LegendBox b = measure_legend(cr, st, legend);
  std::vector<Vec2> occ;
  for (const auto* v : {&spec.fx, &spec.fy, &spec.fmag}) {
    for (const Vec2& p : series(*v)) {
      if (p.allFinite()) occ.push_back(f.to_pixel(p));
    }
  }
  draw_legend(cr, st, legend, place_legend(f, b, 14 * st.k, occ), b);

  s = close_canvas(&cv, out);
  if (!s.ok()) return s;
  if (frame_out) *frame_out = f;
  return Status::Ok();
}

}  // namespace

Status render_force_plot(const ForcePlotSpec& spec, const PlotOptions& opt, Image* out, PlotFrame* frame) {
  try {
    return render_force_plot_impl(spec, opt, out, frame);
  } catch (const std::exception& e) {
    return Status::Error(Status::Code::kInternal, std::string("force plot: ") + e.what());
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

Status write_force_plot_png(const std::string& path, const ForcePlotSpec& spec, const PlotOptions& opt,
                            PlotFrame* frame) {
  Image img;
  Status s = render_force_plot(spec, opt, &img, frame);
  return s.ok() ? write_png(path, img) : s;
}

}  // namespace apfsim::render
