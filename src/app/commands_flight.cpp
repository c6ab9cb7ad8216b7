// The flight verbs: plan, run, compare and render.
#include "app/commands_internal.hpp"

#include "app/files.hpp"
#include "app/flight.hpp"
#include "app/output_json.hpp"
#include "app/replay.hpp"
#include "app/run_dir.hpp"
#include "viewer/replay_page.hpp"

#include <fmt/format.h>

#include <iostream>
#include <iterator>
#include <memory>

namespace apfsim::app {

namespace {

// ---------------------------------------------------------------- plan

struct PlanArgs {
  std::string scenario;
  std::vector<scenario::Override> overrides;
  std::string out;
};

int cmd_plan(const PlanArgs& a) {
  scenario::Scenario s;
  if (!load(a.scenario, a.overrides, &s)) return 2;
  planning::Trajectory traj;
  if (Status st = plan_scenario(s, &traj); !st.ok()) {
    return bad_input(s.path + ": mission.waypoints: planning failed: " + st.message);
  }
  const std::string& dir = a.out;
  std::string err;
  if (!make_dirs(dir, &err)) return bad_input("apfsim plan: --out " + err);
  std::string csv = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2\n";
  for (const auto& p : traj.sample_uniform(s.sim.control_rate_hz)) {
    fmt::format_to(std::back_inserter(csv), "{:.2f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n",
                   p.t_s, p.p_W_m.x(), p.p_W_m.y(), p.p_W_m.z(), p.v_W_mps.x(), p.v_W_mps.y(), p.v_W_mps.z(),
                   p.a_W_mps2.x(), p.a_W_mps2.y(), p.a_W_mps2.z());
  }
  if (!write_file_atomic(dir + "/trajectory.csv", csv, &err)) {
    std::cerr << "apfsim plan: " << err << "\n";
    return 1;
  }
  fmt::print("planned {}: duration {:.3f} s, path length {:.3f} m, {} points -> {}/trajectory.csv\n", s.name,
             traj.duration_s(), traj.path().arc_length_m(), s.mission.waypoints_W_m.size() + 1, dir);
  return 0;
}

// ---------------------------------------------------------------- one flight

void print_summary_line(const RunSummary& r, const std::string& dir) {
  fmt::print("{} [{}]: {}", r.scenario, method_name(r.method), run_status_name(r.status));
  if (r.time_to_goal_s) fmt::print(" in {:.2f} s (planned {:.2f} s)", *r.time_to_goal_s, r.planned_duration_s);
  else fmt::print(" after {:.2f} s, {:.2f} m from the goal", r.sim_time_s, r.final_distance_m);
  if (r.min_clearance_m) fmt::print(", min clearance {:.2f} m", *r.min_clearance_m);
  fmt::print(", APF active {:.1f} s ({} times), {:.0f}x real time -> {}\n", r.apf_active_s, r.apf_activations,
             r.real_time_factor, dir);
}

// Runs one flight into dir (run_dir.hpp) and prints its line; returns the
// exit code. `summary` receives the run's summary.
int run_one(const scenario::Scenario& s, const Method& method, const std::string& dir, bool save_clouds,
            const RenderOptions& render, RunSummary* summary, const FaultInjection& fault = {},
            int log_stride = 1) {
  RunOptions opts;
  opts.method = method;
  opts.fault = fault;
  opts.interrupt = interrupt_flag();
  opts.keep_log = false;  // streamed to log.csv: memory stays bounded however long the flight
  RunDirOptions o;
  o.save_clouds = save_clouds;
  o.render = render;
  o.log_stride = log_stride;
  RunResult result;
  std::string err;
  if (int rc = run_into_dir(s, opts, dir, o, &result, &err); rc != 0) {
    std::cerr << err << "\n";
    return rc;
  }
  print_summary_line(result.summary, dir);
  if (summary) *summary = result.summary;
  return 0;
}

// ---------------------------------------------------------------- run

struct RunArgs {
  std::string scenario;
  std::vector<scenario::Override> overrides;
  Method method = Method::kModified;
  std::optional<std::string> out;
  bool save_clouds = false, no_render = false;
  RenderOptions render;
  std::optional<LogRate> log_rate;
  FaultInjection fault;
};

int cmd_run(const Verb& v, const RunArgs& a) {
  scenario::Scenario s;
  if (!load(a.scenario, a.overrides, &s)) return 2;
  int stride = 1;
  if (!log_stride(v, a.log_rate, s, &stride)) return 2;
  RenderOptions render = a.render;
  render.enabled = !a.no_render;
  const std::string dir = a.out ? *a.out : "runs/" + s.name + "-" + method_name(a.method);
  return run_one(s, a.method, dir, a.save_clouds, render, nullptr, a.fault, stride);
}

// ---------------------------------------------------------------- compare

struct CompareArgs {
  std::string scenario;
  std::vector<scenario::Override> overrides;
  std::optional<std::string> out;
  bool save_clouds = false, no_render = false;
  RenderOptions render;
  std::optional<LogRate> log_rate;
};

int cmd_compare(const Verb& v, const CompareArgs& a) {
  scenario::Scenario s;
  if (!load(a.scenario, a.overrides, &s)) return 2;
  RenderOptions render = a.render;
  render.enabled = !a.no_render;
  int stride = 1;
  if (!log_stride(v, a.log_rate, s, &stride)) return 2;
  const std::string dir = a.out ? *a.out : "runs/" + s.name + "-compare";
  std::string err;
  if (!make_dirs(dir, &err)) return bad_input("apfsim compare: --out " + err);
  DirLock lock;  // the whole compare directory, for both runs and compare.json
  if (!lock.acquire(dir, &err)) {
    std::cerr << "apfsim compare: --out " << err << "\n";
    return 1;
  }
  RunSummary js_mod, js_conv;
  if (int rc = run_one(s, Method::kModified, dir + "/modified", a.save_clouds, render, &js_mod, {}, stride); rc != 0) return rc;
  if (int rc = run_one(s, Method::kConventional, dir + "/conventional", a.save_clouds, render, &js_conv, {}, stride); rc != 0) {
    return rc;
  }
  if (!write_file_atomic(dir + "/compare.json", dump_json(compare_to_json(s.name, js_mod, js_conv)), &err)) {
    std::cerr << "apfsim compare: " << err << "\n";
    return 1;
  }
  if (render.enabled && !write_compare_image(dir, s, render, &err)) {
    std::cerr << "apfsim compare: " << err << "\n";
    return 1;
  }
  if (render.enabled && viewer::viewer_available()) {
    if (int rc = write_replay(dir, &err); rc != 0) {
      std::cerr << err << "\n";
      return 1;
    }
  }
  fmt::print("compare {} -> {}/compare.json\n", s.name, dir);
  return 0;
}

// ---------------------------------------------------------------- render

struct RenderArgs {
  std::string run_dir;
  RenderOptions render;
};

int cmd_render(const RenderArgs& a) {
  RenderOptions render = a.render;
  render.enabled = true;
  std::string err;
  const int rc = rerender_run(a.run_dir, render, &err);
  if (rc != 0) std::cerr << err << "\n";
  return rc;
}

// The scenario file, the only argument of plan, run and compare.
void add_scenario_argument(Verb& v, std::string* out) { v.argument("SCENARIO", "scenario file (YAML)", out); }

// The images of run and compare: --no-render, --image-size, --camera.
void add_image_options(Verb& v, bool* no_render, RenderOptions* r) {
  v.flag("no-render", "skip the PNG images, last_scan.pcd and replay.html", no_render);
  add_image_size_option(v, r);
  add_camera_option(v, r);
}

}  // namespace

void add_plan_verb(CommandLine& cli) {
  auto a = std::make_shared<PlanArgs>();
  Verb& v = cli.add_verb("plan", "SCENARIO --out DIR",
                         "plan the time-optimal trajectory (TOPP-RA) and write DIR/trajectory.csv");
  add_scenario_argument(v, &a->scenario);
  v.option({"out", "DIR", "runs/plan", "output directory"}, DefaultIs::kParsed,
           [a](const std::string& text) { a->out = text; });
  add_set_option(v, &a->overrides);
  v.on_run([a] { return cmd_plan(*a); });
}

void add_run_verb(CommandLine& cli) {
  auto a = std::make_shared<RunArgs>();
  Verb& v = cli.add_verb(
      "run", "SCENARIO [--method M] [--out DIR] [--set KEY=VALUE]...",
      "fly the scenario in the loop and write summary.json, log.csv, scenario.resolved.yaml and images");
  add_scenario_argument(v, &a->scenario);
  v.option({"method", "M", "modified", method_names_bar() + " (apfsim methods)"}, DefaultIs::kParsed,
           [&v, a](const std::string& text) {
             if (!parse_method(text, &a->method)) {
               throw v.error("--method " + text + ": expected " + method_names_or());
             }
           });
  v.option({"out", "DIR", "runs/<name>-<method>", "output directory"}, DefaultIs::kDescribed,
           [a](const std::string& text) { a->out = text; });
  add_set_option(v, &a->overrides);
  v.flag("save-clouds", "write every LiDAR scan as DIR/clouds/scan_NNNNN.pcd", &a->save_clouds);
  add_image_options(v, &a->no_render, &a->render);
  add_log_rate_option(v, LogRateUse::kStride, &a->log_rate);
  const OptionDoc fault{"inject-fault", "KIND@T", "",
                        "testing aid: put a NaN into the vehicle state, the MPC reference or the attitude loop "
                        "(KIND = state | reference | attitude) at T s; the run must end `diverged`"};
  v.option(fault, DefaultIs::kDescribed, [&v, a](const std::string& text) {
    std::string err;
    if (!parse_fault(text, &a->fault, &err)) throw v.error("--inject-fault " + err);
  });
  v.on_run([&v, a] { return cmd_run(v, *a); });
}

void add_compare_verb(CommandLine& cli) {
  auto a = std::make_shared<CompareArgs>();
  Verb& v = cli.add_verb(
      "compare", "SCENARIO --out DIR",
      "run modified and conventional APF into DIR/modified and DIR/conventional, write DIR/compare.json");
  add_scenario_argument(v, &a->scenario);
  v.option({"out", "DIR", "runs/<name>-compare", "output directory"}, DefaultIs::kDescribed,
           [a](const std::string& text) { a->out = text; });
  add_set_option(v, &a->overrides);
  v.flag("save-clouds", "write every LiDAR scan as DIR/modified/clouds/ and DIR/conventional/clouds/scan_NNNNN.pcd",
         &a->save_clouds);
  add_image_options(v, &a->no_render, &a->render);
  add_log_rate_option(v, LogRateUse::kStride, &a->log_rate);
  v.on_run([&v, a] { return cmd_compare(v, *a); });
}

void add_render_verb(CommandLine& cli) {
  auto a = std::make_shared<RenderArgs>();
  Verb& v = cli.add_verb("render", "RUN_DIR", "redraw a run's images from its log.csv and scenario.resolved.yaml");
  v.argument("RUN_DIR", "a run's output directory", &a->run_dir);
  add_image_size_option(v, &a->render);
  add_camera_option(v, &a->render);
  v.on_run([a] { return cmd_render(*a); });
}

}  // namespace apfsim::app
