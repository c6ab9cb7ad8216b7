// Reading back what a run directory holds (report.hpp writes it): the
// logged series, the summary's label, the plans. `apfsim render` and
// `apfsim view` (replay.hpp) draw from these, never from the flight.
#pragma once

#include "app/json_io.hpp"
#include "app/run_series.hpp"
#include "scenario/scenario.hpp"

#include <fstream>
#include <string>
#include <vector>

namespace apfsim::app {

// log.csv's columns the images and the replay need: data rows 0, stride,
// 2 stride, ... and always the last.
bool read_series(const std::string& path, RunSeries* out, std::string* error, std::size_t stride = 1);

// The time between log.csv's first two rows (s), or 0 when it has fewer
// than two rows or they do not increase.
double log_row_spacing_s(const std::string& path);

// The method and status of a run's summary.json, read once ("?" for what
// cannot be read or is absent).
struct RunLabel {
  std::string method = "?", status = "?";
};
RunLabel read_run_label(const std::string& summary_path);
// The same of a summary already parsed (anything but an object gives "?").
RunLabel run_label_of(const Json& summary);

// The scenario's first plan (TOPP-RA), sampled at 10 Hz; empty if it
// cannot be planned.
std::vector<Vec3> planned_points(const scenario::Scenario& s);

// An optional CSV a run may have written (plans.csv, obstacles.csv): opened
// with its header line read, *present false when there is no such file;
// false with *error when its header is not `header`.
bool open_optional_csv(const std::string& path, const std::string& header, std::ifstream* in, bool* present,
                       std::string* error);

// plans.csv (flight_io.hpp plans_csv's format) into one point list per
// re-plan; a run without the file re-planned never (true, nothing read).
bool read_plans(const std::string& path, std::vector<std::vector<Vec3>>* out, std::string* error);

}  // namespace apfsim::app
