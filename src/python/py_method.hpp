// A Python avoidance method on the C++ interface
// (planning/method/avoidance_method.hpp): apfsim.register_method(name,
// factory) puts a slot in the registry whose factory makes a PyMethod; the
// run loop then flies it like a built-in one, from any thread.
//
// Each run calls factory() once, then obj.reset(scenario) and, every control
// tick, obj.command(observation), which returns an apfsim command (Follow,
// Velocity, GoalPoint, Offset). With obj.diagnostic_names() the method names
// scalar diagnostics; obj.diagnostics() is then called after every command
// and its values are logged as m_<name> columns. The GIL is taken only around
// these calls. A Python exception ends the run `diverged` with the exception
// as its message; apfsim.run then raises apfsim.MethodError with the
// traceback (last_method_error()).
#pragma once

#include "core/geometry.hpp"
#include "core/types.hpp"
#include "planning/apf/apf_forces.hpp"
#include "planning/apf/supervisor.hpp"

#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

namespace apfsim::python {

namespace py = pybind11;

// What command(observation) sees: a copy of the tick's observation (it may
// be kept past the call).
struct Observation {
  double t_s = 0.0;
  VehicleState state;
  Vec3 p_sensor_W_m = Vec3::Zero(), p_virtual_W_m = Vec3::Zero();
  double plan_time_s = 0.0;
  TrajectoryPoint planned;
  double phi_rad = 0.0;
  std::vector<PerceivedObstacle> obstacles;
  Vec3 goal_W_m = Vec3::Zero();
  std::vector<Vec3> waypoints_W_m;
};

// What command(observation) returns: apfsim.Follow, Velocity, GoalPoint and
// Offset are this class with one kind each. The forces, when given, are the
// log's f_rt, f_rr and f_t (and f_t_norm) for the tick.
struct Command {
  planning::MotionCommand motion;
  std::optional<planning::ApfForces> forces;
};

// Registers (or, for a name a Python method already holds, replaces) the
// method `name`. Throws ValueError on a name the registry refuses (taken by a
// built-in, or not [a-z0-9_]+).
void register_python_method(const std::string& name, py::object factory, const std::string& description);

// The traceback of the last Python exception a method raised on this thread
// (empty: none); taken clears it.
std::string take_method_error();

// Binds Observation, Command and its four kinds into m.
void bind_method_types(py::module_& m);

}  // namespace apfsim::python
