#include "app/commands.hpp"

#include "app/batch.hpp"
#include "app/files.hpp"
#include "app/flight.hpp"
#include "app/output_json.hpp"
#include "app/report.hpp"
#include "app/reproduce.hpp"
#include "app/sensing.hpp"
#include "scenario/scenario.hpp"
#include "scenario/schema.hpp"
#include "sim/lidar/pcd_writer.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace apfsim::app {

namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_interrupt{false};

extern "C" void on_signal(int) { g_interrupt.store(true); }

void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

const OptionSpec kSet{"set", "KEY=VALUE", "", "override a scenario key, e.g. apf.k_rr=0", true};
const OptionSpec kNoRender{"no-render", "", "", "skip the PNG images"};
const OptionSpec kImageSize{"image-size", "WxH", "1600x1200", "size of the PNG images"};
const OptionSpec kCamera{"camera", "EX,EY,EZ,TX,TY,TZ", "auto", "scene.png camera eye and target, m"};
const OptionSpec kLogRate{"log-rate", "HZ", "the control rate",
                          "log.csv rows per second: the control rate divided by a whole number (e.g. 10)"};

// The whole of `text` as a finite number.
bool parse_finite(const std::string& text, double* out) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

// --log-rate HZ -> the stride for scenario s (1 when absent); false after
// printing the one-line error.
bool log_stride_option(const VerbSpec& spec, const ParsedArgs& args, const scenario::Scenario& s, int* stride) {
  *stride = 1;
  if (!args.has("log-rate")) return true;
  const std::string verb = spec.name;
  const std::string text = args.get(spec, "log-rate");
  char* end = nullptr;
  const double hz = std::strtod(text.c_str(), &end);
  std::string err;
  if (text.empty() || end != text.c_str() + text.size()) {
    err = "expected a number of Hz";
  } else {
    *stride = log_stride_for(hz, s.sim.control_rate_hz, &err);
  }
  if (*stride == 0 || !err.empty()) {
    std::cerr << "apfsim " << verb << ": --log-rate " << text << ": " << err << "\n";
    return false;
  }
  return true;
}

int bad_input(const std::string& msg) {
  std::cerr << msg << "\n";
  return 2;
}

// Loads the scenario with the verb's --set overrides; prints the error.
bool load(const std::string& path, const ParsedArgs& args, scenario::Scenario* s) {
  std::vector<scenario::Override> overrides;
  for (const auto& text : args.all("set")) {
    scenario::Override o;
    std::string err;
    if (!scenario::parse_override(text, &o, &err)) {
      std::cerr << "apfsim: " << err << "\n";
      return false;
    }
    overrides.push_back(o);
  }
  if (Status st = scenario::load_scenario(path, overrides, s); !st.ok()) {
    std::cerr << st.message << "\n";
    return false;
  }
  return true;
}

bool parse_image_size(const std::string& text, RenderOptions* r, std::string* err) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 64 ||
      h < 64 || w > 8192 || h > 8192) {
    *err = "apfsim: --image-size " + text + ": expected WxH with 64 <= W, H <= 8192 (e.g. 1600x1200)";
    return false;
  }
  r->width = w;
  r->height = h;
  return true;
}

bool parse_camera(const std::string& text, RenderOptions* r, std::string* err) {
  if (text == "auto") return true;
  double v[6];
  char extra = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &extra) !=
      6) {
    *err = "apfsim: --camera " + text + ": expected EX,EY,EZ,TX,TY,TZ (six numbers, m)";
    return false;
  }
  for (double d : v) {
    if (!std::isfinite(d)) {
      *err = "apfsim: --camera " + text + ": numbers must be finite";
      return false;
    }
  }
  r->camera_eye_W_m = Vec3(v[0], v[1], v[2]);
  r->camera_target_W_m = Vec3(v[3], v[4], v[5]);
  if ((*r->camera_eye_W_m - *r->camera_target_W_m).norm() < 1e-6) {
    *err = "apfsim: --camera " + text + ": eye and target coincide";
    return false;
  }
  return true;
}

