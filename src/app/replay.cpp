// A run, compare or batch directory into its page (replay.hpp).
#include "app/replay.hpp"

#include "app/files.hpp"
#include "app/json_io.hpp"
#include "app/run_dir_read.hpp"
#include "sim/lidar/pcd_reader.hpp"
#include "sim/vehicle_model.hpp"
#include "viewer/replay_page.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace apfsim::app {

namespace fs = std::filesystem;

namespace {

// fs::exists without throwing (an unreadable path is not there).
bool exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

bool read_text(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return true;
}

void copy_row(const RunSeries& s, std::size_t i, RunSeries* out) {
  out->t_s.push_back(s.t_s[i]);
  out->p_W_m.push_back(s.p_W_m[i]);
  out->rpy_rad.push_back(s.rpy_rad[i]);
  out->f_t.push_back(s.f_t[i]);
  out->f_t_norm.push_back(s.f_t_norm[i]);
  out->active.push_back(s.active[i]);
}

// The rows of `s` at positions 0, k, 2k, ... and the last.
RunSeries every_kth(const RunSeries& s, std::size_t k) {
  RunSeries out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i % k != 0 && i + 1 != s.size()) continue;
    copy_row(s, i, &out);
  }
  return out;
}

// The rows whose time, position, attitude and forces are all finite (a
// diverged run's last rows may not be).
RunSeries finite_rows(const RunSeries& s) {
  RunSeries out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!std::isfinite(s.t_s[i]) || !s.p_W_m[i].allFinite() || !s.rpy_rad[i].allFinite() || !s.f_t[i].allFinite() ||
        !std::isfinite(s.f_t_norm[i])) {
      continue;
    }
    copy_row(s, i, &out);
  }
  return out;
}

// The log at the page's rate: every n-th row (n the largest whole number
// with the log's rate / n >= 20 Hz, at least 1) and the last; a log that would still have more than
// kReplayMaxRows rows keeps every k-th of those. Rows that are not finite
// are left out; a log with no row left is an error.
bool replay_log(const std::string& path, viewer::ReplayLog* out, std::string* error) {
  const double dt_s = log_row_spacing_s(path);
  // The largest whole division of the log's rate that stays at 20 Hz or more.
  const std::size_t stride =
      dt_s > 0.0 ? static_cast<std::size_t>(std::max(1.0, std::floor(1.0 / (viewer::kReplayRate_hz * dt_s) + 1e-6)))
                 : 1;
  RunSeries series;
  if (!read_series(path, &series, error, stride)) return false;
  series = finite_rows(series);
  if (series.size() == 0) {
    *error = path + ": no rows (with finite values) to replay";
    return false;
  }
  std::size_t k = 1;
  const auto kept = [&](std::size_t kk) { return (series.size() - 1) / kk + 1 + ((series.size() - 1) % kk != 0); };
  while (kept(k) > viewer::kReplayMaxRows) ++k;
  if (k > 1) series = every_kth(series, k);
  out->rate_hz = dt_s > 0.0 ? 1.0 / (dt_s * static_cast<double>(stride * k)) : 0.0;
  out->t_s = std::move(series.t_s);
  out->p_W_m = std::move(series.p_W_m);
  out->rpy_rad = std::move(series.rpy_rad);
  out->f_t = std::move(series.f_t);
  out->f_t_norm = std::move(series.f_t_norm);
  out->apf_active = std::move(series.active);
  return true;
}

// The logged position nearest t (the scan's quantisation reference).
Vec3 position_at(const viewer::ReplayLog& log, double t_s) {
  if (log.t_s.empty()) return Vec3::Zero();
  const auto it = std::lower_bound(log.t_s.begin(), log.t_s.end(), t_s);
  std::size_t i = static_cast<std::size_t>(it - log.t_s.begin());
  if (i == log.t_s.size() || (i > 0 && t_s - log.t_s[i - 1] < log.t_s[i] - t_s)) --i;
  return log.p_W_m[i];
}

// At most `cap` of the points above the ground, evenly spaced in scan order.
std::vector<Eigen::Vector3f> subsample(const std::vector<Eigen::Vector3f>& pts, double ground_z, std::size_t cap) {
  std::vector<Eigen::Vector3f> above;
  above.reserve(pts.size());
  for (const auto& p : pts) {
    if (p.z() > ground_z) above.push_back(p);
  }
  if (above.size() <= cap) return above;
  std::vector<Eigen::Vector3f> out;
  out.reserve(cap);
  for (std::size_t i = 0; i < cap; ++i) out.push_back(above[i * above.size() / cap]);
  return out;
}

