#include "render/cairo_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace apfsim::render::detail {

Status image_from_surface(cairo_surface_t* surface, Image* out) {
  if (!surface || cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    return Status::Error(Status::Code::kInternal, "cairo surface is invalid");
  }
  if (cairo_image_surface_get_format(surface) != CAIRO_FORMAT_ARGB32) {
    return Status::Error(Status::Code::kInternal, "cairo surface is not ARGB32");
  }
  cairo_surface_flush(surface);
  const int w = cairo_image_surface_get_width(surface);
  const int h = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  if (!data) return Status::Error(Status::Code::kInternal, "cairo surface has no data");
  Image img;
  img.resize(w, h);
  for (int y = 0; y < h; ++y) {
    const unsigned char* row = data + static_cast<std::ptrdiff_t>(y) * stride;
    for (int x = 0; x < w; ++x) {
      std::uint32_t px;
      std::memcpy(&px, row + 4 * x, 4);
      const unsigned a = (px >> 24) & 0xffu;
      unsigned r = (px >> 16) & 0xffu, g = (px >> 8) & 0xffu, b = px & 0xffu;
      if (a != 0 && a != 255) {
        r = std::min(255u, (r * 255u + a / 2) / a);
        g = std::min(255u, (g * 255u + a / 2) / a);
        b = std::min(255u, (b * 255u + a / 2) / a);
      }
      img.set(x, y, Pixel{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b),
                          static_cast<std::uint8_t>(a)});
    }
  }
  *out = std::move(img);
  return Status::Ok();
}

cairo_surface_t* surface_from_image(const Image& img) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, img.width, img.height);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) return s;
  cairo_surface_flush(s);
  unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < img.height; ++y) {
    unsigned char* row = data + static_cast<std::ptrdiff_t>(y) * stride;
    for (int x = 0; x < img.width; ++x) {
      const Pixel p = img.at(x, y);
      const unsigned a = p.a;
      const unsigned r = (p.r * a + 127u) / 255u, g = (p.g * a + 127u) / 255u, b = (p.b * a + 127u) / 255u;
      const std::uint32_t v = (a << 24) | (r << 16) | (g << 8) | b;
      std::memcpy(row + 4 * x, &v, 4);
    }
  }
  cairo_surface_mark_dirty(s);
  return s;
}

void set_color(cairo_t* cr, const Rgba& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }
void set_color(cairo_t* cr, const Rgba& c, double alpha) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

namespace {
void select_font(cairo_t* cr, double size_px, bool bold) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_px);
}
}  // namespace

double text_width(cairo_t* cr, const std::string& text, double size_px, bool bold) {
  select_font(cr, size_px, bold);
  cairo_text_extents_t te;
  cairo_text_extents(cr, text.c_str(), &te);
  return te.x_advance;
}

void draw_text(cairo_t* cr, const std::string& text, double x, double y, double size_px, HAlign ha, VAlign va,
               bool bold, double angle_rad) {
  if (text.empty()) return;
  select_font(cr, size_px, bold);
  cairo_text_extents_t te;
  cairo_text_extents(cr, text.c_str(), &te);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  double dx = 0.0, dy = 0.0;
  switch (ha) {
    case HAlign::kLeft: dx = 0.0; break;
    case HAlign::kCenter: dx = -0.5 * te.x_advance; break;
    case HAlign::kRight: dx = -te.x_advance; break;
  }
  // Vertical placement from font metrics (stable across strings).
  switch (va) {
    case VAlign::kTop: dy = fe.ascent; break;
    case VAlign::kMiddle: dy = 0.5 * (fe.ascent - fe.descent); break;
    case VAlign::kBaseline: dy = 0.0; break;
    case VAlign::kBottom: dy = -fe.descent; break;
  }
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle_rad);
  cairo_move_to(cr, dx, dy);
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

Status overlay_title(Image* img, const std::string& title) {
  if (!img || img->empty() || title.empty()) return Status::Ok();
  cairo_surface_t* s = surface_from_image(*img);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return Status::Error(Status::Code::kInternal, "overlay_title: cannot create cairo surface");
  }
  cairo_t* cr = cairo_create(s);
  const double scale = std::min(img->width / 1600.0, img->height / 1200.0);
  const double fs = std::max(9.0, 30.0 * scale);
  const double pad = 0.45 * fs;
  const double w = text_width(cr, title, fs, true);
  cairo_rectangle(cr, pad, pad, w + 2 * pad, 1.6 * fs);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.75);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  draw_text(cr, title, 2 * pad, pad + 0.8 * fs, fs, HAlign::kLeft, VAlign::kMiddle, true);
  cairo_destroy(cr);
  Image res;
  Status st = image_from_surface(s, &res);
  cairo_surface_destroy(s);
  if (!st.ok()) return st;
  *img = std::move(res);
  return Status::Ok();
}

PlotStyle make_plot_style(const PlotOptions& opt) {
  PlotStyle s;
  const double fs = std::isfinite(opt.font_scale) && opt.font_scale > 0 ? opt.font_scale : 1.0;
  s.k = std::max(0.15, std::min(opt.width / 1600.0, opt.height / 1200.0));
  const double kf = s.k * fs;
  s.title_fs = std::max(7.0, 34.0 * kf);
  s.label_fs = std::max(6.0, 28.0 * kf);
  s.tick_fs = std::max(6.0, 23.0 * kf);
  s.legend_fs = std::max(6.0, 23.0 * kf);
  s.note_fs = std::max(5.0, 18.0 * kf);
  s.line = std::max(0.5, s.k);
  return s;
}

}  // namespace apfsim::render::detail
