// The chart toolkit shared by the X-Y, force and bar plots (render/chart.hpp).
#include "render/chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace apfsim::render::detail {

// ---------------------------------------------------------------- layout

Style make_style(const PlotOptions& opt) { return make_plot_style(opt); }


Status open_canvas(const PlotOptions& opt, Canvas* c, const std::string& what) {
  if (opt.width <= 0 || opt.height <= 0 || opt.width > 16384 || opt.height > 16384) {
    return Status::Error(Status::Code::kInvalidInput, what + ": image size must be in 1..16384, got " +
                                                          std::to_string(opt.width) + "x" + std::to_string(opt.height));
  }
  c->surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, opt.width, opt.height);
  if (cairo_surface_status(c->surface) != CAIRO_STATUS_SUCCESS) {
    return Status::Error(Status::Code::kInternal, what + ": cannot create cairo surface");
  }
  c->cr = cairo_create(c->surface);
  cairo_set_source_rgb(c->cr, 1, 1, 1);
  cairo_paint(c->cr);
  return Status::Ok();
}

Status close_canvas(Canvas* c, Image* out, const std::string& what) {
  if (cairo_status(c->cr) != CAIRO_STATUS_SUCCESS) {
    return Status::Error(Status::Code::kInternal,
                         what + ": cairo error: " + cairo_status_to_string(cairo_status(c->cr)));
  }
  return image_from_surface(c->surface, out);
}

// Places the plot area in the image, keeping f's data range: margins for
// the title on top, and for the tick labels + axis label left and below.
void place_plot_area(const Style& st, const PlotOptions& opt, double ytick_label_w, bool has_title, PlotFrame* f) {
  const double top = (has_title ? 2.4 * st.title_fs : 1.2 * st.title_fs);
  const double bottom = 12 * st.k + 1.6 * st.tick_fs + 1.9 * st.label_fs;
  const double left = 12 * st.k + ytick_label_w + 0.7 * st.tick_fs + 1.9 * st.label_fs;
  const double right = std::max(28.0 * st.k, 0.02 * opt.width);
  f->left_px = left;
  f->top_px = top;
  f->width_px = std::max(10.0, opt.width - left - right);
  f->height_px = std::max(10.0, opt.height - top - bottom);
}

double max_tick_label_width(cairo_t* cr, const std::vector<double>& ticks, const Style& st) {
  double w = 0.0;
  const double step = ticks.size() >= 2 ? ticks[1] - ticks[0] : 1.0;
  for (double v : ticks) w = std::max(w, text_width(cr, format_tick(v, step), st.tick_fs));
  return w;
}

int tick_target(double len_px, double k, double per_px) { return std::clamp(static_cast<int>(len_px / (per_px * k)), 2, 12); }

void draw_title(cairo_t* cr, const Style& st, const PlotOptions& opt, const std::string& title) {
  if (title.empty()) return;
  double fs = st.title_fs;
  const double maxw = 0.96 * opt.width;
  const double w = text_width(cr, title, fs, true);
  if (w > maxw) fs *= maxw / w;
  cairo_set_source_rgb(cr, 0.08, 0.08, 0.1);
  draw_text(cr, title, 0.5 * opt.width, 1.15 * st.title_fs, fs, HAlign::kCenter, VAlign::kMiddle, true);
}