bool render_options(const ParsedArgs& args, const VerbSpec& spec, RenderOptions* r) {
  std::string err;
  r->enabled = !args.has("no-render");
  if (!parse_image_size(args.get(spec, "image-size"), r, &err) || !parse_camera(args.get(spec, "camera"), r, &err)) {
    std::cerr << err << "\n";
    return false;
  }
  return true;
}

int cmd_plan(const VerbSpec& spec, const ParsedArgs& args) {
  scenario::Scenario s;
  if (!load(args.positional[0], args, &s)) return 2;
  planning::Trajectory traj;
  if (Status st = plan_scenario(s, &traj); !st.ok()) {
    return bad_input(s.path + ": mission.waypoints: planning failed: " + st.message);
  }
  const std::string dir = args.get(spec, "out");
  std::string err;
  if (!make_dirs(dir, &err)) return bad_input("apfsim plan: --out " + err);
  std::string csv = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2\n";
  for (const auto& p : traj.sample_uniform(s.sim.control_rate_hz)) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%.2f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", p.t_s, p.p_W_m.x(),
                  p.p_W_m.y(), p.p_W_m.z(), p.v_W_mps.x(), p.v_W_mps.y(), p.v_W_mps.z(), p.a_W_mps2.x(),
                  p.a_W_mps2.y(), p.a_W_mps2.z());
    csv += buf;
  }
  if (!write_file_atomic(dir + "/trajectory.csv", csv, &err)) {
    std::cerr << "apfsim plan: " << err << "\n";
    return 1;
  }
  std::printf("planned %s: duration %.3f s, path length %.3f m, %zu points -> %s/trajectory.csv\n", s.name.c_str(),
              traj.duration_s(), traj.path().arc_length_m(), s.mission.waypoints_W_m.size() + 1, dir.c_str());
  return 0;
}

void print_summary_line(const RunSummary& r, const std::string& dir) {
  std::printf("%s [%s]: %s", r.scenario.c_str(), method_name(r.method).c_str(), run_status_name(r.status));
  if (r.time_to_goal_s) std::printf(" in %.2f s (planned %.2f s)", *r.time_to_goal_s, r.planned_duration_s);
  else std::printf(" after %.2f s, %.2f m from the goal", r.sim_time_s, r.final_distance_m);
  if (r.min_clearance_m) std::printf(", min clearance %.2f m", *r.min_clearance_m);
  std::printf(", APF active %.1f s (%d times), %.0fx real time -> %s\n", r.apf_active_s, r.apf_activations,
              r.real_time_factor, dir.c_str());
}

// Runs one flight into dir; returns the exit code. `summary` receives the
// run's summary.
int run_one(const scenario::Scenario& s, Method method, const std::string& dir, bool save_clouds,
            const RenderOptions& render, RunSummary* summary, const FaultInjection& fault = {},
            int log_stride = 1) {
  std::string err;
  if (!make_dirs(dir, &err)) return bad_input("apfsim: --out " + err);
  RunOptions opts;
  opts.method = method;
  opts.fault = fault;
  opts.interrupt = &g_interrupt;
  if (save_clouds) {
    if (!make_dirs(dir + "/clouds", &err)) return bad_input("apfsim: --out " + err);
    opts.on_cloud = [dir](int i, double, const std::vector<Eigen::Vector3f>& pts) {
      char name[64];
      std::snprintf(name, sizeof name, "/clouds/scan_%05d.pcd", i);
      sim::write_pcd(dir + name, pts);
    };
  }
  RunResult result;
  if (Status st = run_flight(s, opts, &result); !st.ok()) return bad_input(st.message);
  if (!write_run_outputs(dir, s, result, render, &err, log_stride)) {
    std::cerr << "apfsim: " << err << "\n";
    return 1;
  }
  print_summary_line(result.summary, dir);
  if (summary) *summary = result.summary;
  return 0;
}

