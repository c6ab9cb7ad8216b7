#include "app/report.hpp"

#include "app/summary_json.hpp"

#include "app/run_dir_read.hpp"

#include "app/files.hpp"
#include "app/log_file.hpp"
#include "app/moving_view.hpp"
#include "app/run_series.hpp"
#include "render/plot.hpp"
#include "render/scene.hpp"
#include "sim/lidar/pcd_reader.hpp"
#include "sim/lidar/pcd_writer.hpp"
#include "sim/vehicle_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace apfsim::app {

namespace fs = std::filesystem;

namespace {

// Every plan of a run, as points: the first (dashed in the images) and the
// re-plans (mission.replan; dotted in xy.png).
struct Plans {
  std::vector<Vec3> first;
  std::vector<std::vector<Vec3>> later;
};

std::vector<Vec2> xy_of(const std::vector<Vec3>& pts) {
  std::vector<Vec2> r;
  r.reserve(pts.size());
  for (const auto& p : pts) r.push_back(p.head<2>());
  return r;
}

// scene.png's content: the world, the vehicle at five earlier poses and its
// last, the planned (dashed) and flown lines, the last scan.
render::SceneSpec scene_spec(const scenario::Scenario& s, const WorldGeometry& world, const std::string& title,
                             const RunSeries& series, const Plans& plans, const std::vector<Eigen::Vector3f>& cloud) {
  render::SceneSpec scene;
  const bool moving = has_moving_obstacles(world);
  const double t_end_s = series.t_s.empty() ? 0.0 : series.t_s.back();
  scene.world = moving ? world_at_time(world, t_end_s) : world;  // moving obstacles at their final pose
  scene.title = title;
  sim::VehicleModel vm;
  if (sim::load_vehicle_model(s.uav.urdf, s.uav.rotors, &vm).ok()) scene.vehicle_mesh = vm.visual_mesh;
  const size_t n = series.p_W_m.size();
  if (n > 0) {
    const size_t ghosts = 5;
    for (size_t g = 0; g < ghosts; ++g) {
      const size_t i = (n - 1) * g / ghosts;
      scene.vehicle_poses.push_back(pose_from_xyz_rpy(series.p_W_m[i], series.rpy_rad[i]));
    }
    scene.vehicle_poses.push_back(pose_from_xyz_rpy(series.p_W_m.back(), series.rpy_rad.back()));
  }
  render::Polyline3 plan_line;
  plan_line.points = plans.first;
  plan_line.color = render::Rgba{0.15f, 0.35f, 0.95f, 1.f};
  plan_line.dashed = true;
  plan_line.label = "planned";
  render::Polyline3 flown_line;
  flown_line.points = series.p_W_m;
  flown_line.color = render::Rgba{0.9f, 0.15f, 0.1f, 1.f};
  flown_line.width_px = 4.f;
  flown_line.label = "flown";
  scene.lines = {plan_line, flown_line};
  for (size_t i = 0; i < plans.later.size(); ++i) {
    render::Polyline3 l;
    l.points = plans.later[i];
    l.color = render::Rgba{0.05f, 0.55f, 0.35f, 1.f};
    l.dashed = true;
    if (i == 0) l.label = "re-planned";
    scene.lines.push_back(std::move(l));
  }
  for (auto& track : obstacle_tracks(world, t_end_s)) {
    render::Polyline3 l;
    l.points = std::move(track);
    l.color = render::Rgba{0.35f, 0.36f, 0.42f, 1.f};
    l.width_px = 2.5f;
    l.label = "obstacle track";
    scene.lines.push_back(std::move(l));
  }
  // The last scan without its ground rings (they would hide the scene).
  const double ground_z = s.ground ? s.perception.ground_height_m : -1e300;
  for (const auto& p : cloud) {
    if (p.z() > ground_z) scene.points.push_back(p.cast<double>());
  }
  return scene;
}

render::XyPlotSpec xy_spec(const scenario::Scenario& s, const WorldGeometry& world, const std::string& title,
                           const RunSeries& series, const Plans& plans) {
  render::XyPlotSpec xy;
  xy.title = title;
  xy.world = world;
  if (has_moving_obstacles(world) && !series.t_s.empty()) {
    // Moving obstacles: where they passed, faintly; their footprint at the
    // moment of the run's minimum clearance, and the vehicle then.
    xy.swept = swept_obstacles(world, series.t_s.back());
    if (const auto m = min_clearance_moment(world, series.t_s, series.p_W_m)) {
      xy.world = world_at_time(world, m->t_s);
      xy.obstacle_label = "obstacle (moving ones at min clearance)";
      render::XyMarker marker;
      marker.p = series.p_W_m[m->index].head<2>();
      marker.color = render::Rgba{0.55f, 0.1f, 0.75f, 1.f};
      marker.label = fmt::format("vehicle at min clearance ({:.2f} m, t = {:.1f} s)", m->clearance_m, m->t_s);
      xy.markers.push_back(marker);
    }
  }
  xy.planned = xy_of(plans.first);
  for (const auto& later : plans.later) xy.replanned.push_back(xy_of(later));
  xy.flown = xy_of(series.p_W_m);
  xy.flown_active = series.active;
  xy.start = s.uav.start_W_m.head<2>();
  xy.goal = s.goal_W_m().head<2>();
  for (size_t i = 0; i + 1 < s.mission.waypoints_W_m.size(); ++i) {
    xy.waypoints.push_back(s.mission.waypoints_W_m[i].head<2>());
  }
  return xy;
}

render::ForcePlotSpec force_spec(const scenario::Scenario& s, const std::string& title, const RunSeries& series) {
  render::ForcePlotSpec fp;
  fp.title = title + " - total repulsive force";
  fp.t_s = series.t_s;
  for (const auto& f : series.f_t) {
    fp.fx.push_back(f.x());
    fp.fy.push_back(f.y());
  }
  fp.fmag = series.f_t_norm;
  fp.active = series.active;
  fp.f_threshold = s.apf.forces.f_threshold;
  return fp;
}

// Writes dir/name through a temporary file (renamed when complete), so a
// reader never sees half an image.
template <class Write>
bool write_image(const std::string& dir, const std::string& name, Write&& write, std::string* error) {
  const std::string tmp = dir + "/" + name + ".tmp.png";
  if (Status st = write(tmp); !st.ok()) {
    *error = dir + "/" + name + ": " + st.message;
    return false;
  }
  std::error_code ec;
  fs::rename(tmp, dir + "/" + name, ec);
  if (ec) *error = dir + "/" + name + ": rename failed: " + ec.message();
  return !ec;
}

// Draws the three per-run images into dir from logged data.
bool draw_run_images(const std::string& dir, const scenario::Scenario& s, const std::string& method,
                     const std::string& status, const RunSeries& series, const Plans& plans,
                     const std::vector<Eigen::Vector3f>& cloud, const RenderOptions& ro, std::string* error) {
  const std::string title = s.name + " - " + method + " - " + status;
  const WorldGeometry world = s.world();  // one copy (meshes included) for all three images
  const render::SceneSpec scene = scene_spec(s, world, title, series, plans, cloud);
  render::SceneRenderOptions so;
  so.width = ro.width;
  so.height = ro.height;
  render::Camera cam = render::auto_camera(scene, static_cast<double>(ro.width) / ro.height);
  if (ro.camera_eye_W_m) {
    cam.eye = *ro.camera_eye_W_m;
    cam.target = *ro.camera_target_W_m;
  }
  render::PlotOptions po;
  po.width = ro.width;
  po.height = ro.height;
  return write_image(
             dir, "scene.png", [&](const std::string& f) { return render::write_scene_png(f, scene, so, &cam); },
             error) &&
         write_image(
             dir, "xy.png",
             [&](const std::string& f) { return render::write_xy_plot_png(f, xy_spec(s, world, title, series, plans), po); },
             error) &&
         write_image(
             dir, "forces.png",
             [&](const std::string& f) { return render::write_force_plot_png(f, force_spec(s, title, series), po); },
             error);
}

}  // namespace