// k of "scan_<k>.pcd" (five or more digits, as run_dir.cpp names them),
// or -1 for any other name.
long scan_index(const std::string& name) {
  const std::string head = "scan_", tail = ".pcd";
  if (name.size() < head.size() + 5 + tail.size() || name.compare(0, head.size(), head) != 0 ||
      name.compare(name.size() - tail.size(), tail.size(), tail) != 0) {
    return -1;
  }
  const std::string digits = name.substr(head.size(), name.size() - head.size() - tail.size());
  if (digits.size() > 12 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return -1;
  }
  return std::stol(digits);
}

// The scan count a summary.json gives, or -1.
long summary_scans(const Json& summary) {
  if (!summary.is_object()) return -1;
  const auto it = summary.find("scans");
  return it != summary.end() && it->is_number_integer() ? it->get<long>() : -1;
}

// The scan files of DIR/clouds by index: those of this run only (k below
// the run's scan count `count`, when known (>= 0): a directory flown into
// again keeps an earlier run's higher-numbered files).
std::map<long, std::string> saved_scans(const std::string& dir, long count) {
  std::map<long, std::string> scans;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir + "/clouds", ec)) {
    const long k = scan_index(e.path().filename().string());
    if (k >= 0 && (count < 0 || k < count)) scans[k] = e.path().string();
  }
  return scans;
}

// When the last scan was taken: the run's scan count (`count`, from
// summary.json) at the sensor's rate (scan k is at k / rate), else the end
// of the log.
double last_scan_time(long count, const scenario::Scenario& s, const viewer::ReplayLog& log) {
  if (count > 0) return static_cast<double>(count - 1) / s.sensor.rate_hz;
  return log.t_s.empty() ? 0.0 : log.t_s.back();
}

// --save-clouds scans at kCloudRate_hz (the first of each period), or the
// last scan (last_scan.pcd), subsampled within the page's point budget.
// `scans`: the run's scan count (summary.json), or -1 when unknown.
bool replay_clouds(const std::string& dir, const scenario::Scenario& s, const viewer::ReplayLog& log, long scans,
                   std::size_t point_budget, viewer::ReplayClouds* out, std::string* error) {
  const double ground_z = s.ground ? s.perception.ground_height_m : -1e300;
  const std::map<long, std::string> files = saved_scans(dir, scans);
  std::vector<std::pair<double, std::string>> chosen;  // (t, path)
  const long every = std::max<long>(1, std::lround(s.sensor.rate_hz / viewer::kCloudRate_hz));
  for (const auto& [k, path] : files) {
    if (k % every == 0) chosen.emplace_back(static_cast<double>(k) / s.sensor.rate_hz, path);
  }
  if (!chosen.empty()) {
    out->source = "saved";
  } else if (exists(dir + "/last_scan.pcd")) {
    out->source = "last";
    chosen.emplace_back(last_scan_time(scans, s, log), dir + "/last_scan.pcd");
  } else {
    out->source = "none";
    out->note = "no scan saved (run with --save-clouds for every scan)";
    return true;
  }
  const std::size_t cap = std::max<std::size_t>(1, std::min(viewer::kCloudPointsPerScan, point_budget / chosen.size()));
  for (const auto& [t_s, path] : chosen) {
    std::vector<Eigen::Vector3f> pts;
    if (Status st = sim::read_pcd(path, &pts); !st.ok()) {
      *error = st.message;
      return false;
    }
    out->scans.push_back({t_s, position_at(log, t_s), subsample(pts, ground_z, cap)});
  }
  out->note = out->source == "saved"
                  ? fmt::format("{} of {} scans ({:g} Hz), at most {} points each, ground returns left out",
                                chosen.size(), files.size(), s.sensor.rate_hz / static_cast<double>(every), cap)
                  : fmt::format("the last scan, at most {} points, ground returns left out", cap);
  return true;
}

// The moving obstacles' tracks of one obstacles.csv.
struct Tracks {
  std::vector<double> t_s;
  std::vector<viewer::ObstacleTrack> tracks;
};