int cmd_run(const VerbSpec& spec, const ParsedArgs& args) {
  scenario::Scenario s;
  if (!load(args.positional[0], args, &s)) return 2;
  Method m;
  const std::string ms = args.get(spec, "method");
  if (!parse_method(ms, &m)) {
    return bad_input("apfsim run: --method " + ms + ": expected modified, conventional or khatib");
  }
  RenderOptions render;
  if (!render_options(args, spec, &render)) return 2;
  FaultInjection fault;
  if (args.has("inject-fault")) {
    std::string err;
    if (!parse_fault(args.get(spec, "inject-fault"), &fault, &err)) {
      return bad_input("apfsim run: --inject-fault " + err);
    }
  }
  int stride = 1;
  if (!log_stride_option(spec, args, s, &stride)) return 2;
  const std::string dir = args.has("out") ? args.get(spec, "out") : "runs/" + s.name + "-" + method_name(m);
  return run_one(s, m, dir, args.has("save-clouds"), render, nullptr, fault, stride);
}

int cmd_compare(const VerbSpec& spec, const ParsedArgs& args) {
  scenario::Scenario s;
  if (!load(args.positional[0], args, &s)) return 2;
  RenderOptions render;
  if (!render_options(args, spec, &render)) return 2;
  int stride = 1;
  if (!log_stride_option(spec, args, s, &stride)) return 2;
  const std::string dir = args.has("out") ? args.get(spec, "out") : "runs/" + s.name + "-compare";
  RunSummary js_mod, js_conv;
  if (int rc = run_one(s, Method::kModified, dir + "/modified", false, render, &js_mod, {}, stride); rc != 0) return rc;
  if (int rc = run_one(s, Method::kConventional, dir + "/conventional", false, render, &js_conv, {}, stride); rc != 0) {
    return rc;
  }
  std::string err;
  if (!write_file_atomic(dir + "/compare.json", dump_json(compare_to_json(s.name, js_mod, js_conv)), &err)) {
    std::cerr << "apfsim compare: " << err << "\n";
    return 1;
  }
  if (render.enabled && !write_compare_image(dir, s, render, &err)) {
    std::cerr << "apfsim compare: " << err << "\n";
    return 1;
  }
  std::printf("compare %s -> %s/compare.json\n", s.name.c_str(), dir.c_str());
  return 0;
}

bool parse_xyz(const std::string& text, Vec3* out) {
  char extra = 0;
  double x, y, z;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &extra) != 3) return false;
  *out = Vec3(x, y, z);
  return out->allFinite();
}

int cmd_scan(const VerbSpec& spec, const ParsedArgs& args) {
  scenario::Scenario s;
  if (!load(args.positional[0], args, &s)) return 2;
  Vec3 at;
  if (!args.has("at")) return bad_input("apfsim scan: --at X,Y,Z is required");
  if (!parse_xyz(args.get(spec, "at"), &at)) {
    return bad_input("apfsim scan: --at " + args.get(spec, "at") + ": expected X,Y,Z (three finite numbers, m)");
  }
  double yaw = 0;
  {
    const std::string y = args.get(spec, "yaw");
    if (!parse_finite(y, &yaw)) {
      return bad_input("apfsim scan: --yaw " + y + ": expected a finite number (rad)");
    }
  }
  if (!args.has("out")) return bad_input("apfsim scan: --out DIR is required");
  const std::string dir = args.get(spec, "out");
  scenario::Scenario blind = s;
  blind.sim.raycaster = scenario::RayCasterKind::kEmbree;  // no physics world here
  std::unique_ptr<Sensing> sensing;
  if (Status st = Sensing::create(blind, nullptr, &sensing); !st.ok()) return bad_input(s.path + ": " + st.message);
  const Mat3 R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  const auto& obstacles = sensing->scan(at, R);
  const sim::LidarScan& scan = sensing->last_scan();
  std::string err;
  if (!make_dirs(dir, &err)) return bad_input("apfsim scan: --out " + err);
  if (Status st = sim::write_pcd(dir + "/cloud.pcd", scan.points_W_m); !st.ok()) {
    std::cerr << "apfsim scan: " << st.message << "\n";
    return 1;
  }
  if (!write_file_atomic(dir + "/clusters.json", dump_json(clusters_to_json(scan.rays, scan.hits, obstacles)), &err)) {
    std::cerr << "apfsim scan: " << err << "\n";
    return 1;
  }
  std::printf("scan of %s at [%.2f, %.2f, %.2f]: %d rays, %d hits, %zu clusters -> %s\n", s.name.c_str(), at.x(),
              at.y(), at.z(), scan.rays, scan.hits, obstacles.size(), dir.c_str());
  return 0;
}

