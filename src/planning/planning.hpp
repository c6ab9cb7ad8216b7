// Umbrella header of the planning layer.
#pragma once

#include "planning/apf/apf_forces.hpp"
#include "planning/apf/supervisor.hpp"
#include "planning/method/apf_method.hpp"
#include "planning/method/avoidance_method.hpp"
#include "planning/path/cubic_spline_path.hpp"
#include "planning/replan/replanner.hpp"
#include "planning/toppra/toppra.hpp"
#include "planning/toppra/trajectory.hpp"
