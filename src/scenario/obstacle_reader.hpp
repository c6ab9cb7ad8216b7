// Reading world.obstacles: each item's one shape key, its pose and size, and
// mesh files (resolved beside the scenario, loaded once per (file, scale),
// bounded). Internal to apfsim_scenario; errors are detail::ReadError.
#pragma once

#include "scenario/scenario.hpp"
#include "scenario/yaml_section.hpp"

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace apfsim::scenario::detail {

// p resolved against dir, absolute (scenario.resolved.yaml, written into the
// run directory, must still find the files).
std::string resolve(const std::string& dir, const std::string& p);

// A path named by the scenario must be a regular file (not a directory, a
// device such as /dev/zero or a FIFO, which would hang or exhaust memory).
// Returns "" or the problem; a missing file is left to the loader that
// reports it in its own words.
std::string file_kind_problem(const std::string& p, const std::string& expected);

// "once", "loop" or "pingpong": a path motion's mode in a file.
const char* motion_mode_name(ObstacleMotion::Mode m);

// "box", "cylinder", "sphere" or "mesh": the item's key in a file.
std::string shape_name(const Shape& s);

// Reads world.obstacles (the list under `w`, absent or null: none) into *out,
// with the per-world limits (count, triangles in all).
void read_obstacles(Section& w, const std::string& dir, std::vector<ObstacleSpec>* out);

}  // namespace apfsim::scenario::detail
