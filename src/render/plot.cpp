// The data->pixel mapping of the 2D plots (PlotFrame) and their axis ticks:
// nice_ticks() and format_tick(), shared by every plot kind.
#include "render/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace apfsim::render {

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

}  // namespace apfsim::render
