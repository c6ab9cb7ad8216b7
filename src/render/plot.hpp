// 2D plots with cairo: the X-Y path plot (paper Figs. 3, 5-7), a multi-path
// comparison over the same obstacles, and the force time series (Fig. 4).
// Every renderer returns the data->pixel mapping it used (PlotFrame).
#pragma once

#include "core/geometry.hpp"
#include "render/image.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace apfsim::render {

// Maps data coordinates to image pixels for one plot area. Pixel coordinates
// are continuous: x right, y down, (0, 0) the top-left corner of the image,
// so the pixel containing to_pixel(p) is (floor(x), floor(y)).
struct PlotFrame {
  double left_px = 0.0, top_px = 0.0, width_px = 1.0, height_px = 1.0;  // plot area
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;            // data shown
  Vec2 to_pixel(const Vec2& data) const;
  Vec2 to_data(const Vec2& pixel) const;
  bool contains_pixel(const Vec2& pixel) const;
  double px_per_unit_x() const { return width_px / (x_max - x_min); }
  double px_per_unit_y() const { return height_px / (y_max - y_min); }
};

struct PlotOptions {
  int width = 1600;
  int height = 1200;
  double font_scale = 1.0;  // on top of the automatic scale min(width/1600, height/1200)
};

// Extra marker (filled circle, no outline: its centre pixel has exactly
// `color`), drawn on top of everything else in the plot area.
struct XyMarker {
  Vec2 p = Vec2::Zero();
  Rgba color{0.f, 0.f, 0.f, 1.f};
  double radius_px = 8.0;
  std::string label;  // legend entry if non-empty
};

struct XyPlotSpec {
  std::string title;  // e.g. "s1_wall — modified — reached_goal"
  WorldGeometry world;  // obstacle footprints; ground ignored
  // Footprints filled faintly under everything else, e.g. every place a
  // moving obstacle passed (its swept area); ground ignored.
  WorldGeometry swept;
  std::string obstacle_label = "obstacle";
  std::string swept_label = "swept by a moving obstacle";
  std::vector<Vec2> planned;             // dashed
  std::vector<std::vector<Vec2>> replanned;  // later plans (mission.replan), dotted
  std::vector<Vec2> flown;               // solid
  std::vector<std::uint8_t> flown_active;  // per flown sample; segment i->i+1 highlighted if [i] != 0
  Vec2 start = Vec2::Zero();
  Vec2 goal = Vec2::Zero();
  bool show_start_goal = true;
  std::vector<Vec2> waypoints;
  std::vector<XyMarker> markers;
  std::string planned_label = "planned trajectory";
  std::string replanned_label = "re-planned trajectory";
  std::string flown_label = "flown path";
  std::string active_label = "APF active";
};

struct XyPath {
  std::string label;
  std::vector<Vec2> points;
  std::vector<std::uint8_t> active;  // optional; highlighted stretches drawn thicker, translucent
  std::optional<Rgba> color;         // default: palette by index
  bool dashed = false;
  float width_px = 3.5f;  // at 1600x1200
};

struct ComparePlotSpec {
  std::string title;
  WorldGeometry world;
  WorldGeometry swept;  // as XyPlotSpec::swept
  std::string obstacle_label = "obstacle";
  std::string swept_label = "swept by a moving obstacle";
  std::vector<Vec2> planned;
  std::vector<std::vector<Vec2>> replanned;  // as XyPlotSpec::replanned (usually left empty)
  std::vector<XyPath> paths;  // e.g. "modified", "conventional"
  Vec2 start = Vec2::Zero();
  Vec2 goal = Vec2::Zero();
  bool show_start_goal = true;
  std::vector<Vec2> waypoints;
  std::vector<XyMarker> markers;
  std::string planned_label = "planned trajectory";
  std::string replanned_label = "re-planned trajectory";
};

struct ForcePlotSpec {
  std::string title;
  std::vector<double> t_s, fx, fy, fmag;  // series shorter than t_s are drawn as far as they go
  std::vector<std::uint8_t> active;        // per sample; intervals shaded
  double f_threshold = 0.0;                // dashed horizontal line (skipped if not finite)
  std::string y_label = "repulsive force F\u209C";
  std::string active_label = "APF active";
};

// Renders into `out` (RGBA, opt.width x opt.height); `frame` gets the
// mapping used. Non-finite samples are skipped (they break lines).
Status render_xy_plot(const XyPlotSpec& spec, const PlotOptions& opt, Image* out, PlotFrame* frame = nullptr);
Status render_compare_plot(const ComparePlotSpec& spec, const PlotOptions& opt, Image* out,
                           PlotFrame* frame = nullptr);
Status render_force_plot(const ForcePlotSpec& spec, const PlotOptions& opt, Image* out, PlotFrame* frame = nullptr);

Status write_xy_plot_png(const std::string& path, const XyPlotSpec& spec, const PlotOptions& opt,
                         PlotFrame* frame = nullptr);
Status write_compare_plot_png(const std::string& path, const ComparePlotSpec& spec, const PlotOptions& opt,
                              PlotFrame* frame = nullptr);
Status write_force_plot_png(const std::string& path, const ForcePlotSpec& spec, const PlotOptions& opt,
                            PlotFrame* frame = nullptr);

// "Nice" tick positions (1, 2, 2.5, 5 x 10^k steps) inside [lo, hi], about
// `target` of them. Empty for a non-finite or empty range.
std::vector<double> nice_ticks(double lo, double hi, int target);
// Tick label with just enough decimals for `step`; never "-0".
std::string format_tick(double v, double step);

}  // namespace apfsim::render
