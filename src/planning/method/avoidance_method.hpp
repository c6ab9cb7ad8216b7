// The avoidance-method interface: what the run loop asks of a method every
// control tick, and the registry of methods by name (`apfsim methods`).
//
// Each tick the loop hands the method an observation (time, vehicle state,
// the plan in force and its heading phi, the perceived obstacles with their
// tracks, the goal and the waypoints not yet reached) and the method answers
// with a MotionCommand: follow the plan, fly a velocity, fly to a goal point
// under the MPC's limits, or fly the plan displaced by an offset (the command
// kinds the APF supervisor executes, supervisor.hpp). A method may keep state
// between ticks; reset() starts a run. It may also name scalar diagnostics,
// which the loop logs as extra log.csv columns m_<name>.
//
// The built-in methods (`modified`, `conventional`, `khatib`) are
// planning/method/apf_method.hpp. Eigen only; nothing here throws.
#pragma once

#include "core/geometry.hpp"
#include "core/types.hpp"
#include "planning/apf/apf_forces.hpp"
#include "planning/apf/supervisor.hpp"
#include "planning/toppra/trajectory.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace apfsim::planning {

// What a method knows of the run before the first tick.
struct MethodContext {
  ApfParams forces;             // the scenario's force-law parameters (apf.k_rt, k_rr, d0, ...; Table I)
  SupervisorConfig supervisor;  // the scenario's supervisor config (apf.command, ..., v_max, thresholds, ground)
  double lookahead_s = 0.0;     // apf.lookahead_s (an extension; 0: static)
  bool evaluate_at_sensor = true;  // apf.evaluate_at: sensor (true) or centre_of_mass
  AxisLimits limits;            // uav.v_max, uav.a_max
  std::vector<Vec3> route_W_m;  // start followed by the waypoints (the last is the goal)
  std::vector<double> offsets_s;  // the MPC reference sample times from now (tau_i)
  // The run's whole scenario as resolved YAML (scenario.resolved.yaml), for
  // methods that read more than the fields above (a Python method's
  // reset(scenario) gets it as an apfsim.Scenario). Plain text: planning does
  // not see the scenario layer.
  std::string scenario_yaml;
};

// What a method sees in one control tick. Pointers are valid for the call.
struct MethodObservation {
  double t_s = 0.0;                    // mission time
  VehicleState state;                  // the vehicle (centre of mass, world frame)
  Vec3 p_sensor_W_m = Vec3::Zero();    // the LiDAR origin the obstacles were seen from
  Vec3 p_virtual_W_m = Vec3::Zero();   // the MPC's virtual vehicle (velocity commands move from it)
  const Trajectory* plan = nullptr;    // the plan in force ...
  double plan_time_s = 0.0;            // ... at its own clock (re-plans restart it)
  TrajectoryPoint planned;             // plan->sample(plan_time_s)
  double phi_rad = 0.0;                // the plan's heading (Eq. 7's phi; supervisor.hpp TrajectoryHeading)
  const std::vector<PerceivedObstacle>* obstacles = nullptr;  // the latest scan's clusters, with track velocity
  Vec3 goal_W_m = Vec3::Zero();
  std::vector<Vec3> waypoints_W_m;     // not yet reached, in order (the last is the goal)
};

class AvoidanceMethod {
 public:
  virtual ~AvoidanceMethod() = default;
  // Starts a run; kInvalidInput on a context it cannot work with.
  virtual Status reset(const MethodContext& context) = 0;
  // One control tick.
  virtual MotionCommand command(const MethodObservation& obs) = 0;
  // The APF fields this tick's command came from, for the log's f_rt, f_rr,
  // f_t columns (nullptr: the method has none; the columns read 0).
  virtual const ApfForces* apf_forces() const { return nullptr; }
  // Names of the scalar diagnostics (fixed after reset) and this tick's values.
  virtual std::vector<std::string> diagnostic_names() const { return {}; }
  virtual std::vector<double> diagnostics() const { return {}; }
  // Ok while the method can go on. An error (say a Python method raised)
  // ends the run `diverged` after the tick it failed in, with its message.
  virtual Status status() const { return Status::Ok(); }
};

struct MethodInfo {
  std::string name;         // what --method and --methods take
  std::string description;  // one line, for `apfsim methods`
  std::function<std::unique_ptr<AvoidanceMethod>()> factory;
};

// The registry: the built-in methods, then any registered later, by name.
// register_method fails (false) on an empty or taken name, or a name that is
// not [a-z0-9_]+. Not thread-safe against concurrent registration; lookups
// after registration are.
bool register_method(MethodInfo info);
const MethodInfo* find_method(const std::string& name);
std::vector<MethodInfo> registered_methods();

}  // namespace apfsim::planning
