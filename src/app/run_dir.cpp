#include "app/run_dir.hpp"

#include "app/files.hpp"
#include "app/log_file.hpp"
#include "app/replay.hpp"
#include "viewer/replay_page.hpp"
#include "sim/lidar/pcd_writer.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <vector>

namespace apfsim::app {

namespace {

// What an earlier run into dir may have left that this one might not write
// again (files written only with some options or worlds): removed first, so
// the directory holds one run's outputs. Nothing else in dir is touched.
void remove_stale_outputs(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const char* f : {"summary.json", "replay.html", "last_scan.pcd", "scene.png", "xy.png", "forces.png",
                        "obstacles.csv", "tracks.csv", "plans.csv"}) {
    fs::remove(fs::path(dir) / f, ec);
  }
  std::vector<fs::path> scans;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "clouds", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("scan_", 0) == 0 && e.path().extension() == ".pcd") scans.push_back(e.path());
  }
  for (const auto& p : scans) fs::remove(p, ec);
}

}  // namespace

int run_into_dir(const scenario::Scenario& s, RunOptions options, const std::string& dir, const RunDirOptions& o,
                 RunResult* result, std::string* error) {
  std::string err;
  if (!make_dirs(dir, &err)) {
    *error = "apfsim: --out " + err;
    return 2;
  }
  DirLock lock;
  if (!lock.acquire(dir, &err)) {
    *error = "apfsim: --out " + err;
    return 1;
  }
  remove_stale_outputs(dir);
  if (o.save_clouds) {
    if (!make_dirs(dir + "/clouds", &err)) {
      *error = "apfsim: --out " + err;
      return 2;
    }
    options.on_cloud = [dir](int i, double, const std::vector<Eigen::Vector3f>& pts) {
      sim::write_pcd(dir + fmt::format("/clouds/scan_{:05d}.pcd", i), pts);
    };
  }
  LogCsvFile log(dir + "/log.csv", o.log_stride);
  options.log_sink = &log;
  if (Status st = run_flight(s, options, result); !st.ok()) {
    *error = st.message;
    return 2;
  }
  if (!log.finish(&err)) {
    *error = "apfsim: " + err;
    return 1;
  }
  if (!write_run_outputs(dir, s, *result, o.render, &err, o.log_stride)) {
    *error = "apfsim: " + err;
    return 1;
  }
  // The replay page is drawn from the directory just written, as `apfsim
  // view DIR` draws it; it comes after summary.json, like compare.png.
  if (o.render.enabled && viewer::viewer_available()) {
    if (int rc = write_replay(dir, &err); rc != 0) {
      *error = err;
      return 1;
    }
  }
  return 0;
}

}  // namespace apfsim::app
