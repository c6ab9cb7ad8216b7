// The start and every waypoint against the world: not inside an obstacle,
// not closer to one than the vehicle's radius, not in the ground. Exact
// distances (sim/clearance) with a bounding-box shortcut for meshes and a
// cap on the work. Internal to apfsim_scenario; errors are detail::ReadError.
#pragma once

#include "scenario/scenario.hpp"
#include "sim/vehicle_model.hpp"

#include <string>

namespace apfsim::scenario::detail {

void check_points_clear(const std::string& path, const Scenario& s, const sim::VehicleModel& vehicle);

}  // namespace apfsim::scenario::detail