int cmd_render(const VerbSpec& spec, const ParsedArgs& args) {
  RenderOptions render;
  if (!render_options(args, spec, &render)) return 2;
  render.enabled = true;
  std::string err;
  const int rc = rerender_run(args.positional[0], render, &err);
  if (rc != 0) std::cerr << err << "\n";
  return rc;
}

int cmd_generate(const VerbSpec& spec, const ParsedArgs& args) {
  ParsedArgs with_seed = args;
  if (args.has("seed")) {
    std::vector<std::uint64_t> seeds;
    std::string err;
    const std::string text = args.get(spec, "seed");
    if (!parse_seed_list(text, &seeds, &err) || seeds.size() != 1) {
      return bad_input("apfsim generate: --seed " + text + ": expected one whole number from 0 to 2^53");
    }
    with_seed.values["set"].push_back("seed=" + std::to_string(seeds[0]));  // after the user's --set: it wins
  }
  if (!args.has("out")) return bad_input("apfsim generate: --out FILE.yaml is required");
  scenario::Scenario s;
  if (!load(args.positional[0], with_seed, &s)) return 2;
  const std::string out = args.get(spec, "out");
  std::string err;
  const fs::path parent = fs::path(out).parent_path();
  if (!parent.empty() && !make_dirs(parent.string(), &err)) return bad_input("apfsim generate: --out " + err);
  if (!write_file_atomic(out, scenario::to_resolved_yaml(s, std::nullopt), &err)) {
    std::cerr << "apfsim generate: " << err << "\n";
    return 1;
  }
  std::printf("generated %s (seed %llu): %zu obstacles -> %s\n", s.name.c_str(),
              static_cast<unsigned long long>(s.seed), s.obstacles.size(), out.c_str());
  return 0;
}

// --jobs J (1 to 4096) into *jobs; absent leaves it. False with *err set.
bool jobs_option(const VerbSpec& spec, const ParsedArgs& args, int* jobs, std::string* err) {
  if (!args.has("jobs")) return true;
  const std::string j = args.get(spec, "jobs");
  std::vector<std::uint64_t> v;
  if (!parse_seed_list(j, &v, err) || v.size() != 1 || v[0] < 1 || v[0] > 4096) {
    *err = "--jobs " + j + ": expected a whole number from 1 to 4096";
    return false;
  }
  *jobs = static_cast<int>(v[0]);
  return true;
}

int cmd_batch(const VerbSpec& spec, const ParsedArgs& args) {
  BatchOptions o;
  std::string err;
  auto fail = [&](const std::string& e) { return bad_input("apfsim batch: " + e); };
  o.scenarios = args.positional;
  if (!args.has("out")) return fail("--out DIR is required");
  o.out_dir = args.get(spec, "out");
  if (!parse_method_list(args.get(spec, "methods"), &o.methods, &err)) return fail(err);
  if (!parse_seed_list(args.get(spec, "seeds"), &o.seeds, &err)) return fail(err);
  if (!parse_shard(args.get(spec, "shard"), &o.shard_k, &o.shard_n, &err)) return fail(err);
  if (!jobs_option(spec, args, &o.jobs, &err)) return fail(err);
  for (const auto& text : args.all("set")) {
    scenario::Override ov;
    if (!scenario::parse_override(text, &ov, &err)) return bad_input("apfsim: " + err);
    o.overrides.push_back(ov);
  }
  RenderOptions render;
  if (!parse_image_size(args.get(spec, "image-size"), &render, &err)) return bad_input(err);
  o.image_width = render.width;
  o.image_height = render.height;
  o.render = args.has("render");
  if (args.has("log-rate")) {
    const std::string text = args.get(spec, "log-rate");
    if (!parse_finite(text, &o.log_rate_hz) || !(o.log_rate_hz > 0)) {
      return fail("--log-rate " + text + ": expected a positive number of Hz");
    }
  }
  o.quiet = args.has("quiet");
  o.interrupt = &g_interrupt;
  return run_batch(o);
}

