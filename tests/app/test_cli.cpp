// The apfsim executable: exit codes, outputs and their formats.
#include "app/files.hpp"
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

// APFSIM_SIMD picks a vector level (core/simd.hpp): a name that is none is
// refused before any work, one line, exit 2; each level gives the same
// log.csv byte for byte (levels above the CPU's run the CPU's best).
TEST(Cli, ApfsimSimdPicksALevelAndTheLogIsTheSameAtEvery) {
  const std::string dir = fresh_dir("simd");
  const std::string s1 = test::source_path("scenarios/s1_wall.yaml");
  const auto bad = test::run_cli("run " + s1 + " --out " + dir, "APFSIM_SIMD=sse9");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "apfsim: APFSIM_SIMD: 'sse9' is not a vector level (baseline, avx2 or avx512)\n");
  EXPECT_FALSE(fs::exists(dir));
  std::string first;
  for (const char* level : {"baseline", "avx2", "avx512"}) {
    const std::string d = dir + "_" + level;
    const auto r = test::run_cli("run " + s1 + " --no-render --set time_limit=8 --out " + d,
                                 std::string("APFSIM_SIMD=") + level);
    ASSERT_EQ(r.code, 0) << level << ": " << r.err;
    const std::string log = test::slurp(fs::path(d) / "log.csv");
    EXPECT_GT(log.size(), 1000u);
    if (first.empty()) first = log;
    EXPECT_TRUE(log == first) << level;
  }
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
    for (const char* k : {"\"wall_time_s\"", "\"real_time_factor\"", "\"perception_ms_per_scan\"",
                          "\"perception_ms_per_scan_median\""}) {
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

// ---------------------------------------------------------------- arguments (CLI11)

namespace {

// `apfsim ARGS` fails with exactly `message` as its one line on stderr.
void expect_bad_argument(const std::string& args, const std::string& message) {
  const auto r = run(args);
  EXPECT_EQ(r.code, 2) << args;
  EXPECT_EQ(r.err, message + "\n") << args;
  EXPECT_EQ(r.out, "") << args;
}

const std::string kRunUsage = "(usage: apfsim run SCENARIO [--method M] [--out DIR] [--set KEY=VALUE]...)";

// Every verb's options: "--NAME VALUE" as the help shows it, then its
// default ("" for none; "[repeatable]" for --set).
const std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>> kVerbOptions = {
    {"plan", {{"--out DIR", "runs/plan"}, {"--set KEY=VALUE", "[repeatable]"}}},
    {"run",
     {{"--method M", "modified"},
      {"--out DIR", "runs/<name>-<method>"},
      {"--set KEY=VALUE", "[repeatable]"},
      {"--save-clouds", ""},
      {"--no-render", ""},
      {"--image-size WxH", "1600x1200"},
      {"--camera EX,EY,EZ,TX,TY,TZ", "auto"},
      {"--log-rate HZ", "the control rate"},
      {"--inject-fault KIND@T", ""}}},
    {"compare",
     {{"--out DIR", "runs/<name>-compare"},
      {"--set KEY=VALUE", "[repeatable]"},
      {"--no-render", ""},
      {"--image-size WxH", "1600x1200"},
      {"--camera EX,EY,EZ,TX,TY,TZ", "auto"},
      {"--log-rate HZ", "the control rate"}}},
    {"scan", {{"--at X,Y,Z", ""}, {"--yaw RAD", "0"}, {"--out DIR", ""}, {"--set KEY=VALUE", "[repeatable]"}}},
    {"render", {{"--image-size WxH", "1600x1200"}, {"--camera EX,EY,EZ,TX,TY,TZ", "auto"}}},
    {"generate", {{"--seed S", "the scenario's seed"}, {"--out FILE.yaml", ""}, {"--set KEY=VALUE", "[repeatable]"}}},
    {"batch",
     {{"--out DIR", ""},
      {"--methods M,...", "modified,conventional,khatib"},
      {"--seeds LIST", "1-10"},
      {"--jobs J", "all cores"},
      {"--shard K/N", "1/1"},
      {"--set KEY=VALUE", "[repeatable]"},
      {"--render", ""},
      {"--image-size WxH", "1600x1200"},
      {"--log-rate HZ", "the control rate"},
      {"--quiet", ""}}},
    {"reproduce",
     {{"--out DIR", ""},
      {"--seeds LIST", "1-10"},
      {"--command C", "the scenarios' apf.command"},
      {"--jobs J", "all cores"},
      {"--noise M", "0.01"},
      {"--scenarios DIR", "the source tree's scenarios/"},
      {"--set KEY=VALUE", "[repeatable]"},
      {"--quiet", ""}}},
    {"schema", {}},
    {"merge", {{"--out DIR", ""}, {"--quiet", ""}}},
};

// The help text of one option: from its name to the next option.
std::string option_entry(const std::string& help, const std::string& option) {
  const size_t at = help.find("  " + option + " ");
  if (at == std::string::npos) return "";
  const size_t next = help.find("\n  -", at + 1);
  return help.substr(at, next == std::string::npos ? std::string::npos : next - at);
}

}  // namespace

TEST(Cli, GivenVerbHelpThenUsageAndEveryOptionWithValueNameDefaultAndMeaning) {
  for (const auto& [verb, options] : kVerbOptions) {
    const auto h = run(verb + " --help");
    EXPECT_EQ(h.code, 0) << verb;
    EXPECT_EQ(h.err, "") << verb;
    EXPECT_EQ(h.out.rfind("usage: apfsim " + verb, 0), 0u) << h.out;
    EXPECT_NE(h.out.find("--help"), std::string::npos) << verb;
    EXPECT_EQ(run(verb + " -h").out, h.out) << verb;
    for (const auto& [option, def] : options) {
      const std::string entry = option_entry(h.out, option);
      ASSERT_NE(entry, "") << verb << " " << option << " in\n" << h.out;
      EXPECT_GT(entry.find_first_not_of(' ', 2 + option.size()), 2 + option.size()) << entry;  // a meaning
      if (def == "[repeatable]") {
        EXPECT_NE(entry.find("[repeatable]"), std::string::npos) << entry;
      } else if (!def.empty()) {
        EXPECT_NE(entry.find("(default: " + def + ")"), std::string::npos) << entry;
      }
    }
  }
  // The options' meanings, as they were.
  const std::string r = run("run --help").out;
  EXPECT_NE(option_entry(r, "--inject-fault KIND@T").find("(KIND = state | reference | attitude)"), std::string::npos);
  EXPECT_NE(option_entry(run("scan --help").out, "--at X,Y,Z").find("sensor origin in the world, m (required)"),
            std::string::npos);
}

TEST(Cli, GivenMainHelpThenEveryVerbWithItsSummary) {
  const auto none = run("");
  EXPECT_EQ(none.code, 2);
  for (const char* a : {"--help", "-h", "help", "help run --bogus"}) {
    const auto h = run(a);
    EXPECT_EQ(h.code, 0) << a;
    EXPECT_EQ(h.out, none.out) << a;
  }
  const std::vector<std::pair<std::string, std::string>> summaries = {
      {"plan", "plan the time-optimal trajectory (TOPP-RA)"},
      {"run", "fly the scenario in the loop"},
      {"compare", "run modified and conventional APF"},
      {"scan", "one LiDAR scan from a level sensor at a point"},
      {"render", "redraw a run's images from its log.csv"},
      {"generate", "write the scenario's concrete world"},
      {"batch", "run scenarios x methods x seeds in parallel"},
      {"reproduce", "check the paper's claims"},
      {"schema", "print the scenario reference as Markdown"},
      {"merge", "join batch directories (e.g. shards) into one"}};
  for (const auto& [verb, summary] : summaries) {
    const size_t at = none.out.find("\n  " + verb + " ");
    ASSERT_NE(at, std::string::npos) << verb << " in\n" << none.out;
    EXPECT_NE(none.out.substr(at, none.out.find('\n', at + 1) - at).find(summary), std::string::npos) << verb;
  }
  const auto v = run("--version");
  EXPECT_EQ(v.out.rfind("apfsim ", 0), 0u);
  EXPECT_EQ(std::count(v.out.begin(), v.out.end(), '\n'), 1);
  EXPECT_EQ(v.out.find(' ', 7), std::string::npos) << v.out;  // `apfsim <version>` and nothing else
}

TEST(Cli, GivenJobsOutOfRangeThenOneLineAndExitTwo) {
  const std::string sc = test::source_path("tests/app/scenarios/free_3d.yaml"), out = fresh_dir("jobs");
  for (const char* j : {"0", "4097", "-1", "x", "1-1", "2,3", "+4", "", "99999999999999999999"}) {
    expect_bad_argument("batch " + sc + " --jobs '" + j + "' --out " + out,
                        "apfsim batch: --jobs " + std::string(j) + ": expected a whole number from 1 to 4096");
  }
  expect_bad_argument("reproduce --jobs 4097 --out " + out,
                      "apfsim reproduce: --jobs 4097: expected a whole number from 1 to 4096");
  // 1 and 4096 are jobs: the error is the next thing wrong.
  for (const char* j : {"1", "4096", "0004"}) {
    expect_bad_argument("batch " + sc + " --jobs " + j + " --seeds 2-1 --out " + out,
                        "apfsim batch: --seeds 2-1: range end 1 is before its start 2");
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, GivenOptionMistakesThenTheOneLineMessagesAndNoOutput) {
  const std::string sc = test::source_path("scenarios/s1_wall.yaml"), out = fresh_dir("mistakes");
  expect_bad_argument("run " + sc + " --foo --out " + out, "apfsim run: unknown option --foo (see apfsim run --help)");
  expect_bad_argument("run " + sc + " --foo=3", "apfsim run: unknown option --foo (see apfsim run --help)");
  expect_bad_argument("run --foo", "apfsim run: unknown option --foo (see apfsim run --help)");
  expect_bad_argument("run " + sc + " --foo --help", "apfsim run: unknown option --foo (see apfsim run --help)");
  expect_bad_argument("run " + sc + " --help=1", "apfsim run: unknown option --help (see apfsim run --help)");
  expect_bad_argument("run " + sc + " --out", "apfsim run: option --out needs a value DIR");
  expect_bad_argument("run " + sc + " --out " + out + " --log-rate", "apfsim run: option --log-rate needs a value HZ");
  expect_bad_argument("run " + sc + " --out= " + out, "apfsim run: option --out needs a value DIR");
  expect_bad_argument("batch " + sc + " --out " + out + " --seeds", "apfsim batch: option --seeds needs a value LIST");
  expect_bad_argument("run " + sc + " --out " + out + " --out " + out, "apfsim run: option --out given twice");
  expect_bad_argument("run " + sc + " --method modified --method=khatib", "apfsim run: option --method given twice");
  expect_bad_argument("run", "apfsim run: missing argument " + kRunUsage);
  expect_bad_argument("run " + sc + " x --out " + out, "apfsim run: unexpected argument 'x' " + kRunUsage);
  expect_bad_argument("schema x", "apfsim schema: unexpected argument 'x' (usage: apfsim schema )");
  expect_bad_argument("reproduce x --out " + out,
                      "apfsim reproduce: unexpected argument 'x' (usage: apfsim reproduce --out DIR [--seeds LIST] "
                      "[--command C] [--jobs J])");
  for (const char* flag : {"--no-render=1", "--no-render=true", "--no-render=", "--save-clouds=yes"}) {
    const std::string name = std::string(flag).substr(0, std::string(flag).find('='));
    expect_bad_argument("run " + sc + " " + flag + " --out " + out, "apfsim run: option " + name + " takes no value");
  }
  expect_bad_argument("batch " + sc + " --quiet=no --out " + out, "apfsim batch: option --quiet takes no value");
  expect_bad_argument("scan " + sc + " --out " + out, "apfsim scan: --at X,Y,Z is required");
  expect_bad_argument("scan " + sc + " --at 1,2,3", "apfsim scan: --out DIR is required");
  expect_bad_argument("generate " + sc, "apfsim generate: --out FILE.yaml is required");
  expect_bad_argument("merge " + out, "apfsim merge: --out DIR is required");
  expect_bad_argument("frobnicate", "apfsim: unknown verb 'frobnicate' (see apfsim --help)");
  expect_bad_argument("--bogus run " + sc, "apfsim: unknown verb '--bogus' (see apfsim --help)");
  expect_bad_argument("x run --help", "apfsim: unknown verb 'x' (see apfsim --help)");
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, GivenStructuredValuesThenTheirOneLineMessages) {
  const std::string sc = test::source_path("scenarios/s1_wall.yaml"), out = fresh_dir("values");
  const std::string run_sc = "run " + sc + " --out " + out;
  expect_bad_argument(run_sc + " --image-size 10x10",
                      "apfsim: --image-size 10x10: expected WxH with 64 <= W, H <= 8192 (e.g. 1600x1200)");
  expect_bad_argument(run_sc + " --image-size=100x",
                      "apfsim: --image-size 100x: expected WxH with 64 <= W, H <= 8192 (e.g. 1600x1200)");
  expect_bad_argument(run_sc + " --camera 1,2,3", "apfsim: --camera 1,2,3: expected EX,EY,EZ,TX,TY,TZ (six numbers, m)");
  expect_bad_argument(run_sc + " --camera 1,2,3,1,2,3", "apfsim: --camera 1,2,3,1,2,3: eye and target coincide");
  expect_bad_argument(run_sc + " --camera 1,2,3,4,5,inf", "apfsim: --camera 1,2,3,4,5,inf: numbers must be finite");
  expect_bad_argument(run_sc + " --set apf.k_rr", "apfsim: --set apf.k_rr: expected key=value (e.g. apf.k_rr=0)");
  expect_bad_argument(run_sc + " --method=sideways", "apfsim run: --method sideways: expected modified, conventional or khatib");
  expect_bad_argument(run_sc + " --inject-fault state",
                      "apfsim run: --inject-fault 'state': missing @SECONDS (KIND@SECONDS, e.g. state@2.5)");
  expect_bad_argument("scan " + sc + " --at 5,0 --out " + out,
                      "apfsim scan: --at 5,0: expected X,Y,Z (three finite numbers, m)");
  expect_bad_argument("scan " + sc + " --at 5,0,2 --yaw inf --out " + out,
                      "apfsim scan: --yaw inf: expected a finite number (rad)");
  expect_bad_argument("generate " + sc + " --seed 1-3 --out " + out + "/g.yaml",
                      "apfsim generate: --seed 1-3: expected one whole number from 0 to 2^53");
  expect_bad_argument("batch " + sc + " --shard 4/3 --out " + out,
                      "apfsim batch: --shard 4/3: K must be from 1 to N = 3 (shards are 1-based)");
  expect_bad_argument("batch " + sc + " --methods modified,fancy --out " + out,
                      "apfsim batch: --methods modified,fancy: unknown method 'fancy' (expected modified, conventional "
                      "or khatib)");
  expect_bad_argument("reproduce --out " + out + " --noise -1", "apfsim reproduce: --noise -1: expected a number of metres >= 0");
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, GivenLogRateThenOneNumberParseAndEachVerbsCheck) {
  const std::string sc = test::source_path("scenarios/s1_wall.yaml"), out = fresh_dir("log_rate");
  const std::string control = ": must be the control rate (100 Hz) divided by a whole number, e.g. 100, 10 or 1";
  expect_bad_argument("run " + sc + " --log-rate x --out " + out, "apfsim run: --log-rate x: expected a number of Hz");
  expect_bad_argument("compare " + sc + " --log-rate ten --out " + out,
                      "apfsim compare: --log-rate ten: expected a number of Hz");
  expect_bad_argument("run " + sc + " --log-rate nan --out " + out, "apfsim run: --log-rate nan" + control);
  expect_bad_argument("run " + sc + " --log-rate=-10 --out " + out, "apfsim run: --log-rate -10" + control);
  for (const char* bad : {"x", "nan", "inf", "0", "-10"}) {
    expect_bad_argument("batch " + sc + " --log-rate " + bad + " --out " + out,
                        "apfsim batch: --log-rate " + std::string(bad) + ": expected a positive number of Hz");
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, GivenNegativeNumbersAsOptionValuesThenTheyAreTheValues) {
  const std::string sc = test::source_path("scenarios/s1_wall.yaml"), dir = fresh_dir("negative");
  const auto r = run("scan " + sc + " --at -3,0,2 --yaw -1.5 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("scan of s1_wall at [-3.00, 0.00, 2.00]: 28800 rays"), std::string::npos) << r.out;
  const auto a = run("scan " + sc + " --at=-3,0,2 --yaw=-1.5 --out=" + dir);
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(a.out, r.out);
  // --set passes a negative number on to the scenario, which checks it.
  expect_bad_argument("run " + sc + " --set apf.k_rt=-5 --no-render --out " + fresh_dir("negative_run"),
                      sc + ": apf.k_rt: must be >= 0, got -5");
}

TEST(Cli, GivenCli11OnlySyntaxThenWhatTheOldParserSaid) {
  const std::string sc = test::source_path("scenarios/s1_wall.yaml"), out = fresh_dir("syntax");
  // No case or underscore folding, no prefixes, no config file, no /opt.
  for (const char* o : {"--OUT", "--Out", "--ou", "--o", "--config", "--image_size"}) {
    expect_bad_argument("run " + sc + " " + o + " " + out,
                        "apfsim run: unknown option " + std::string(o) + " (see apfsim run --help)");
  }
  expect_bad_argument("run " + sc + " /out " + out, "apfsim run: unexpected argument '/out' " + kRunUsage);
  expect_bad_argument("run " + sc + " -o " + out, "apfsim run: unexpected argument '-o' " + kRunUsage);
  // CLI11's separators are arguments like any other.
  expect_bad_argument("run " + sc + " --", "apfsim run: unexpected argument '--' " + kRunUsage);
  expect_bad_argument("run " + sc + " -- --out " + out, "apfsim run: unexpected argument '--' " + kRunUsage);
  expect_bad_argument("run " + sc + " ++", "apfsim run: unexpected argument '++' " + kRunUsage);
  expect_bad_argument("run " + sc + " ++ --out " + out, "apfsim run: unexpected argument '++' " + kRunUsage);
  expect_bad_argument("schema --", "apfsim schema: unexpected argument '--' (usage: apfsim schema )");
  expect_bad_argument("schema ++", "apfsim schema: unexpected argument '++' (usage: apfsim schema )");
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, MethodsListsEveryBuiltInWithItsDescription) {
  const auto r = test::run_cli("methods");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* m : {"modified ", "conventional ", "khatib "}) EXPECT_NE(r.out.find(m), std::string::npos) << m;
  EXPECT_NE(r.out.find("translational + rotational repulsion"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3) << r.out;
}

TEST(Cli, GivenAnUnknownMethodThenOneLineNamingTheRegisteredOnes) {
  const auto r = test::run_cli("run " + test::source_path("scenarios/s1_wall.yaml") + " --method vfh --no-render");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--method vfh: expected modified, conventional or khatib"), std::string::npos) << r.err;
}

// Two runs into one --out: the second fails at once (exit 1, one line naming
// the directory) while the first holds the directory's lock, and writes nothing.
TEST(Cli, GivenAnOutputDirectoryInUseThenASecondRunFailsAtOnce) {
  const std::string dir = test::fresh_dir("locked_run");
  fs::create_directories(dir);
  std::string err;
  {
    app::DirLock held;
    ASSERT_TRUE(held.acquire(dir, &err)) << err;
    const auto r = test::run_cli("run " + test::source_path("tests/app/scenarios/free_3d.yaml") + " --out " + dir +
                                 " --no-render --set time_limit=1");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err, "apfsim: --out " + dir + ": another apfsim process is writing into this directory\n");
    EXPECT_FALSE(fs::exists(dir + "/summary.json"));
    const auto c = test::run_cli("compare " + test::source_path("tests/app/scenarios/free_3d.yaml") + " --out " + dir +
                                 " --no-render");
    EXPECT_EQ(c.code, 1);
    EXPECT_NE(c.err.find("another apfsim process is writing into this directory"), std::string::npos) << c.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/.apfsim.lock"));  // released and removed
  const auto r = test::run_cli("run " + test::source_path("tests/app/scenarios/free_3d.yaml") + " --out " + dir +
                               " --no-render --set time_limit=1");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/summary.json"));
  EXPECT_FALSE(fs::exists(dir + "/.apfsim.lock"));
}
