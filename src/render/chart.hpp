// The chart toolkit of the 2D plots (internal to apfsim_render): the canvas,
// the plot-area layout, title, grid, frame with ticks and labels, the legend,
// polylines and the series palette, shared by the X-Y and compare
// (xy_plot.cpp), force (force_plot.cpp) and bar (bar_plot.cpp) plots.
#pragma once

#include "render/cairo_util.hpp"
#include "render/image.hpp"
#include "render/plot.hpp"

#include <cairo.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace apfsim::render::detail {

using Style = PlotStyle;

// Plot area, ticks and the width of the y tick labels.
struct Axes {
  PlotFrame f;
  std::vector<double> xt, yt;
  double ylw = 0.0;
};


// A white ARGB32 surface of the plot's size; `what` starts the messages.
struct Canvas {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  ~Canvas() {
    if (cr) cairo_destroy(cr);
    if (surface) cairo_surface_destroy(surface);
  }
};

struct LegendEntry {
  enum class Kind { kLine, kDashed, kPatch, kCircle, kStar, kSquare, kHalo, kDotted } kind = Kind::kLine;
  Rgba color;
  Rgba edge{0.f, 0.f, 0.f, 1.f};
  double width = 3.0;  // line width in px
  std::string label;
};

struct LegendBox {
  double w = 0, h = 0, row = 0, swatch = 0, pad = 0;
};

Style make_style(const PlotOptions& opt);
Status open_canvas(const PlotOptions& opt, Canvas* c, const std::string& what = "plot");
Status close_canvas(Canvas* c, Image* out, const std::string& what = "plot");
void place_plot_area(const Style& st, const PlotOptions& opt, double ytick_label_w, bool has_title, PlotFrame* f);
double max_tick_label_width(cairo_t* cr, const std::vector<double>& ticks, const Style& st);
int tick_target(double len_px, double k, double per_px);
void draw_title(cairo_t* cr, const Style& st, const PlotOptions& opt, const std::string& title);
void draw_grid(cairo_t* cr, const Style& st, const PlotFrame& f, const std::vector<double>& xt, const std::vector<double>& yt);
void draw_frame_ticks_labels(cairo_t* cr, const Style& st, const PlotFrame& f, const std::vector<double>& xt, const std::vector<double>& yt, const std::string& xlabel, const std::string& ylabel, double ytick_label_w);
void star_path(cairo_t* cr, double cx, double cy, double r);
void draw_symbol(cairo_t* cr, LegendEntry::Kind kind, double cx, double cy, double r, const Rgba& fill, const Rgba& edge, double edge_w);
LegendBox measure_legend(cairo_t* cr, const Style& st, const std::vector<LegendEntry>& e);
Vec2 place_legend(const PlotFrame& f, const LegendBox& b, double inset, const std::vector<Vec2>& occupied_px);
void draw_legend(cairo_t* cr, const Style& st, const std::vector<LegendEntry>& entries, const Vec2& at, const LegendBox& b);
void path_polyline(cairo_t* cr, const PlotFrame& f, const std::vector<Vec2>& pts, const std::vector<std::uint8_t>* mask);
enum class Stroke { kSolid, kDashed, kDotted };
void stroke_polyline(cairo_t* cr, const PlotFrame& f, const std::vector<Vec2>& pts, const std::vector<std::uint8_t>* mask, const Rgba& color, double width, Stroke stroke);
bool any_true(const std::vector<std::uint8_t>& v);
Rgba palette(std::size_t i);

}  // namespace apfsim::render::detail
