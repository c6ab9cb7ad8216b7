// The replay pages `apfsim view` writes: one self-contained HTML file per
// run, compare or batch directory, with its data and its JavaScript (the
// esbuild bundle of web/*.js, three.js inside) embedded, so it opens
// offline from file://. The data layout is web/FORMAT.md. This layer turns
// plain structs into the page; reading a run directory is the app's.
#pragma once

#include "core/geometry.hpp"
#include "render/image.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace apfsim::viewer {

// A run's log, already decimated (app/replay.cpp): one row per sample.
struct ReplayLog {
  double rate_hz = 0.0;  // rows per second (nominal)
  std::vector<double> t_s;
  std::vector<Vec3> p_W_m, rpy_rad, f_t;
  std::vector<double> f_t_norm;
  std::vector<std::uint8_t> apf_active;
};

// One LiDAR scan: its time, a reference point near the sensor then (the
// points are stored in centimetres from it; the app uses the logged vehicle
// position nearest the scan), its points (world).
struct ReplayScan {
  double t_s = 0.0;
  Vec3 o_W_m = Vec3::Zero();
  std::vector<Eigen::Vector3f> points_W_m;
};

struct ReplayClouds {
  std::string source = "none";  // "saved" (--save-clouds), "last" (the run's last scan) or "none"
  std::string note;             // how the scans were chosen and subsampled, shown on the page
  std::vector<ReplayScan> scans;
};

struct ReplayRun {
  std::string name, method;
  render::Rgba color;
  std::string summary_json;  // summary.json's text (an object), or "" for none
  std::vector<Vec3> planned_W_m;
  std::vector<std::vector<Vec3>> replans_W_m;
  ReplayLog log;
  ReplayClouds clouds;
};

// A moving obstacle's translation over time (obstacles.csv).
struct ObstacleTrack {
  int obstacle = 0;  // index into world.obstacles
  std::vector<Vec3> p_W_m;  // one per ReplayDoc::track_t_s
};

struct ReplayDoc {
  std::string kind = "run";  // "run" or "compare"
  std::string title;
  WorldGeometry world;
  std::vector<Vec3> waypoints_W_m;  // start first, goal last
  TriangleMesh vehicle_mesh;        // body frame; empty: render::default_vehicle_mesh()
  double f_threshold = 0.0;
  std::vector<double> track_t_s;
  std::vector<ObstacleTrack> tracks;
  std::vector<ReplayRun> runs;
};

// A batch directory's results table (results.csv) and its report.
struct BatchTable {
  std::string title;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::optional<std::string>> replays;  // per row, relative to the page; none when absent
  std::string report_md;
};

// False when this build has no page assets (cmake -DAPFSIM_VIEWER=OFF).
bool viewer_available();

// The page's HTML. Fails on an obstacle that cannot be tessellated, a run
// whose log columns disagree in length, or non-finite positions.
Status replay_page(const ReplayDoc& doc, std::string* html);
Status report_page(const BatchTable& table, std::string* html);

// The data alone (the JSON in the page's apfsim-data element, before every
// "<" is escaped), for tests and for tools that want it without the page.
Status replay_data(const ReplayDoc& doc, std::string* json);
std::string report_data(const BatchTable& table);

// What the page keeps of a run (the app applies these when it reads a run
// directory; web/FORMAT.md and the page's notes state them):
constexpr double kReplayRate_hz = 20.0;        // log rows per second kept
constexpr std::size_t kReplayMaxRows = 24000;  // per run; longer runs are kept at a lower rate
constexpr double kCloudRate_hz = 2.0;          // saved scans kept per second
constexpr std::size_t kCloudPointsPerScan = 2000;
constexpr std::size_t kCloudPointsPerPage = 150000;

}  // namespace apfsim::viewer
