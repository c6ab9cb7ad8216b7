// Internal to apfsim_render: cairo <-> Image conversions and text helpers.
#pragma once

#include "render/image.hpp"
#include "render/plot.hpp"

#include <cairo.h>

#include <string>

namespace apfsim::render::detail {

// Copies an ARGB32 (premultiplied, native endian) surface into RGBA8.
Status image_from_surface(cairo_surface_t* surface, Image* out);
// New ARGB32 surface holding a copy of `img` (caller destroys it).
cairo_surface_t* surface_from_image(const Image& img);

void set_color(cairo_t* cr, const Rgba& c);
void set_color(cairo_t* cr, const Rgba& c, double alpha);

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };
// Draws UTF-8 text anchored at (x, y); `angle_rad` rotates about the anchor.
void draw_text(cairo_t* cr, const std::string& text, double x, double y, double size_px, HAlign ha, VAlign va,
               bool bold = false, double angle_rad = 0.0);
double text_width(cairo_t* cr, const std::string& text, double size_px, bool bold = false);

// Font sizes and line width of the 2D plots, in pixels: the sizes at
// 1600x1200, scaled with the image (k) and PlotOptions::font_scale.
struct PlotStyle {
  double k = 1.0;  // pixel scale relative to 1600x1200
  double title_fs = 34, label_fs = 28, tick_fs = 23, legend_fs = 23, note_fs = 18;
  double line = 1.0;
};
PlotStyle make_plot_style(const PlotOptions& opt);

// Title in a translucent box, top-left, on an existing image.
Status overlay_title(Image* img, const std::string& title);

}  // namespace apfsim::render::detail
