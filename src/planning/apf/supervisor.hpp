// The APF supervisor of Batinovic et al. (Sec. III-C, Fig. 2): the switch
// between following the TOPP-RA trajectory and flying the potential field,
// the running trajectory clock, and the mapping of F_t onto the MPC tracker's
// horizon reference. Eigen only; the run loop calls tick() once per control
// tick and hands the reference it fills to the MPC. Nothing here throws.
//
// Switch (Sec. III-C): the APF flies while |F_t| >= f_threshold. With a
// hysteresis band (f_threshold_off < f_threshold, an extension; the paper's
// switch is f_threshold_off == f_threshold) it switches on at f_threshold and
// off below f_threshold_off.
//
// Re-planning (mission.replan, planning/replan/replanner.hpp): with a
// Replanner attached, the supervisor tells it where the vehicle is every
// tick and asks it at every switch-off; when it re-plans, the new plan is
// followed from this tick on and the trajectory clock restarts on it
// (trajectory time = t - the plan's t_start_s).
//
// Clock: "Let the APF method trigger at the time t_k ... the time needed for
// the APF method to be deactivated ... t_o ... the UAV continues ...
// following the trajectory point with state x(t_k + t_o)." The trajectory
// clock therefore runs through an activation: the trajectory time is the
// mission time t, and on deactivation the reference resumes at
// x(t_k + t_o) = x(t). Past the trajectory's end, x(t) is the goal at rest.
//
// How F_t becomes motion (the paper does not say; `apf.command`):
//   kVelocity:           v = sat(gain F_t); the horizon moves along v from the
//                        MPC's virtual vehicle p_v: r_i = p_v + v tau_i.
//   kVelocityCorrection: v = sat(v_plan(t) + gain F_t), r_i = p_v + v tau_i:
//                        the field corrects the planned motion ("the local
//                        part utilize[s] the APF method for the planned
//                        trajectory corrections").
//   kGoalPoint:          r_i = q + gain F_t for every i: the MPC flies to a
//                        goal point under its hard limits ("the tracker
//                        enables safe and stable flight, regardless of the
//                        goal point resulting from the potential fields").
//   kCorrection:         r_i = x(t + tau_i) + gain F_t: the planned points
//                        displaced by the field.
// tau_i are the MPC's reference offsets, sat() brings a velocity inside the
// v_max box (per axis or keeping its direction), q is the vehicle's centre.
// In the velocity readings gain is (m/s) per unit of F_t, in the position
// readings m per unit of F_t; gain 1 reads F_t literally in m/s or m.
//
// Altitude floor (when there is a ground): the ground is removed before
// clustering, so nothing in the field resists a descent. The supervisor never
// commands a descent below min_altitude: a velocity's v_z is limited so that
// the virtual vehicle reaches the floor within 1 s at most, never passes it;
// a position reading's displacement is limited so that no reference sample
// lies below min(floor, the undisplaced sample). min_altitude 0 disables it.
//
// Attraction (the `khatib` baseline, not the paper's method, where U_a = 0):
// the APF is always active and v = sat(F_att + gain F_t) with the attractive
// F_att = k_att (q_g - q) already in m/s (saturated at att_max), whatever the
// command reading.
#pragma once

#include "core/types.hpp"
#include "planning/apf/apf_forces.hpp"
#include "planning/replan/replanner.hpp"
#include "planning/toppra/trajectory.hpp"

#include <string>
#include <vector>

namespace apfsim::planning {

enum class ApfCommand { kVelocity, kVelocityCorrection, kGoalPoint, kCorrection };
bool parse_apf_command(const std::string& text, ApfCommand* out);
const char* apf_command_name(ApfCommand c);

enum class VelocitySaturation { kPerAxis, kDirection };

// A velocity brought inside the box |v_i| <= v_max_i: clipped per axis (the
// direction may turn by up to 45 deg), or scaled as a whole so that the
// tightest axis sits at its limit (the direction is kept).
Vec3 saturate_velocity(const Vec3& v_W_mps, const Vec3& v_max_mps, VelocitySaturation mode);

// The scenario's apf section holds one (scenario::ApfSpec::supervisor):
// command, velocity_gain, saturation, min_altitude_m, k_att_per_s and
// att_max_mps are its keys; v_max_mps, the thresholds, ground and attraction
// come from other sections and are set by the run.
struct SupervisorConfig {
  ApfCommand command = ApfCommand::kVelocityCorrection;  // apf.command
  double velocity_gain = 1.0;  // apf.velocity_gain: (m/s) or m per unit of F_t, see the header
  VelocitySaturation saturation = VelocitySaturation::kPerAxis;  // apf.velocity_saturation
  Vec3 v_max_mps = Vec3::Constant(2.0);  // the run sets uav.v_max
  double f_threshold = 0.2;      // the run sets apf.f_threshold: switch on at |F_t| >= this
  double f_threshold_off = 0.2;  // the run sets apf.f_threshold_off: switch off at |F_t| < this (<= f_threshold)
  bool ground = true;            // the run sets world.ground: the altitude floor applies only with a ground
  double min_altitude_m = 1.0;   // apf.min_altitude; 0: no floor
  // The khatib baseline: attraction to the goal, always active.
  bool attraction = false;       // the run sets it for the khatib method
  double k_att_per_s = 1.0;      // apf.k_att: (m/s) per m
  double att_max_mps = 2.0;      // apf.att_max
};

// What drives the MPC's reference in one tick: the plan, or a command of one
// of the kinds the APF readings produce (any avoidance method may return one,
// planning/method/avoidance_method.hpp).
struct MotionCommand {
  enum class Kind {
    kFollow,     // the plan in force: r_i = x(t + tau_i)
    kVelocity,   // value in m/s: r_i = p_v + value tau_i
    kGoalPoint,  // value in m: r_i = value for every i (the MPC flies there under its limits)
    kOffset,     // value in m: r_i = x(t + tau_i) + value (the plan displaced)
  };
  Kind kind = Kind::kFollow;
  Vec3 value = Vec3::Zero();
};

// kInvalidInput when a config cannot be flown (gains, limits, thresholds).
Status validate_supervisor_config(const SupervisorConfig& config);

// The paper's switch and the readings of F_t (the header's first half): this
// tick's forces in, a MotionCommand out. Keeps the hysteresis state; the
// built-in methods and ApfSupervisor::tick use it.
class ApfSwitch {
 public:
  void configure(const SupervisorConfig& config);  // validated by the caller
  void reset() { was_active_ = false; }
  // plan at plan_time_s: v_plan (velocity_correction) and the undisplaced
  // samples at plan_time_s + offsets_s (the floor of the position readings).
  MotionCommand decide(const ApfForces& forces, const Vec3& q_W_m, const Vec3& p_virtual_W_m, const Vec3& goal_W_m,
                       const Trajectory& plan, double plan_time_s, const std::vector<double>& offsets_s);

