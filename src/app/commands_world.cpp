// The world verbs: scan (one LiDAR scan), generate (a scenario's concrete
// world as a file) and schema (the scenario reference).
#include "app/commands_internal.hpp"

#include "app/batch.hpp"
#include "app/files.hpp"
#include "app/output_json.hpp"
#include "app/sensing.hpp"
#include "scenario/schema.hpp"
#include "sim/lidar/pcd_writer.hpp"

#include <algorithm>
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace apfsim::app {

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------- scan

struct ScanArgs {
  std::string scenario;
  std::vector<scenario::Override> overrides;
  Vec3 at = Vec3::Zero();
  double yaw = 0.0;
  std::string out;
};

bool parse_xyz(const std::string& text, Vec3* out) {
  char extra = 0;
  double x, y, z;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &extra) != 3) return false;
  *out = Vec3(x, y, z);
  return out->allFinite();
}

int cmd_scan(const ScanArgs& a) {
  scenario::Scenario s;
  if (!load(a.scenario, a.overrides, &s)) return 2;
  const Vec3& at = a.at;
  const std::string& dir = a.out;
  LevelScan level;
  if (Status st = level_scan(s, at, a.yaw, &level); !st.ok()) return bad_input(st.message);
  const sim::LidarScan& scan = level.scan;
  const auto& obstacles = level.obstacles;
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
  fmt::print("scan of {} at [{:.2f}, {:.2f}, {:.2f}]: {} rays, {} hits, {} clusters -> {}\n", s.name, at.x(), at.y(),
             at.z(), scan.rays, scan.hits, obstacles.size(), dir);
  return 0;
}

// ---------------------------------------------------------------- generate

struct GenerateArgs {
  std::string scenario;
  std::vector<scenario::Override> overrides;
  std::optional<std::uint64_t> seed;
  std::string out;
};

int cmd_generate(const GenerateArgs& a) {
  std::vector<scenario::Override> overrides = a.overrides;
  if (a.seed) overrides.push_back({"seed", std::to_string(*a.seed)});  // after the user's --set: it wins
  scenario::Scenario s;
  if (!load(a.scenario, overrides, &s)) return 2;
  const std::string& out = a.out;
  std::string err;
  const fs::path parent = fs::path(out).parent_path();
  if (!parent.empty() && !make_dirs(parent.string(), &err)) return bad_input("apfsim generate: --out " + err);
  if (!write_file_atomic(out, scenario::to_resolved_yaml(s, std::nullopt), &err)) {
    std::cerr << "apfsim generate: " << err << "\n";
    return 1;
  }
  fmt::print("generated {} (seed {}): {} obstacles -> {}\n", s.name, s.seed, s.obstacles.size(), out);
  return 0;
}

}  // namespace

void add_scan_verb(CommandLine& cli) {
  auto a = std::make_shared<ScanArgs>();
  Verb& v = cli.add_verb("scan", "SCENARIO --at X,Y,Z [--yaw RAD] --out DIR",
                         "one LiDAR scan from a level sensor at a point: DIR/cloud.pcd and DIR/clusters.json");
  v.argument("SCENARIO", "scenario file (YAML)", &a->scenario);
  v.option(
      {"at", "X,Y,Z", "", "sensor origin in the world, m (required)"}, DefaultIs::kDescribed,
      [&v, a](const std::string& text) {
        if (!parse_xyz(text, &a->at)) throw v.error("--at " + text + ": expected X,Y,Z (three finite numbers, m)");
      },
      Presence::kRequired);
  v.option({"yaw", "RAD", "0", "sensor yaw, rad"}, DefaultIs::kParsed, [&v, a](const std::string& text) {
    if (!parse_finite(text, &a->yaw)) throw v.error("--yaw " + text + ": expected a finite number (rad)");
  });
  v.option(
      {"out", "DIR", "", "output directory (required)"}, DefaultIs::kDescribed,
      [a](const std::string& text) { a->out = text; }, Presence::kRequired);
  add_set_option(v, &a->overrides);
  v.on_run([a] { return cmd_scan(*a); });
}

void add_generate_verb(CommandLine& cli) {
  auto a = std::make_shared<GenerateArgs>();
  Verb& v = cli.add_verb("generate", "SCENARIO --out FILE.yaml [--seed S] [--set KEY=VALUE]...",
                         "write the scenario's concrete world (world.random generated) as an ordinary scenario file");
  v.argument("SCENARIO", "scenario file (YAML)", &a->scenario);
  const OptionDoc seed{"seed", "S", "the scenario's seed",
                       "set the scenario's top-level seed (drives world.random without its own seed)"};
  v.option(seed, DefaultIs::kDescribed, [&v, a](const std::string& text) {
    std::vector<std::uint64_t> seeds;
    std::string err;
    if (!parse_seed_list(text, &seeds, &err) || seeds.size() != 1) {
      throw v.error("--seed " + text + ": expected one whole number from 0 to 2^53");
    }
    a->seed = seeds[0];
  });
  v.option(
      {"out", "FILE.yaml", "", "output scenario file (required)"}, DefaultIs::kDescribed,
      [a](const std::string& text) { a->out = text; }, Presence::kRequired);
  add_set_option(v, &a->overrides);
  v.on_run([a] { return cmd_generate(*a); });
}

void add_schema_verb(CommandLine& cli) {
  Verb& v = cli.add_verb(
      "schema", "",
      "print the scenario reference as Markdown: every key with its type, unit, default, range and meaning, then the "
      "rotors.yaml keys");
  v.on_run([] {
    std::cout << scenario::schema_reference_markdown();
    return 0;
  });
}

void add_methods_verb(CommandLine& cli) {
  Verb& v = cli.add_verb("methods", "", "list the avoidance methods --method and --methods take, with what each does");
  v.on_run([] {
    size_t w = 0;
    for (const planning::MethodInfo& m : planning::registered_methods()) w = std::max(w, m.name.size());
    for (const planning::MethodInfo& m : planning::registered_methods()) {
      fmt::print("{:<{}}  {}\n", m.name, w, m.description);
    }
    return 0;
  });
}

}  // namespace apfsim::app