// obstacles.csv (t_s,obstacle,x_m,y_m,z_m; every moving obstacle at each
// time; obstacle indexes world.obstacles, of which there are `obstacles`)
// into *out; a run without the file has none.
bool read_tracks(const std::string& path, std::size_t obstacles, Tracks* out, std::string* error) {
  std::ifstream in;
  bool present = false;
  if (!open_optional_csv(path, "t_s,obstacle,x_m,y_m,z_m", &in, &present, error)) return false;
  if (!present) return true;
  std::string line;
  std::map<int, std::size_t> track_of;  // obstacle -> index in out->tracks
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    double t = 0, x = 0, y = 0, z = 0;
    int obstacle = 0;
    if (std::sscanf(line.c_str(), "%lf,%d,%lf,%lf,%lf", &t, &obstacle, &x, &y, &z) != 5) {
      *error = path + ":" + std::to_string(lineno) + ": expected t_s,obstacle,x_m,y_m,z_m";
      return false;
    }
    if (obstacle < 0 || static_cast<std::size_t>(obstacle) >= obstacles) {
      *error = path + ":" + std::to_string(lineno) + ": obstacle " + std::to_string(obstacle) +
               " is not one of world.obstacles (" + std::to_string(obstacles) + ")";
      return false;
    }
    if (out->t_s.empty() || t > out->t_s.back()) out->t_s.push_back(t);
    auto [it, added] = track_of.emplace(obstacle, out->tracks.size());
    if (added) out->tracks.push_back({obstacle, {}});
    out->tracks[it->second].p_W_m.emplace_back(x, y, z);
  }
  for (const viewer::ObstacleTrack& tr : out->tracks) {
    if (tr.p_W_m.size() != out->t_s.size()) {
      *error = path + ": obstacle " + std::to_string(tr.obstacle) + " has " + std::to_string(tr.p_W_m.size()) +
               " rows, expected one per time (" + std::to_string(out->t_s.size()) + ")";
      return false;
    }
  }
  return true;
}

// One run directory's part of the page; the first run also gives the
// scene (world, waypoints, vehicle, tracks).
bool read_replay_run(const std::string& run_dir, const std::string& name, const render::Rgba& color,
                     std::size_t point_budget, viewer::ReplayDoc* doc, std::string* error) {
  scenario::Scenario s;
  if (Status st = scenario::load_scenario(run_dir + "/scenario.resolved.yaml", {}, &s); !st.ok()) {
    *error = st.message;
    return false;
  }
  viewer::ReplayRun run;
  run.name = name;
  run.color = color;
  // summary.json, read and parsed once: the page embeds its text; the
  // method and the scan count come from it.
  read_text(run_dir + "/summary.json", &run.summary_json);
  const Json summary = Json::parse(run.summary_json, nullptr, /*allow_exceptions=*/false);
  run.method = run_label_of(summary).method;
  if (!replay_log(run_dir + "/log.csv", &run.log, error)) return false;
  run.planned_W_m = planned_points(s);
  if (!read_plans(run_dir + "/plans.csv", &run.replans_W_m, error)) return false;
  if (!replay_clouds(run_dir, s, run.log, summary_scans(summary), point_budget, &run.clouds, error)) return false;
  if (doc->runs.empty()) {
    doc->title = s.name;
    doc->world = s.world();
    doc->waypoints_W_m = s.route_W_m();
    doc->f_threshold = s.apf.forces.f_threshold;
    sim::VehicleModel vm;
    if (sim::load_vehicle_model(s.uav.urdf, s.uav.rotors, &vm).ok()) doc->vehicle_mesh = vm.visual_mesh;
  }
  // A compare's runs move the same obstacles the same way: the longer
  // flight's tracks cover the other's.
  Tracks tracks;
  if (!read_tracks(run_dir + "/obstacles.csv", doc->world.obstacles.size(), &tracks, error)) return false;
  if (!tracks.t_s.empty() && (doc->track_t_s.empty() || tracks.t_s.back() > doc->track_t_s.back())) {
    doc->track_t_s = std::move(tracks.t_s);
    doc->tracks = std::move(tracks.tracks);
  }
  doc->runs.push_back(std::move(run));
  return true;
}

// The directory's own name ("seed_1" for runs/x/modified/seed_1/).
std::string dir_name(const std::string& dir) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  return p.filename().string();
}

// The page's colours: scene.png's vehicle orange for a run and for
// modified; blue for conventional.
constexpr render::Rgba kModifiedColor{0.95f, 0.45f, 0.08f, 1.f};
constexpr render::Rgba kConventionalColor{0.16f, 0.40f, 0.85f, 1.f};