int cmd_reproduce(const VerbSpec& spec, const ParsedArgs& args) {
  ReproduceOptions o;
  std::string err;
  auto fail = [&](const std::string& e) { return bad_input("apfsim reproduce: " + e); };
  if (!args.has("out")) return fail("--out DIR is required");
  o.out_dir = args.get(spec, "out");
  if (!parse_seed_list(args.get(spec, "seeds"), &o.seeds, &err)) return fail(err);
  if (args.has("command")) {
    o.command = args.get(spec, "command");
    planning::ApfCommand c;
    if (!planning::parse_apf_command(o.command, &c)) {
      return fail("--command " + o.command + ": expected velocity, velocity_correction, goal_point or correction");
    }
  }
  o.scenario_dir = args.has("scenarios") ? args.get(spec, "scenarios") : default_scenario_dir();
  if (!jobs_option(spec, args, &o.jobs, &err)) return fail(err);
  if (args.has("noise")) {
    const std::string text = args.get(spec, "noise");
    if (!parse_finite(text, &o.noise_std_m) || o.noise_std_m < 0) {
      return fail("--noise " + text + ": expected a number of metres >= 0");
    }
  }
  for (const auto& text : args.all("set")) {
    scenario::Override ov;
    if (!scenario::parse_override(text, &ov, &err)) return bad_input("apfsim: " + err);
    o.overrides.push_back(ov);
  }
  o.quiet = args.has("quiet");
  o.interrupt = &g_interrupt;
  return run_reproduce(o);
}

int cmd_merge(const VerbSpec& spec, const ParsedArgs& args) {
  if (!args.has("out")) return bad_input("apfsim merge: --out DIR is required");
  return merge_batches(args.positional, args.get(spec, "out"), args.has("quiet"));
}

}  // namespace

