#include "render/bar_plot.hpp"

#include "render/cairo_util.hpp"
#include "render/chart.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace apfsim::render {

using detail::draw_text;
using detail::HAlign;
using detail::set_color;
using detail::text_width;
using detail::VAlign;

namespace {



std::string tick_text(double v, double step, bool percent) {
  if (!percent) return format_tick(v, step);
  return format_tick(100.0 * v, 100.0 * step) + "%";
}

// The value axis: zero (or y_min) to the highest value or whisker plus
// headroom for the annotations, or y_max.
std::pair<double, double> value_range(const BarPlotSpec& spec) {
  double v0 = spec.y_min.value_or(0.0), v1 = -std::numeric_limits<double>::infinity();
  for (const auto& g : spec.groups) {
    for (std::size_t i = 0; i < g.values.size(); ++i) {
      if (std::isfinite(g.values[i])) v1 = std::max(v1, g.values[i]);
      if (i < g.hi.size() && std::isfinite(g.hi[i])) v1 = std::max(v1, g.hi[i]);
    }
  }
  if (spec.y_max) v1 = *spec.y_max;
  else v1 = std::isfinite(v1) ? v0 + 1.12 * (v1 - v0) : v0 + 1.0;
  if (!(v1 > v0)) v1 = v0 + 1.0;
  return {v0, v1};
}

// The value ticks; a rate has no tick above 100%, even with headroom for
// the annotations.
std::vector<double> value_ticks(const BarPlotSpec& spec, double v0, double v1) {
  std::vector<double> yt = nice_ticks(v0, v1, 8);
  if (spec.percent) {
    yt.erase(std::remove_if(yt.begin(), yt.end(), [](double v) { return v > 1.0 + 1e-9; }), yt.end());
  }
  return yt;
}

double tick_label_width(cairo_t* cr, const detail::PlotStyle& st, const BarPlotSpec& spec,
                        const std::vector<double>& yt) {
  double ylw = 0.0;
  const double step = yt.size() >= 2 ? yt[1] - yt[0] : 1.0;
  for (double v : yt) ylw = std::max(ylw, text_width(cr, tick_text(v, step, spec.percent), st.tick_fs));
  return ylw;
}

// Layout: title, legend row under it, plot area, group labels, axis label.
PlotFrame layout(const BarPlotSpec& spec, const PlotOptions& opt, const detail::PlotStyle& st, double ylw,
                 std::size_t ng, double v0, double v1) {
  const bool has_title = !spec.title.empty();
  const double legend_h = spec.series.empty() ? 0.0 : 1.8 * st.legend_fs;
  PlotFrame f;
  f.left_px = 12 * st.k + ylw + 0.7 * st.tick_fs + 1.9 * st.label_fs;
  f.top_px = (has_title ? 2.4 * st.title_fs : 1.2 * st.title_fs) + legend_h;
  const double right = std::max(28.0 * st.k, 0.02 * opt.width);
  const double bottom = 12 * st.k + 2.2 * st.label_fs;
  f.width_px = std::max(10.0, opt.width - f.left_px - right);
  f.height_px = std::max(10.0, opt.height - f.top_px - bottom);
  f.x_min = 0.0;
  f.x_max = static_cast<double>(ng);
  f.y_min = v0;
  f.y_max = v1;
  return f;
}

// A filled swatch with its outline (bars and legend entries).
void fill_outlined(cairo_t* cr, const detail::PlotStyle& st, const Rgba& c) {
  set_color(cr, c, 0.85);
  cairo_fill_preserve(cr);
  set_color(cr, c);
  cairo_set_line_width(cr, 1.2 * st.line);
  cairo_stroke(cr);
}

// The [lo, hi] whisker of a bar at pixel column xm; returns its top (px).
double draw_whisker(cairo_t* cr, const detail::PlotStyle& st, const PlotFrame& f, double xm, double cap,
                    double lo, double hi) {
  const double ylo = f.to_pixel(Vec2(0, lo)).y(), yhi = f.to_pixel(Vec2(0, hi)).y();
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  cairo_set_line_width(cr, 2.2 * st.line);
  cairo_move_to(cr, xm, ylo);
  cairo_line_to(cr, xm, yhi);
  cairo_move_to(cr, xm - cap, ylo);
  cairo_line_to(cr, xm + cap, ylo);
  cairo_move_to(cr, xm - cap, yhi);
  cairo_line_to(cr, xm + cap, yhi);
  cairo_stroke(cr);
  return yhi;
}

// Bar i of group g, its whisker and its annotation.
void draw_bar(cairo_t* cr, const detail::PlotStyle& st, const PlotFrame& f, const BarPlotSpec& spec, std::size_t g,
              std::size_t i, double bar_w, double group_w) {
  const BarGroup& grp = spec.groups[g];
  const double v = grp.values[i];
  if (!std::isfinite(v)) return;
  const Rgba c = i < spec.colors.size() ? spec.colors[i] : detail::palette(i);
  const double x0 = static_cast<double>(g) + 0.5 * (1.0 - group_w) + static_cast<double>(i) * bar_w;
  const Vec2 a = f.to_pixel(Vec2(x0 + 0.06 * bar_w, std::max(f.y_min, 0.0)));
  const Vec2 b = f.to_pixel(Vec2(x0 + 0.94 * bar_w, v));
  // At least a sliver, so that a zero still shows its colour.
  const double h_px = std::max(2.0 * st.line, std::abs(a.y() - b.y()));
  cairo_rectangle(cr, a.x(), std::max(a.y(), b.y()) - h_px, b.x() - a.x(), h_px);
  fill_outlined(cr, st, c);
  const double xm = f.to_pixel(Vec2(x0 + 0.5 * bar_w, 0)).x();
  double top_px = b.y();
  if (i < grp.lo.size() && i < grp.hi.size() && std::isfinite(grp.lo[i]) && std::isfinite(grp.hi[i])) {
    top_px = std::min(top_px, draw_whisker(cr, st, f, xm, 0.22 * (b.x() - a.x()), grp.lo[i], grp.hi[i]));
  }
  if (i < grp.annotations.size() && !grp.annotations[i].empty()) {
    double fs = st.note_fs;
    const double w = text_width(cr, grp.annotations[i], fs);
    const double avail = 1.05 * (b.x() - a.x());
    if (w > avail && w > 0) fs *= avail / w;
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
    draw_text(cr, grp.annotations[i], xm, top_px - 0.35 * fs, fs, HAlign::kCenter, VAlign::kBottom);
  }
}

void draw_bars(cairo_t* cr, const detail::PlotStyle& st, const PlotFrame& f, const BarPlotSpec& spec,
               std::size_t ns) {
  const double L = f.left_px, T = f.top_px, R = f.left_px + f.width_px, B = f.top_px + f.height_px;
  const double group_w = 0.8, bar_w = group_w / static_cast<double>(ns);
  cairo_save(cr);
  cairo_rectangle(cr, L, T, R - L, B - T);
  cairo_clip(cr);
  for (std::size_t g = 0; g < spec.groups.size(); ++g) {
    for (std::size_t i = 0; i < spec.groups[g].values.size(); ++i) draw_bar(cr, st, f, spec, g, i, bar_w, group_w);
  }
  cairo_restore(cr);
}

// Frame, value ticks and their labels, group labels, the axis label.
void draw_axes(cairo_t* cr, const detail::PlotStyle& st, const PlotFrame& f, const BarPlotSpec& spec,
               const std::vector<double>& yt, double ylw, std::size_t ng) {
  const double L = f.left_px, T = f.top_px, R = f.left_px + f.width_px, B = f.top_px + f.height_px;
  cairo_save(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  cairo_set_line_width(cr, 1.5 * st.line);
  cairo_rectangle(cr, L, T, R - L, B - T);
  cairo_stroke(cr);
  const double tick = 10 * st.k;
  const double ystep = yt.size() >= 2 ? yt[1] - yt[0] : 1.0;
  for (double y : yt) {
    const double py = f.to_pixel(Vec2(0, y)).y();
    cairo_move_to(cr, L, py);
    cairo_line_to(cr, L - tick, py);
  }
  cairo_stroke(cr);
  for (double y : yt) {
    const double py = f.to_pixel(Vec2(0, y)).y();
    draw_text(cr, tick_text(y, ystep, spec.percent), L - tick - 0.35 * st.tick_fs, py, st.tick_fs, HAlign::kRight,
              VAlign::kMiddle);
  }
  for (std::size_t g = 0; g < spec.groups.size(); ++g) {
    const double px = f.to_pixel(Vec2(static_cast<double>(g) + 0.5, 0)).x();
    double fs = st.label_fs;
    const double w = text_width(cr, spec.groups[g].label, fs);
    const double avail = 0.95 * f.width_px / static_cast<double>(ng);
    if (w > avail && w > 0) fs *= avail / w;
    draw_text(cr, spec.groups[g].label, px, B + tick + 0.3 * st.tick_fs, fs, HAlign::kCenter, VAlign::kTop);
  }
  draw_text(cr, spec.y_label, L - tick - 0.7 * st.tick_fs - ylw - 0.55 * st.label_fs, 0.5 * (T + B), st.label_fs,
            HAlign::kCenter, VAlign::kMiddle, false, -0.5 * kPi);
  cairo_restore(cr);
}

// One row of swatches, centred above the plot area.
void draw_legend(cairo_t* cr, const detail::PlotStyle& st, const PlotFrame& f, const BarPlotSpec& spec) {
  if (spec.series.empty()) return;
  const double L = f.left_px, T = f.top_px, R = f.left_px + f.width_px;
  const double sw = 1.6 * st.legend_fs, gap = 0.5 * st.legend_fs, sep = 1.6 * st.legend_fs;
  double total = 0.0;
  for (const auto& s : spec.series) total += sw + gap + text_width(cr, s, st.legend_fs) + sep;
  total -= sep;
  double x = 0.5 * (L + R) - 0.5 * total;
  const double cy = T - 0.9 * st.legend_fs;
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const Rgba c = i < spec.colors.size() ? spec.colors[i] : detail::palette(i);
    cairo_rectangle(cr, x, cy - 0.45 * st.legend_fs, sw, 0.9 * st.legend_fs);
    fill_outlined(cr, st, c);
    x += sw + gap;
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
    draw_text(cr, spec.series[i], x, cy, st.legend_fs, HAlign::kLeft, VAlign::kMiddle);
    x += text_width(cr, spec.series[i], st.legend_fs) + sep;
  }
}

Status render_bar_plot_impl(const BarPlotSpec& spec, const PlotOptions& opt, Image* out, PlotFrame* frame_out) {
  if (!out) return Status::Error(Status::Code::kInvalidInput, "bar plot: null output image");
  detail::Canvas canvas;
  if (Status s = detail::open_canvas(opt, &canvas, "bar plot"); !s.ok()) return s;
  cairo_t* cr = canvas.cr;
  const detail::PlotStyle st = detail::make_plot_style(opt);
  const std::size_t ng = std::max<std::size_t>(1, spec.groups.size());
  std::size_t ns = spec.series.size();
  for (const auto& g : spec.groups) ns = std::max(ns, g.values.size());
  ns = std::max<std::size_t>(1, ns);

  const auto [v0, v1] = value_range(spec);
  const std::vector<double> yt = value_ticks(spec, v0, v1);
  const double ylw = tick_label_width(cr, st, spec, yt);
  const PlotFrame f = layout(spec, opt, st, ylw, ng, v0, v1);
  detail::draw_title(cr, st, opt, spec.title);
  detail::draw_grid(cr, st, f, {}, yt);  // horizontal lines only
  draw_bars(cr, st, f, spec, ns);
  draw_axes(cr, st, f, spec, yt, ylw, ng);
  draw_legend(cr, st, f, spec);
  if (Status s = detail::close_canvas(&canvas, out, "bar plot"); !s.ok()) return s;
  if (frame_out) *frame_out = f;
  return Status::Ok();
}

}  // namespace

Status render_bar_plot(const BarPlotSpec& spec, const PlotOptions& opt, Image* out, PlotFrame* frame) {
  try {
    return render_bar_plot_impl(spec, opt, out, frame);
  } catch (const std::exception& e) {
    return Status::Error(Status::Code::kInternal, std::string("bar plot: ") + e.what());
  }
}

Status write_bar_plot_png(const std::string& path, const BarPlotSpec& spec, const PlotOptions& opt,
                          PlotFrame* frame) {
  Image img;
  Status s = render_bar_plot(spec, opt, &img, frame);
  return s.ok() ? write_png(path, img) : s;
}

}  // namespace apfsim::render