int log_stride_for(double rate_hz, double control_rate_hz, std::string* error) {
  const double n = control_rate_hz / rate_hz;
  const double whole = std::round(n);
  if (!std::isfinite(rate_hz) || !(rate_hz > 0.0) || !(whole >= 1.0) || std::abs(n - whole) > 1e-9 * whole) {
    *error = fmt::format("must be the control rate ({:g} Hz) divided by a whole number, e.g. {:g}, {:g} or {:g}",
                         control_rate_hz, control_rate_hz, control_rate_hz / 10.0, control_rate_hz / 100.0);
    return 0;
  }
  return static_cast<int>(whole);
}

bool write_run_outputs(const std::string& dir, const scenario::Scenario& s, const RunResult& r,
                       const RenderOptions& render, std::string* error, int log_stride) {
  if (!write_file_atomic(dir + "/scenario.resolved.yaml", scenario::to_resolved_yaml(s, r.resolved_time_limit_s),
                         error)) {
    return false;
  }
  if (!r.log_streamed) {
    // The rows kept in memory, through the same writer (and stride rule) as
    // a streamed log.
    LogCsvFile log(dir + "/log.csv", log_stride);
    log.begin(r.diagnostic_names);
    for (const LogRow& row : r.log) log.add(row);
    if (!log.finish(error)) return false;
  }
  if (!r.obstacle_log.empty() && !write_file_atomic(dir + "/obstacles.csv", obstacles_csv(r.obstacle_log), error)) {
    return false;
  }
  if (s.sensor.enabled && !write_file_atomic(dir + "/tracks.csv", tracks_csv(r.track_log), error)) return false;
  if (!r.replans.empty() && !write_file_atomic(dir + "/plans.csv", plans_csv(r.replans), error)) return false;
  if (render.enabled && !r.last_cloud.empty()) {
    // The last scan, for `apfsim render` (scene.png) and the replay page.
    if (Status st = sim::write_pcd(dir + "/last_scan.pcd.tmp", r.last_cloud); !st.ok()) {
      *error = dir + "/last_scan.pcd: " + st.message;
      return false;
    }
    std::error_code ec;
    fs::rename(dir + "/last_scan.pcd.tmp", dir + "/last_scan.pcd", ec);
    if (ec) {
      *error = dir + "/last_scan.pcd: rename failed: " + ec.message();
      return false;
    }
  }
  if (render.enabled) {
    Plans plans;
    plans.first = r.planned_path_W_m;
    for (const ReplanRecord& p : r.replans) plans.later.push_back(p.points_W_m);
    if (!draw_run_images(dir, s, method_name(r.summary.method), run_status_name(r.summary.status),
                         r.series, plans, r.last_cloud, render, error)) {
      return false;
    }
  }
  // The summary goes last: its presence marks a complete run directory.
  return write_file_atomic(dir + "/summary.json", summary_json(r.summary), error);
}