const std::vector<VerbSpec>& verbs() {
  static const std::vector<VerbSpec> v = {
      {"plan", "SCENARIO --out DIR", "plan the time-optimal trajectory (TOPP-RA) and write DIR/trajectory.csv", 1, 1,
       {{"out", "DIR", "runs/plan", "output directory"}, kSet}},
      {"run", "SCENARIO [--method M] [--out DIR] [--set KEY=VALUE]...",
       "fly the scenario in the loop and write summary.json, log.csv, scenario.resolved.yaml and images", 1, 1,
       {{"method", "M", "modified", "modified | conventional | khatib"},
        {"out", "DIR", "runs/<name>-<method>", "output directory"},
        kSet,
        {"save-clouds", "", "", "write every LiDAR scan as DIR/clouds/scan_NNNNN.pcd"},
        kNoRender,
        kImageSize,
        kCamera,
        kLogRate,
        {"inject-fault", "KIND@T", "",
         "testing aid: put a NaN into the vehicle state, the MPC reference or the attitude loop "
         "(KIND = state | reference | attitude) at T s; the run must end `diverged`"}}},
      {"compare", "SCENARIO --out DIR",
       "run modified and conventional APF into DIR/modified and DIR/conventional, write DIR/compare.json", 1, 1,
       {{"out", "DIR", "runs/<name>-compare", "output directory"}, kSet, kNoRender, kImageSize, kCamera, kLogRate}},
      {"scan", "SCENARIO --at X,Y,Z [--yaw RAD] --out DIR",
       "one LiDAR scan from a level sensor at a point: DIR/cloud.pcd and DIR/clusters.json", 1, 1,
       {{"at", "X,Y,Z", "", "sensor origin in the world, m (required)"},
        {"yaw", "RAD", "0", "sensor yaw, rad"},
        {"out", "DIR", "", "output directory (required)"},
        kSet}},
      {"render", "RUN_DIR", "redraw a run's images from its log.csv and scenario.resolved.yaml", 1, 1,
       {kImageSize, kCamera}},
      {"generate", "SCENARIO --out FILE.yaml [--seed S] [--set KEY=VALUE]...",
       "write the scenario's concrete world (world.random generated) as an ordinary scenario file", 1, 1,
       {{"seed", "S", "the scenario's seed", "set the scenario's top-level seed (drives world.random without its own seed)"},
        {"out", "FILE.yaml", "", "output scenario file (required)"},
        kSet}},
      {"batch", "SCENARIO... --out DIR [--methods M,...] [--seeds A-B] [--jobs J] [--shard K/N] [--render] [--quiet]",
       "run scenarios x methods x seeds in parallel into DIR/runs/, write DIR/results.csv, report.md, report.png", 1,
       100000,
       {{"out", "DIR", "", "batch directory (required); rerunning skips runs already complete"},
        {"methods", "M,...", "modified,conventional,khatib", "comma-separated methods"},
        {"seeds", "LIST", "1-10", "seeds, e.g. 1-200 or 1,5,10-20; each overrides the scenario's seed"},
        {"jobs", "J", "all cores", "runs in parallel (threads)"},
        {"shard", "K/N", "1/1", "run only the K-th of N contiguous slices of the job list (K from 1 to N)"},
        kSet,
        {"render", "", "", "also write each run's PNG images (off by default)"},
        kImageSize,
        kLogRate,
        {"quiet", "", "", "no progress line on stderr"}}},
      {"reproduce", "--out DIR [--seeds LIST] [--command C] [--jobs J]",
       "check the paper's claims: S1-S5 x modified, conventional x seeds (sensor noise on); write DIR/reproduction.md "
       "and DIR/reproduction.json",
       0, 0,
       {{"out", "DIR", "", "output directory (required): the batch's runs/ and reports, plus the reproduction files"},
        {"seeds", "LIST", "1-10", "seeds, e.g. 1-10; a claim is reproduced when it holds in at least 90% of them"},
        {"command", "C", "the scenarios' apf.command", "velocity | velocity_correction | goal_point | correction"},
        {"jobs", "J", "all cores", "runs in parallel (threads)"},
        {"noise", "M", "0.01", "sensor.noise_std for every run, m"},
        {"scenarios", "DIR", "the source tree's scenarios/", "folder holding s1_wall.yaml ... s5_experiment.yaml"},
        kSet,
        {"quiet", "", "", "no progress line on stderr"}}},
      {"schema", "", "print the scenario reference as Markdown: every key with its type, unit, default, range and meaning",
       0, 0, {}},
      {"merge", "DIR... --out DIR", "join batch directories (e.g. shards) into one: runs/, results.csv, report.md, report.png",
       1, 100000,
       {{"out", "DIR", "", "merged batch directory (required; may be one of the inputs)"},
        {"quiet", "", "", "no summary line on stderr"}}},
  };
  return v;
}

int run_verb(const VerbSpec& spec, const ParsedArgs& args) {
  install_signal_handlers();
  if (spec.name == "plan") return cmd_plan(spec, args);
  if (spec.name == "run") return cmd_run(spec, args);
  if (spec.name == "compare") return cmd_compare(spec, args);
  if (spec.name == "scan") return cmd_scan(spec, args);
  if (spec.name == "render") return cmd_render(spec, args);
  if (spec.name == "generate") return cmd_generate(spec, args);
  if (spec.name == "batch") return cmd_batch(spec, args);
  if (spec.name == "merge") return cmd_merge(spec, args);
  if (spec.name == "reproduce") return cmd_reproduce(spec, args);
  if (spec.name == "schema") {
    std::cout << scenario::schema_markdown();
    return 0;
  }
  return 2;
}

}  // namespace apfsim::app
