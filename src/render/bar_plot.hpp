// Grouped bar chart with interval whiskers (cairo), e.g. the success rate of
// each method per scenario with its 95% Wilson interval (apfsim batch
// report.png). Same look and scaling as render/plot.hpp.
#pragma once

#include "render/image.hpp"
#include "render/plot.hpp"

#include <optional>
#include <string>
#include <vector>

namespace apfsim::render {

struct BarGroup {
  std::string label;           // under the group, e.g. the scenario name
  std::vector<double> values;  // one per series; non-finite: no bar
  std::vector<double> lo, hi;  // optional whiskers per series (same length as values, or empty)
  std::vector<std::string> annotations;  // optional text above each bar, e.g. "97% (n=200)"
};

struct BarPlotSpec {
  std::string title;
  std::string y_label;
  std::vector<std::string> series;  // legend, one per bar in a group
  std::vector<Rgba> colors;         // optional, per series (default: the plot palette)
  std::vector<BarGroup> groups;
  std::optional<double> y_min, y_max;  // default: 0 and the largest value/whisker + 10%
  bool percent = false;                // tick labels as percentages of 1
};

Status render_bar_plot(const BarPlotSpec& spec, const PlotOptions& opt, Image* out, PlotFrame* frame = nullptr);
Status write_bar_plot_png(const std::string& path, const BarPlotSpec& spec, const PlotOptions& opt,
                          PlotFrame* frame = nullptr);

}  // namespace apfsim::render