bool write_compare_image(const std::string& dir, const scenario::Scenario& s, const RenderOptions& ro,
                         std::string* error) {
  render::ComparePlotSpec cp;
  cp.title = s.name + " - modified vs conventional APF";
  cp.world = s.world();
  const bool moving = has_moving_obstacles(cp.world);
  double t_end_s = 0.0;
  cp.planned = xy_of(planned_points(s));
  cp.start = s.uav.start_W_m.head<2>();
  cp.goal = s.goal_W_m().head<2>();
  for (const char* m : {"modified", "conventional"}) {
    RunSeries series;
    if (!read_series(dir + "/" + m + "/log.csv", &series, error)) return false;
    render::XyPath path;
    path.label = std::string(m) + " (" + read_run_label(dir + "/" + m + "/summary.json").status + ")";
    path.points = xy_of(series.p_W_m);
    path.active = series.active;
    cp.paths.push_back(path);
    if (!series.t_s.empty()) t_end_s = std::max(t_end_s, series.t_s.back());
  }
  if (moving) {
    cp.swept = swept_obstacles(cp.world, t_end_s);
    cp.obstacle_label = "obstacle (moving ones at t = 0)";
  }
  render::PlotOptions po;
  po.width = ro.width;
  po.height = ro.height;
  if (Status st = render::write_compare_plot_png(dir + "/compare.png.tmp.png", cp, po); !st.ok()) {
    *error = dir + "/compare.png: " + st.message;
    return false;
  }
  std::error_code ec;
  fs::rename(dir + "/compare.png.tmp.png", dir + "/compare.png", ec);
  if (ec) *error = dir + "/compare.png: rename failed";
  return !ec;
}

int rerender_run(const std::string& dir, const RenderOptions& render, std::string* error) {
  const bool is_compare = !fs::exists(dir + "/log.csv") && fs::exists(dir + "/modified/log.csv") &&
                          fs::exists(dir + "/conventional/log.csv");
  const std::vector<std::string> runs =
      is_compare ? std::vector<std::string>{dir + "/modified", dir + "/conventional"} : std::vector<std::string>{dir};
  scenario::Scenario s;
  for (const auto& run : runs) {
    const std::string yaml = run + "/scenario.resolved.yaml";
    if (!fs::exists(yaml)) {
      *error = "apfsim render: " + run + ": not a run directory (no scenario.resolved.yaml)";
      return 2;
    }
    if (Status st = scenario::load_scenario(yaml, {}, &s); !st.ok()) {
      *error = st.message;
      return 2;
    }
    RunSeries series;
    if (!read_series(run + "/log.csv", &series, error)) return 2;
    const RunLabel label = read_run_label(run + "/summary.json");
    Plans plans{planned_points(s), {}};
    if (!read_plans(run + "/plans.csv", &plans.later, error)) return 2;
    std::vector<Eigen::Vector3f> cloud;  // the last scan, written with the images
    if (fs::exists(run + "/last_scan.pcd")) {
      if (Status st = sim::read_pcd(run + "/last_scan.pcd", &cloud); !st.ok()) {
        *error = st.message;
        return 2;
      }
    }
    if (!draw_run_images(run, s, label.method, label.status, series, plans, cloud, render, error)) {
      return 1;
    }
    fmt::print("rendered {}: scene.png, xy.png, forces.png\n", run);
  }
  if (is_compare) {
    if (!write_compare_image(dir, s, render, error)) return 1;
    fmt::print("rendered {}/compare.png\n", dir);
  }
  return 0;
}

}  // namespace apfsim::app
