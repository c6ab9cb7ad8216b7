// The apfsim executable: exit codes, outputs and their formats.
#include "render/image.hpp"
#include "cli_util.hpp"
#include "test_util.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace apfsim;

namespace {

using test::fresh_dir;
using test::slurp;
test::CliResult run(const std::string& args) { return test::run_cli(args); }

}  // namespace

TEST(Cli, VersionAndHelp) {
  EXPECT_EQ(run("--version").code, 0);
  const auto h = run("run --help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("--method M"), std::string::npos);
  EXPECT_NE(h.out.find("(default: modified)"), std::string::npos);
}

TEST(Cli, BadInputExitsTwoWithOneLineAndNoRunDirectory) {
  const std::string dir = fresh_dir("bad");
  const std::string bad = (test::tmp_root() / "bad.yaml").string();
  std::ofstream(bad) << "name: bad\nuav: {start: [0, 0, 2], v_max: [2, 2], a_max: [1, 1, 1]}\nmission: {waypoints: [[5, 0, 2]]}\n";
  const auto r = run("run " + bad + " --out " + dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, bad + ": uav.v_max: expected 3 numbers, got 2\n");
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_EQ(run("run " + bad + " --bogus").code, 2);
  const auto m = run("run " + test::source_path("scenarios/s1_wall.yaml") + " --method sideways --out " + dir);
  EXPECT_EQ(m.code, 2);
  EXPECT_NE(m.err.find("--method sideways"), std::string::npos);
  EXPECT_EQ(run("run " + test::source_path("scenarios/s1_wall.yaml") + " --image-size 10x10 --out " + dir).code, 2);
  EXPECT_EQ(run("run " + test::source_path("scenarios/s1_wall.yaml") + " --set apf.k_rr --out " + dir).code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Cli, RunWritesSummaryLogResolvedScenarioAndImages) {
  const std::string dir = fresh_dir("run");
  const auto r = run("run " + test::source_path("tests/app/scenarios/free_3d.yaml") + " --out " + dir +
                     " --image-size 320x240 --set mission.goal_tolerance=0.3");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string summary = slurp(dir + "/summary.json");
  for (const char* key : {"scenario", "method", "seed", "status", "reached_goal", "collided", "oscillation",
                          "time_to_goal_s", "planned_duration_s", "sim_time_s", "path_length_m", "planned_length_m",
                          "min_clearance_m", "max_deviation_m", "final_distance_m", "apf_active_s", "apf_activations",
                          "returned_to_trajectory", "wall_time_s", "real_time_factor"}) {
    EXPECT_NE(summary.find(std::string("\"") + key + "\": "), std::string::npos) << key;
  }
  EXPECT_NE(summary.find("\"status\": \"reached_goal\""), std::string::npos);
  EXPECT_NE(summary.find("\"min_clearance_m\": null"), std::string::npos);
  const std::string log = slurp(dir + "/log.csv");
  EXPECT_EQ(log.rfind("t_s,x_m,y_m,z_m,vx_mps", 0), 0u);
  EXPECT_NE(log.find("f_t_norm,apf_active,clusters"), std::string::npos);
  EXPECT_NE(slurp(dir + "/scenario.resolved.yaml").find("goal_tolerance: 0.3"), std::string::npos);
  for (const char* png : {"scene.png", "xy.png", "forces.png"}) {
    render::Image img;
    ASSERT_TRUE(render::read_png(dir + "/" + png, &img).ok()) << png;
    EXPECT_EQ(img.width, 320);
    EXPECT_EQ(img.height, 240);
  }
  // Redrawn from the logged data alone, at another size.
  fs::remove(dir + "/xy.png");
  ASSERT_EQ(run("render " + dir + " --image-size 400x300").code, 0);
  render::Image img;
  ASSERT_TRUE(render::read_png(dir + "/xy.png", &img).ok());
  EXPECT_EQ(img.width, 400);
  // The resolved scenario reproduces the run.
  const std::string dir2 = fresh_dir("rerun");
  ASSERT_EQ(run("run " + dir + "/scenario.resolved.yaml --out " + dir2 + " --no-render").code, 0);
  EXPECT_EQ(slurp(dir2 + "/log.csv"), log);
  EXPECT_FALSE(fs::exists(dir2 + "/xy.png"));
}

TEST(Cli, InjectedFaultEndsDivergedWithEveryOutputWritten) {
  const std::string dir = fresh_dir("fault");
  const auto r = run("run " + test::source_path("tests/app/scenarios/free_3d.yaml") + " --out " + dir +
                     " --image-size 320x240 --inject-fault reference@2");
  ASSERT_EQ(r.code, 0) << r.err;  // a diverged flight is a result, not an error
  EXPECT_NE(r.out.find(": diverged after 2.00 s"), std::string::npos) << r.out;
  const std::string summary = slurp(dir + "/summary.json");
  EXPECT_NE(summary.find("\"status\": \"diverged\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("non-finite setpoint at t = 2.0"), std::string::npos) << summary;
  const std::string log = slurp(dir + "/log.csv");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1 + 201);  // header + 0.00 .. 2.00 s
  for (const char* png : {"scene.png", "xy.png", "forces.png"}) {
    render::Image img;
    EXPECT_TRUE(render::read_png(dir + "/" + png, &img).ok()) << png;
  }
  EXPECT_FALSE(fs::exists(dir + "/summary.json.tmp"));
  // The diverged run's log (with its non-finite last setpoint) redraws.
  EXPECT_EQ(run("render " + dir + " --image-size 320x240").code, 0);
  // A bad fault text is bad input.
  const std::string bad_dir = fresh_dir("fault_bad");
  const auto b = run("run " + test::source_path("tests/app/scenarios/free_3d.yaml") + " --out " + bad_dir +
                     " --inject-fault motor@1");
  EXPECT_EQ(b.code, 2);
  EXPECT_EQ(std::count(b.err.begin(), b.err.end(), '\n'), 1) << b.err;
  EXPECT_NE(b.err.find("--inject-fault 'motor@1'"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(bad_dir));
}

TEST(Cli, LogRateThinsTheLogAndKeepsItsLastRow) {
  const std::string full = fresh_dir("log_full"), thin = fresh_dir("log_thin");
  const std::string sc = test::source_path("tests/app/scenarios/free_3d.yaml");
  ASSERT_EQ(run("run " + sc + " --no-render --out " + full).code, 0);
  const auto r = run("run " + sc + " --no-render --log-rate 20 --out " + thin);
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream a(slurp(full + "/log.csv")), b(slurp(thin + "/log.csv"));
  std::vector<std::string> fa, fb;
  for (std::string l; std::getline(a, l);) fa.push_back(l);
  for (std::string l; std::getline(b, l);) fb.push_back(l);
  ASSERT_GT(fa.size(), 100u);
  std::vector<std::string> expect{fa[0]};
  for (size_t i = 1; i < fa.size(); i += 5) expect.push_back(fa[i]);  // 100 Hz / 20 Hz
  if ((fa.size() - 2) % 5 != 0) expect.push_back(fa.back());
  EXPECT_EQ(fb, expect);
  // The run is the same; its images redraw from the thinned log.
  auto strip = [](std::string j) {
    for (const char* k : {"\"wall_time_s\"", "\"real_time_factor\"", "\"perception_ms_per_scan\""}) {
      const size_t at = j.find(k);
      if (at != std::string::npos) j.erase(at, j.find('\n', at) - at);
    }
    return j;
  };
  EXPECT_EQ(strip(slurp(thin + "/summary.json")), strip(slurp(full + "/summary.json")));
  EXPECT_EQ(run("render " + thin + " --image-size 320x240").code, 0);
  EXPECT_TRUE(fs::exists(thin + "/xy.png"));
  // Rates that are not the control rate over a whole number are bad input.
  for (const char* bad : {"30", "0", "-10", "200", "x", "nan"}) {
    const std::string dir = fresh_dir("log_bad");
    const auto b2 = run("run " + sc + " --log-rate " + std::string(bad) + " --out " + dir);
    EXPECT_EQ(b2.code, 2) << bad;
    EXPECT_EQ(std::count(b2.err.begin(), b2.err.end(), '\n'), 1) << b2.err;
    EXPECT_EQ(b2.err.rfind("apfsim run: --log-rate ", 0), 0u) << b2.err;
    EXPECT_FALSE(fs::exists(dir)) << bad;
  }
}

TEST(Cli, PlanWritesTheTrajectoryCsv) {
  const std::string dir = fresh_dir("plan");
  const auto r = run("plan " + test::source_path("scenarios/s1_wall.yaml") + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("duration 22.000 s"), std::string::npos) << r.out;
  const std::string csv = slurp(dir + "/trajectory.csv");
  EXPECT_EQ(csv.rfind("t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2\n", 0), 0u);
  // 22 s at 100 Hz: 2201 samples plus the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2202);
}

TEST(Cli, ScanWritesPcdAndClusters) {
  const std::string dir = fresh_dir("scan");
  const auto r = run("scan " + test::source_path("scenarios/s1_wall.yaml") + " --at 5,0,2 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string js = slurp(dir + "/clusters.json");
  EXPECT_NE(js.find("\"rays\": 28800"), std::string::npos);
  EXPECT_NE(js.find("\"centroid\": ["), std::string::npos);
  const std::string pcd = slurp(dir + "/cloud.pcd");
  EXPECT_EQ(pcd.rfind("# .PCD v0.7", 0), 0u);
  EXPECT_NE(pcd.find("FIELDS x y z"), std::string::npos);
  EXPECT_EQ(run("scan " + test::source_path("scenarios/s1_wall.yaml") + " --at 5,0 --out " + dir).code, 2);
}

TEST(Cli, SaveCloudsWritesEveryScan) {
  const std::string dir = fresh_dir("clouds");
  const auto r = run("run " + test::source_path("scenarios/s1_wall.yaml") + " --out " + dir +
                     " --no-render --save-clouds --set time_limit=1");
  ASSERT_EQ(r.code, 0) << r.err;
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir + "/clouds")) n += e.path().extension() == ".pcd";
  EXPECT_EQ(n, 11);  // scans at t = 0, 0.1, ..., 1.0 s at 10 Hz
  EXPECT_TRUE(fs::exists(dir + "/clouds/scan_00000.pcd"));
}

// A flight that never ends by itself (the conventional APF stalls in front
// of the S1 wall), sent `signal` after 4 s of wall time (the handlers are
// installed before loading, so an early signal still ends it cleanly).
static void expect_signal_ends_run_as_interrupted(const std::string& signal) {
  const std::string dir = fresh_dir("signal_" + signal);
  const auto r = run("--version >/dev/null && timeout --preserve-status -s " + signal + " 4 " +
                     std::string(APFSIM_EXE) + " run " + test::source_path("scenarios/s1_wall.yaml") +
                     " --method conventional --out " + dir + " --no-render --set time_limit=100000");
  EXPECT_EQ(r.code, 0) << r.err;
  const std::string summary = slurp(dir + "/summary.json");
  EXPECT_NE(summary.find("\"status\": \"interrupted\""), std::string::npos) << summary;
  const std::string log = slurp(dir + "/log.csv");
  EXPECT_GT(std::count(log.begin(), log.end(), '\n'), 100);
  EXPECT_FALSE(fs::exists(dir + "/summary.json.tmp"));
}

TEST(Cli, SigintEndsTheRunCleanlyAsInterrupted) { expect_signal_ends_run_as_interrupted("INT"); }
TEST(Cli, SigtermEndsTheRunCleanlyAsInterrupted) { expect_signal_ends_run_as_interrupted("TERM"); }

// The README's key table is `apfsim schema`'s output (issue: one schema):
// the table the loader validates with is the one users read.
TEST(Cli, SchemaPrintsTheReadmeKeyTable) {
  const auto r = test::run_cli("schema");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string readme = test::slurp(test::source_path("README.md"));
  const std::string begin = "<!-- apfsim schema: begin -->\n", end = "<!-- apfsim schema: end -->";
  const size_t a = readme.find(begin), b = readme.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(readme.substr(a + begin.size(), b - a - begin.size()), r.out)
      << "README.md's key table differs from `apfsim schema`: paste its output between the markers";
  // Every key the loader accepts is in it, e.g. the newest ones.
  for (const char* key : {"`apf.command`", "`apf.evaluate_at`", "`uav.yaw`", "`mpc.s_max`", "`world.random`"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  }
}
