// The force time series (paper Fig. 4): F_t x, F_t y and |F_t| against
// time, the f_threshold line, and the APF-active intervals shaded.
#include "render/plot.hpp"

#include "render/cairo_util.hpp"
#include "render/chart.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace apfsim::render {

using namespace detail;  // the chart toolkit (render/chart.hpp)
using detail::set_color;

namespace {

const Rgba kFx{0.10f, 0.36f, 0.82f, 1.f};
const Rgba kFy{0.15f, 0.62f, 0.25f, 1.f};
const Rgba kMag{0.1f, 0.1f, 0.12f, 1.f};
const Rgba kThreshold{0.85f, 0.15f, 0.1f, 1.f};
const Rgba kActiveShade{1.0f, 0.62f, 0.15f, 0.22f};
const Rgba kActivePatch{1.0f, 0.62f, 0.15f, 0.35f};
const Rgba kActivePatchEdge{1.0f, 0.62f, 0.15f, 0.8f};

// Data range shown: [t0, t1] x [v0, v1].
struct Range2 {
  double t0 = 0, t1 = 1, v0 = 0, v1 = 0;
};

bool has_threshold(const ForcePlotSpec& spec) { return std::isfinite(spec.f_threshold); }

// Finite time range; a unit one when empty, widened when a single instant.
void time_range(const ForcePlotSpec& spec, Range2* r) {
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
  r->t0 = t0;
  r->t1 = t1;
}

// Value range of the three series and the threshold, always including zero,
// padded (below only when negative).
void value_range(const ForcePlotSpec& spec, Range2* r) {
  const std::size_t n = spec.t_s.size();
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
  if (has_threshold(spec)) {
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
  r->v0 = v0;
  r->v1 = v1;
}

// Two passes so the left margin fits the y tick labels.
Axes layout(cairo_t* cr, const Style& st, const PlotOptions& opt, bool has_title, const Range2& r) {
  Axes a;
  a.ylw = 3.0 * st.tick_fs;
  for (int pass = 0; pass < 2; ++pass) {
    place_plot_area(st, opt, a.ylw, has_title, &a.f);
    a.f.x_min = r.t0;
    a.f.x_max = r.t1;
    a.f.y_min = r.v0;
    a.f.y_max = r.v1;
    a.xt = nice_ticks(r.t0, r.t1, tick_target(a.f.width_px, st.k, 150.0));
    a.yt = nice_ticks(r.v0, r.v1, tick_target(a.f.height_px, st.k, 100.0));
    a.ylw = max_tick_label_width(cr, a.yt, st);
  }
  return a;
}

void clip_to_plot_area(cairo_t* cr, const PlotFrame& f) {
  cairo_save(cr);
  cairo_rectangle(cr, f.left_px, f.top_px, f.width_px, f.height_px);
  cairo_clip(cr);
}

// Shaded active intervals (sample i covers [t_i, t_{i+1})); true if any.
bool shade_active(cairo_t* cr, const PlotFrame& f, const ForcePlotSpec& spec) {
  const std::size_t n = spec.t_s.size();
  clip_to_plot_area(cr, f);
  bool any_act = false;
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
  set_color(cr, kActiveShade);
  cairo_fill(cr);
  cairo_restore(cr);
  return any_act;
}

// (t_i, v_i) as far as both series go.
std::vector<Vec2> series(const ForcePlotSpec& spec, const std::vector<double>& v) {
  std::vector<Vec2> pts;
  const std::size_t m = std::min(spec.t_s.size(), v.size());
  pts.reserve(m);
  for (std::size_t i = 0; i < m; ++i) pts.emplace_back(spec.t_s[i], v[i]);
  return pts;
}

// Zero line, threshold, |F|, F x and F y, clipped to the plot area.
void draw_series(cairo_t* cr, const Style& st, const PlotFrame& f, const ForcePlotSpec& spec) {
  clip_to_plot_area(cr, f);
  const double py = f.to_pixel(Vec2(0, 0)).y();
  cairo_move_to(cr, f.left_px, py);
  cairo_line_to(cr, f.left_px + f.width_px, py);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.64);
  cairo_set_line_width(cr, 1.2 * st.line);
  cairo_stroke(cr);
  if (has_threshold(spec)) {
    stroke_polyline(cr, f, {Vec2(f.x_min, spec.f_threshold), Vec2(f.x_max, spec.f_threshold)}, nullptr, kThreshold,
                    2.4 * st.k, Stroke::kDashed);
  }
  stroke_polyline(cr, f, series(spec, spec.fmag), nullptr, kMag, 3.2 * st.k, Stroke::kSolid);
  stroke_polyline(cr, f, series(spec, spec.fx), nullptr, kFx, 2.4 * st.k, Stroke::kSolid);
  stroke_polyline(cr, f, series(spec, spec.fy), nullptr, kFy, 2.4 * st.k, Stroke::kSolid);
  cairo_restore(cr);
}

// Legend placed away from the series' points.
void draw_force_legend(cairo_t* cr, const Style& st, const PlotFrame& f, const ForcePlotSpec& spec, bool any_act) {
  std::vector<LegendEntry> legend = {
      {LegendEntry::Kind::kLine, kFx, kFx, 2.4 * st.k, "F\u209C x"},
      {LegendEntry::Kind::kLine, kFy, kFy, 2.4 * st.k, "F\u209C y"},
      {LegendEntry::Kind::kLine, kMag, kMag, 3.2 * st.k, "|F\u209C|"},
  };
  if (has_threshold(spec)) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "F_threshold = %g", spec.f_threshold);
    legend.push_back({LegendEntry::Kind::kDashed, kThreshold, kThreshold, 2.4 * st.k, buf});
  }
  if (any_act) legend.push_back({LegendEntry::Kind::kPatch, kActivePatch, kActivePatchEdge, 0, spec.active_label});
  const LegendBox b = measure_legend(cr, st, legend);
  std::vector<Vec2> occ;
  for (const auto* v : {&spec.fx, &spec.fy, &spec.fmag}) {
    for (const Vec2& p : series(spec, *v)) {
      if (p.allFinite()) occ.push_back(f.to_pixel(p));
    }
  }
  draw_legend(cr, st, legend, place_legend(f, b, 14 * st.k, occ), b);
}

Status render_force_plot_impl(const ForcePlotSpec& spec, const PlotOptions& opt, Image* out, PlotFrame* frame_out) {
  if (!out) return Status::Error(Status::Code::kInvalidInput, "plot: null output image");
  Canvas cv;
  Status s = open_canvas(opt, &cv);
  if (!s.ok()) return s;
  cairo_t* cr = cv.cr;
  const Style st = make_style(opt);

  Range2 r;
  time_range(spec, &r);
  value_range(spec, &r);
  const Axes a = layout(cr, st, opt, !spec.title.empty(), r);
  const PlotFrame& f = a.f;

  draw_title(cr, st, opt, spec.title);
  const bool any_act = shade_active(cr, f, spec);
  draw_grid(cr, st, f, a.xt, a.yt);
  draw_series(cr, st, f, spec);
  draw_frame_ticks_labels(cr, st, f, a.xt, a.yt, "t [s]", spec.y_label, a.ylw);
  draw_force_legend(cr, st, f, spec, any_act);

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

Status write_force_plot_png(const std::string& path, const ForcePlotSpec& spec, const PlotOptions& opt,
                            PlotFrame* frame) {
  Image img;
  Status s = render_force_plot(spec, opt, &img, frame);
  return s.ok() ? write_png(path, img) : s;
}

}  // namespace apfsim::render