 private:
  Vec3 floor_velocity(const Vec3& v_W_mps, const Vec3& p_virtual_W_m) const;
  Vec3 floor_offset(const Vec3& offset_W_m, const std::vector<Vec3>& undisplaced) const;

  SupervisorConfig config_;
  std::vector<Vec3> base_;  // work: undisplaced reference samples
  bool was_active_ = false;
};

// What the supervisor decided in one tick (logged by the run loop).
struct SupervisorTick {
  bool active = false;          // the APF flies this tick
  bool switched_on = false;     // ... and did not in the previous one
  bool switched_off = false;    // the previous tick flew the APF, this one follows
  double trajectory_time_s = 0; // the trajectory clock (= mission time t, or t - the re-plan's time)
  bool replanned = false;       // a new plan starts this tick (mission.replan)
  int plan = 0;                 // the plan in force: 0 the first, k the k-th re-plan
  double t_k_s = -1;            // start of the current (or last) activation; -1: none yet
  double t_o_s = 0;             // its length so far (or its total once it ended)
  Vec3 v_cmd_W_mps = Vec3::Zero();    // velocity commands: the velocity
  Vec3 offset_W_m = Vec3::Zero();     // position commands: the displacement (goal point: from q)
  Vec3 goal_point_W_m = Vec3::Zero(); // goal_point: q + offset
};

struct SupervisorInput {
  double t_s = 0;                       // mission time
  Vec3 q_W_m = Vec3::Zero();            // vehicle centre (goal point, attraction, re-plan)
  Vec3 v_W_mps = Vec3::Zero();          // vehicle velocity (re-plan)
  Vec3 p_virtual_W_m = Vec3::Zero();    // the MPC's virtual vehicle (velocity readings)
  ApfForces forces;                     // this tick's F_rt, F_rr, F_t
  Vec3 goal_W_m = Vec3::Zero();         // the mission goal (attraction)
};

// The executor: the trajectory clock, the re-plans, and the MPC reference
// built from a MotionCommand; tick() also decides, with its own ApfSwitch.
class ApfSupervisor {
 public:
  // offsets_s: the MPC reference sample times from now (tau_i). The
  // trajectory must outlive the supervisor. kInvalidInput on a bad config.
  Status configure(const SupervisorConfig& config, const Trajectory* trajectory, std::vector<double> offsets_s);
  void reset();
  // Optional: re-plan at switch-offs (it must outlive the supervisor; its
  // first plan is the trajectory given to configure). nullptr: never.
  void set_replanner(Replanner* replanner) { replanner_ = replanner; }
  // The trajectory in force and the mission time its clock started at.
  const Trajectory& trajectory() const { return *trajectory_; }
  double trajectory_start_s() const { return t0_s_; }

  // One control tick of the paper's method: decides (ApfSwitch) and fills
  // *reference (offsets().size() samples).
  const SupervisorTick& tick(const SupervisorInput& in, std::vector<Vec3>* reference);
  // One control tick with a command decided elsewhere (any avoidance
  // method): the APF is active while the command is not kFollow.
  const SupervisorTick& execute(double t_s, const MotionCommand& command, const Vec3& q_W_m, const Vec3& v_W_mps,
                                const Vec3& p_virtual_W_m, std::vector<Vec3>* reference);

  const SupervisorTick& last() const { return last_; }
  const std::vector<double>& offsets_s() const { return offsets_s_; }

 private:
  // At a switch-off, asks the replanner (if any) and adopts its new plan.
  void replan(double t_s, const Vec3& q_W_m, const Vec3& v_W_mps, SupervisorTick* k);

  ApfSwitch switch_;  // tick()'s decisions (execute() takes them from elsewhere)
  const Trajectory* trajectory_ = nullptr;
  const Trajectory* first_ = nullptr;
  Replanner* replanner_ = nullptr;
  double t0_s_ = 0.0;
  std::vector<double> offsets_s_;
  SupervisorTick last_;
};

// Heading phi of the trajectory used by the rotational field (Eq. 7): the
// planned horizontal velocity direction at trajectory time t; where that is
// zero (at rest at the ends), the direction from the vehicle to the next
// waypoint not yet reached along the path.
class TrajectoryHeading {
 public:
  // points: start followed by the waypoints, as planned.
  TrajectoryHeading(const Trajectory& trajectory, std::vector<Vec3> points);
  double operator()(const TrajectoryPoint& planned, const Vec3& q_W_m);

 private:
  const Trajectory& trajectory_;
  std::vector<Vec3> points_;
  std::vector<double> chord_m_;
  double last_rad_ = 0.0;
};

}  // namespace apfsim::planning