// html into path through a temporary file.
int write_page(const std::string& path, const std::string& html, std::string* error) {
  std::string err;
  if (!write_file_atomic(path, html, &err)) {
    *error = "apfsim view: " + err;
    return 1;
  }
  return 0;
}

// results.csv's cells: comma-separated, a cell in double quotes may hold
// commas and doubled quotes.
std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else if (c != '\r') {
      cells.back() += c;
    }
  }
  return cells;
}

}  // namespace

ViewDir view_dir_kind(const std::string& dir) {
  if (exists(dir + "/results.csv")) return ViewDir::kBatch;
  if (exists(dir + "/log.csv")) return ViewDir::kRun;
  if (exists(dir + "/modified/log.csv") && exists(dir + "/conventional/log.csv")) return ViewDir::kCompare;
  return ViewDir::kNone;
}

int write_replay(const std::string& dir, std::string* error) {
  const ViewDir kind = view_dir_kind(dir);
  if (kind != ViewDir::kRun && kind != ViewDir::kCompare) {
    *error = "apfsim view: " + dir + ": not a run or compare directory (no log.csv, nor modified/ and conventional/)";
    return 2;
  }
  viewer::ReplayDoc doc;
  doc.kind = kind == ViewDir::kRun ? "run" : "compare";
  if (kind == ViewDir::kRun) {
    if (!read_replay_run(dir, dir_name(dir), kModifiedColor, viewer::kCloudPointsPerPage, &doc, error)) {
      return 2;
    }
  } else {
    const std::size_t budget = viewer::kCloudPointsPerPage / 2;
    if (!read_replay_run(dir + "/modified", "modified", kModifiedColor, budget, &doc, error) ||
        !read_replay_run(dir + "/conventional", "conventional", kConventionalColor, budget, &doc, error)) {
      return 2;
    }
    doc.title += ": modified vs conventional";
  }
  std::string html;
  if (Status st = viewer::replay_page(doc, &html); !st.ok()) {
    // What the directory holds (an obstacle, a position) is bad input; the
    // page's own assets missing is not.
    *error = "apfsim view: " + dir + ": " + st.message;
    return st.code == Status::Code::kInternal ? 1 : 2;
  }
  return write_page(dir + "/replay.html", html, error);
}

int write_batch_page(const std::string& dir, std::string* error) {
  const std::string path = dir + "/results.csv";
  std::ifstream in(path);
  if (!in) {
    *error = "apfsim view: " + dir + ": not a batch directory (no results.csv)";
    return 2;
  }
  viewer::BatchTable table;
  std::string line;
  if (!std::getline(in, line)) {
    *error = "apfsim view: " + path + ": empty (no header)";
    return 2;
  }
  table.columns = csv_cells(line);
  const auto run_dir_col = std::find(table.columns.begin(), table.columns.end(), "run_dir") - table.columns.begin();
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::vector<std::string> cells = csv_cells(line);
    if (cells.size() != table.columns.size()) {
      *error = fmt::format("apfsim view: {}:{}: {} cells, the header has {}", path, lineno, cells.size(),
                           table.columns.size());
      return 2;
    }
    std::optional<std::string> replay;
    if (run_dir_col < static_cast<long>(cells.size())) {
      const std::string rel = cells[static_cast<std::size_t>(run_dir_col)] + "/replay.html";
      if (exists(dir + "/" + rel)) replay = rel;
    }
    table.rows.push_back(std::move(cells));
    table.replays.push_back(replay);
  }
  read_text(dir + "/report.md", &table.report_md);
  table.title = "batch: " + dir_name(dir);
  std::string html;
  if (Status st = viewer::report_page(table, &html); !st.ok()) {
    *error = "apfsim view: " + dir + ": " + st.message;
    return 1;
  }
  return write_page(dir + "/report.html", html, error);
}

int write_view(const std::string& dir, std::string* page, std::string* error) {
  const ViewDir kind = view_dir_kind(dir);
  if (kind == ViewDir::kNone) {
    *error = "apfsim view: " + dir +
             ": not a run, compare or batch directory (no log.csv, modified/ and conventional/, or results.csv)";
    return 2;
  }
  const bool batch = kind == ViewDir::kBatch;
  const int rc = batch ? write_batch_page(dir, error) : write_replay(dir, error);
  if (rc == 0) *page = (fs::path(dir) / (batch ? "report.html" : "replay.html")).lexically_normal().string();
  return rc;
}

}  // namespace apfsim::app