void draw_grid(cairo_t* cr, const Style& st, const PlotFrame& f, const std::vector<double>& xt,
               const std::vector<double>& yt) {
  const double L = f.left_px, T = f.top_px, R = f.left_px + f.width_px, B = f.top_px + f.height_px;
  // Grid.
  cairo_save(cr);
  cairo_set_line_width(cr, st.line);
  cairo_set_source_rgb(cr, 0.87, 0.88, 0.90);
  for (double x : xt) {
    const double px = f.to_pixel(Vec2(x, 0)).x();
    cairo_move_to(cr, px, T);
    cairo_line_to(cr, px, B);
  }
  for (double y : yt) {
    const double py = f.to_pixel(Vec2(0, y)).y();
    cairo_move_to(cr, L, py);
    cairo_line_to(cr, R, py);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void draw_frame_ticks_labels(cairo_t* cr, const Style& st, const PlotFrame& f, const std::vector<double>& xt,
                             const std::vector<double>& yt, const std::string& xlabel, const std::string& ylabel,
                             double ytick_label_w) {
  const double L = f.left_px, T = f.top_px, R = f.left_px + f.width_px, B = f.top_px + f.height_px;
  const double tick = 10 * st.k;
  cairo_save(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  cairo_set_line_width(cr, 1.5 * st.line);
  cairo_rectangle(cr, L, T, R - L, B - T);
  cairo_stroke(cr);
  const double xstep = xt.size() >= 2 ? xt[1] - xt[0] : 1.0;
  const double ystep = yt.size() >= 2 ? yt[1] - yt[0] : 1.0;
  for (double x : xt) {
    const double px = f.to_pixel(Vec2(x, 0)).x();
    cairo_move_to(cr, px, B);
    cairo_line_to(cr, px, B + tick);
    cairo_move_to(cr, px, T);
    cairo_line_to(cr, px, T + 0.6 * tick);
  }
  for (double y : yt) {
    const double py = f.to_pixel(Vec2(0, y)).y();
    cairo_move_to(cr, L, py);
    cairo_line_to(cr, L - tick, py);
    cairo_move_to(cr, R, py);
    cairo_line_to(cr, R - 0.6 * tick, py);
  }
  cairo_stroke(cr);
  for (double x : xt) {
    const double px = f.to_pixel(Vec2(x, 0)).x();
    draw_text(cr, format_tick(x, xstep), px, B + tick + 0.3 * st.tick_fs, st.tick_fs, HAlign::kCenter, VAlign::kTop);
  }
  for (double y : yt) {
    const double py = f.to_pixel(Vec2(0, y)).y();
    draw_text(cr, format_tick(y, ystep), L - tick - 0.35 * st.tick_fs, py, st.tick_fs, HAlign::kRight,
              VAlign::kMiddle);
  }
  draw_text(cr, xlabel, 0.5 * (L + R), B + tick + 0.3 * st.tick_fs + 1.45 * st.tick_fs + 0.25 * st.label_fs,
            st.label_fs, HAlign::kCenter, VAlign::kTop);
  draw_text(cr, ylabel, L - tick - 0.7 * st.tick_fs - ytick_label_w - 0.55 * st.label_fs, 0.5 * (T + B), st.label_fs,
            HAlign::kCenter, VAlign::kMiddle, false, -0.5 * kPi);
  cairo_restore(cr);
}

// ---------------------------------------------------------------- legend


void star_path(cairo_t* cr, double cx, double cy, double r) {
  for (int i = 0; i < 10; ++i) {
    const double a = -0.5 * kPi + i * kPi / 5.0;
    const double rr = (i % 2 == 0) ? r : 0.45 * r;
    if (i == 0) cairo_move_to(cr, cx + rr * std::cos(a), cy + rr * std::sin(a));
    else cairo_line_to(cr, cx + rr * std::cos(a), cy + rr * std::sin(a));
  }
  cairo_close_path(cr);
}

void draw_symbol(cairo_t* cr, LegendEntry::Kind kind, double cx, double cy, double r, const Rgba& fill,
                 const Rgba& edge, double edge_w) {
  switch (kind) {
    case LegendEntry::Kind::kCircle: cairo_arc(cr, cx, cy, r, 0, 2 * kPi); break;
    case LegendEntry::Kind::kStar: star_path(cr, cx, cy, 1.35 * r); break;
    case LegendEntry::Kind::kSquare: cairo_rectangle(cr, cx - 0.75 * r, cy - 0.75 * r, 1.5 * r, 1.5 * r); break;
    default: return;
  }
  set_color(cr, fill);
  cairo_fill_preserve(cr);
  set_color(cr, edge);
  cairo_set_line_width(cr, edge_w);
  cairo_stroke(cr);
}


LegendBox measure_legend(cairo_t* cr, const Style& st, const std::vector<LegendEntry>& e) {
  LegendBox b;
  b.row = 1.55 * st.legend_fs;
  b.swatch = 2.4 * st.legend_fs;
  b.pad = 0.6 * st.legend_fs;
  double tw = 0;
  for (const auto& x : e) tw = std::max(tw, text_width(cr, x.label, st.legend_fs));
  b.w = 2 * b.pad + b.swatch + 0.5 * st.legend_fs + tw;
  b.h = 2 * b.pad + b.row * static_cast<double>(e.size()) - (b.row - st.legend_fs * 1.2);
  return b;
}

// Picks the plot-area corner whose legend rectangle covers the fewest
// occupied sample pixels.
Vec2 place_legend(const PlotFrame& f, const LegendBox& b, double inset, const std::vector<Vec2>& occupied_px) {
  const std::array<Vec2, 4> cand = {Vec2(f.left_px + f.width_px - inset - b.w, f.top_px + inset),
                                    Vec2(f.left_px + inset, f.top_px + inset),
                                    Vec2(f.left_px + f.width_px - inset - b.w, f.top_px + f.height_px - inset - b.h),
                                    Vec2(f.left_px + inset, f.top_px + f.height_px - inset - b.h)};
  std::size_t best = 0;
  long best_score = std::numeric_limits<long>::max();
  for (std::size_t i = 0; i < cand.size(); ++i) {
    long score = 0;
    for (const Vec2& p : occupied_px) {
      if (p.x() >= cand[i].x() - inset && p.x() <= cand[i].x() + b.w + inset && p.y() >= cand[i].y() - inset &&
          p.y() <= cand[i].y() + b.h + inset) {
        ++score;
      }
    }
    if (score < best_score) {
      best_score = score;
      best = i;
    }
  }
  return cand[best];
}

void draw_legend(cairo_t* cr, const Style& st, const std::vector<LegendEntry>& entries, const Vec2& at,
                 const LegendBox& b) {
  if (entries.empty()) return;
  cairo_save(cr);
  cairo_rectangle(cr, at.x(), at.y(), b.w, b.h);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.55, 0.55, 0.6);
  cairo_set_line_width(cr, st.line);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double cy = at.y() + b.pad + 0.6 * st.legend_fs + b.row * static_cast<double>(i);
    const double x0 = at.x() + b.pad, x1 = x0 + b.swatch;
    cairo_new_path(cr);
    switch (e.kind) {
      case LegendEntry::Kind::kLine:
      case LegendEntry::Kind::kDashed:
      case LegendEntry::Kind::kDotted:
      case LegendEntry::Kind::kHalo: {
        set_color(cr, e.color);
        cairo_set_line_width(cr, e.width);
        cairo_set_line_cap(cr, e.kind == LegendEntry::Kind::kDashed ? CAIRO_LINE_CAP_BUTT : CAIRO_LINE_CAP_ROUND);
        if (e.kind == LegendEntry::Kind::kDashed) {
          const double d[2] = {3.2 * e.width, 2.2 * e.width};
          cairo_set_dash(cr, d, 2, 0);
        } else if (e.kind == LegendEntry::Kind::kDotted) {
          const double d[2] = {0.0, 2.4 * e.width};  // round caps turn zero-length dashes into dots
          cairo_set_dash(cr, d, 2, 0);
        }
        cairo_move_to(cr, x0 + 0.5 * e.width, cy);
        cairo_line_to(cr, x1 - 0.5 * e.width, cy);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
        break;
      }
      case LegendEntry::Kind::kPatch:
        cairo_rectangle(cr, x0, cy - 0.45 * st.legend_fs, b.swatch, 0.9 * st.legend_fs);
        set_color(cr, e.color);
        cairo_fill_preserve(cr);
        set_color(cr, e.edge);
        cairo_set_line_width(cr, 1.2 * st.line);
        cairo_stroke(cr);
        break;
      default:
        draw_symbol(cr, e.kind, 0.5 * (x0 + x1), cy, 0.42 * st.legend_fs, e.color, e.edge, 1.2 * st.line);
        break;
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
    draw_text(cr, e.label, x1 + 0.5 * st.legend_fs, cy, st.legend_fs, HAlign::kLeft, VAlign::kMiddle);
  }
  cairo_restore(cr);
}

// ---------------------------------------------------------------- paths

// Strokes a polyline in data coordinates; non-finite samples break it. With
// a mask, only segments i->i+1 with mask[i] != 0 are drawn.
void path_polyline(cairo_t* cr, const PlotFrame& f, const std::vector<Vec2>& pts, const std::vector<std::uint8_t>* mask) {
  bool open = false;  // a sub-path is open and ends at the previous sample
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].allFinite()) {
      open = false;
      continue;
    }
    const bool seg_on = mask == nullptr || (i < mask->size() && (*mask)[i] != 0);  // segment i -> i+1
    const Vec2 p = f.to_pixel(pts[i]);
    if (open) {
      cairo_line_to(cr, p.x(), p.y());
      open = seg_on;
    } else if (seg_on) {
      cairo_move_to(cr, p.x(), p.y());
      // A lone point (no following segment) still shows as a round dot.
      const bool next_ok = i + 1 < pts.size() && pts[i + 1].allFinite();
      if (!next_ok && mask == nullptr) cairo_line_to(cr, p.x(), p.y());
      open = true;
    }
  }
}

