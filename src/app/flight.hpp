// The closed loop: TOPP-RA trajectory -> APF supervisor -> MPC tracker ->
// PID cascade -> mixer -> Bullet, with the LiDAR and clustering feeding the
// supervisor. Runs headless and deterministically; nothing here throws.
#pragma once

#include "core/geometry.hpp"
#include "core/types.hpp"
#include "app/run_series.hpp"
#include "planning/planning.hpp"
#include "scenario/scenario.hpp"

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace apfsim::app {

// An avoidance method, by its registered name (planning/method/
// avoidance_method.hpp: the built-ins modified, conventional and khatib, and
// any registered later). Parsed once at the CLI and file boundary.
class Method {
 public:
  Method() = default;  // modified
  static const Method kModified, kConventional, kKhatib;
  const std::string& name() const { return name_; }
  bool operator==(const Method& o) const { return name_ == o.name_; }
  bool operator!=(const Method& o) const { return name_ != o.name_; }

 private:
  explicit Method(std::string name) : name_(std::move(name)) {}
  friend bool parse_method(const std::string& s, Method* out);
  std::string name_ = "modified";
};
// How a run ended; the names are the `status` of summary.json.
enum class RunStatus { kReachedGoal, kCollision, kTimeout, kDiverged, kInterrupted };
const char* run_status_name(RunStatus s);
// True (and *out set) when s names a registered method.
bool parse_method(const std::string& s, Method* out);
std::string method_name(const Method& m);
// The registered names joined: "modified, conventional or khatib" (messages)
// and "modified | conventional | khatib" (help).
std::string method_names_or();
std::string method_names_bar();

// One 100 Hz log row. Units are in the CSV header (log_csv_header()).
struct LogRow {
  double t_s = 0;
  Vec3 p_W_m = Vec3::Zero(), v_W_mps = Vec3::Zero(), rpy_rad = Vec3::Zero();
  Vec3 sp_p_W_m = Vec3::Zero(), sp_v_W_mps = Vec3::Zero(), sp_a_W_mps2 = Vec3::Zero();
  Vec3 plan_p_W_m = Vec3::Zero();
  Vec3 f_rt = Vec3::Zero(), f_rr = Vec3::Zero(), f_t = Vec3::Zero();
  double f_t_norm = 0;
  bool apf_active = false;
  int clusters = 0;
  double clearance_m = 0;   // NaN/inf-free: -1 when there are no obstacles
  double phi_rad = 0;       // trajectory heading used by the APF
  int mpc_status = 0;       // 0 ok, else Status::Code of the tick
  double sp_yaw_rad = 0;    // the setpoint's heading (uav.yaw)
  int plan = 0;             // the plan in force: 0 the first, k after the k-th re-plan (mission.replan)
  std::vector<double> diagnostics;  // the method's named diagnostics (m_<name> columns), if it has any
};

struct RunSummary {
  std::string scenario;
  Method method = Method::kModified;
  std::uint64_t seed = 1;
  RunStatus status = RunStatus::kTimeout;
  std::string message;
  bool reached_goal = false, collided = false, oscillation = false;
  std::optional<double> time_to_goal_s;
  double planned_duration_s = 0, sim_time_s = 0, path_length_m = 0, planned_length_m = 0;
  std::optional<double> min_clearance_m;
  double max_deviation_m = 0, final_distance_m = 0, apf_active_s = 0;
  int apf_activations = 0;
  bool returned_to_trajectory = false;
  double wall_time_s = 0, real_time_factor = 0;
  // Extra diagnostics (beyond the contract).
  int collision_obstacle = -2;
  double time_limit_s = 0;
  int scans = 0;
  double perception_ms_per_scan = 0;         // mean wall time of a scan (ray cast, clustering, tracking)
  double perception_ms_per_scan_median = 0;  // its median over the run
  double approach_reversals = 0;
  int replans = 0;  // mission.replan: new plans made after an avoidance
};

// A re-plan made during a run (mission.replan: after_apf).
struct ReplanRecord {
  int plan = 1;                  // its index (the log's `plan` column from t_start_s on)
  double t_start_s = 0;          // mission time it was made at
  double requested_speed_mps = 0;  // the vehicle's speed then
  double start_speed_mps = 0;      // the speed the plan starts at (less where the limits demand it)
  double duration_s = 0;         // its own length in time
  std::vector<Vec3> points_W_m;  // its path at 10 Hz of its own clock (plans.csv)
};

// One row of obstacles.csv: a moving obstacle's position (its xyz: the
// centre of a primitive, a mesh's origin) at t_s.
struct ObstacleSample {
  double t_s = 0;
  int obstacle = 0;  // index in the resolved world.obstacles
  Vec3 p_W_m = Vec3::Zero();
};
constexpr double kObstacleLogRate_hz = 10.0;

// One row of tracks.csv: a track updated by a cluster of the scan at t_s.
struct TrackSample {
  double t_s = 0;
  int track = 0;
  Vec3 c_W_m = Vec3::Zero();    // filtered centroid
  Vec3 v_W_mps = Vec3::Zero();  // estimated velocity
  int points = 0;
};

struct RunResult {
  RunSummary summary;
  std::vector<LogRow> log;                            // every control tick, with RunOptions::keep_log
  bool log_streamed = false;                          // the rows went to RunOptions::log_sink
  RunSeries series;                                   // what the images draw (bounded: run_series.hpp)
  planning::Trajectory trajectory;
  std::vector<Vec3> planned_path_W_m;                 // the plan at every 10th control tick and its end
  std::vector<Eigen::Isometry3d> pose_history;        // 1 Hz, for renders
  std::vector<Eigen::Vector3f> last_cloud;            // last LiDAR scan (world)
  std::vector<ObstacleSample> obstacle_log;           // 10 Hz, moving obstacles only
  std::vector<TrackSample> track_log;                 // every scan, the tracks it updated
  std::vector<ReplanRecord> replans;                  // mission.replan: the later plans, in order
  std::vector<std::string> diagnostic_names;          // the method's diagnostics: log.csv columns m_<name>
  double resolved_time_limit_s = 0;
};

// Fault injection, for robustness tests (`apfsim run --inject-fault KIND@T`).
// At the first control tick at or after at_s a NaN is put into
//   kVehicleState: the simulated body's velocity (a physics blow-up),
//   kReference:    the MPC's reference (a planner or APF producing NaN),
//   kAttitude:     the body rates the attitude loop is given (a bad estimate).
// The run must then end with status `diverged`, its outputs written.
struct FaultInjection {
  enum class Kind { kNone, kVehicleState, kReference, kAttitude };
  Kind kind = Kind::kNone;
  double at_s = 0.0;
};
// "state@2.5" -> {kVehicleState, 2.5}; false (with *err set) on a bad text.
bool parse_fault(const std::string& text, FaultInjection* out, std::string* err);

// Where the log rows go as the flight makes them (log.csv streamed to its
// file: log_file.hpp), so that a long run need not hold them all.
class LogSink {
 public:
  virtual ~LogSink() = default;
  // Once, before the first row: the method's diagnostics (m_<name> columns).
  virtual void begin(const std::vector<std::string>& diagnostic_names) = 0;
  virtual void add(const LogRow& row) = 0;
};

struct RunOptions {
  Method method = Method::kModified;
  // Every row also goes to log_sink when set; keep_log false keeps none in
  // RunResult::log (its memory then stays bounded however long the run).
  LogSink* log_sink = nullptr;
  bool keep_log = true;
  // Called with every scan's cloud (world frame) when set (--save-clouds).
  std::function<void(int scan_index, double t_s, const std::vector<Eigen::Vector3f>&)> on_cloud;
  // Set from a signal handler: the run ends with status `interrupted`.
  const std::atomic<bool>* interrupt = nullptr;
  FaultInjection fault;
};

// Plans the trajectory of the scenario (start + waypoints) with TOPP-RA.
Status plan_scenario(const scenario::Scenario& s, planning::Trajectory* out);

Status run_flight(const scenario::Scenario& s, const RunOptions& options, RunResult* out);

// The header; a method's diagnostics add columns m_<name> at the end.
std::string log_csv_header(const std::vector<std::string>& diagnostic_names = {});
std::string log_csv_row(const LogRow& r);
// obstacles.csv: header t_s,obstacle,x_m,y_m,z_m, one row per sample.
std::string obstacles_csv(const std::vector<ObstacleSample>& rows);
// tracks.csv: header t_s,track,cx_m,cy_m,cz_m,vx_mps,vy_mps,vz_mps,points.
std::string tracks_csv(const std::vector<TrackSample>& rows);
// plans.csv (runs that re-planned): header plan,t_start_s,t_s,x_m,y_m,z_m;
// each re-plan's path at 10 Hz of its own clock t_s (mission time t_start_s + t_s).
std::string plans_csv(const std::vector<ReplanRecord>& plans);
constexpr double kPlanSampleRate_hz = 10.0;
// summary.json: app/summary_json.hpp.

}  // namespace apfsim::app