void stroke_polyline(cairo_t* cr, const PlotFrame& f, const std::vector<Vec2>& pts, const std::vector<std::uint8_t>* mask,
                     const Rgba& color, double width, Stroke stroke) {
  if (pts.empty()) return;
  cairo_save(cr);
  cairo_new_path(cr);
  path_polyline(cr, f, pts, mask);
  set_color(cr, color);
  cairo_set_line_width(cr, width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (stroke == Stroke::kDashed) {
    const double d[2] = {4.0 * width, 2.6 * width};
    cairo_set_dash(cr, d, 2, 0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  } else if (stroke == Stroke::kDotted) {
    const double d[2] = {0.0, 2.4 * width};  // round caps turn zero-length dashes into dots
    cairo_set_dash(cr, d, 2, 0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  } else {
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

bool any_true(const std::vector<std::uint8_t>& v) {
  return std::any_of(v.begin(), v.end(), [](std::uint8_t b) { return b != 0; });
}

// ---------------------------------------------------------------- X-Y plots

Rgba palette(std::size_t i) {
  static const Rgba p[] = {{0.10f, 0.36f, 0.82f, 1.f}, {0.88f, 0.30f, 0.08f, 1.f}, {0.15f, 0.62f, 0.25f, 1.f},
                           {0.58f, 0.25f, 0.72f, 1.f}, {0.05f, 0.65f, 0.70f, 1.f}, {0.75f, 0.55f, 0.05f, 1.f}};
  return p[i % (sizeof(p) / sizeof(p[0]))];
}

}  // namespace apfsim::render::detail
